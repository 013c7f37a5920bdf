//! Criterion bench `road`: filled in by its issue. Run with `cargo bench -p covib-benches --bench road`.
fn main() {}

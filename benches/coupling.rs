//! Criterion bench `coupling`: filled in by its issue. Run with `cargo bench -p covib-benches --bench coupling`.
fn main() {}

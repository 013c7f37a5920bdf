//! Criterion bench `ride`: filled in by its issue. Run with `cargo bench -p covib-benches --bench ride`.
fn main() {}

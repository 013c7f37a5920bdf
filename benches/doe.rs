//! Criterion bench `doe`: filled in by its issue. Run with `cargo bench -p covib-benches --bench doe`.
fn main() {}

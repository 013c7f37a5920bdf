//! Criterion benchmarks live in `benches/*.rs` beside this file; run `cargo bench -p covib-benches`.

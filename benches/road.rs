//! Criterion bench `road`: a 1 km two-track ISO 8608 profile at 5 cm spacing with 10 000
//! components per track (target ≤ 10 ms). Run with
//! `cargo bench -p covib-benches --bench road`.

use covib_road::{RoadClass, RoadSpec};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn road(c: &mut Criterion) {
    let spec = RoadSpec::new(RoadClass::B, 1000.0)
        .with_components(10_000)
        .with_seed(1);
    c.bench_function("road/1km_dx0.05_K10000_two_tracks", |b| {
        b.iter(|| {
            let road = black_box(spec).build().unwrap();
            black_box(road.profile(0.05).unwrap())
        })
    });
}

criterion_group!(benches, road);
criterion_main!(benches);

//! Criterion bench `ride`: 60 s of the 15-DOF truck at 1 ms steps (60 000 Newmark steps of
//! a 30-state system; target ≤ 20 ms), plus the road under the tyres and the
//! frequency-domain RMS for reference. Run with `cargo bench -p covib-benches --bench ride`.

use covib_road::{RideConfig, RoadClass, TruckModel, TyreInputs, frequency_domain_rms, integrate};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn ride(c: &mut Criterion) {
    let model = TruckModel::baseline();
    let cfg = RideConfig::kmh(RoadClass::B, 60.0);
    let inputs = TyreInputs::generate(&model, &cfg).unwrap();
    c.bench_function("ride/integrate_60s_dt1ms", |b| {
        b.iter(|| {
            black_box(
                integrate(
                    &model,
                    black_box(&inputs),
                    cfg.dt,
                    cfg.settling,
                    cfg.newmark,
                )
                .unwrap(),
            )
        })
    });
    let mut g = c.benchmark_group("ride_reference");
    g.sample_size(10);
    g.bench_function("tyre_inputs_60s_60kmh", |b| {
        b.iter(|| black_box(TyreInputs::generate(&model, black_box(&cfg)).unwrap()))
    });
    g.bench_function("frequency_domain_rms", |b| {
        b.iter(|| black_box(frequency_domain_rms(&model, black_box(&cfg)).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, ride);
criterion_main!(benches);

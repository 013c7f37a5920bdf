//! Criterion bench `ride`: 60 s of the 15-DOF truck (its system file as the generic ride
//! model) at 1 ms
//! steps on a class B road at 60 km/h, seed 1: the integration alone over pre-sampled
//! road inputs (60 000 Newmark steps of a 30-state system with the streaming statistics;
//! target ≤ 20 ms), and the whole simulation with the road generated block by block; plus
//! the road under the tyres sampled at once and the frequency-domain RMS for reference.
//! Run with `cargo bench -p covib-benches --bench ride`.

use covib_road::{
    RideConfig, RideModel, RoadClass, SampledInputs, frequency_domain_rms, integrate, simulate,
};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn ride(c: &mut Criterion) {
    let truck = covib_vehicle::model();
    let model = RideModel::from_system(truck, &truck.parameters.baseline())
        .expect("the truck file is a ride model");
    let cfg = RideConfig::kmh(RoadClass::B, 60.0);
    let road = cfg
        .road_spec(model.x_front() - model.x_rear())
        .unwrap()
        .build()
        .unwrap();
    let sample =
        || SampledInputs::from_road(&model, &road, cfg.speed, cfg.dt, cfg.steps()).unwrap();
    let inputs = sample();
    c.bench_function("ride/integrate_60s_dt1ms", |b| {
        b.iter_batched_ref(
            || inputs.clone(),
            |inputs| black_box(integrate(&model, inputs, &cfg, &mut ()).unwrap()),
            criterion::BatchSize::LargeInput,
        )
    });
    c.bench_function("ride/simulate_60s_dt1ms", |b| {
        b.iter(|| black_box(simulate(&model, black_box(&cfg)).unwrap()))
    });
    let mut g = c.benchmark_group("ride_reference");
    g.sample_size(10);
    g.bench_function("tyre_inputs_60s_60kmh", |b| b.iter(|| black_box(sample())));
    g.bench_function("frequency_domain_rms", |b| {
        b.iter(|| black_box(frequency_domain_rms(&model, black_box(&cfg)).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, ride);
criterion_main!(benches);

//! Criterion bench `study`: the truck's sensitivity study (`covib sensitivity --samples 1024
//! --seed 1`: the Saltelli design over its 55 study variables, 1024 × 57 = 58 368 coupling
//! analyses, and the Sobol indices of γ and λ with 1000 bootstrap resamples) and its
//! NSGA-II run (`covib optimize --minimize lambda_cab,lambda_car`, population 100, 100
//! generations, seed 1: 10 100 coupling analyses), both on rayon's default pool (every
//! core), with fixed seeds.
//! Run with `cargo bench -p covib-benches --bench study`.
use covib_doe::Nsga2Config;
use covib_study::{
    Goals, Objective, Output, OutputSet, Sense, SensitivityConfig, optimize, sensitivity,
};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

/// The whole sensitivity study of the truck at base size 1024.
fn sensitivity_truck(c: &mut Criterion) {
    let truck = covib_vehicle::model();
    let base = truck.parameters.baseline();
    let config = SensitivityConfig::new(1024, 1);
    let mut g = c.benchmark_group("study");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(30));
    g.bench_function("sensitivity_truck_n1024_seed1", |b| {
        b.iter(|| sensitivity(truck, black_box(&base), &config, &|_| {}).unwrap())
    });
    g.finish();
}

/// NSGA-II on the truck: minimize λ_cab and λ_car over the 55 study variables.
fn nsga2_truck(c: &mut Criterion) {
    let truck = covib_vehicle::model();
    let base = truck.parameters.baseline();
    let set = OutputSet::of(truck);
    let goals = Goals::new(
        vec![
            Objective {
                output: Output::Lambda(0),
                sense: Sense::Minimize,
            },
            Objective {
                output: Output::Lambda(1),
                sense: Sense::Minimize,
            },
        ],
        vec![],
        &set,
    )
    .unwrap();
    let config = Nsga2Config {
        population: 100,
        generations: 100,
        seed: 1,
        ..Nsga2Config::default()
    };
    let mut g = c.benchmark_group("study");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(20));
    g.bench_function("nsga2_truck_lambda_p100_g100_seed1", |b| {
        b.iter(|| optimize(truck, black_box(&base), &goals, &config, &|_| {}).unwrap())
    });
    g.finish();
}

criterion_group!(benches, sensitivity_truck, nsga2_truck);
criterion_main!(benches);

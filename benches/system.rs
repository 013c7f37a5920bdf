//! Criterion bench `system`: reading and building a system file, the whole analysis of a
//! system, and the truck's design study through its file (the sampling stage of
//! `covib study --samples 10000 --seed 1` on every core, and the study's own `γ → λ`
//! network, and the formatting of its `samples.csv`), with fixed seeds.
//! Run with `cargo bench -p covib-benches --bench system`.
use covib_study::{StudyConfig, attenuation_network, csv_rows, sample};
use covib_system::{Format, SystemModel, read};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

fn example(name: &str) -> String {
    let path = format!("{}/../examples/systems/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(path).expect("the example exists")
}

/// Reading a file (parse, check, compile every expression), and reading plus building the
/// whole system (evaluate at the file's values, build and assemble `M, C, K`).
fn read_and_build(c: &mut Criterion) {
    let mut g = c.benchmark_group("system");
    for name in ["truck.toml", "powertrain.toml"] {
        let text = example(name);
        g.bench_function(format!("read_{name}"), |b| {
            b.iter(|| read(black_box(&text), Format::Toml, name).unwrap())
        });
        g.bench_function(format!("read_build_assemble_{name}"), |b| {
            b.iter(|| {
                let m = read(black_box(&text), Format::Toml, name).unwrap();
                let ev = m.evaluate(&m.parameters.baseline()).unwrap();
                m.mount_system(&ev).unwrap().assemble().unwrap()
            })
        });
    }
    g.finish();
}

/// Everything `covib analyze` computes (normal modes with their energy distribution, damped
/// modes, the static state, γ, λ and the modes of `D_coupled`), for a model already read.
fn analyze(c: &mut Criterion) {
    let mut g = c.benchmark_group("system");
    for name in ["powertrain.toml", "truck.toml"] {
        let m: SystemModel = read(&example(name), Format::Toml, name).unwrap();
        let values = m.parameters.baseline();
        g.bench_function(format!("analyze_{name}"), |b| {
            b.iter(|| m.analyze(black_box(&values)).unwrap())
        });
    }
    g.finish();
}

/// The sampling stage of `covib study --samples 10000 --seed 1` on the embedded truck's
/// file: the Latin hypercube over its 55 study variables and the coupling analysis (both
/// `γ`, both `λ`) of every sample, in parallel on rayon's default pool (every core).
fn study_sampling(c: &mut Criterion) {
    let truck = covib_vehicle::model();
    let base = truck.parameters.baseline();
    let config = StudyConfig {
        samples: 10_000,
        seed: 1,
    };
    let mut g = c.benchmark_group("study");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(10));
    g.bench_function("sample_gamma_lambda_n10000_seed1", |b| {
        b.iter(|| sample(truck, black_box(&base), &config, &|_| {}).unwrap())
    });
    // The study's own network: (γ_cab, γ_car) → (λ_cab, λ_car) at those samples, trained on
    // 9000 of them (docs/MODEL.md §5 split).
    let samples = sample(truck, &base, &config, &|_| {}).unwrap();
    let net = attenuation_network(&samples, 1).unwrap();
    eprintln!(
        "study network: {:?}, test MSE [0,1] {:?}",
        net.report(),
        net.test_mse()
    );
    g.bench_function("train_study_lambda_n10000_seed1", |bch| {
        bch.iter(|| attenuation_network(black_box(&samples), 1).unwrap())
    });
    // The lines of samples.csv for those samples (590 000 numbers, one core), and the same
    // numbers by std's `{}`, whose bytes they are.
    let (d, r) = (samples.variables.len(), samples.responses.len());
    g.bench_function("samples_csv_rows_n10000", |bch| {
        bch.iter(|| csv_rows(black_box(&samples.x), black_box(&samples.y), d, r))
    });
    g.bench_function("samples_csv_std_display_n10000", |bch| {
        bch.iter(|| {
            use std::fmt::Write;
            let mut out = String::with_capacity(samples.x.len() * 20);
            for v in black_box(&samples.x).iter().chain(&samples.y) {
                let _ = write!(out, "{v},");
            }
            out
        })
    });
    g.finish();
}

criterion_group!(benches, read_and_build, analyze, study_sampling);
criterion_main!(benches);

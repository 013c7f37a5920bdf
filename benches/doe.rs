//! Criterion bench `doe`: the generic design-of-experiments kernels: Latin hypercube
//! sampling, the d = 55 quadratic response surface fit, BPNN training (on a smooth synthetic
//! map to the 1e-8 goal), Sobol indices (the Saltelli design and the
//! estimators with their bootstrap, at the truck's size) and NSGA-II's own overhead on
//! ZDT1, all with fixed seeds.
//! Run with `cargo bench -p covib-benches --bench doe`.
use covib_doe::{
    BpnnConfig, Interval, Nsga2Config, Problem, QuadraticOptions, SaltelliDesign, SobolOptions,
    fit_quadratic, latin_hypercube, maximin_improve, nsga2, sobol_indices, train_bpnn,
};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

fn lhs(c: &mut Criterion) {
    c.bench_function("lhs_n10000_d55_seed1", |b| {
        b.iter(|| latin_hypercube(black_box(10_000), 55, 1).unwrap())
    });
    let base = latin_hypercube(1000, 55, 1).unwrap();
    let mut g = c.benchmark_group("lhs_maximin");
    g.sample_size(10);
    g.bench_function("maximin_n1000_d55_swaps1000", |b| {
        b.iter(|| {
            let mut d = base.clone();
            maximin_improve(&mut d, 1000, 2)
        })
    });
    g.finish();
}

/// 10 000 samples of a smooth non-quadratic response in 55 variables (±10 % bounds).
fn quadratic_data() -> (Vec<f64>, Vec<f64>, Vec<Interval>) {
    let d = 55;
    let bounds: Vec<Interval> = (0..d)
        .map(|i| Interval::relative(1.0 + i as f64, 0.1).unwrap())
        .collect();
    let x = latin_hypercube(10_000, d, 3)
        .unwrap()
        .map_to(&bounds)
        .unwrap();
    let y = x
        .chunks_exact(d)
        .map(|r| {
            r.iter()
                .enumerate()
                .map(|(i, v)| (v / (1.0 + i as f64)).ln() * (1.0 + (i % 7) as f64))
                .sum::<f64>()
                .exp()
        })
        .collect();
    (x, y, bounds)
}

fn quadratic(c: &mut Criterion) {
    let (x, y, bounds) = quadratic_data();
    let mut g = c.benchmark_group("quadratic");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(30));
    for holdout in [0.0, 0.2] {
        let opts = QuadraticOptions {
            holdout_fraction: holdout,
            seed: 4,
        };
        g.bench_function(format!("fit_n10000_d55_holdout{holdout}"), |b| {
            b.iter(|| fit_quadratic(&x, &y, &bounds, &opts).unwrap())
        });
    }
    g.finish();
}

/// 10 000 samples of the smooth map (sin x1 + x2², x1·x2) on [-2, 2] × [0, 1]; the
/// default split trains on 9000 (7650 training + 1350 validation), 1000 test.
fn bpnn(c: &mut Criterion) {
    let b = [
        Interval::new(-2.0, 2.0).unwrap(),
        Interval::new(0.0, 1.0).unwrap(),
    ];
    let x = latin_hypercube(10_000, 2, 5).unwrap().map_to(&b).unwrap();
    let t: Vec<f64> = x
        .chunks_exact(2)
        .flat_map(|r| [r[0].sin() + r[1] * r[1], r[0] * r[1]])
        .collect();
    let cfg = BpnnConfig::default();
    let net = train_bpnn(&x, &t, 2, 2, &cfg).unwrap();
    eprintln!(
        "bpnn 2-10-2: {:?}, test MSE [0,1] {:?}",
        net.report(),
        net.test_mse()
    );
    let mut g = c.benchmark_group("bpnn");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(20));
    g.bench_function("train_2_10_2_n10000_default_split", |bch| {
        bch.iter(|| train_bpnn(&x, &t, 2, 2, &cfg).unwrap())
    });
    g.finish();
}

/// Sobol indices at the truck's size: d = 55 parameters, N = 1024 base points, so
/// N (d + 2) = 58 368 rows (as many coupling analyses on the truck). The model here is a
/// cheap analytic one, `Σ_i (1 + i mod 5) x_i + x_0 x_1`, so the figures are the design's
/// and the estimators' own cost: generating every row, and S1, ST with 1000 bootstrap
/// resamples.
fn sobol(c: &mut Criterion) {
    let d = 55;
    let bounds: Vec<Interval> = (0..d)
        .map(|i| Interval::relative(1.0 + i as f64, 0.1).unwrap())
        .collect();
    let des = SaltelliDesign::new(&bounds, 1024, 1).unwrap();
    let rows = des.n_rows();
    let x = des.rows(0..rows).unwrap();
    let y: Vec<f64> = x
        .chunks_exact(d)
        .map(|r| {
            r.iter()
                .enumerate()
                .map(|(i, v)| (1 + i % 5) as f64 * v)
                .sum::<f64>()
                + r[0] * r[1]
        })
        .collect();
    let mut g = c.benchmark_group("sobol");
    g.sample_size(20);
    g.bench_function("saltelli_rows_d55_n1024", |b| {
        b.iter(|| des.rows(black_box(0..rows)).unwrap())
    });
    g.bench_function("indices_d55_n1024_bootstrap1000", |b| {
        b.iter(|| sobol_indices(d, black_box(&y), &SobolOptions::default()).unwrap())
    });
    g.finish();
}

/// NSGA-II's own overhead: population 100, 100 generations (10 100 evaluations) on ZDT1
/// (30 variables), whose evaluation costs next to nothing; on the truck the 10 000
/// coupling analyses dominate.
fn nsga2_zdt1(c: &mut Criterion) {
    let problem = Problem {
        bounds: vec![Interval::new(0.0, 1.0).unwrap(); 30],
        n_objectives: 2,
        n_constraints: 0,
    };
    let config = Nsga2Config {
        population: 100,
        generations: 100,
        seed: 1,
        ..Default::default()
    };
    let zdt1 = |x: &[f64], f: &mut [f64], _: &mut [f64]| -> Result<(), std::convert::Infallible> {
        let g = 1.0 + 9.0 * x[1..].iter().sum::<f64>() / 29.0;
        f[0] = x[0];
        f[1] = g * (1.0 - (x[0] / g).sqrt());
        Ok(())
    };
    let mut g = c.benchmark_group("nsga2");
    g.sample_size(20);
    g.bench_function("zdt1_pop100_gen100", |b| {
        b.iter(|| nsga2(black_box(&problem), &config, zdt1).unwrap())
    });
    g.finish();
}

criterion_group!(benches, lhs, quadratic, bpnn, sobol, nsga2_zdt1);
criterion_main!(benches);

//! Criterion bench `coupling`: the full coupling analysis of the 18-state truck (docs/MODEL.md §3
//! baseline; chassis basis on 4 ground suspensions, cab on 4 mounts, carriage on 8; both γ,
//! both λ), by the fast [`covib_coupling::Analyzer`] and by the reference path, plus the
//! `‖H‖₂` kernels alone. Run with `cargo bench -p covib-benches --bench coupling`.
//!
//! - `truck_18_states`: the baseline and 64 jittered trucks, one design at a time
//!   ([`Analyzer::analyze_into`], the Schur path) and as one batch
//!   ([`Analyzer::analyze_batch`], the squared Smith path; criterion reports the time per
//!   design through its element throughput);
//! - `kernel_vs_size`: seeded asymmetric chains of 2, 3, 6 and 10 bodies (covib-testkit's
//!   `body_chain`: 12, 18, 36 and 60 states, nothing decoupled), both APIs;
//! - `study_designs`: 256 designs of the truck's study drawn as `covib study` draws them
//!   (the Latin hypercube over the study space, every parameter evaluated and the coupling
//!   set assembled): the evaluation and assembly alone, then with the per-design analysis
//!   the study runs today, then with the batch API.
//!
//! Every assembly is built before the timed loops except in `study_designs`, so the
//! other groups measure covib-coupling only.

use std::hint::black_box;

use covib_coupling::{Analyzer, Coefficients, LyapunovWorkspace, StateSpace, inspection_norm};
use covib_mount::Assembly;
use covib_system::{Quantity, Role};
use covib_vehicle::{Params, registry};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The baseline truck (covib-vehicle's assembly of docs/MODEL.md §3, with its assumed chassis and
/// suspension values), every stiffness and damping of the coupling model scaled by
/// `1 + jitter·u`, `u` uniform in `[-1, 1]` from `rng` (jitter 0 gives the baseline). Built
/// outside the timed loops, so the bench measures covib-coupling only.
fn truck(rng: &mut ChaCha8Rng, jitter: f64) -> Assembly {
    let mut p = Params::baseline();
    for (i, s) in registry::all().iter().enumerate().filter(|(_, s)| {
        matches!(s.quantity, Some(Quantity::Stiffness | Quantity::Damping))
            && s.role != Some(Role::RideAssumed)
    }) {
        p.set_at(i, s.value * (1.0 + jitter * rng.random_range(-1.0..=1.0)))
            .expect("a jitter below 100 % keeps every value >= 0");
    }
    covib_vehicle::truck::assemble(&p).expect("the jittered truck assembles")
}

const SPRUNG: [&str; 2] = ["cab", "carriage"];

fn bench_truck(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(2015);
    let baseline = truck(&mut rng, 0.0);
    let samples: Vec<Assembly> = (0..64).map(|_| truck(&mut rng, 0.1)).collect();
    let mut analyzer = Analyzer::new();
    let mut out = Coefficients::default();
    analyzer
        .analyze_into(&baseline, "chassis", &SPRUNG, &mut out)
        .unwrap();
    println!(
        "baseline: gamma = {:?}, lambda = {:?}",
        out.gamma, out.lambda
    );

    let mut g = c.benchmark_group("truck_18_states");
    g.bench_function("analyzer_baseline", |b| {
        b.iter(|| {
            analyzer
                .analyze_into(black_box(&baseline), "chassis", &SPRUNG, &mut out)
                .unwrap();
            black_box(&out);
        })
    });
    let mut i = 0;
    g.bench_function("analyzer_jittered_samples", |b| {
        b.iter(|| {
            i = (i + 1) % samples.len();
            analyzer
                .analyze_into(black_box(&samples[i]), "chassis", &SPRUNG, &mut out)
                .unwrap();
            black_box(&out);
        })
    });
    let mut batch_out = Vec::new();
    g.throughput(Throughput::Elements(samples.len() as u64));
    g.bench_function("analyzer_jittered_batch", |b| {
        b.iter(|| {
            analyzer.analyze_batch(black_box(&samples), "chassis", &SPRUNG, &mut batch_out);
            black_box(&batch_out);
        })
    });
    g.throughput(Throughput::Elements(1));
    g.bench_function("reference_state_space", |b| {
        b.iter(|| {
            let ss = StateSpace::new(black_box(&baseline), "chassis", &SPRUNG).unwrap();
            black_box((
                ss.coupling_coefficients(),
                ss.attenuation_coefficients().unwrap(),
            ))
        })
    });
    let d = StateSpace::new(&baseline, "chassis", &SPRUNG)
        .unwrap()
        .d_coupled()
        .clone();
    let mut ws = LyapunovWorkspace::new();
    g.bench_function("h_norm_fast_18", |b| {
        b.iter(|| black_box(ws.inspection_norm(black_box(&d)).unwrap()))
    });
    g.bench_function("h_norm_reference_18", |b| {
        b.iter(|| black_box(inspection_norm(black_box(&d)).unwrap()))
    });
    g.finish();
}

/// Designs per size in `kernel_vs_size`: two full batches of four lanes.
const CHAIN_DESIGNS: u64 = 8;

fn bench_sizes(c: &mut Criterion) {
    let mut g = c.benchmark_group("kernel_vs_size");
    for bodies in [2usize, 3, 6, 10] {
        let states = 6 * bodies;
        let (basis, sprung) = covib_testkit::systems::chain_names(bodies);
        let sprung: Vec<&str> = sprung.iter().map(String::as_str).collect();
        let asms: Vec<Assembly> = (0..CHAIN_DESIGNS)
            .map(|s| covib_testkit::systems::body_chain(bodies, 2015 + s))
            .collect();
        let mut analyzer = Analyzer::new();
        let mut out = Coefficients::default();
        let mut batch_out = Vec::new();
        g.throughput(Throughput::Elements(CHAIN_DESIGNS));
        g.bench_with_input(BenchmarkId::new("analyze", states), &asms, |b, asms| {
            b.iter(|| {
                for asm in asms {
                    analyzer
                        .analyze_into(black_box(asm), &basis, &sprung, &mut out)
                        .unwrap();
                    black_box(&out);
                }
            })
        });
        g.bench_with_input(BenchmarkId::new("batch", states), &asms, |b, asms| {
            b.iter(|| {
                analyzer.analyze_batch(black_box(asms), &basis, &sprung, &mut batch_out);
                black_box(&batch_out);
            })
        });
    }
    g.finish();
}

/// Designs drawn in `study_designs`, and the batch size of its batch variant.
const STUDY_DESIGNS: usize = 256;
const STUDY_BATCH: usize = 64;

fn bench_study_designs(c: &mut Criterion) {
    let model = covib_vehicle::model();
    let space = covib_study::StudySpace::of(model).unwrap();
    let d = space.dim();
    let x = covib_doe::latin_hypercube(STUDY_DESIGNS, d, 2015)
        .unwrap()
        .map_to(&space.bounds)
        .unwrap();
    let coupling = model.coupling.as_ref().unwrap();
    let names: Vec<&str> = coupling
        .subsystems
        .iter()
        .map(|s| s.name.as_str())
        .collect();
    let base = model.parameters.baseline();
    // the study's per-sample work up to the assembly of the coupling set
    let assemble = |row: &[f64], values: &mut Vec<f64>| -> Assembly {
        for (&k, &v) in space.index.iter().zip(row) {
            values[k] = v;
        }
        let ev = model.evaluate(values).unwrap();
        model.coupling_assembly(&ev).unwrap().unwrap()
    };
    let mut g = c.benchmark_group("study_designs");
    g.throughput(Throughput::Elements(STUDY_DESIGNS as u64));
    let mut values = base.clone();
    g.bench_function("evaluate_and_assemble", |b| {
        b.iter(|| {
            for row in x.chunks(d) {
                black_box(assemble(row, &mut values));
            }
        })
    });
    let mut analyzer = Analyzer::new();
    let mut out = Coefficients::default();
    g.bench_function("per_design_analyze", |b| {
        b.iter(|| {
            for row in x.chunks(d) {
                let asm = assemble(row, &mut values);
                analyzer
                    .analyze_into(&asm, &coupling.base_name, &names, &mut out)
                    .unwrap();
                black_box(&out);
            }
        })
    });
    let mut asms = Vec::with_capacity(STUDY_BATCH);
    let mut batch_out = Vec::new();
    g.bench_function("batched_analyze", |b| {
        b.iter(|| {
            for rows in x.chunks(d * STUDY_BATCH) {
                asms.clear();
                asms.extend(rows.chunks(d).map(|row| assemble(row, &mut values)));
                analyzer.analyze_batch(&asms, &coupling.base_name, &names, &mut batch_out);
                black_box(&batch_out);
            }
        })
    });
    // what `covib study` runs per batch: `CouplingRunner::coefficients_batch`, whose system
    // of the coupling set is refilled design after design instead of built again
    let rows: Vec<Vec<f64>> = x
        .chunks(d)
        .map(|row| {
            let mut v = base.clone();
            for (&k, &xv) in space.index.iter().zip(row) {
                v[k] = xv;
            }
            v
        })
        .collect();
    let mut runner = covib_system::CouplingRunner::new();
    let mut runner_out = Vec::new();
    g.bench_function("study_runner", |b| {
        b.iter(|| {
            for batch in rows.chunks(STUDY_BATCH) {
                runner.coefficients_batch(
                    model,
                    batch.iter().map(|r| r.as_slice()),
                    &mut runner_out,
                );
                black_box(&runner_out);
            }
        })
    });
    g.finish();
}

criterion_group!(benches, bench_truck, bench_sizes, bench_study_designs);
criterion_main!(benches);

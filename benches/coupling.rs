//! Criterion bench `coupling`: the full coupling analysis of the 18-state truck (MODEL.md §3
//! baseline; chassis basis on 4 ground suspensions, cab on 4 mounts, carriage on 8; both γ,
//! both λ), by the fast [`covib_coupling::Analyzer`] and by the reference path, plus the
//! `‖H‖₂` kernels alone. Run with `cargo bench -p covib-benches --bench coupling`.
//!
//! The truck is assembled by covib-vehicle before the timed loops, so the bench measures
//! covib-coupling only.

use std::hint::black_box;

use covib_coupling::{Analyzer, Coefficients, LyapunovWorkspace, StateSpace, inspection_norm};
use covib_mount::Assembly;
use covib_system::{Quantity, Role};
use covib_vehicle::{Params, registry};
use criterion::{Criterion, criterion_group, criterion_main};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The baseline truck (covib-vehicle's assembly of MODEL.md §3, with its assumed chassis and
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

criterion_group!(benches, bench_truck);
criterion_main!(benches);

//! Criterion bench `coupling`: the full coupling analysis of the 18-state truck (MODEL.md §3
//! baseline; chassis basis on 4 ground suspensions, cab on 4 mounts, carriage on 8; both γ,
//! both λ), by the fast [`covib_coupling::Analyzer`] and by the reference path, plus the
//! `‖H‖₂` kernels alone. Run with `cargo bench -p covib-benches --bench coupling`.
//!
//! The truck is built here by hand (not with covib-vehicle) so that the bench measures
//! covib-coupling only: a vertical spring `k` at plan point `(x, y)` relative to a body's
//! CoG has displacement row `e = (1, y, -x)` over `(z, α, β)`, and a mount joining body `s`
//! to body `b` adds `k [e_s, -e_b]ᵀ [e_s, -e_b]` to `K` (and `c …` to `C`).

use std::hint::black_box;

use covib_coupling::{Analyzer, Coefficients, LyapunovWorkspace, StateSpace, inspection_norm};
use covib_mount::{Assembly, BodyBlock};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Adds a vertical spring-damper between body `s` (row `e_s`) and body `b` (row `e_b`, or
/// the ground).
fn add_mount(
    asm: &mut Assembly,
    s: usize,
    e_s: [f64; 3],
    b: Option<(usize, [f64; 3])>,
    k: f64,
    c: f64,
) {
    let mut e = [0.0; 9];
    for i in 0..3 {
        e[asm.bodies[s].offset + i] += e_s[i];
    }
    if let Some((b, e_b)) = b {
        for i in 0..3 {
            e[asm.bodies[b].offset + i] -= e_b[i];
        }
    }
    for i in 0..9 {
        for j in 0..9 {
            asm.k[(i, j)] += k * e[i] * e[j];
            asm.c[(i, j)] += c * e[i] * e[j];
        }
    }
}

/// The baseline truck of MODEL.md §3 (chassis mass and inertias, suspension damping: the
/// assumed values), each stiffness and damping scaled by `1 + jitter·u`, `u` uniform in
/// `[-1, 1]` from `rng` (jitter 0 gives the baseline).
fn truck(rng: &mut ChaCha8Rng, jitter: f64) -> Assembly {
    let mut f = || 1.0 + jitter * rng.random_range(-1.0..=1.0);
    let m = DMatrix::from_diagonal(&DVector::from_vec(vec![
        3500.0, 800.0, 20000.0, 2280.0, 314.0, 478.0, 10000.0, 1257.0, 1519.0,
    ]));
    let bodies = ["chassis", "cab", "carriage"]
        .iter()
        .enumerate()
        .map(|(i, n)| BodyBlock {
            name: n.to_string(),
            offset: 3 * i,
            ndof: 3,
        })
        .collect();
    let mut asm = Assembly {
        bodies,
        m,
        c: DMatrix::zeros(9, 9),
        k: DMatrix::zeros(9, 9),
    };
    let row = |x: f64, y: f64| [1.0, y, -x];
    let (l1, l2, l3, l4, l5, l6) = (3.2, 0.875, 0.9, 0.9, 2.704, 0.2);
    for (x, y, k, c) in [
        (l1, l3, 595390.0, 12000.0),
        (l1, -l3, 595390.0, 12000.0),
        (-l2, l4, 1552200.0, 24000.0),
        (-l2, -l4, 1552200.0, 24000.0),
    ] {
        add_mount(&mut asm, 0, row(x, y), None, k * f(), c * f());
    }
    for (x, y, k, c) in [
        (0.977, 0.8, 48000.0, 5300.0),
        (0.977, -0.8, 48000.0, 5300.0),
        (-0.977, 0.8, 30000.0, 6100.0),
        (-0.977, -0.8, 30000.0, 6100.0),
    ] {
        add_mount(
            &mut asm,
            1,
            row(x, y),
            Some((0, row(l5 + x, y))),
            k * f(),
            c * f(),
        );
    }
    for (x, y) in [
        (2.0, 1.0),
        (2.0, -1.0),
        (1.1, 1.0),
        (1.1, -1.0),
        (-1.1, 1.0),
        (-1.1, -1.0),
        (-2.0, 1.0),
        (-2.0, -1.0),
    ] {
        add_mount(
            &mut asm,
            2,
            row(x, y),
            Some((0, row(-l6 + x, y))),
            4.83e6 * f(),
            1300.0 * f(),
        );
    }
    asm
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

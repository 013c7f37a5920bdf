//! Sobol indices against analytic values: the Ishigami function and an additive linear
//! model; bootstrap intervals that cover them; the same bits for 1 and 2 threads.

use covib_doe::{Interval, SaltelliDesign, SobolIndices, SobolOptions, sobol_indices};
use rayon::prelude::*;
use std::f64::consts::PI;

/// Evaluates `f` at every row of `design`, in parallel, in design order.
fn evaluate(design: &SaltelliDesign, f: impl Fn(&[f64]) -> f64 + Sync) -> Vec<f64> {
    let d = design.n_params();
    let x = design.rows(0..design.n_rows()).unwrap();
    x.par_chunks_exact(d).map(&f).collect()
}

const A: f64 = 7.0;
const B: f64 = 0.1;

/// Ishigami & Homma (1990): `f = sin x1 + a sin² x2 + b x3⁴ sin x1`, `x_i ~ U[−π, π]`.
fn ishigami(x: &[f64]) -> f64 {
    x[0].sin() + A * x[1].sin().powi(2) + B * x[2].powi(4) * x[0].sin()
}

/// The analytic indices of the Ishigami function, from its closed-form variances
/// (Sobol' & Levitan 1999; Saltelli et al. 2008, "Global Sensitivity Analysis: The
/// Primer", §4.7). With `E[sin² x] = 1/2`, `E[sin⁴ x] = 3/8`, `E[x⁴] = π⁴/5`,
/// `E[x⁸] = π⁸/9` on `U[−π, π]`:
///
/// * `V1 = Var E[f | x1] = Var((1 + b π⁴/5) sin x1) = ½ (1 + b π⁴/5)²`;
/// * `V2 = Var(a sin² x2) = a² (3/8 − 1/4) = a²/8`;
/// * `V3 = 0` (`E[f | x3] = a/2` does not depend on `x3`, as `E[sin x1] = 0`);
/// * `V13 = Var(b sin x1 (x3⁴ − π⁴/5)) = ½ b² (π⁸/9 − π⁸/25) = 8 b² π⁸ / 225`;
/// * `V = V1 + V2 + V13 = a²/8 + b π⁴/5 + b² π⁸/18 + 1/2`.
///
/// So `S1 = (V1, V2, 0)/V`, `ST = (V1 + V13, V2, V13)/V`; for `a = 7`, `b = 0.1`:
/// `V = 13.8446`, `S1 = (0.3139, 0.4424, 0)`, `ST = (0.5576, 0.4424, 0.2437)`.
fn ishigami_indices() -> ([f64; 3], [f64; 3]) {
    let v1 = 0.5 * (1.0 + B * PI.powi(4) / 5.0).powi(2);
    let v2 = A * A / 8.0;
    let v13 = 8.0 * B * B * PI.powi(8) / 225.0;
    let v = A * A / 8.0 + B * PI.powi(4) / 5.0 + B * B * PI.powi(8) / 18.0 + 0.5;
    assert!((v1 + v2 + v13 - v).abs() < 1e-12 * v, "variances add up");
    ([v1 / v, v2 / v, 0.0], [(v1 + v13) / v, v2 / v, v13 / v])
}

fn ishigami_run(n: usize, seed: u64) -> SobolIndices {
    let bounds = [Interval::new(-PI, PI).unwrap(); 3];
    let des = SaltelliDesign::new(&bounds, n, seed).unwrap();
    let y = evaluate(&des, ishigami);
    sobol_indices(
        3,
        &y,
        &SobolOptions {
            resamples: 1000,
            seed: seed + 1,
        },
    )
    .unwrap()
}

/// N = 2^14 base points (81 920 evaluations). The estimators' plain Monte-Carlo
/// standard deviation at this N, which the bootstrap measures (it treats the base
/// points as independent), is 0.0035-0.011 here (half-widths 0.007-0.022 / 1.96), so a
/// tolerance of 0.01 on every index is one to three such deviations; the scrambled
/// Sobol' points do better than independent ones (errors of about 1e-3 measured), and
/// the intervals must cover the analytic values.
#[test]
fn ishigami_matches_analytic_indices() {
    let (s1_true, st_true) = ishigami_indices();
    assert!((s1_true[0] - 0.3139).abs() < 5e-5 && (s1_true[1] - 0.4424).abs() < 5e-5);
    assert!((st_true[0] - 0.5576).abs() < 5e-5 && (st_true[2] - 0.2437).abs() < 5e-5);
    let s = ishigami_run(1 << 14, 1);
    eprintln!("Ishigami N=2^14: {s:?}");
    for i in 0..3 {
        assert!((s.s1[i] - s1_true[i]).abs() < 0.01, "S1[{i}] = {}", s.s1[i]);
        assert!((s.st[i] - st_true[i]).abs() < 0.01, "ST[{i}] = {}", s.st[i]);
        assert!((s.s1[i] - s1_true[i]).abs() <= s.s1_conf[i], "S1 CI {i}");
        assert!((s.st[i] - st_true[i]).abs() <= s.st_conf[i], "ST CI {i}");
        assert!(s.s1_conf[i] > 0.0 && s.s1_conf[i] < 0.03);
        assert!(s.st_conf[i] > 0.0 && s.st_conf[i] < 0.03);
    }
}

/// Additive linear model `f = Σ c_i x_i` with `x_i ~ U[lo_i, hi_i]` of widths `w_i`:
/// `Var f = Σ c_i² w_i²/12` and there are no interactions, so
/// `S1_i = ST_i = c_i² w_i² / Σ_j c_j² w_j²` (`c_i² / Σ c_j²` for equal widths).
#[test]
fn additive_linear_model_has_exact_indices() {
    let c = [1.0, -2.0, 0.5, 3.0, 0.0];
    let bounds = [
        Interval::new(0.0, 1.0).unwrap(),
        Interval::new(-1.0, 0.0).unwrap(),
        Interval::new(2.0, 4.0).unwrap(),
        Interval::new(10.0, 10.5).unwrap(),
        Interval::new(-5.0, 5.0).unwrap(),
    ];
    let w2: Vec<f64> = c
        .iter()
        .zip(&bounds)
        .map(|(ci, b)| (ci * b.width()).powi(2))
        .collect();
    let total: f64 = w2.iter().sum();
    let des = SaltelliDesign::new(&bounds, 1 << 12, 3).unwrap();
    let y = evaluate(&des, |x| x.iter().zip(&c).map(|(xi, ci)| xi * ci).sum());
    let s = sobol_indices(5, &y, &SobolOptions::default()).unwrap();
    eprintln!("linear: {s:?}");
    for (i, wi) in w2.iter().enumerate() {
        let exact = wi / total;
        assert!(
            (s.s1[i] - exact).abs() < 0.01,
            "S1[{i}] {} vs {exact}",
            s.s1[i]
        );
        assert!(
            (s.st[i] - exact).abs() < 0.01,
            "ST[{i}] {} vs {exact}",
            s.st[i]
        );
        assert!((s.s1[i] - exact).abs() <= s.s1_conf[i] || exact == 0.0);
        assert!((s.st[i] - exact).abs() <= s.st_conf[i] || exact == 0.0);
    }
    // A parameter the model ignores has f(A_B) = f(A) exactly: S1 = ST = 0 and no spread.
    assert_eq!(
        (s.s1[4], s.st[4], s.s1_conf[4], s.st_conf[4]),
        (0.0, 0.0, 0.0, 0.0)
    );
    // Exact variance of the 2N values against Σ c_i² w_i²/12 (sampling error only).
    assert!((s.variance - total / 12.0).abs() < 0.01 * total / 12.0);
}

/// Adding a constant to the model changes nothing but rounding (centring).
#[test]
fn indices_do_not_depend_on_the_models_offset() {
    let bounds = [Interval::new(-PI, PI).unwrap(); 3];
    let des = SaltelliDesign::new(&bounds, 256, 4).unwrap();
    let y = evaluate(&des, ishigami);
    let y_off: Vec<f64> = y.iter().map(|v| v + 1000.0).collect();
    let o = SobolOptions::default();
    let (a, b) = (
        sobol_indices(3, &y, &o).unwrap(),
        sobol_indices(3, &y_off, &o).unwrap(),
    );
    for i in 0..3 {
        assert!((a.s1[i] - b.s1[i]).abs() < 1e-9);
        assert!((a.st[i] - b.st[i]).abs() < 1e-9);
        assert!((a.s1_conf[i] - b.s1_conf[i]).abs() < 1e-9);
    }
}

/// The same seed gives the same bits with 1 and 2 threads (two explicit pools), for the
/// design, the evaluations and the indices with their intervals.
#[test]
fn same_bits_for_one_and_two_threads() {
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| ishigami_run(1 << 10, 9))
    };
    let (a, b) = (run(1), run(2));
    let bits = |s: &SobolIndices| {
        [&s.s1, &s.s1_conf, &s.st, &s.st_conf]
            .iter()
            .flat_map(|v| v.iter().map(|x| x.to_bits()))
            .chain([s.variance.to_bits()])
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&b));
    // Another resampling seed moves the intervals, not the point estimates.
    let bounds = [Interval::new(-PI, PI).unwrap(); 3];
    let des = SaltelliDesign::new(&bounds, 1 << 10, 9).unwrap();
    let y = evaluate(&des, ishigami);
    let c = sobol_indices(
        3,
        &y,
        &SobolOptions {
            resamples: 1000,
            seed: 77,
        },
    )
    .unwrap();
    assert_eq!(c.s1, a.s1);
    assert_ne!(c.s1_conf, a.s1_conf);
}

/// Sharding: evaluating row ranges separately and concatenating gives the same indices
/// bit for bit.
#[test]
fn shards_merge_to_the_single_run() {
    let bounds = [Interval::new(-PI, PI).unwrap(); 3];
    let des = SaltelliDesign::new(&bounds, 512, 2).unwrap();
    let whole = evaluate(&des, ishigami);
    let rows = des.n_rows();
    let cuts = [0, 7, 1000, 1001, rows];
    let mut merged = Vec::new();
    for w in cuts.windows(2) {
        let x = des.rows(w[0]..w[1]).unwrap();
        merged.extend(x.chunks_exact(3).map(ishigami));
    }
    assert_eq!(merged, whole);
    let o = SobolOptions::default();
    assert_eq!(
        sobol_indices(3, &merged, &o).unwrap(),
        sobol_indices(3, &whole, &o).unwrap()
    );
}

//! Properties of configurations anywhere inside the study bounds (all 55 study variables at
//! once, anywhere in their ±10 % ranges): each analyzes without error and the fast path
//! agrees with the reference; and the fast path's `‖H‖₂` of every matrix the coupling
//! analysis solves (`D_coupled` and, for each coupling, the two blocks of
//! `D_coupled − A_i`) agrees with an independent solve of eq 29 through its Kronecker form
//! `(I⊗Dᵀ + Dᵀ⊗I) vec(H) = −vec(I)` (dense LU, no Schur form), to 1e-11 relative; and so do
//! the `λ_i` of the batched path (`Analyzer::analyze_batch`, the squared Smith solver)
//! for batches of such configurations, and of each configuration alone (`Analyzer::analyze`,
//! the same solver one matrix at a time: the batch's bits).

use covib_coupling::{Analyzer, LyapunovWorkspace};
use covib_testkit::kronecker_norm;
use covib_vehicle::{Params, TruckAnalyzer, analysis::state_space, analyze, registry};
use nalgebra::DMatrix;
use proptest::prelude::*;

/// The baseline with every study variable at `lower + u·(upper − lower)`.
fn config(u: &[f64]) -> Params {
    let mut p = Params::baseline();
    for (s, u) in registry::study_variables().zip(u) {
        p.set(&s.name, s.lower() + u * (s.upper() - s.lower()))
            .unwrap();
    }
    p
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn any_config_inside_the_study_bounds_analyzes(u in proptest::collection::vec(0.0f64..=1.0, 55)) {
        let p = config(&u);
        let a = analyze(&p).unwrap();
        let c = a.coefficients;
        prop_assert!(c.gamma_cab > 0.0 && c.gamma_car > c.gamma_cab);
        prop_assert!(c.lambda_cab.is_finite() && c.lambda_car.is_finite());
        prop_assert_eq!(a.modes.iter().map(|m| if m.oscillatory { 2 } else { 1 }).sum::<usize>(), 18);
        let fast = TruckAnalyzer::new().coefficients(&p).unwrap();
        for (f, r) in [(fast.lambda_cab, c.lambda_cab), (fast.lambda_car, c.lambda_car), (fast.gamma_cab, c.gamma_cab), (fast.gamma_car, c.gamma_car)] {
            prop_assert!((f - r).abs() <= 1e-9 * r, "fast {f} vs reference {r}: relative {}", (f - r).abs() / r);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

    #[test]
    fn fast_norms_match_the_kronecker_solve(u in proptest::collection::vec(0.0f64..=1.0, 55)) {
        let d = state_space(&config(&u)).unwrap().d_coupled().clone();
        // states: chassis 0..6, cab 6..12, carriage 12..18
        let blocks: [Vec<usize>; 5] = [
            (0..18).collect(),
            (6..12).collect(),
            (0..6).chain(12..18).collect(),
            (12..18).collect(),
            (0..12).collect(),
        ];
        let mut ws = LyapunovWorkspace::new();
        for idx in &blocks {
            let m = idx.len();
            let sub = DMatrix::from_fn(m, m, |i, j| d[(idx[i], idx[j])]);
            let fast = ws.inspection_norm(&sub).unwrap();
            let want = kronecker_norm(&sub);
            prop_assert!((fast - want).abs() <= 1e-11 * want, "{m} states: fast {fast} vs Kronecker {want}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]

    #[test]
    fn batched_lambdas_match_the_kronecker_solve(u in proptest::collection::vec(0.0f64..=1.0, 55 * 5)) {
        let configs: Vec<Params> = u.chunks(55).map(config).collect();
        let asms: Vec<_> = configs.iter().map(|p| covib_vehicle::truck::assemble(p).unwrap()).collect();
        let mut out = Vec::new();
        Analyzer::new().analyze_batch(&asms, "chassis", &["cab", "carriage"], &mut out);
        for ((p, asm), got) in configs.iter().zip(&asms).zip(&out) {
            let d = state_space(p).unwrap().d_coupled().clone();
            let norm = |idx: Vec<usize>| {
                let m = idx.len();
                kronecker_norm(&DMatrix::from_fn(m, m, |i, j| d[(idx[i], idx[j])]))
            };
            // D − A_i is block diagonal: its ‖H‖₂ is the larger of its two blocks' (eq 30)
            let h = norm((0..18).collect());
            let cab = h / norm((6..12).collect()).max(norm((0..6).chain(12..18).collect()));
            let car = h / norm((12..18).collect()).max(norm((0..12).collect()));
            let got = &got.as_ref().unwrap().lambda;
            for (g, w) in got.iter().zip([cab, car]) {
                prop_assert!((g - w).abs() <= 1e-11 * w, "batch {g} vs Kronecker {w}");
            }
            let alone = Analyzer::new().analyze(asm, "chassis", &["cab", "carriage"]).unwrap();
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            prop_assert_eq!(bits(&alone.lambda), bits(got), "alone vs in the batch");
        }
    }
}

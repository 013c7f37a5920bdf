//! Property: for truck configurations anywhere inside the study bounds, the fast path's
//! `‖H‖₂` of every matrix the coupling analysis solves (`D_coupled` and, for each coupling,
//! the two blocks of `D_coupled − A_i`) agrees with an independent solve of eq 29 through
//! its Kronecker form `(I⊗Dᵀ + Dᵀ⊗I) vec(H) = −vec(I)` (dense LU, no Schur form), to
//! 1e-11 relative. The fast path's own `λ` then rests on these five norms.

use covib_coupling::LyapunovWorkspace;
use covib_vehicle::{Params, analysis::state_space, registry};
use nalgebra::DMatrix;
use proptest::prelude::*;

fn kronecker_norm(d: &DMatrix<f64>) -> f64 {
    let n = d.nrows();
    let i = DMatrix::<f64>::identity(n, n);
    let dt = d.transpose();
    let op = i.kronecker(&dt) + dt.kronecker(&i);
    let rhs = DMatrix::from_fn(n * n, 1, |k, _| if k % (n + 1) == 0 { -1.0 } else { 0.0 });
    let h = DMatrix::from_column_slice(n, n, op.lu().solve(&rhs).unwrap().as_slice());
    ((&h + h.transpose()) * 0.5).symmetric_eigenvalues().max()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

    #[test]
    fn fast_norms_match_the_kronecker_solve(u in proptest::collection::vec(0.0f64..=1.0, 55)) {
        let mut p = Params::baseline();
        for (s, u) in registry::study_variables().zip(&u) {
            p.set(s.name, s.lower() + u * (s.upper() - s.lower())).unwrap();
        }
        let d = state_space(&p).unwrap().d_coupled().clone();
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

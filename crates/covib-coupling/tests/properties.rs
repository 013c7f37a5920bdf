//! Invariants (docs/MODEL.md §2 testing note): γ and λ do not change when a body's coordinates
//! flip sign or the sprung bodies are listed in another order; H is symmetric positive
//! definite; every mode is an eigenpair of the second-order system.

mod common;

use common::{KroneckerNorms, random_hurwitz, random_layout};
use covib_coupling::{
    Analyzer, Coefficients, LyapunovWorkspace, StateSpace, inspection_matrix, inspection_norm,
};
use covib_mount::Assembly;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// `q' = S q` with `S = diag(±1)`: `M' = S M S`, `C' = S C S`, `K' = S K S`.
fn flip(asm: &Assembly, mask: u64) -> Assembly {
    let n = asm.m.nrows();
    let s = DMatrix::from_diagonal(&DVector::from_fn(n, |i, _| {
        if mask >> (i % 64) & 1 == 1 { -1.0 } else { 1.0 }
    }));
    Assembly {
        bodies: asm.bodies.clone(),
        m: &s * &asm.m * &s,
        c: &s * &asm.c * &s,
        k: &s * &asm.k * &s,
    }
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| (x - y).abs() <= tol * y.abs().max(1e-300))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn coordinate_sign_flips_leave_gamma_and_lambda(seed in any::<u64>(), mask in any::<u64>(), nb in 1usize..4, n1 in 1usize..4, n2 in 1usize..4) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let asm = random_layout(&mut rng, nb, &[n1, n2]);
        let flipped = flip(&asm, mask);
        let mut an = Analyzer::new();
        let a = an.analyze(&asm, "basis", &["s0", "s1"]).unwrap();
        let b = an.analyze(&flipped, "basis", &["s0", "s1"]).unwrap();
        // λ to 1e-9, or to the first-order bound εκ where a lightly damped layout makes it
        // larger (see tests/batch.rs)
        let tol = KroneckerNorms::of(&asm, "basis", &["s0", "s1"])
            .conditioning_tolerance()
            .max(1e-9);
        prop_assert!(close(&a.gamma, &b.gamma, 1e-12));
        prop_assert!(close(&a.lambda, &b.lambda, tol));
        let ss = StateSpace::new(&flipped, "basis", &["s0", "s1"]).unwrap();
        prop_assert!(close(&ss.coupling_coefficients(), &a.gamma, 1e-12));
        prop_assert!(close(&ss.attenuation_coefficients().unwrap(), &a.lambda, tol));
    }

    #[test]
    fn sprung_order_does_not_matter(seed in any::<u64>(), perm in 0usize..6) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let asm = random_layout(&mut rng, 3, &[1, 2, 3]);
        let orders = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
        let names = ["s0", "s1", "s2"];
        let order = orders[perm];
        let listed: Vec<&str> = order.iter().map(|&i| names[i]).collect();
        let mut an = Analyzer::new();
        let base = an.analyze(&asm, "basis", &names).unwrap();
        let other = an.analyze(&asm, "basis", &listed).unwrap();
        let tol = KroneckerNorms::of(&asm, "basis", &names)
            .conditioning_tolerance()
            .max(1e-9);
        for (k, &i) in order.iter().enumerate() {
            prop_assert!((other.gamma[k] - base.gamma[i]).abs() <= 1e-12 * base.gamma[i]);
            prop_assert!((other.lambda[k] - base.lambda[i]).abs() <= tol * base.lambda[i]);
        }
    }

    #[test]
    fn inspection_matrix_is_spd(seed in any::<u64>(), n in 1usize..20, shift in 0.01f64..3.0) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let d = random_hurwitz(&mut rng, n, shift);
        let h = inspection_matrix(&d).unwrap();
        prop_assert!((&h - h.transpose()).norm() <= 1e-14 * h.norm());
        let min = h.clone().symmetric_eigenvalues().min();
        prop_assert!(min > 0.0, "smallest eigenvalue {min}");
        // xᵀHx = ∫‖e^{Dt}x‖² dt ≥ ‖x‖²/(2‖D‖₂) for every x (since d/dt‖y‖² ≥ -2‖D‖₂‖y‖²),
        // so λ_min(H) ≥ 1/(2‖D‖₂) ≥ 1/(2‖D‖_F).
        prop_assert!(min >= 1.0 / (2.0 * d.norm()) * (1.0 - 1e-10));
    }

    #[test]
    fn fast_kernel_agrees_with_reference(seed in any::<u64>(), n in 1usize..31, shift in 0.01f64..3.0, scale in -3i32..4) {
        // own Schur kernel + Bartels-Stewart on T against nalgebra's Schur + H = U X Uᵀ,
        // on non-normal matrices scaled over several decades
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let d = random_hurwitz(&mut rng, n, shift) * 10f64.powi(scale);
        let reference = inspection_norm(&d).unwrap();
        let fast = LyapunovWorkspace::new().inspection_norm(&d).unwrap();
        prop_assert!((fast - reference).abs() <= 1e-10 * reference, "{fast} vs {reference}");
    }

    #[test]
    fn modes_are_eigenpairs_of_the_second_order_system(seed in any::<u64>(), nb in 1usize..5, n1 in 1usize..5, n2 in 1usize..5) {
        // every mode: (s²M + sC + K) φ = 0 to rounding (φ mapped from listed order back to
        // the assembly's coordinates), and the eigenvalues are nalgebra's (an independent
        // solver: unbalanced Schur form) of D_coupled, one per pair
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let asm = random_layout(&mut rng, nb, &[n1, n2]);
        let ss = StateSpace::new(&asm, "s1", &["basis", "s0"]).unwrap();
        let modes = ss.modes().unwrap();
        let n = asm.m.nrows();
        let mut reference: Vec<Complex64> = ss
            .d_coupled()
            .complex_eigenvalues()
            .iter()
            .copied()
            .filter(|s| s.im >= -(f64::EPSILON.sqrt()) * s.norm())
            .collect();
        prop_assert_eq!(modes.len(), reference.len());
        let dn = ss.d_coupled().norm();
        for mode in &modes {
            let s = mode.eigenvalue;
            let (k, closest) = reference
                .iter()
                .enumerate()
                .map(|(k, r)| (k, (r - s).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            prop_assert!(closest <= 1e-9 * dn, "{s} is no eigenvalue of D ({closest:e})");
            reference.swap_remove(k);
            let mut phi = DVector::from_element(n, Complex64::new(0.0, 0.0));
            for b in ss.bodies() {
                for k in 0..b.ndof {
                    phi[b.dof_offset + k] = mode.shape[b.input_offset + k];
                }
            }
            let cx = |x: &DMatrix<f64>| x.map(|v| Complex64::new(v, 0.0));
            let r = (cx(&asm.m) * &phi * (s * s) + cx(&asm.c) * &phi * s + cx(&asm.k) * &phi).norm();
            let scale = s.norm_sqr() * asm.m.norm() + s.norm() * asm.c.norm() + asm.k.norm();
            prop_assert!(r <= 1e-13 * scale, "s = {s}: residual {:e}", r / scale);
            prop_assert!((mode.shape.norm() - 1.0).abs() < 1e-12);
        }
        // the fast path's eigenvalues (its balanced Schur forms of the decoupled
        // subsystems) give the same modes; none are claimed after a batch
        let mut analyzer = Analyzer::new();
        prop_assert!(analyzer.eigenvalues().is_none());
        let _ = analyzer.analyze_schur_into(&asm, "s1", &["basis", "s0"], &mut Coefficients::default());
        let shared = ss.modes_from_eigenvalues(analyzer.eigenvalues().unwrap());
        prop_assert_eq!(shared.len(), modes.len());
        for (a, b) in shared.iter().zip(&modes) {
            prop_assert!((a.eigenvalue - b.eigenvalue).norm() <= 1e-9 * dn);
            prop_assert!((a.shape.dotc(&b.shape).norm() - 1.0).abs() <= 1e-8);
        }
        let mut out = Vec::new();
        analyzer.analyze_batch(std::slice::from_ref(&asm), "s1", &["basis", "s0"], &mut out);
        prop_assert!(analyzer.eigenvalues().is_none());
    }
}

//! The modal solve of `H(D_coupled)` ([`Analyzer::analyze_with_shapes_into`], the crate
//! docs' "The modal solve"): its λ against an independent Kronecker solve and against the
//! per-design (Schur) path, its eigenvectors as eigenpairs of the second-order system, and
//! the Schur fallback where the modes are not a usable basis (a repeated eigenvalue).

mod common;

use common::{KroneckerNorms, random_layout};
use covib_coupling::{Analyzer, Coefficients, StateSpace};
use covib_mount::Assembly;
use covib_testkit::systems::{add_mount, assembly, body_chain, chain_names};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// λ and the modes by the modal solve, and λ by the per-design Schur path.
fn both_paths(asm: &Assembly, basis: &str, sprung: &[&str]) -> (Coefficients, Vec<f64>, Analyzer) {
    let mut analyzer = Analyzer::new();
    let mut schur = Coefficients::default();
    analyzer
        .analyze_schur_into(asm, basis, sprung, &mut schur)
        .unwrap();
    let schur = schur.lambda;
    let mut modal = Coefficients::default();
    analyzer
        .analyze_with_shapes_into(asm, basis, sprung, &mut modal)
        .unwrap();
    (modal, schur, analyzer)
}

/// `(s²M + sC + K) φ` relative to `|s|²‖M‖ + |s|‖C‖ + ‖K‖`, for the shape `shape` in input
/// order.
fn pencil_residual(
    asm: &Assembly,
    ss: &StateSpace,
    s: Complex64,
    shape: &DVector<Complex64>,
) -> f64 {
    let n = asm.m.nrows();
    let mut phi = DVector::from_element(n, Complex64::new(0.0, 0.0));
    for b in ss.bodies() {
        for k in 0..b.ndof {
            phi[b.dof_offset + k] = shape[b.input_offset + k];
        }
    }
    let cx = |x: &DMatrix<f64>| x.map(|v| Complex64::new(v, 0.0));
    let r = (cx(&asm.m) * &phi * (s * s) + cx(&asm.c) * &phi * s + cx(&asm.k) * &phi).norm();
    r / (s.norm_sqr() * asm.m.norm() + s.norm() * asm.c.norm() + asm.k.norm())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn modal_lambda_agrees_with_kronecker_and_the_schur_path(seed in any::<u64>(), nb in 1usize..5, n1 in 1usize..5, n2 in 1usize..5) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let asm = random_layout(&mut rng, nb, &[n1, n2]);
        let sprung = ["s0", "s1"];
        let (modal, schur, _) = both_paths(&asm, "basis", &sprung);
        let kron = KroneckerNorms::of(&asm, "basis", &sprung);
        // to 1e-10, or to the first-order bound εκ where a lightly damped layout makes it
        // larger (as tests/properties.rs)
        let tol = kron.conditioning_tolerance().max(1e-10);
        for ((m, s), k) in modal.lambda.iter().zip(&schur).zip(kron.lambda()) {
            prop_assert!((m - k).abs() <= tol * k, "modal {m} vs Kronecker {k}");
            prop_assert!((m - s).abs() <= tol * s, "modal {m} vs Schur {s}");
        }
    }

    #[test]
    fn modal_shapes_are_eigenpairs_and_the_inverse_iterations(seed in any::<u64>(), nb in 1usize..5, n1 in 1usize..5) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let asm = random_layout(&mut rng, nb, &[n1]);
        let (_, _, analyzer) = both_paths(&asm, "basis", &["s0"]);
        let ss = StateSpace::new(&asm, "basis", &["s0"]).unwrap();
        let eigs = analyzer.eigenvalues().unwrap();
        let shapes = analyzer.eigenvector_shapes().expect("every block gave its eigenvectors");
        let modes = ss.modes_from_shapes(eigs, shapes);
        let own = ss.modes_from_eigenvalues(eigs);
        prop_assert_eq!(modes.len(), own.len());
        for (a, b) in modes.iter().zip(&own) {
            prop_assert_eq!(a.eigenvalue, b.eigenvalue);
            prop_assert!(pencil_residual(&asm, &ss, a.eigenvalue, &a.shape) <= 1e-13);
            prop_assert!((a.shape.norm() - 1.0).abs() < 1e-12);
            prop_assert!((a.shape.dotc(&b.shape).norm() - 1.0).abs() <= 1e-8);
        }
        // the shapes belong to that call only
        let mut analyzer = analyzer;
        analyzer.analyze(&asm, "basis", &["s0"]).unwrap();
        prop_assert!(analyzer.eigenvector_shapes().is_none());
    }
}

/// Seeded chains of bodies (the kernel bench's systems, 12 to 60 states): the modal λ
/// against the Kronecker solve.
#[test]
fn body_chains_agree_with_kronecker() {
    for (bodies, seed) in [(2, 1), (3, 2), (4, 3), (6, 4)] {
        let asm = body_chain(bodies, seed);
        let (basis, sprung) = chain_names(bodies);
        let sprung: Vec<&str> = sprung.iter().map(String::as_str).collect();
        let (modal, schur, _) = both_paths(&asm, &basis, &sprung);
        let kron = KroneckerNorms::of(&asm, &basis, &sprung);
        let tol = kron.conditioning_tolerance().max(1e-10);
        for ((m, s), k) in modal.lambda.iter().zip(&schur).zip(kron.lambda()) {
            assert!((m - k).abs() <= tol * k, "{bodies} bodies: {m} vs {k}");
            assert!((m - s).abs() <= tol * s, "{bodies} bodies: {m} vs {s}");
        }
    }
}

/// A base on one mount carrying three identical oscillators on identical mounts: the three
/// oscillators' relative motions share one eigenvalue pair (a double one), so the inverse
/// iteration finds the same vector twice and the modes are no basis. The modal solve must
/// not accept that; the Schur form it falls back to gives the Kronecker solve's λ.
#[test]
fn a_repeated_eigenvalue_falls_back_to_the_schur_form() {
    let names = [("base", 1), ("a", 1), ("b", 1), ("c", 1)];
    let m = DMatrix::from_diagonal(&DVector::from_vec(vec![10.0, 1.0, 1.0, 1.0]));
    let zero = DMatrix::zeros(4, 4);
    let mut asm = assembly(&names, m, zero.clone(), zero);
    add_mount(&mut asm, 0, &[1.0], None, 50.0, 2.0);
    for s in 1..4 {
        add_mount(&mut asm, s, &[1.0], Some((0, &[1.0])), 20.0, 0.4);
    }
    let sprung = ["a", "b", "c"];
    let (modal, schur, analyzer) = both_paths(&asm, "base", &sprung);
    let kron = KroneckerNorms::of(&asm, "base", &sprung);
    for ((m, s), k) in modal.lambda.iter().zip(&schur).zip(kron.lambda()) {
        assert!((m - k).abs() <= 1e-10 * k, "{m} vs {k}");
        assert!((m - s).abs() <= 1e-12 * s, "{m} vs {s}");
    }
    // the eigenvalues hold the double pair
    let eigs = analyzer.eigenvalues().unwrap();
    let close = eigs
        .iter()
        .filter(|s| s.im > 0.0)
        .filter(|s| (**s - Complex64::new(-0.2, (20.0f64 - 0.04).sqrt())).norm() < 1e-6)
        .count();
    assert_eq!(close, 2, "{eigs:?}");
}

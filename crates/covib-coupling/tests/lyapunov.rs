//! Bartels-Stewart (both paths) against the Kronecker form, and the residual bound.

mod common;

use common::{kronecker_lyapunov, max_eig, random_hurwitz, rel};
use covib_coupling::{LyapunovWorkspace, inspection_matrix, inspection_norm};
use nalgebra::DMatrix;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[test]
fn bartels_stewart_matches_kronecker_solve() {
    let mut rng = ChaCha8Rng::seed_from_u64(2015);
    let mut ws = LyapunovWorkspace::new();
    for &n in &[1usize, 2, 3, 5, 12, 18, 30] {
        for shift in [0.05, 0.5, 3.0] {
            let d = random_hurwitz(&mut rng, n, shift);
            let h_ref = kronecker_lyapunov(&d);
            let h = inspection_matrix(&d).unwrap();
            let e = rel(&h, &h_ref);
            assert!(
                e < 1e-10,
                "n = {n}, shift = {shift}: relative difference {e:e}"
            );
            // residual bound ‖DᵀH + HD + I‖_F ≤ c·ε·‖D‖_F·‖H‖_F with c = 4n (observed ≤ 4.5; tighter
            // than the error threshold 64 n of the crate)
            let mut r = d.transpose() * &h + &h * &d;
            r += DMatrix::<f64>::identity(n, n);
            let bound = 4.0 * n as f64 * f64::EPSILON * d.norm() * h.norm();
            assert!(
                r.norm() <= bound,
                "n = {n}: residual {:e} > {bound:e}",
                r.norm()
            );
            // ‖H‖₂ by both paths against the Kronecker H
            let h2 = max_eig(&h_ref);
            let fast = ws.inspection_norm(&d).unwrap();
            let reference = inspection_norm(&d).unwrap();
            assert!(
                (fast - h2).abs() <= 1e-10 * h2,
                "n = {n}: fast {fast} vs {h2}"
            );
            assert!(
                (reference - h2).abs() <= 1e-10 * h2,
                "n = {n}: reference {reference} vs {h2}"
            );
        }
    }
}

#[test]
fn inspection_matrix_is_symmetric_positive_definite() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for &n in &[2usize, 6, 18] {
        let d = random_hurwitz(&mut rng, n, 0.2);
        let h = inspection_matrix(&d).unwrap();
        assert!((&h - h.transpose()).norm() <= 1e-14 * h.norm());
        assert!(h.clone().cholesky().is_some(), "H not positive definite");
    }
}

#[test]
fn scalar_closed_form() {
    // D = [-a]: 2(-a)h + 1 = 0, h = 1/(2a)
    let d = DMatrix::from_element(1, 1, -4.0);
    let h = inspection_matrix(&d).unwrap();
    assert!((h[(0, 0)] - 0.125).abs() < 1e-16);
}

//! Bartels-Stewart (both paths) against the Kronecker form, and the residual bound.

mod common;

use common::{random_hurwitz, rel};
use covib_coupling::{LyapunovWorkspace, inspection_matrix, inspection_norm};
use covib_testkit::{kronecker_lyapunov, max_eig};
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

/// A matrix whose zero pattern splits into independent subsystems (two dense Hurwitz blocks
/// and a 1x1 block, states interleaved by a seeded permutation): the fast path solves the
/// blocks one by one, and must agree with the whole-matrix Kronecker solve and with the
/// reference path, which never splits.
#[test]
fn decoupled_subsystems_match_the_whole_solve() {
    use rand::seq::SliceRandom;
    let mut rng = ChaCha8Rng::seed_from_u64(8608);
    let mut ws = LyapunovWorkspace::new();
    for &(n1, n2) in &[(1usize, 1usize), (2, 3), (4, 8), (12, 6)] {
        let a = random_hurwitz(&mut rng, n1, 0.3);
        let b = random_hurwitz(&mut rng, n2, 0.3);
        let n = n1 + n2 + 1;
        let mut perm: Vec<usize> = (0..n).collect();
        perm.shuffle(&mut rng);
        let mut d = DMatrix::<f64>::zeros(n, n);
        for j in 0..n1 {
            for i in 0..n1 {
                d[(perm[i], perm[j])] = a[(i, j)];
            }
        }
        for j in 0..n2 {
            for i in 0..n2 {
                d[(perm[n1 + i], perm[n1 + j])] = b[(i, j)];
            }
        }
        d[(perm[n - 1], perm[n - 1])] = -0.7;
        let h2 = max_eig(&kronecker_lyapunov(&d));
        let fast = ws.inspection_norm(&d).unwrap();
        let reference = inspection_norm(&d).unwrap();
        assert!(
            (fast - h2).abs() <= 1e-11 * h2,
            "{n1} + {n2} + 1: fast {fast} vs {h2}"
        );
        assert!((reference - h2).abs() <= 1e-11 * h2);
        // ‖H‖₂ of the block-diagonal H is the largest block norm
        let blocks = [
            inspection_norm(&a).unwrap(),
            inspection_norm(&b).unwrap(),
            1.0 / 1.4,
        ];
        let largest = blocks.iter().fold(0.0_f64, |m, &v| m.max(v));
        assert!((fast - largest).abs() <= 1e-11 * largest);
    }
}

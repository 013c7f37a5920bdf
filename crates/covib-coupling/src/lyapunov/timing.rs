//! Timing of the fast-path stages on truck-like state matrices of 18, 12 and 6 states, for
//! tuning only: `cargo test --release -p covib-coupling --lib -- --ignored --nocapture
//! kernel_timing` (the criterion bench `coupling` is the measurement of record).

use std::time::Instant;

use nalgebra::DMatrix;

use super::LyapunovWorkspace;
use crate::linalg::balancing::balance_slice;
use crate::linalg::{bartels_stewart, hessenberg, schur, symmetric};

/// Minimum over 300 short rounds of the mean wall time per call: on a loaded machine
/// some rounds run without being preempted, and the minimum keeps those.
fn time(label: &str, reps: usize, mut f: impl FnMut()) {
    let reps = (reps / 20).max(1);
    let mut best = f64::INFINITY;
    for _ in 0..300 {
        let t0 = Instant::now();
        for _ in 0..reps {
            f();
        }
        best = best.min(t0.elapsed().as_secs_f64() / reps as f64 * 1e6);
    }
    println!("{label}: {best:.2} µs");
}

/// A second-order state matrix `[-M⁻¹C, -M⁻¹K; I, 0]` with scales like the truck's.
fn state_matrix(n: usize) -> DMatrix<f64> {
    let mut state = 777u64;
    let mut rnd = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let g = DMatrix::from_fn(n, n, |_, _| rnd() - 0.5);
    let k = (&g * g.transpose() + DMatrix::identity(n, n)) * 2000.0;
    let h = DMatrix::from_fn(n, n, |_, _| rnd() - 0.5);
    let c = (&h * h.transpose() + DMatrix::identity(n, n)) * 5.0;
    let mut d = DMatrix::zeros(2 * n, 2 * n);
    d.view_mut((0, 0), (n, n)).copy_from(&(-c));
    d.view_mut((0, n), (n, n)).copy_from(&(-k));
    d.view_mut((n, 0), (n, n)).fill_with_identity();
    d
}

#[test]
#[ignore]
fn kernel_timing() {
    for n in [18usize, 12, 6] {
        let src = state_matrix(n / 2).as_slice().to_vec();
        let mut t = src.clone();
        let mut s = vec![0.0; n];
        let (mut v, mut w) = (vec![0.0; n], vec![0.0; n]);
        time(&format!("{n}: balance"), 2000, || {
            t.copy_from_slice(&src);
            balance_slice(&mut t, n, &mut s);
        });
        let balanced = t.clone();
        let mut u = vec![0.0; n * n];
        time(&format!("{n}: hessenberg with Q"), 2000, || {
            t.copy_from_slice(&balanced);
            u.fill(0.0);
            (0..n).for_each(|i| u[i * n + i] = 1.0);
            hessenberg::hessenberg(&mut t, n, &mut v, &mut w, Some(&mut u));
        });
        let (hess, uh) = (t.clone(), u.clone());
        time(&format!("{n}: hqr"), 2000, || {
            t.copy_from_slice(&hess);
            schur::hqr(&mut t, n, 300, None);
        });
        time(&format!("{n}: hqr with Z"), 2000, || {
            t.copy_from_slice(&hess);
            u.copy_from_slice(&uh);
            schur::hqr(&mut t, n, 300, Some(&mut u));
        });
        let (mut x, mut tt) = (vec![0.0; n * n], vec![0.0; n * n]);
        let c = {
            let mut c = vec![0.0; n * n];
            (0..n).for_each(|i| c[i * n + i] = -1.0);
            c
        };
        time(&format!("{n}: Bartels-Stewart"), 2000, || {
            bartels_stewart::solve_with_rhs(&t, n, &c, &mut x, &mut tt);
        });
        time(&format!("{n}: residual"), 2000, || {
            std::hint::black_box(bartels_stewart::residual_with_rhs(&t, n, &x, &c));
        });
        let (mut xx, mut dd, mut e) = (x.clone(), vec![0.0; n], vec![0.0; n]);
        time(&format!("{n}: max eigenvalue"), 2000, || {
            xx.copy_from_slice(&x);
            std::hint::black_box(symmetric::max_eigenvalue(
                &mut xx, n, &mut v, &mut w, &mut dd, &mut e,
            ));
        });
        let idx: Vec<usize> = (0..n).collect();
        let mut ws = LyapunovWorkspace::new();
        time(&format!("{n}: whole"), 2000, || {
            std::hint::black_box(ws.norm_of_submatrix(&src, n, &idx, 300).unwrap());
        });
    }
}

/// The batched Smith solver on [`crate::linalg::lanes::LANES`] truck-like
/// matrices of 18, 12 and 6 states (tuning only, as above: `... -- --ignored --nocapture
/// smith_timing`).
#[test]
#[ignore]
fn smith_timing() {
    use super::smith::{Outcome, SmithBatch, balanced};
    use crate::linalg::lanes::LANES;
    for n in [18usize, 12, 6] {
        let packed: Vec<(Vec<f64>, Vec<f64>)> = (0..LANES)
            .map(|k| {
                let mut d = state_matrix(n / 2);
                d[(0, 1)] *= 1.0 + 0.01 * k as f64;
                balanced(&d)
            })
            .collect();
        let problems: Vec<(&[f64], &[f64])> =
            packed.iter().map(|(d, s)| (&d[..], &s[..])).collect();
        let mut batch = SmithBatch::default();
        let mut out = [Outcome::Empty; LANES];
        time(&format!("{n}: Smith batch of {LANES}"), 200, || {
            batch.solve(n, &problems, &mut out)
        });
        use crate::linalg::lanes::{Lane, gauss_jordan_inverse, gemm_nt};
        let mut a = vec![[0.0; LANES]; n * n];
        for (l, (d, _)) in packed.iter().enumerate() {
            for (x, v) in a.iter_mut().zip(d) {
                x[l] = *v;
            }
        }
        let (mut inv, mut c) = (a.clone(), a.clone());
        let mut piv = vec![[0usize; LANES]; n];
        let mut work: Vec<Lane> = vec![[0.0; LANES]; 2 * n];
        let mut ok = [true; LANES];
        time(&format!("{n}: Gauss-Jordan of {LANES}"), 2000, || {
            inv.copy_from_slice(&a);
            gauss_jordan_inverse(&mut inv, n, &mut piv, &mut work, &mut ok);
        });
        time(&format!("{n}: product of {LANES}"), 2000, || {
            gemm_nt(&mut c, &a, &inv, n, false)
        });
        time(&format!("{n}: symmetric product of {LANES}"), 2000, || {
            gemm_nt(&mut c, &a, &inv, n, true)
        });
        assert!(out.iter().all(|o| matches!(o, Outcome::Norm(_))), "{out:?}");
    }
}

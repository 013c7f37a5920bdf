//! The inspection matrix `H(D)` (paper eqs 27, 29): `Dᵀ H + H D + I = 0`, solved by
//! Bartels-Stewart on the real Schur form.
//!
//! Both paths first balance `D` by a diagonal power-of-two similarity, `D = S D' S⁻¹`
//! ([`crate::linalg::balancing`]); then `H' = S H S` solves `D'ᵀ H' + H' D' = −S²`, and
//! with the real Schur form `D' = U T Uᵀ`, `X = Uᵀ H' U` solves `Tᵀ X + X T = −Uᵀ S² U`,
//! and `H = S⁻¹ U X Uᵀ S⁻¹`. Balancing matters: state matrices in SI units are badly scaled
//! (velocity rows of size `k/m` ~ 1e4, identity rows of size 1), and without it the error of
//! `‖H‖₂` against an independent Kronecker solve reached 8e-8 on truck matrices inside the
//! study bounds; with it, 1e-13. The two paths share the quasi-triangular back substitution
//! of [`crate::linalg::bartels_stewart`] and the stability test of [`hurwitz`]:
//! - the reference path ([`reference`](mod@reference): [`inspection_matrix`] / [`inspection_norm`]):
//!   nalgebra's `Schur::try_new` (with an iteration cap), residual checked on `D` itself,
//!   `‖H‖₂` from nalgebra's capped symmetric eigen solver;
//! - the fast path ([`fast`]: [`LyapunovWorkspace`]): the matrix split into its exactly
//!   decoupled subsystems ([`crate::linalg::components`]), then for each block the crate's
//!   own Hessenberg and Schur kernels (`U` accumulated), residual checked on the
//!   quasi-triangular equation, `‖H‖₂` by tridiagonalization and Laguerre's method; no
//!   allocation once the workspace has grown.
//! - the modal path ([`modal`], for `D_coupled` in one analysis that also reports the
//!   modes): each block's `H` from its eigenvalues and eigenvectors, checked on the
//!   balanced equation by the same bound, the Schur path of the fast path where it fails.

pub(crate) mod fast;
pub(crate) mod hurwitz;
pub(crate) mod modal;
pub(crate) mod reference;
pub(crate) mod smith;
#[cfg(test)]
mod timing;

use nalgebra::DMatrix;

use crate::error::{CouplingError, Result};
use crate::layout::check_finite;

pub use fast::LyapunovWorkspace;
pub use reference::{inspection_matrix, inspection_norm, spectral_norm_spd};

/// Residual bound factor: a solve is accepted when
/// `‖Dᵀ H + H D + I‖_F ≤ RESIDUAL_FACTOR · n · ε · ‖D‖_F · ‖H‖_F`.
pub const RESIDUAL_FACTOR: f64 = 64.0;

/// The bound `RESIDUAL_FACTOR · n · ε · ‖D‖_F · ‖H‖_F` on the residual of an `n x n` solve.
pub(crate) fn residual_bound(n: usize, d_norm: f64, h_norm: f64) -> f64 {
    RESIDUAL_FACTOR * n as f64 * f64::EPSILON * d_norm * h_norm
}

/// [`CouplingError::LyapunovResidual`] unless `residual ≤ bound` (a NaN residual fails).
pub(crate) fn check_residual(residual: f64, bound: f64) -> Result<()> {
    if residual.is_nan() || residual > bound {
        return Err(CouplingError::LyapunovResidual { residual, bound });
    }
    Ok(())
}

/// Iteration cap handed to nalgebra's Schur and symmetric eigen solvers for an `n x n`
/// matrix (a cap on all iterations together).
pub(crate) fn reference_iteration_cap(n: usize) -> usize {
    30 * n.max(10) * n.max(1)
}

/// LAPACK's iteration cap per deflation, `30·max(10, n)`, for the own Schur kernel.
pub(crate) fn default_iteration_cap(n: usize) -> usize {
    30 * n.max(10)
}

/// The size of a square, non-empty, finite `d`.
fn check_square(d: &DMatrix<f64>) -> Result<usize> {
    if d.nrows() != d.ncols() || d.nrows() == 0 {
        return Err(CouplingError::NotSquare {
            rows: d.nrows(),
            cols: d.ncols(),
        });
    }
    check_finite("D", d)?;
    Ok(d.nrows())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{bartels_stewart, dense, hessenberg, schur};

    fn rotation_like() -> DMatrix<f64> {
        // a Hurwitz, non-normal 4x4 matrix with two complex pairs
        DMatrix::from_row_slice(
            4,
            4,
            &[
                -0.3, 5.0, 1.0, 0.2, -5.0, -0.3, 0.0, 1.0, 0.0, 0.0, -0.1, 2.0, 0.0, 0.0, -2.0,
                -0.1,
            ],
        )
    }

    /// `−I` (`n x n`, column-major): the right-hand side `C` of `TᵀX + XT = C` for eq 29.
    fn minus_identity(n: usize) -> Vec<f64> {
        let mut c = vec![0.0; n * n];
        (0..n).for_each(|i| c[i * n + i] = -1.0);
        c
    }

    #[test]
    fn residual_check_rejects_a_wrong_solution() {
        let d = rotation_like();
        let h = inspection_matrix(&d).unwrap();
        let n = 4;
        let bound = residual_bound(n, d.norm(), h.norm());
        let residual_of = |h: &DMatrix<f64>| {
            let mut r = d.transpose() * h + h * &d;
            for i in 0..n {
                r[(i, i)] += 1.0;
            }
            r.norm()
        };
        assert!(check_residual(residual_of(&h), bound).is_ok());
        let mut wrong = h.clone();
        wrong[(0, 0)] *= 1.0 + 1e-6;
        let e = check_residual(residual_of(&wrong), bound).unwrap_err();
        assert!(
            matches!(e, CouplingError::LyapunovResidual { residual, bound: b } if residual > b)
        );
        assert!(check_residual(f64::NAN, bound).is_err());
        // the quasi-triangular residual of the fast path detects a wrong X as well
        let mut t = d.as_slice().to_vec();
        let (mut v, mut w) = (vec![0.0; n], vec![0.0; n]);
        hessenberg::hessenberg(&mut t, n, &mut v, &mut w, None);
        assert!(schur::hqr(&mut t, n, default_iteration_cap(n), None));
        let mut x = vec![0.0; n * n];
        assert!(bartels_stewart::solve(&t, n, &mut x));
        let minus_i = minus_identity(n);
        let ok = bartels_stewart::residual_with_rhs(&t, n, &x, &minus_i);
        x[0] *= 1.0 + 1e-6;
        let bad = bartels_stewart::residual_with_rhs(&t, n, &x, &minus_i);
        let bound = residual_bound(n, dense::frobenius(&t), dense::frobenius(&x));
        assert!(ok <= bound && bad > bound, "{ok:e} {bad:e} {bound:e}");
        // the tiled residual of the fast path agrees with the dot-product form
        let mut tt = vec![0.0; n * n];
        let mut p = vec![0.0; n * n];
        for j in 0..n {
            for i in 0..n {
                tt[i * n + j] = t[j * n + i];
            }
        }
        let bad_tiled = bartels_stewart::residual_tiled(&tt, n, &x, &minus_i, &mut p);
        x[0] /= 1.0 + 1e-6;
        let ok_tiled = bartels_stewart::residual_tiled(&tt, n, &x, &minus_i, &mut p);
        assert!(
            (bad_tiled - bad).abs() <= 1e-9 * bad,
            "{bad_tiled:e} vs {bad:e}"
        );
        assert!(ok_tiled <= bound && bad_tiled > bound);
    }
}

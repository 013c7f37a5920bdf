//! The reference path for `H(D)`: balancing, nalgebra's real Schur form (capped),
//! Bartels-Stewart, `H` in the original coordinates and its residual on `D` itself; `‖H‖₂`
//! from nalgebra's symmetric eigen solver (capped). Full-size, allocating, simple: the
//! yardstick of the fast path.

use nalgebra::{DMatrix, Schur, SymmetricEigen};

use super::hurwitz::check_hurwitz;
use super::{check_residual, check_square, reference_iteration_cap, residual_bound};
use crate::error::{CouplingError, Result};
use crate::linalg::balancing::balance;
use crate::linalg::{bartels_stewart, schur};

/// [`inspection_matrix`] with the Schur iteration capped at `max_niter`.
pub(crate) fn inspection_matrix_capped(d: &DMatrix<f64>, max_niter: usize) -> Result<DMatrix<f64>> {
    let n = check_square(d)?;
    // D = S D' S⁻¹ with D' balanced; then H' = S H S solves D'ᵀH' + H'D' = -S², and with
    // D' = U T Uᵀ, X = Uᵀ H' U solves Tᵀ X + X T = -Uᵀ S² U.
    let mut db = d.clone();
    let s = balance(&mut db);
    let schur =
        Schur::try_new(db, f64::EPSILON, max_niter).ok_or(CouplingError::NoConvergence {
            what: "real Schur form",
            n,
            max_iterations: max_niter,
        })?;
    let (u, mut t) = schur.unpack();
    // nalgebra leaves round-off below the subdiagonal untouched in places: clear it.
    for j in 0..n {
        for i in j + 2..n {
            t[(i, j)] = 0.0;
        }
    }
    if !schur::is_quasi_triangular(t.as_slice(), n) {
        return Err(CouplingError::NoConvergence {
            what: "real Schur form",
            n,
            max_iterations: max_niter,
        });
    }
    let mut eigs = Vec::with_capacity(n);
    schur::for_each_eigenvalue(t.as_slice(), n, |s| eigs.push(s));
    check_hurwitz(eigs.into_iter())?;
    let minus_s2 = nalgebra::DVector::from_iterator(n, s.iter().map(|v| -v * v));
    let c = u.transpose() * DMatrix::from_diagonal(&minus_s2) * &u;
    let c = (&c + c.transpose()) * 0.5;
    let mut x = DMatrix::<f64>::zeros(n, n);
    let mut tt = vec![0.0; n * n];
    bartels_stewart::solve_with_rhs(t.as_slice(), n, c.as_slice(), x.as_mut_slice(), &mut tt);
    let hp = &u * x * u.transpose();
    let mut h = DMatrix::from_fn(n, n, |i, j| hp[(i, j)] / (s[i] * s[j]));
    let ht = h.transpose();
    h = (h + ht) * 0.5;
    let mut r = d.transpose() * &h + &h * d;
    for i in 0..n {
        r[(i, i)] += 1.0;
    }
    let residual = r.norm();
    let bound = residual_bound(n, d.norm(), h.norm());
    check_residual(residual, bound)?;
    Ok(h)
}

/// The inspection matrix `H(D) = ∫₀^∞ exp(Dᵀt) exp(Dt) dt` (eq 27), the symmetric positive
/// definite solution of `Dᵀ H + H D + I = 0` (eq 29), by Bartels-Stewart on nalgebra's real
/// Schur form. This is the reference path.
///
/// # Errors
/// [`CouplingError::NotSquare`] for a non-square or empty `d`, [`CouplingError::NonFinite`],
/// [`CouplingError::NoConvergence`] if the Schur iteration hits its cap,
/// [`CouplingError::NotHurwitz`] (naming the eigenvalue with the largest real part) unless
/// `max Re(s) < -√ε·max|s|`, and [`CouplingError::LyapunovResidual`] if
/// `‖DᵀH + HD + I‖_F > 64·n·ε·‖D‖_F·‖H‖_F`.
pub fn inspection_matrix(d: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    inspection_matrix_capped(d, reference_iteration_cap(d.nrows()))
}

/// `‖H‖₂`, the largest eigenvalue of the SPD matrix `h` (nalgebra's symmetric eigen solver,
/// capped). `h` must be square and non-empty.
///
/// # Errors
/// [`CouplingError::NotSquare`], [`CouplingError::NonFinite`], or
/// [`CouplingError::NoConvergence`].
pub fn spectral_norm_spd(h: &DMatrix<f64>) -> Result<f64> {
    let n = check_square(h)?;
    let cap = reference_iteration_cap(n);
    let eig = SymmetricEigen::try_new(h.clone(), f64::EPSILON, cap).ok_or(
        CouplingError::NoConvergence {
            what: "symmetric eigenvalues",
            n,
            max_iterations: cap,
        },
    )?;
    Ok(eig
        .eigenvalues
        .iter()
        .fold(f64::NEG_INFINITY, |m, &v| m.max(v)))
}

/// `‖H(D)‖₂` by the reference path: [`inspection_matrix`] then [`spectral_norm_spd`].
///
/// # Errors
/// As [`inspection_matrix`].
pub fn inspection_norm(d: &DMatrix<f64>) -> Result<f64> {
    spectral_norm_spd(&inspection_matrix(d)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schur_iteration_cap_is_an_error() {
        let d = covib_testkit::dense_hurwitz(8, 12345);
        assert_eq!(
            inspection_matrix_capped(&d, 1),
            Err(CouplingError::NoConvergence {
                what: "real Schur form",
                n: 8,
                max_iterations: 1
            })
        );
        assert!(inspection_matrix(&d).is_ok());
    }
}

//! Normal modes of the whole system and their kinetic-energy distribution, and the damped
//! modes of its first-order form.
//!
//! Undamped normal modes solve `K φ = ω² M φ` (every body, nothing held). With the Cholesky
//! factor `M = L Lᵀ` the problem is the symmetric `(L⁻¹ K L⁻ᵀ) v = ω² v`, `φ = L⁻ᵀ v`. The
//! kinetic-energy distribution of mode `j` over the coordinates is
//!
//! ```text
//! E_kj = 100 · φ_kj (M φ_j)_k / (φ_jᵀ M φ_j)   %,      Σ_k E_kj = 100 %
//! ```
//!
//! (a term of a DOF coupled to others by products of inertia may be negative; the shares
//! still sum to 100 %). Damped modes are the eigenvalues of `[−M⁻¹C, −M⁻¹K; I, 0]`,
//! classified as `covib-coupling` classifies the modes of `D_coupled` (docs/MODEL.md §2).

use covib_coupling::{Mode, StateSpace};
use covib_mount::{Assembly, BodyBlock};
use nalgebra::{DMatrix, DVector, SymmetricEigen};

use crate::error::{AnalysisError, Result};

/// Relative size of `ω²` below which a mode is free (`ω² ≤ 1e-10 · max ω²`): the eigenvalue
/// of an unheld DOF is zero up to round-off, about `ε·max ω²`.
pub const FREE_MODE_RTOL: f64 = 1e-10;

/// One undamped normal mode.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalMode {
    /// `ω/2π`, Hz.
    pub frequency_hz: f64,
    /// The mode shape `φ` (coordinates in the system's order), scaled so that `φᵀ M φ = 1`
    /// with its largest entry positive.
    pub shape: DVector<f64>,
    /// `E_kj`, % per coordinate, summing to 100.
    pub energy_pct: Vec<f64>,
}

/// The undamped normal modes of `M, K`, ascending. `labels` name the coordinates for the
/// error of a free mode.
///
/// # Errors
/// [`AnalysisError::FreeMode`] naming the coordinates the zero-frequency mode moves (those
/// with more than 1 % of its kinetic energy); [`AnalysisError::MassNotPositiveDefinite`].
pub fn normal_modes(
    m: &DMatrix<f64>,
    k: &DMatrix<f64>,
    labels: &[String],
) -> Result<Vec<NormalMode>> {
    let n = m.nrows();
    let chol = m
        .clone()
        .cholesky()
        .ok_or(AnalysisError::MassNotPositiveDefinite)?;
    let l = chol.l();
    // A = L⁻¹ K L⁻ᵀ, symmetrized against round-off.
    let y = l
        .solve_lower_triangular(k)
        .ok_or(AnalysisError::MassNotPositiveDefinite)?;
    let a = l
        .solve_lower_triangular(&y.transpose())
        .ok_or(AnalysisError::MassNotPositiveDefinite)?;
    let a = (&a + a.transpose()) * 0.5;
    let eig = SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let max = eig.eigenvalues.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
    let lt = l.transpose();
    let mut modes = Vec::with_capacity(n);
    for &i in &order {
        let w2 = eig.eigenvalues[i];
        let v = eig.eigenvectors.column(i).into_owned();
        let mut phi = lt
            .solve_upper_triangular(&v)
            .ok_or(AnalysisError::MassNotPositiveDefinite)?;
        let big = phi
            .iter()
            .copied()
            .max_by(|a, b| a.abs().total_cmp(&b.abs()))
            .unwrap_or(1.0);
        if big < 0.0 {
            phi = -phi;
        }
        let energy_pct = energy_distribution(m, &phi);
        if w2 <= FREE_MODE_RTOL * max {
            let moved: Vec<String> = energy_pct
                .iter()
                .zip(labels)
                .filter(|(e, _)| e.abs() > 1.0)
                .map(|(_, l)| l.clone())
                .collect();
            return Err(AnalysisError::FreeMode {
                coordinates: moved,
                omega_squared: w2,
            });
        }
        modes.push(NormalMode {
            frequency_hz: w2.sqrt() / std::f64::consts::TAU,
            shape: phi,
            energy_pct,
        });
    }
    Ok(modes)
}

/// `E_k = 100 · φ_k (M φ)_k / (φᵀ M φ)`, % per coordinate.
pub fn energy_distribution(m: &DMatrix<f64>, phi: &DVector<f64>) -> Vec<f64> {
    let mphi = m * phi;
    let total = phi.dot(&mphi);
    phi.iter()
        .zip(mphi.iter())
        .map(|(p, q)| 100.0 * p * q / total)
        .collect()
}

/// The damped modes of `M q̈ + C q̇ + K q = 0`: eigenvalues of its first-order form, one entry
/// per oscillatory pair and per real eigenvalue, by frequency (docs/MODEL.md §2's classification).
/// Shapes are over the coordinates of `M`.
///
/// # Errors
/// As [`StateSpace::modes`].
pub fn damped_modes(m: &DMatrix<f64>, c: &DMatrix<f64>, k: &DMatrix<f64>) -> Result<Vec<Mode>> {
    // One block holding every coordinate: D of that block is the whole first-order form.
    let asm = Assembly {
        bodies: vec![BodyBlock {
            name: "system".into(),
            offset: 0,
            ndof: m.nrows(),
        }],
        m: m.clone(),
        c: c.clone(),
        k: k.clone(),
    };
    let ss = StateSpace::new(&asm, "system", &[])?;
    Ok(ss.modes()?)
}

/// The kinetic-energy shares `Re(φ̄_k (M φ)_k) / Re(φᴴ M φ)` of a complex mode shape (sum 1).
pub fn complex_energy_shares(
    m: &DMatrix<f64>,
    shape: &DVector<num_complex::Complex64>,
) -> Vec<f64> {
    let n = shape.len();
    let mut mphi = vec![num_complex::Complex64::new(0.0, 0.0); n];
    for (i, out) in mphi.iter_mut().enumerate() {
        for j in 0..n {
            *out += shape[j] * m[(i, j)];
        }
    }
    let e: Vec<f64> = (0..n).map(|k| (shape[k].conj() * mphi[k]).re).collect();
    let total: f64 = e.iter().sum();
    if total > 0.0 {
        e.iter().map(|v| v / total).collect()
    } else {
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two masses in a chain, ground-k1-m1-k2-m2: ω² are the roots of
    /// `m1 m2 ω⁴ − (m1 k2 + m2 (k1 + k2)) ω² + k1 k2 = 0` (e.g. Rao, *Mechanical Vibrations*,
    /// §5.3).
    #[test]
    fn two_mass_chain_frequencies_are_the_closed_form() {
        let (m1, m2, k1, k2) = (2.0, 1.0, 3000.0, 1000.0);
        let m = DMatrix::from_row_slice(2, 2, &[m1, 0.0, 0.0, m2]);
        let k = DMatrix::from_row_slice(2, 2, &[k1 + k2, -k2, -k2, k2]);
        let modes = normal_modes(&m, &k, &["a.z".into(), "b.z".into()]).unwrap();
        let (a, b, c) = (m1 * m2, -(m1 * k2 + m2 * (k1 + k2)), k1 * k2);
        let disc = (b * b - 4.0 * a * c).sqrt();
        let w2 = [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)];
        for (mode, w2) in modes.iter().zip(w2) {
            let f = w2.sqrt() / std::f64::consts::TAU;
            assert!((mode.frequency_hz - f).abs() < 1e-12 * f);
            let sum: f64 = mode.energy_pct.iter().sum();
            assert!((sum - 100.0).abs() < 1e-12);
            // K φ = ω² M φ
            let r = &k * &mode.shape - &m * &mode.shape * w2;
            assert!(r.norm() < 1e-9 * k.norm() * mode.shape.norm());
        }
    }

    #[test]
    fn a_free_dof_is_named() {
        let m = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1.0]);
        let k = DMatrix::from_row_slice(2, 2, &[1000.0, 0.0, 0.0, 0.0]);
        let e = normal_modes(&m, &k, &["a.z".into(), "a.rx".into()]).unwrap_err();
        assert!(e.to_string().contains("a.rx"), "{e}");
        assert!(!e.to_string().contains("a.z,"), "{e}");
    }

    #[test]
    fn damped_modes_of_one_oscillator() {
        // m = 1, c = 2ζω, k = ω²: s = −ζω ± iω√(1 − ζ²).
        let (w, z) = (10.0, 0.1);
        let one = |v| DMatrix::from_element(1, 1, v);
        let modes = damped_modes(&one(1.0), &one(2.0 * z * w), &one(w * w)).unwrap();
        assert_eq!(modes.len(), 1);
        assert!((modes[0].frequency_hz - w / std::f64::consts::TAU).abs() < 1e-12);
        assert!((modes[0].damping_ratio - z).abs() < 1e-12);
    }
}

//! Transfer functions `G(s) = (sI - D_coupled)⁻¹ B` (paper eqs 63-64) and the block forms
//! for excitation of the basis (eq 65, and eqs 66-67 corrected as MODEL.md §2 says).

use nalgebra::DMatrix;
use num_complex::Complex64;

use crate::complex_lu::ComplexLu;
use crate::error::{CouplingError, Result};
use crate::state_space::StateSpace;

/// `sI - D`, and an error if `s` is not finite.
fn shifted(s: Complex64, d: &DMatrix<f64>) -> Result<DMatrix<Complex64>> {
    if !s.re.is_finite() || !s.im.is_finite() {
        return Err(CouplingError::NonFiniteFrequency { value: s });
    }
    let n = d.nrows();
    Ok(DMatrix::from_fn(n, n, |i, j| {
        let v = Complex64::new(-d[(i, j)], 0.0);
        if i == j { v + s } else { v }
    }))
}

/// Solves `(sI - D) X = rhs`, or `SingularAtS` if `sI - D` is singular to working precision.
fn solve_shifted(
    s: Complex64,
    d: &DMatrix<f64>,
    mut rhs: DMatrix<Complex64>,
) -> Result<DMatrix<Complex64>> {
    let n = d.nrows();
    let lu = ComplexLu::new(shifted(s, d)?, None);
    if lu.min_rel_pivot <= n as f64 * f64::EPSILON {
        return Err(CouplingError::SingularAtS { s });
    }
    lu.solve_in_place(&mut rhs);
    Ok(rhs)
}

fn to_complex(m: &DMatrix<f64>) -> DMatrix<Complex64> {
    m.map(|v| Complex64::new(v, 0.0))
}

/// The response of the system to forces on the basis only (paper eqs 65-67, corrected):
/// `G_B→B = (sI - D_B - Σ_i A_{B,Si} (sI - D_Si)⁻¹ A_{Si,B})⁻¹ B_B` (eq 65, a Schur
/// complement) and `G_B→Si = (sI - D_Si)⁻¹ A_{Si,B} G_B→B` (the correct form of eqs 66-67:
/// as printed they invert the singular `A_{Si,B}`).
#[derive(Debug, Clone, PartialEq)]
pub struct BasisTransfer {
    /// `G_B→B`: basis states (`2 n_B` rows) per basis force (`n_B` columns).
    pub basis: DMatrix<Complex64>,
    /// `G_B→Si` for each sprung body: its states (`2 n_Si` rows) per basis force.
    pub sprung: Vec<DMatrix<Complex64>>,
}

impl StateSpace {
    /// `G(s) = (sI - D_coupled)⁻¹ B` (eq 63) at a complex `s`: all states (rows, listed
    /// order, velocities first per body) per input force (columns, listed order).
    ///
    /// # Errors
    /// [`CouplingError::NonFiniteFrequency`], or [`CouplingError::SingularAtS`] if `s` is an
    /// eigenvalue of `D_coupled` to working precision.
    pub fn transfer(&self, s: Complex64) -> Result<DMatrix<Complex64>> {
        solve_shifted(s, self.d_coupled(), to_complex(self.b()))
    }

    /// Frequency responses `G(i 2π f)` for every frequency `f` (Hz) of `freqs`.
    ///
    /// # Errors
    /// [`CouplingError::NonFiniteFrequency`] for a non-finite frequency, and as
    /// [`StateSpace::transfer`].
    pub fn frequency_response(&self, freqs: &[f64]) -> Result<Vec<DMatrix<Complex64>>> {
        freqs
            .iter()
            .map(|&f| {
                if !f.is_finite() {
                    return Err(CouplingError::NonFiniteFrequency {
                        value: Complex64::new(f, 0.0),
                    });
                }
                self.transfer(Complex64::new(0.0, 2.0 * std::f64::consts::PI * f))
            })
            .collect()
    }

    /// The block forms for excitation of the basis: eq 65 and the corrected eqs 66-67.
    ///
    /// # Errors
    /// As [`StateSpace::transfer`], also when `sI - D_Si` of a sprung body is singular.
    pub fn basis_transfer(&self, s: Complex64) -> Result<BasisTransfer> {
        let bodies = self.bodies();
        let basis = &bodies[0];
        let nb = 2 * basis.ndof;
        let d_b = self.state_matrix(0).expect("the basis exists");
        // Z = sI - D_B - Σ A_{B,Si} (sI - D_Si)⁻¹ A_{Si,B}
        let mut z = shifted(s, &d_b)?;
        let mut ys = Vec::with_capacity(bodies.len() - 1);
        for k in 1..bodies.len() {
            let d_s = self.state_matrix(k).expect("listed body");
            let a_sb = to_complex(&self.interaction_matrix(k, 0).expect("listed body"));
            let a_bs = to_complex(&self.interaction_matrix(0, k).expect("listed body"));
            // Y = (sI - D_Si)⁻¹ A_{Si,B}
            let y = solve_shifted(s, &d_s, a_sb)?;
            z -= &a_bs * &y;
            ys.push(y);
        }
        let lu = ComplexLu::new(z, None);
        if lu.min_rel_pivot <= nb as f64 * f64::EPSILON {
            return Err(CouplingError::SingularAtS { s });
        }
        let mut g_bb = to_complex(
            &self
                .b()
                .view((basis.state_offset, basis.input_offset), (nb, basis.ndof))
                .into_owned(),
        );
        lu.solve_in_place(&mut g_bb);
        let sprung = ys.iter().map(|y| y * &g_bb).collect();
        Ok(BasisTransfer {
            basis: g_bb,
            sprung,
        })
    }
}

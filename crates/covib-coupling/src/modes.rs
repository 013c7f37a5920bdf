//! Modes of the coupled system: eigenvalues of `D_coupled` with natural frequencies, damping
//! ratios and mode shapes (docs/MODEL.md §2).
//!
//! The eigenvalues come from the crate's own kernels: `D_coupled` is balanced
//! ([`crate::linalg::balancing`]), reduced to Hessenberg form and to real Schur form by the
//! Francis double-shift iteration on the active block (neither the rest of the Schur form
//! nor its vectors are formed). The shape of the mode
//! with eigenvalue `s` is the displacement part `φ` of its eigenvector `x = (sφ, φ)`, the null
//! vector of the second-order matrix
//!
//! ```text
//! Q(s) = s² I − s D_vv − D_vq,      Q(s) φ = 0   ⇔   (s² M + s C + K) φ = 0
//! ```
//!
//! where `D_vv = −M⁻¹C` and `D_vq = −M⁻¹K` are the velocity rows of `D_coupled` (eqs 18-21),
//! gathered over the listed bodies. `φ` is found by inverse iteration on `Q(s)` (a complex
//! LU of the `n_dof x n_dof` matrix, a quarter of the state count squared: an eighth of the
//! work of an LU of `D − sI`), which refines against the matrix itself, so the residual
//! `‖(s²M + sC + K)φ‖` stays at rounding.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use crate::complex_lu::ComplexLu;
use crate::error::{CouplingError, Result};
use crate::linalg::balancing::balance_slice;
use crate::linalg::{hessenberg, schur};
use crate::lyapunov::{RESIDUAL_FACTOR, default_iteration_cap};
use crate::state_space::StateSpace;

/// One mode of the coupled system.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// The eigenvalue `s` of `D_coupled` (for a pair, the one with `Im s > 0`).
    pub eigenvalue: Complex64,
    /// `true` for a conjugate pair (`|Im s| > √ε·|s|`), `false` for a real eigenvalue.
    pub oscillatory: bool,
    /// `|s|/2π` in Hz: the undamped natural frequency of a pair, the corner frequency of a
    /// real eigenvalue.
    pub frequency_hz: f64,
    /// `-Re(s)/|s|` for a pair; 1 for a real eigenvalue. A pair whose `|Re s|` is within
    /// the eigenvalues' rounding error, `64·n·ε·‖D_coupled‖_F` (`n` states), is undamped to
    /// the precision of the computation, and its damping ratio is 0 (not a round-off of
    /// either sign).
    pub damping_ratio: f64,
    /// `1/|s|` in seconds for a real eigenvalue (infinite for `s = 0`); `None` for a pair.
    pub time_constant: Option<f64>,
    /// The eigenvector restricted to the displacement states, in listed-body order (see
    /// [`crate::StateBody::inputs`]), scaled to unit Euclidean norm with its largest entry
    /// real and positive.
    pub shape: DVector<Complex64>,
}

/// The eigenvalues of the square `d`: balanced, Hessenberg form, Francis double-shift QR on
/// the active block only ([`schur::hqr_eigenvalues`]) with LAPACK's cap per deflation.
///
/// # Errors
/// [`CouplingError::NoConvergence`] if the iteration hits its cap.
fn eigenvalues(d: &DMatrix<f64>) -> Result<Vec<Complex64>> {
    let n = d.nrows();
    let mut t = d.as_slice().to_vec();
    let (mut s, mut v, mut w) = (vec![1.0; n], vec![0.0; n], vec![0.0; n]);
    balance_slice(&mut t, n, &mut s);
    hessenberg::hessenberg(&mut t, n, &mut v, &mut w, None);
    let cap = default_iteration_cap(n);
    if !schur::hqr_eigenvalues(&mut t, n, cap) {
        return Err(CouplingError::NoConvergence {
            what: "real Schur form",
            n,
            max_iterations: cap,
        });
    }
    let mut eigs = Vec::with_capacity(n);
    schur::for_each_eigenvalue(&t, n, |s| eigs.push(s));
    Ok(eigs)
}

impl StateSpace {
    /// The modes of `D_coupled`: one entry per conjugate pair and one per real eigenvalue,
    /// sorted by frequency. Eigenvalues from the own real Schur kernel (balanced, capped
    /// iteration), shapes by inverse iteration on `s²I − s D_vv − D_vq` (see the module
    /// docs).
    ///
    /// # Errors
    /// [`CouplingError::NoConvergence`] if the Schur iteration hits its cap.
    pub fn modes(&self) -> Result<Vec<Mode>> {
        Ok(self.modes_from_eigenvalues(&eigenvalues(self.d_coupled())?))
    }

    /// As [`StateSpace::modes`], from eigenvalues of `D_coupled` computed elsewhere (every
    /// eigenvalue, a pair as both members, in any order), such as
    /// [`crate::Analyzer::eigenvalues`] after it analysed the same assembly: the shapes are
    /// found for these eigenvalues, whatever matrix they came from.
    pub fn modes_from_eigenvalues(&self, eigs: &[Complex64]) -> Vec<Mode> {
        let (dvv, dvq) = self.velocity_rows();
        self.modes_with(eigs, |_, s| mode_shape(&dvv, &dvq, s))
    }

    /// As [`StateSpace::modes_from_eigenvalues`], with the eigenvectors too:
    /// `shapes` holds, for each of `eigs` in order, the coordinates' part `φ` of its
    /// eigenvector (`n_states / 2` entries in input order, any nonzero scale), such as
    /// [`crate::Analyzer::eigenvector_shapes`] after it analysed the same assembly. Each is
    /// normalized as [`StateSpace::modes`] normalizes its own.
    ///
    /// # Panics
    /// If `shapes` does not hold `n_states / 2` entries per eigenvalue.
    pub fn modes_from_shapes(&self, eigs: &[Complex64], shapes: &[Complex64]) -> Vec<Mode> {
        let nd = self.n_states() / 2;
        assert_eq!(shapes.len(), eigs.len() * nd, "one shape per eigenvalue");
        self.modes_with(eigs, |k, _| {
            normalized(DVector::from_column_slice(&shapes[k * nd..(k + 1) * nd]))
        })
    }

    /// The modes of `eigs` (one per pair, by frequency), the shape of eigenvalue `k`, `s`
    /// from `shape(k, s)`.
    fn modes_with(
        &self,
        eigs: &[Complex64],
        mut shape_of: impl FnMut(usize, Complex64) -> DVector<Complex64>,
    ) -> Vec<Mode> {
        let tol = f64::EPSILON.sqrt();
        // |Re s| below this is round-off: the eigenvalues of D + E with ‖E‖ ≈ nε‖D‖
        let d = self.d_coupled();
        let undamped = RESIDUAL_FACTOR * d.nrows() as f64 * f64::EPSILON * d.norm();
        let mut modes = Vec::new();
        for (k, &s) in eigs.iter().enumerate() {
            let r = s.norm();
            let oscillatory = s.im.abs() > tol * r;
            if oscillatory && s.im < 0.0 {
                continue;
            }
            let shape = shape_of(k, s);
            let (damping_ratio, time_constant) = if oscillatory {
                (
                    if s.re.abs() <= undamped {
                        0.0
                    } else {
                        -s.re / r
                    },
                    None,
                )
            } else {
                (1.0, Some(if r > 0.0 { 1.0 / r } else { f64::INFINITY }))
            };
            modes.push(Mode {
                eigenvalue: s,
                oscillatory,
                frequency_hz: r / (2.0 * std::f64::consts::PI),
                damping_ratio,
                time_constant,
                shape,
            });
        }
        modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
        modes
    }

    /// `D_vv = −M⁻¹C` and `D_vq = −M⁻¹K` of the listed bodies: the velocity rows of
    /// `D_coupled` against its velocity and displacement states, in listed-body
    /// (input) order.
    fn velocity_rows(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let d = self.d_coupled();
        let ndof: usize = self.bodies().iter().map(|b| b.ndof).sum();
        let mut dvv = DMatrix::zeros(ndof, ndof);
        let mut dvq = DMatrix::zeros(ndof, ndof);
        for bs in self.bodies() {
            let (v0, q0) = (bs.velocity_states().start, bs.displacement_states().start);
            for j in 0..bs.ndof {
                let col = bs.input_offset + j;
                for br in self.bodies() {
                    for (i, row) in br.velocity_states().enumerate() {
                        dvv[(br.input_offset + i, col)] = d[(row, v0 + j)];
                        dvq[(br.input_offset + i, col)] = d[(row, q0 + j)];
                    }
                }
            }
        }
        (dvv, dvq)
    }
}

/// The null vector of `Q(s) = s²I − s D_vv − D_vq` by inverse iteration (two steps from a
/// fixed generic start, the LU's pivots floored at `ε·max|Q|`), scaled to unit norm with its
/// largest entry real and positive. On the shipped examples the largest residual
/// `‖(s²M + sC + K)φ‖` (relative, as in the examples' test) is 9e-15 after one step and
/// 2.2e-15 after two, as after three.
fn mode_shape(dvv: &DMatrix<f64>, dvq: &DMatrix<f64>, s: Complex64) -> DVector<Complex64> {
    let n = dvv.nrows();
    let s2 = s * s;
    let q = DMatrix::from_fn(n, n, |i, j| {
        let v = -s * dvv[(i, j)] - dvq[(i, j)];
        if i == j { v + s2 } else { v }
    });
    let lu = ComplexLu::new(q, Some(f64::EPSILON));
    // a fixed, generic start vector
    let mut x = DMatrix::from_fn(n, 1, |i, _| {
        Complex64::new(1.0 + 0.1 * i as f64, 0.05 * i as f64)
    });
    for _ in 0..2 {
        lu.solve_in_place(&mut x);
        let norm = x.norm();
        if norm.is_finite() && norm > 0.0 {
            x /= Complex64::new(norm, 0.0);
        }
    }
    normalized(DVector::from_column_slice(x.as_slice()))
}

/// `shape` scaled to unit norm with its largest entry real and positive (unchanged if zero).
fn normalized(mut shape: DVector<Complex64>) -> DVector<Complex64> {
    let norm = shape.norm();
    if norm > 0.0 {
        let big = shape
            .iter()
            .copied()
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))
            .unwrap_or(Complex64::new(1.0, 0.0));
        let phase = big.conj() / big.norm();
        shape *= phase / norm;
    }
    shape
}

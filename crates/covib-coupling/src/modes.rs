//! Modes of the coupled system: eigenvalues of `D_coupled` with natural frequencies, damping
//! ratios and mode shapes (docs/MODEL.md §2).

use nalgebra::{DMatrix, DVector, Schur};
use num_complex::Complex64;

use crate::complex_lu::ComplexLu;
use crate::error::{CouplingError, Result};
use crate::linalg::schur;
use crate::lyapunov::reference_iteration_cap;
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
    /// `-Re(s)/|s|` for a pair; 1 for a real eigenvalue.
    pub damping_ratio: f64,
    /// `1/|s|` in seconds for a real eigenvalue (infinite for `s = 0`); `None` for a pair.
    pub time_constant: Option<f64>,
    /// The eigenvector restricted to the displacement states, in listed-body order (see
    /// [`crate::StateBody::inputs`]), scaled to unit Euclidean norm with its largest entry
    /// real and positive.
    pub shape: DVector<Complex64>,
}

impl StateSpace {
    /// The modes of `D_coupled`: one entry per conjugate pair and one per real eigenvalue,
    /// sorted by frequency. Eigenvalues from nalgebra's real Schur form (capped iteration),
    /// eigenvectors by inverse iteration.
    ///
    /// # Errors
    /// [`CouplingError::NoConvergence`] if the Schur iteration hits its cap.
    pub fn modes(&self) -> Result<Vec<Mode>> {
        let d = self.d_coupled();
        let n = d.nrows();
        let cap = reference_iteration_cap(n);
        let schur =
            Schur::try_new(d.clone(), f64::EPSILON, cap).ok_or(CouplingError::NoConvergence {
                what: "real Schur form",
                n,
                max_iterations: cap,
            })?;
        let (_, mut t) = schur.unpack();
        for j in 0..n {
            for i in j + 2..n {
                t[(i, j)] = 0.0;
            }
        }
        let mut eigs = Vec::with_capacity(n);
        schur::for_each_eigenvalue(t.as_slice(), n, |s| eigs.push(s));
        let tol = f64::EPSILON.sqrt();
        let mut modes = Vec::new();
        for s in eigs {
            let r = s.norm();
            let oscillatory = s.im.abs() > tol * r;
            if oscillatory && s.im < 0.0 {
                continue;
            }
            let shape = self.mode_shape(d, s);
            let (damping_ratio, time_constant) = if oscillatory {
                (-s.re / r, None)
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
        Ok(modes)
    }

    /// Eigenvector of `d` for the eigenvalue `s` by inverse iteration, restricted to the
    /// displacement states and normalized.
    fn mode_shape(&self, d: &DMatrix<f64>, s: Complex64) -> DVector<Complex64> {
        let n = d.nrows();
        let a = DMatrix::from_fn(n, n, |i, j| {
            let v = Complex64::new(d[(i, j)], 0.0);
            if i == j { v - s } else { v }
        });
        let lu = ComplexLu::new(a, Some(f64::EPSILON));
        // a fixed, generic start vector
        let mut x = DMatrix::from_fn(n, 1, |i, _| {
            Complex64::new(1.0 + 0.1 * i as f64, 0.05 * i as f64)
        });
        for _ in 0..3 {
            lu.solve_in_place(&mut x);
            let norm = x.norm();
            if norm.is_finite() && norm > 0.0 {
                x /= Complex64::new(norm, 0.0);
            }
        }
        let ndof: usize = self.bodies().iter().map(|b| b.ndof).sum();
        let mut shape = DVector::zeros(ndof);
        for b in self.bodies() {
            for (k, i) in b.displacement_states().enumerate() {
                shape[b.input_offset + k] = x[(i, 0)];
            }
        }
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
}

//! The stability test before a Lyapunov solve: `H(D)` exists only for a Hurwitz `D`.
//!
//! Today's rule: every eigenvalue `s` must satisfy `Re(s) < −√ε·max|s|`, the maximum taken
//! over all eigenvalues of the matrix, so that an undamped system (whose eigenvalues are
//! imaginary up to round-off) is always [`CouplingError::NotHurwitz`].

use num_complex::Complex64;

use crate::error::{CouplingError, Result};

/// The Hurwitz test over the eigenvalues `eigs`: the offending eigenvalue (largest real
/// part) as [`CouplingError::NotHurwitz`] unless every one passes.
pub(crate) fn check_hurwitz(eigs: impl Iterator<Item = Complex64>) -> Result<()> {
    let mut tracker = HurwitzTracker::new();
    eigs.for_each(|s| tracker.push(s));
    tracker.check()
}

/// Running maximum of `Re(s)` and `|s|` over the eigenvalues, for a test over several
/// decoupled blocks at once.
pub(crate) struct HurwitzTracker {
    /// The eigenvalue with the largest real part so far (a NaN one sticks).
    worst: Complex64,
    /// `max|s|` so far.
    max_abs: f64,
}

impl HurwitzTracker {
    /// No eigenvalue yet.
    pub(crate) fn new() -> Self {
        Self {
            worst: Complex64::new(f64::NEG_INFINITY, 0.0),
            max_abs: 0.0,
        }
    }

    /// Takes eigenvalue `s` into account.
    pub(crate) fn push(&mut self, s: Complex64) {
        self.max_abs = self.max_abs.max(s.norm());
        if s.re.is_nan() || s.re > self.worst.re || (s.re == self.worst.re && s.im > self.worst.im)
        {
            self.worst = s;
        }
    }

    /// The test over all eigenvalues pushed.
    pub(crate) fn check(&self) -> Result<()> {
        let (worst, max_abs) = (self.worst, self.max_abs);
        let margin = -f64::EPSILON.sqrt() * max_abs;
        if worst.re.is_nan() || worst.re >= margin {
            return Err(CouplingError::NotHurwitz {
                eigenvalue: worst,
                margin,
            });
        }
        Ok(())
    }
}

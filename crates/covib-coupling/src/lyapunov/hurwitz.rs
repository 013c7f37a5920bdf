//! The stability test before a Lyapunov solve: `H(D)` exists only for a Hurwitz `D`.
//!
//! Rule: every computed eigenvalue `s` must have `Re(s) < −√ε·|s|`, a damping ratio
//! `ζ = −Re(s)/|s|` above `√ε ≈ 1.5e-8`, each eigenvalue judged on its own scale.
//!
//! Why per eigenvalue, and why `√ε`: the computed real part of an undamped mode is
//! round-off, small relative to the mode's own `|s|` once `D` is balanced (below `ε·|s|` on
//! the truck, about `1e3·ε·|s|` when a lever arm of 1000 km spreads the eigenvalues over six
//! decades), so `√ε·|s|`, some `7e7·ε·|s|`, separates it from the smallest damping of a real
//! structure by orders of magnitude on either side. A mode exactly at the limit has
//! `‖H‖ ≈ 1/(2√ε·|s|)` and still about half the digits of `H`. A test against the largest
//! eigenvalue instead (`Re(s) < −√ε·max|s|`, the rule before) rejected clearly stable
//! matrices: an overdamped eigenvalue of `−2.3e13` next to a mode with real part `−2.1` and
//! damping ratio `0.13`.

use num_complex::Complex64;

use crate::error::{CouplingError, Result};

/// `√ε`, the smallest damping ratio `−Re(s)/|s|` an eigenvalue may have.
pub(crate) fn min_damping_ratio() -> f64 {
    f64::EPSILON.sqrt()
}

/// The Hurwitz test over the eigenvalues `eigs`: [`CouplingError::NotHurwitz`] naming the
/// eigenvalue of the smallest damping ratio unless every one passes.
pub(crate) fn check_hurwitz(eigs: impl Iterator<Item = Complex64>) -> Result<()> {
    let mut tracker = HurwitzTracker::new();
    eigs.for_each(|s| tracker.push(s));
    tracker.check()
}

/// The eigenvalue of the smallest damping ratio seen, for a test over several decoupled
/// blocks at once (a NaN eigenvalue is the worst of all).
pub(crate) struct HurwitzTracker {
    /// The worst eigenvalue so far, and its damping ratio.
    worst: Option<(Complex64, f64)>,
}

/// `−Re(s)/|s|` (0 for `s = 0`, NaN for a NaN `s`).
fn damping_ratio(s: Complex64) -> f64 {
    let r = s.norm();
    if r == 0.0 { 0.0 } else { -s.re / r }
}

impl HurwitzTracker {
    /// No eigenvalue yet.
    pub(crate) fn new() -> Self {
        Self { worst: None }
    }

    /// Takes eigenvalue `s` into account.
    pub(crate) fn push(&mut self, s: Complex64) {
        let zeta = damping_ratio(s);
        let worse = match self.worst {
            None => true,
            Some((w, wz)) => {
                !wz.is_nan() && (zeta.is_nan() || zeta < wz || (zeta == wz && s.im > w.im))
            }
        };
        if worse {
            self.worst = Some((s, zeta));
        }
    }

    /// The test over all eigenvalues pushed (none pushed passes).
    pub(crate) fn check(&self) -> Result<()> {
        match self.worst {
            Some((s, zeta)) if zeta.is_nan() || zeta <= min_damping_ratio() => {
                Err(CouplingError::NotHurwitz {
                    eigenvalue: s,
                    margin: -min_damping_ratio() * s.norm(),
                })
            }
            _ => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex64 {
        Complex64::new(re, im)
    }

    #[test]
    fn each_eigenvalue_is_judged_on_its_own_scale() {
        let eps = f64::EPSILON.sqrt();
        // a slow, well damped mode beside a huge overdamped one passes
        assert!(
            check_hurwitz([c(-2.1, 16.6), c(-2.1, -16.6), c(-2.3e13, 0.0)].into_iter()).is_ok()
        );
        // damping ratio just above and at √ε
        let above = c(-1.01 * eps * 100.0, 100.0);
        assert!(check_hurwitz([above].into_iter()).is_ok());
        let at = c(-eps * 100.0 * 0.999, 100.0);
        let e = check_hurwitz([c(-1.0, 0.0), at].into_iter()).unwrap_err();
        assert!(matches!(e, CouplingError::NotHurwitz { eigenvalue, margin }
            if eigenvalue == at && (margin + eps * at.norm()).abs() < 1e-20));
        // round-off on the imaginary axis, either sign, and exact zeros
        for s in [c(1e-15, 3.0), c(-1e-15, 3.0), c(0.0, 3.0), c(0.0, 0.0)] {
            assert!(check_hurwitz([c(-1.0, 0.0), s].into_iter()).is_err(), "{s}");
        }
        // the worst of several: the smallest damping ratio, the unstable one first
        let e = check_hurwitz([c(0.0, 5.0), c(0.5, 0.0), c(-1.0, 1.0)].into_iter()).unwrap_err();
        assert!(
            matches!(e, CouplingError::NotHurwitz { eigenvalue, .. } if eigenvalue == c(0.5, 0.0))
        );
        // a conjugate pair is named by its member with Im s > 0
        let e = check_hurwitz([c(0.0, -5.0), c(0.0, 5.0)].into_iter()).unwrap_err();
        assert!(matches!(e, CouplingError::NotHurwitz { eigenvalue, .. } if eigenvalue.im > 0.0));
        // NaN is never stable, wherever it comes
        for eigs in [
            [c(f64::NAN, 0.0), c(-1.0, 0.0)],
            [c(-1.0, 0.0), c(f64::NAN, 0.0)],
        ] {
            let e = check_hurwitz(eigs.into_iter()).unwrap_err();
            assert!(
                matches!(e, CouplingError::NotHurwitz { eigenvalue, .. } if eigenvalue.re.is_nan())
            );
        }
    }
}

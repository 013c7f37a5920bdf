//! Variable bounds `[lo, hi]` and the affine maps to `[0, 1)` and `[-1, 1]`.

use crate::error::{DoeError, Result};
use serde::{Deserialize, Serialize};

/// The range `[lo, hi]` of one design variable (finite, `lo < hi`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

impl Interval {
    /// The interval `[lo, hi]`; error unless both are finite and `lo < hi`.
    pub fn new(lo: f64, hi: f64) -> Result<Self> {
        let b = Self { lo, hi };
        b.check(0)?;
        Ok(b)
    }

    /// `baseline · [1 − rel, 1 + rel]` (ordered, so a negative baseline works too): the
    /// "±10 % of baseline" ranges of docs/MODEL.md §5 are `Interval::relative(b, 0.1)`.
    pub fn relative(baseline: f64, rel: f64) -> Result<Self> {
        if !(rel.is_finite() && rel > 0.0) {
            return Err(DoeError::InvalidParameter {
                name: "rel",
                value: rel,
                allowed: "finite and > 0",
            });
        }
        let (a, b) = (baseline * (1.0 - rel), baseline * (1.0 + rel));
        Self::new(a.min(b), a.max(b))
    }

    /// Width `hi − lo`.
    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }

    /// `lo + t · (hi − lo)`: maps `t ∈ [0, 1]` onto the interval.
    pub fn from_fraction(&self, t: f64) -> f64 {
        self.lo + t * (self.hi - self.lo)
    }

    /// `u = 2 (x − lo) / (hi − lo) − 1`: maps the interval onto `[-1, 1]`.
    pub fn to_unit(&self, x: f64) -> f64 {
        2.0 * (x - self.lo) / (self.hi - self.lo) - 1.0
    }

    /// Inverse of [`Interval::to_unit`].
    pub fn from_unit(&self, u: f64) -> f64 {
        self.lo + 0.5 * (u + 1.0) * (self.hi - self.lo)
    }

    /// Error (reporting variable `index`) unless finite with `lo < hi`.
    pub(crate) fn check(&self, index: usize) -> Result<()> {
        // `!(lo < hi)` is also true when either is NaN.
        if !(self.lo.is_finite() && self.hi.is_finite() && self.lo < self.hi) {
            return Err(DoeError::InvalidBounds {
                index,
                lo: self.lo,
                hi: self.hi,
            });
        }
        Ok(())
    }
}

/// Checks every interval of `bounds`.
pub(crate) fn check_bounds(bounds: &[Interval]) -> Result<()> {
    if bounds.is_empty() {
        return Err(DoeError::ZeroSize {
            what: "number of variables",
        });
    }
    bounds.iter().enumerate().try_for_each(|(i, b)| b.check(i))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_are_affine_and_inverse() {
        let b = Interval::new(2.0, 6.0).unwrap();
        assert_eq!(b.to_unit(2.0), -1.0);
        assert_eq!(b.to_unit(6.0), 1.0);
        assert_eq!(b.to_unit(4.0), 0.0);
        assert_eq!(b.from_unit(0.5), 5.0);
        assert_eq!(b.from_fraction(0.25), 3.0);
        assert_eq!(b.width(), 4.0);
    }

    #[test]
    fn relative_interval_is_ordered() {
        let b = Interval::relative(-10.0, 0.1).unwrap();
        assert_eq!((b.lo, b.hi), (-11.0, -9.0));
        assert!(matches!(
            Interval::relative(1.0, 0.0),
            Err(DoeError::InvalidParameter { name: "rel", .. })
        ));
        // A zero baseline gives a zero-width interval.
        assert!(matches!(
            Interval::relative(0.0, 0.1),
            Err(DoeError::InvalidBounds { .. })
        ));
    }

    #[test]
    fn invalid_bounds_are_rejected() {
        for (lo, hi) in [
            (1.0, 1.0),
            (2.0, 1.0),
            (f64::NAN, 1.0),
            (0.0, f64::INFINITY),
        ] {
            assert!(matches!(
                Interval::new(lo, hi),
                Err(DoeError::InvalidBounds { .. })
            ));
        }
        assert!(matches!(check_bounds(&[]), Err(DoeError::ZeroSize { .. })));
    }
}

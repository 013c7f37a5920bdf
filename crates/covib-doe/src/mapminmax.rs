//! MATLAB `mapminmax`: per-variable affine scaling of data onto `[-1, 1]` (per column
//! of our row-major data; MATLAB's variables are rows).

use crate::error::{DoeError, Result};
use serde::{Deserialize, Serialize};

/// Per-column min-max scaling `y = 2 (x − min)/(max − min) − 1` (MATLAB `mapminmax`
/// with its defaults `ymin = −1`, `ymax = 1`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MinMax {
    /// Column minima.
    pub min: Vec<f64>,
    /// Column maxima.
    pub max: Vec<f64>,
}

impl MinMax {
    /// Settings from row-major data with `cols` columns; error if a column is
    /// constant (`what` names the data in the message).
    pub fn fit(what: &'static str, data: &[f64], cols: usize) -> Result<Self> {
        let mut min = vec![f64::INFINITY; cols];
        let mut max = vec![f64::NEG_INFINITY; cols];
        for row in data.chunks_exact(cols) {
            for j in 0..cols {
                min[j] = min[j].min(row[j]);
                max[j] = max[j].max(row[j]);
            }
        }
        for j in 0..cols {
            if min[j] >= max[j] || min[j].is_nan() || max[j].is_nan() {
                return Err(DoeError::ConstantColumn {
                    what,
                    index: j,
                    value: min[j],
                });
            }
        }
        Ok(Self { min, max })
    }

    /// Number of columns.
    pub fn len(&self) -> usize {
        self.min.len()
    }

    /// Whether there are no columns.
    pub fn is_empty(&self) -> bool {
        self.min.is_empty()
    }

    /// Scales one row in place onto `[-1, 1]`.
    pub fn apply(&self, row: &mut [f64]) {
        for ((v, lo), hi) in row.iter_mut().zip(&self.min).zip(&self.max) {
            *v = 2.0 * (*v - lo) / (hi - lo) - 1.0;
        }
    }

    /// Maps one scaled row back to original units, in place.
    pub fn reverse(&self, row: &mut [f64]) {
        for ((v, lo), hi) in row.iter_mut().zip(&self.min).zip(&self.max) {
            *v = lo + 0.5 * (*v + 1.0) * (hi - lo);
        }
    }

    /// Error unless sizes agree and `min < max`, all finite (checks deserialized data).
    pub(crate) fn check(&self, what: &'static str, cols: usize) -> Result<()> {
        if self.min.len() != cols || self.max.len() != cols {
            return Err(DoeError::SizeMismatch {
                what,
                expected: cols,
                got: self.min.len().min(self.max.len()),
            });
        }
        crate::error::check_finite(what, &self.min)?;
        crate::error::check_finite(what, &self.max)?;
        match (0..cols).find(|&j| self.min[j] >= self.max[j]) {
            Some(j) => Err(DoeError::ConstantColumn {
                what,
                index: j,
                value: self.min[j],
            }),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scales_to_unit_interval_and_back() {
        // Columns: [1, 3, 2] → [-1, 1, 0];  [10, 20, 15] → [-1, 1, 0].
        let data = [1.0, 10.0, 3.0, 20.0, 2.0, 15.0];
        let m = MinMax::fit("input", &data, 2).unwrap();
        let mut r = [2.0, 20.0];
        m.apply(&mut r);
        assert_eq!(r, [0.0, 1.0]);
        m.reverse(&mut r);
        assert_eq!(r, [2.0, 20.0]);
        assert_eq!(m.len(), 2);
        assert!(!m.is_empty());
    }

    #[test]
    fn constant_column_is_an_error() {
        let data = [1.0, 5.0, 2.0, 5.0];
        assert!(matches!(
            MinMax::fit("output", &data, 2),
            Err(DoeError::ConstantColumn {
                what: "output",
                index: 1,
                ..
            })
        ));
    }
}

//! Contribution of each variable to a quadratic response surface (docs/MODEL.md §5, choice),
//! and ranks.

use crate::basis::{linear_index, n_quadratic_terms, product_index, square_index};
use crate::error::{DoeError, Result};

/// Contributions `C_i` in percent from the coefficients of the full quadratic model
/// in the order of [`crate::quadratic_features`] (intercept, `d` linear, `d` squares,
/// `d(d−1)/2` products `i < j` in lexicographic order):
///
/// `C_i = (|b_i| + |b_ii| + ½ Σ_{j≠i} |b_ij|) / Σ_terms |b| × 100 %`,
///
/// the intercept excluded from the sum, so that `Σ_i C_i = 100 %` (each product is
/// shared half and half between its two variables).
pub fn contributions(d: usize, coefficients: &[f64]) -> Result<Vec<f64>> {
    let p = n_quadratic_terms(d);
    if coefficients.len() != p {
        return Err(DoeError::SizeMismatch {
            what: "number of quadratic coefficients, 1 + 2d + d(d-1)/2",
            expected: p,
            got: coefficients.len(),
        });
    }
    crate::error::check_finite("coefficients", coefficients)?;
    let total: f64 = coefficients[1..].iter().map(|b| b.abs()).sum();
    if total == 0.0 {
        return Err(DoeError::DegenerateContributions);
    }
    let mut c: Vec<f64> = (0..d)
        .map(|i| coefficients[linear_index(i)].abs() + coefficients[square_index(d, i)].abs())
        .collect();
    for i in 0..d {
        for j in i + 1..d {
            let half = 0.5 * coefficients[product_index(d, i, j)].abs();
            c[i] += half;
            c[j] += half;
        }
    }
    Ok(c.into_iter().map(|ci| 100.0 * ci / total).collect())
}

/// Ranks (1 = largest) of `values`; ties keep the lower index first.
pub fn ranks(values: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[b].total_cmp(&values[a]).then(a.cmp(&b)));
    let mut rank = vec![0; values.len()];
    for (r, &i) in order.iter().enumerate() {
        rank[i] = r + 1;
    }
    rank
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn hand_computed_contributions() {
        // d = 3, layout [b0; b1 b2 b3; b11 b22 b33; b12 b13 b23].
        // f = 5 + 2u1 − u2 + 0u3 + 1u1² + 0u2² + 3u3² + 4u1u2 − 2u1u3 + 0u2u3.
        // Σ|b| (no intercept) = 2+1+0+1+0+3+4+2+0 = 13.
        // C1 = (2 + 1 + ½(4 + 2))/13 = 6/13, C2 = (1 + 0 + ½·4)/13 = 3/13,
        // C3 = (0 + 3 + ½·2)/13 = 4/13.
        let b = [5.0, 2.0, -1.0, 0.0, 1.0, 0.0, 3.0, 4.0, -2.0, 0.0];
        let c = contributions(3, &b).unwrap();
        assert_relative_eq!(c[0], 600.0 / 13.0, max_relative = 1e-14);
        assert_relative_eq!(c[1], 300.0 / 13.0, max_relative = 1e-14);
        assert_relative_eq!(c[2], 400.0 / 13.0, max_relative = 1e-14);
        assert_eq!(ranks(&c), vec![1, 3, 2]);
    }

    #[test]
    fn ranks_break_ties_by_index() {
        assert_eq!(ranks(&[1.0, 3.0, 1.0, 2.0]), vec![3, 1, 4, 2]);
    }

    #[test]
    fn errors() {
        assert!(matches!(
            contributions(2, &[1.0; 5]),
            Err(DoeError::SizeMismatch {
                expected: 6,
                got: 5,
                ..
            })
        ));
        assert!(matches!(
            contributions(1, &[1.0, 0.0, 0.0]),
            Err(DoeError::DegenerateContributions)
        ));
        assert!(matches!(
            contributions(1, &[1.0, f64::NAN, 0.0]),
            Err(DoeError::NonFinite { index: 1, .. })
        ));
    }
}

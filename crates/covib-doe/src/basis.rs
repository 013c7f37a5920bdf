//! The full quadratic basis in `d` scaled variables: its terms, their order, and the
//! scaling of each variable onto `[-1, 1]`, shared by the fit ([`crate::fit_quadratic`])
//! and the contributions ([`crate::contributions`]).
//!
//! Terms, in order: `1`; `u_1 … u_d`; `u_1² … u_d²`; `u_i u_j` for `i < j` in
//! lexicographic order (`(0,1), (0,2) … (0,d−1), (1,2) …`), `1 + 2d + d(d−1)/2` in all.
//! The scaling is `u_i = 2 (x_i − lo_i)/(hi_i − lo_i) − 1` ([`Interval::to_unit`]).

use crate::interval::Interval;

/// Number of terms of the full quadratic model in `d` variables:
/// `1 + d + d + d(d−1)/2` (1596 for `d = 55`).
pub fn n_quadratic_terms(d: usize) -> usize {
    1 + 2 * d + d * d.saturating_sub(1) / 2
}

/// Position of the linear term `u_i`.
pub(crate) fn linear_index(i: usize) -> usize {
    1 + i
}

/// Position of the square term `u_i²` among the terms of `d` variables.
pub(crate) fn square_index(d: usize, i: usize) -> usize {
    1 + d + i
}

/// Position of the product `u_i u_j` (`i ≠ j`, either order) among the terms of `d`
/// variables: the products `(a, b)` with `a < min(i, j)` come first, `Σ_{a<i} (d − 1 − a)`
/// of them.
pub(crate) fn product_index(d: usize, i: usize, j: usize) -> usize {
    let (i, j) = (i.min(j), i.max(j));
    1 + 2 * d + i * (2 * d - i - 1) / 2 + (j - i - 1)
}

/// Writes the regressors of scaled point `u` into `out` (length
/// [`n_quadratic_terms`]): `1, u_1..u_d, u_1²..u_d², u_i·u_j (i < j, lexicographic)`.
pub fn quadratic_features(u: &[f64], out: &mut [f64]) {
    let d = u.len();
    out[0] = 1.0;
    out[1..=d].copy_from_slice(u);
    for (o, &ui) in out[1 + d..=2 * d].iter_mut().zip(u) {
        *o = ui * ui;
    }
    let mut k = 1 + 2 * d;
    for i in 0..d {
        for j in i + 1..d {
            out[k] = u[i] * u[j];
            k += 1;
        }
    }
}

/// Scales point `x` (original units) onto `[-1, 1]^d` into `u`.
pub(crate) fn scale_to_unit(x: &[f64], bounds: &[Interval], u: &mut [f64]) {
    for ((uj, &xj), b) in u.iter_mut().zip(x).zip(bounds) {
        *uj = b.to_unit(xj);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn term_count() {
        assert_eq!(n_quadratic_terms(55), 1596);
        assert_eq!(n_quadratic_terms(1), 3);
        assert_eq!(n_quadratic_terms(2), 6);
    }

    /// The index functions agree with the layout [`quadratic_features`] writes (with
    /// `u_i = 2^i` every product is exact, so equality is bitwise).
    #[test]
    fn indices_match_the_feature_layout() {
        let d = 6;
        let u: Vec<f64> = (0..d).map(|i| f64::powi(2.0, i as i32)).collect();
        let mut f = vec![0.0; n_quadratic_terms(d)];
        quadratic_features(&u, &mut f);
        assert_eq!(f[0], 1.0);
        for i in 0..d {
            assert_eq!(f[linear_index(i)], u[i]);
            assert_eq!(f[square_index(d, i)], u[i] * u[i]);
            for j in 0..d {
                if i != j {
                    assert_eq!(f[product_index(d, i, j)], u[i] * u[j]);
                }
            }
        }
        // Products in lexicographic order fill the tail exactly.
        let mut k = 1 + 2 * d;
        for i in 0..d {
            for j in i + 1..d {
                assert_eq!(product_index(d, i, j), k);
                k += 1;
            }
        }
        assert_eq!(k, n_quadratic_terms(d));
    }
}

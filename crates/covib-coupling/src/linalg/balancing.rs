//! Diagonal balancing `D' = S⁻¹ D S`, `S = diag(s)` with `s_i` powers of two (so the
//! similarity is exact), equalizing the off-diagonal row and column norms: the scaling loop
//! of EISPACK's `balanc` / LAPACK's `dgebal` (Parlett & Reinsch, "Balancing a matrix for
//! calculation of eigenvalues and eigenvectors", Numer. Math. 13, 1969), without the
//! permutations. State matrices in SI units are badly balanced (velocity rows of size
//! `k/m`, identity rows of size 1); balancing keeps the Schur form's rounding errors
//! relative to each entry's scale.

use nalgebra::DMatrix;

/// [`balance_slice`] on a nalgebra matrix, in place; returns the scale factors `s`.
pub(crate) fn balance(d: &mut DMatrix<f64>) -> Vec<f64> {
    let n = d.nrows();
    let mut s = vec![1.0; n];
    balance_slice(d.as_mut_slice(), n, &mut s);
    s
}

crate::simd::dispatch! {
    /// Balances the column-major `n x n` slice `d` in place, `d ← S⁻¹ d S`; the scale
    /// factors `s_i` (powers of two) go to `s[..n]`.
    pub(crate) fn balance_slice(d: &mut [f64], n: usize, s: &mut [f64]) = balance_slice_impl;
}

/// The body of [`balance_slice`].
#[inline(always)]
fn balance_slice_impl(d: &mut [f64], n: usize, s: &mut [f64]) {
    const RADIX: f64 = 2.0;
    let d = &mut d[..n * n];
    s[..n].fill(1.0);
    for _ in 0..100 {
        let mut changed = false;
        for i in 0..n {
            // off-diagonal column and row sums, j ascending
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..i {
                c += d[i * n + j].abs();
                r += d[j * n + i].abs();
            }
            for j in i + 1..n {
                c += d[i * n + j].abs();
                r += d[j * n + i].abs();
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let total = c + r;
            let mut f = 1.0;
            let mut g = r / RADIX;
            while c < g {
                f *= RADIX;
                c *= RADIX * RADIX;
            }
            g = r * RADIX;
            while c >= g {
                f /= RADIX;
                c /= RADIX * RADIX;
            }
            if (c + r) / f < 0.95 * total {
                changed = true;
                s[i] *= f;
                // f is a power of two: x / f and x · (1/f) round the same exact quotient
                let inv_f = 1.0 / f;
                for x in d[i..].iter_mut().step_by(n) {
                    *x *= inv_f;
                }
                for x in &mut d[i * n..(i + 1) * n] {
                    *x *= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A state matrix `[−M⁻¹C, −M⁻¹K; I, 0]` with entries of very different sizes.
    fn unbalanced() -> DMatrix<f64> {
        DMatrix::from_row_slice(
            4,
            4,
            &[
                -3.0, 1.0, -4.0e5, 2.0e5, //
                0.5, -2.0, 1.0e5, -6.0e5, //
                1.0, 0.0, 0.0, 0.0, //
                0.0, 1.0, 0.0, 0.0,
            ],
        )
    }

    #[test]
    fn balancing_is_an_exact_similarity_by_powers_of_two() {
        let d = unbalanced();
        let mut b = d.clone();
        let s = balance(&mut b);
        for &si in &s {
            // a power of two: the mantissa is exactly 1
            assert_eq!(si, 2f64.powi(si.log2().round() as i32), "{si}");
        }
        // D' = S⁻¹ D S entry by entry, exactly (multiplying by powers of two is exact)
        for j in 0..4 {
            for i in 0..4 {
                assert_eq!(b[(i, j)], d[(i, j)] / s[i] * s[j], "({i}, {j})");
            }
        }
        // the off-diagonal row and column norms of each state now agree within the radix
        // step (a factor 2 in the scale changes their ratio by 4)
        for i in 0..4 {
            let c: f64 = (0..4).filter(|&j| j != i).map(|j| b[(j, i)].abs()).sum();
            let r: f64 = (0..4).filter(|&j| j != i).map(|j| b[(i, j)].abs()).sum();
            assert!(
                c / r < 4.0 && r / c < 4.0,
                "state {i}: column {c:e}, row {r:e}"
            );
        }
        // and the norm dropped by orders of magnitude
        assert!(b.norm() < 1e-2 * d.norm(), "{} vs {}", b.norm(), d.norm());
    }

    #[test]
    fn a_balanced_or_decoupled_matrix_is_left_alone() {
        let sym =
            DMatrix::from_row_slice(3, 3, &[-2.0, 1.0, 0.5, 1.0, -3.0, 0.25, 0.5, 0.25, -1.0]);
        let mut b = sym.clone();
        assert_eq!(balance(&mut b), vec![1.0; 3]);
        assert_eq!(b, sym);
        // a state with no off-diagonal entries keeps its scale 1
        let diag = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![-1.0, -1e8]));
        let mut b = diag.clone();
        assert_eq!(balance(&mut b), vec![1.0; 2]);
    }
}

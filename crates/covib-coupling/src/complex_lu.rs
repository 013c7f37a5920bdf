//! Dense complex LU with partial pivoting, for `(sI - D)⁻¹` and inverse iteration.

// Index loops mirror the textbook (LAPACK) formulation of these kernels.
#![allow(clippy::needless_range_loop)]

use nalgebra::DMatrix;
use num_complex::Complex64;

/// `P A = L U` of a square complex matrix.
pub(crate) struct ComplexLu {
    lu: DMatrix<Complex64>,
    perm: Vec<usize>,
    /// Smallest `|u_kk|` relative to the largest entry of `A`.
    pub(crate) min_rel_pivot: f64,
}

impl ComplexLu {
    /// Factors `a`. If `floor` is set, a pivot smaller than `floor · max|a|` is replaced by
    /// that size (for inverse iteration, where `a` is singular on purpose).
    pub(crate) fn new(mut a: DMatrix<Complex64>, floor: Option<f64>) -> Self {
        let n = a.nrows();
        // max |a_ij| (by `hypot`, as the pivot floor has always used), with `hypot` taken
        // only for the entries whose |a_ij|² is within rounding of the largest
        let m2 = a.iter().fold(0.0_f64, |m, v| m.max(v.norm_sqr()));
        let near = m2 * (1.0 - 16.0 * f64::EPSILON);
        let amax = a
            .iter()
            .filter(|v| v.norm_sqr() >= near)
            .fold(0.0_f64, |m, v| m.max(v.norm()));
        let amax = if amax > 0.0 { amax } else { 1.0 };
        let mut perm: Vec<usize> = (0..n).collect();
        let mut min_rel_pivot = f64::INFINITY;
        for k in 0..n {
            // the largest |a_ik|, compared through |a_ik|² (no square root; the same order)
            let (mut p, mut best) = (k, -1.0);
            for i in k..n {
                let v = a[(i, k)].norm_sqr();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if p != k {
                a.swap_rows(p, k);
                perm.swap(p, k);
            }
            if let Some(f) = floor
                && a[(k, k)].norm() < f * amax
            {
                a[(k, k)] = Complex64::new(f * amax, 0.0);
            }
            let piv = a[(k, k)];
            min_rel_pivot = min_rel_pivot.min(piv.norm() / amax);
            if piv.norm() == 0.0 {
                continue;
            }
            for i in k + 1..n {
                a[(i, k)] /= piv;
            }
            // a_ij −= f_i u_j, column by column (the storage order; each entry is updated
            // once per step, so the order does not change a bit); rows with f_i = 0 are
            // left as they are
            let zero = Complex64::new(0.0, 0.0);
            let (left, right) = a.as_mut_slice().split_at_mut((k + 1) * n);
            let fk = &left[k * n + k + 1..(k + 1) * n];
            for col in right.chunks_exact_mut(n) {
                let u = col[k];
                for (x, &f) in col[k + 1..].iter_mut().zip(fk) {
                    if f != zero {
                        *x -= f * u;
                    }
                }
            }
        }
        Self {
            lu: a,
            perm,
            min_rel_pivot,
        }
    }

    /// Solves `A X = B` in place.
    pub(crate) fn solve_in_place(&self, b: &mut DMatrix<Complex64>) {
        let n = self.lu.nrows();
        let lu = self.lu.as_slice();
        let mut tmp = vec![Complex64::new(0.0, 0.0); n];
        for c in 0..b.ncols() {
            for i in 0..n {
                tmp[i] = b[(self.perm[i], c)];
            }
            for i in 0..n {
                let mut s = tmp[i];
                for k in 0..i {
                    s -= lu[k * n + i] * tmp[k];
                }
                tmp[i] = s;
            }
            for i in (0..n).rev() {
                let mut s = tmp[i];
                for k in i + 1..n {
                    s -= lu[k * n + i] * tmp[k];
                }
                tmp[i] = s / lu[i * n + i];
            }
            for i in 0..n {
                b[(i, c)] = tmp[i];
            }
        }
    }
}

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
        let mut perm: Vec<usize> = (0..n).collect();
        let min_rel_pivot = factor(a.as_mut_slice(), n, &mut perm, floor.unwrap_or(0.0));
        Self {
            lu: a,
            perm,
            min_rel_pivot,
        }
    }

    /// Solves `A X = B` in place.
    pub(crate) fn solve_in_place(&self, b: &mut DMatrix<Complex64>) {
        let n = self.lu.nrows();
        let mut tmp = vec![Complex64::new(0.0, 0.0); n];
        solve(
            self.lu.as_slice(),
            n,
            &self.perm,
            b.as_mut_slice(),
            &mut tmp,
        );
    }
}

crate::simd::dispatch! {
    /// `X = A⁻¹ B` in place of the column-major `b` (`n` rows), with the factors `lu` and
    /// the row order `perm` of [`factor`]; `tmp` holds `n` entries.
    fn solve(lu: &[Complex64], n: usize, perm: &[usize], b: &mut [Complex64], tmp: &mut [Complex64]) = solve_kernel;
}

#[inline(always)]
fn solve_kernel(
    lu: &[Complex64],
    n: usize,
    perm: &[usize],
    b: &mut [Complex64],
    tmp: &mut [Complex64],
) {
    for col in b.chunks_exact_mut(n) {
        for (t, &p) in tmp.iter_mut().zip(perm) {
            *t = col[p];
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
        col.copy_from_slice(tmp);
    }
}

crate::simd::dispatch! {
    /// `P A = L U` in place of the column-major `n x n` slice `a`, the row swaps recorded in
    /// `perm` (which starts as `0..n`); a pivot smaller than `floor · max|a|` is replaced by
    /// that size (`floor = 0`: none is). Returns the smallest `|u_kk| / max|a|`.
    fn factor(a: &mut [Complex64], n: usize, perm: &mut [usize], floor: f64) -> f64 = factor_kernel;
}

#[inline(always)]
fn factor_kernel(a: &mut [Complex64], n: usize, perm: &mut [usize], floor: f64) -> f64 {
    // max |a_ij| (by `hypot`, as the pivot floor has always used), with `hypot` taken only
    // for the entries whose |a_ij|² is within rounding of the largest
    let m2 = a.iter().fold(0.0_f64, |m, v| m.max(v.norm_sqr()));
    let near = m2 * (1.0 - 16.0 * f64::EPSILON);
    let amax = a
        .iter()
        .filter(|v| v.norm_sqr() >= near)
        .fold(0.0_f64, |m, v| m.max(v.norm()));
    let amax = if amax > 0.0 { amax } else { 1.0 };
    let mut min_rel_pivot = f64::INFINITY;
    let zero = Complex64::new(0.0, 0.0);
    for k in 0..n {
        // the largest |a_ik|, compared through |a_ik|² (no square root; the same order)
        let (mut p, mut best) = (k, -1.0);
        for (i, v) in a[k * n + k..(k + 1) * n].iter().enumerate() {
            let v = v.norm_sqr();
            if v > best {
                best = v;
                p = k + i;
            }
        }
        if p != k {
            for col in a.chunks_exact_mut(n) {
                col.swap(p, k);
            }
            perm.swap(p, k);
        }
        let mut piv_norm = a[k * n + k].norm();
        if piv_norm < floor * amax {
            a[k * n + k] = Complex64::new(floor * amax, 0.0);
            piv_norm = floor * amax;
        }
        let piv = a[k * n + k];
        min_rel_pivot = min_rel_pivot.min(piv_norm / amax);
        if piv_norm == 0.0 {
            continue;
        }
        for x in &mut a[k * n + k + 1..(k + 1) * n] {
            *x /= piv;
        }
        // a_ij −= f_i u_j, column by column (the storage order; each entry is updated once
        // per step, so the order does not change a bit); rows with f_i = 0 are left as they
        // are
        let (left, right) = a.split_at_mut((k + 1) * n);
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
    min_rel_pivot
}

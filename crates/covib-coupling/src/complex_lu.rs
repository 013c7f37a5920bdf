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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random(n: usize, seed: u64) -> DMatrix<Complex64> {
        random_rect(n, n, seed)
    }

    fn random_rect(n: usize, m: usize, seed: u64) -> DMatrix<Complex64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        DMatrix::from_fn(n, m, |_, _| {
            Complex64::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
        })
    }

    fn solved(a: &DMatrix<Complex64>, b: &DMatrix<Complex64>) -> DMatrix<Complex64> {
        let lu = ComplexLu::new(a.clone(), None);
        let mut x = b.clone();
        lu.solve_in_place(&mut x);
        x
    }

    /// The AVX2/FMA build and the baseline build of the factorization and the solves give
    /// the same bits (the same operations in the same order); on a CPU without AVX2 and FMA
    /// both take the baseline path.
    #[test]
    fn instruction_sets_agree_to_the_bit() {
        for n in [1usize, 2, 3, 12, 25] {
            let a = random(n, 7 + n as u64);
            let b = random_rect(n, 3, 99);
            let dispatched = solved(&a, &b);
            crate::simd::FORCE_BASELINE.with(|f| f.set(true));
            let baseline = solved(&a, &b);
            crate::simd::FORCE_BASELINE.with(|f| f.set(false));
            for (x, y) in dispatched.iter().zip(baseline.iter()) {
                assert_eq!(
                    (x.re.to_bits(), x.im.to_bits()),
                    (y.re.to_bits(), y.im.to_bits()),
                    "n = {n}"
                );
            }
        }
    }

    /// Against nalgebra's own LU (an independent implementation), and the residual.
    #[test]
    fn solves_agree_with_nalgebra_and_leave_a_small_residual() {
        for n in [1usize, 4, 12, 30] {
            let a = random(n, 3 * n as u64);
            let b = random_rect(n, 2, 5);
            let x = solved(&a, &b);
            let reference = a
                .clone()
                .lu()
                .solve(&b)
                .expect("a random matrix is regular");
            let scale = reference.norm();
            assert!((&x - &reference).norm() <= 1e-12 * scale, "n = {n}");
            assert!(
                (&a * &x - &b).norm() <= 1e-12 * a.norm() * x.norm(),
                "n = {n}"
            );
        }
    }

    /// A singular matrix: without a floor the smallest pivot is reported as (near) zero;
    /// with one, the solve stays finite (what inverse iteration needs).
    #[test]
    fn a_floor_keeps_a_singular_solve_finite() {
        let mut a = random(6, 11);
        let row = a.row(0).into_owned();
        a.set_row(5, &row);
        assert!(ComplexLu::new(a.clone(), None).min_rel_pivot <= 1e-14);
        let lu = ComplexLu::new(a, Some(f64::EPSILON));
        assert!(lu.min_rel_pivot >= f64::EPSILON * (1.0 - 1e-12));
        let mut x = random_rect(6, 1, 12);
        lu.solve_in_place(&mut x);
        assert!(x.iter().all(|v| v.re.is_finite() && v.im.is_finite()));
    }
}

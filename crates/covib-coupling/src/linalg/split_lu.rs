//! Dense complex LU with partial pivoting on split real and imaginary parts, for the
//! inverse iteration of the modal solve ([`crate::lyapunov::modal`]): each complex
//! multiply-add is four real ones on contiguous columns, which the compiler puts in SIMD
//! lanes (the interleaved `Complex64` of [`crate::complex_lu`] keeps its own order of
//! operations, to the bit, for the mode shapes and transfer functions).

// Index loops mirror the textbook (LAPACK) formulation of these kernels.
#![allow(clippy::needless_range_loop)]

/// `a_i −= f_i u` for the complex column `a = (ar, ai)`, multipliers `f = (fr, fi)` and
/// the complex number `u = (ur, ui)`, four entries at a time.
#[inline(always)]
fn axpy_neg(ar: &mut [f64], ai: &mut [f64], fr: &[f64], fi: &[f64], ur: f64, ui: f64) {
    let n = ar.len();
    let (ai, fr, fi) = (&mut ai[..n], &fr[..n], &fi[..n]);
    let mut k = 0;
    while k + 4 <= n {
        for l in k..k + 4 {
            ar[l] = (-fr[l]).mul_add(ur, fi[l].mul_add(ui, ar[l]));
            ai[l] = (-fr[l]).mul_add(ui, (-fi[l]).mul_add(ur, ai[l]));
        }
        k += 4;
    }
    for l in k..n {
        ar[l] = (-fr[l]).mul_add(ur, fi[l].mul_add(ui, ar[l]));
        ai[l] = (-fr[l]).mul_add(ui, (-fi[l]).mul_add(ur, ai[l]));
    }
}

/// `P A = L U` in place of the column-major `n x n` complex matrix `(re, im)`, the row
/// order in `perm` (set here). A pivot smaller than `floor · max|a_ij|` is replaced by that
/// size (for inverse iteration, where `A` is singular on purpose; `floor = 0`: none is).
/// Inlined into its caller, whose instruction set it takes (a dispatched kernel's).
#[inline(always)]
pub(crate) fn factor(re: &mut [f64], im: &mut [f64], n: usize, perm: &mut [usize], floor: f64) {
    let nn = n * n;
    let (re, im, perm) = (&mut re[..nn], &mut im[..nn], &mut perm[..n]);
    perm.iter_mut().enumerate().for_each(|(i, v)| *v = i);
    let m2 = re
        .iter()
        .zip(im.iter())
        .fold(0.0_f64, |m, (r, i)| m.max(r.mul_add(*r, i * i)));
    let amax = if m2 > 0.0 { m2.sqrt() } else { 1.0 };
    let small = floor * amax;
    for k in 0..n {
        // the largest |a_ik|², i ≥ k
        let (mut p, mut best) = (k, -1.0);
        for i in k..n {
            let v = re[k * n + i].mul_add(re[k * n + i], im[k * n + i] * im[k * n + i]);
            if v > best {
                best = v;
                p = i;
            }
        }
        if p != k {
            for j in 0..n {
                re.swap(j * n + p, j * n + k);
                im.swap(j * n + p, j * n + k);
            }
            perm.swap(p, k);
        }
        let (mut pr, mut pi) = (re[k * n + k], im[k * n + k]);
        if best.sqrt() < small {
            (pr, pi) = (small, 0.0);
            (re[k * n + k], im[k * n + k]) = (pr, pi);
        }
        let d = pr.mul_add(pr, pi * pi);
        if d == 0.0 {
            continue;
        }
        // multipliers f_i = a_ik / a_kk, by the pivot's inverse
        let (qr, qi) = (pr / d, -pi / d);
        for i in k + 1..n {
            let (ar, ai) = (re[k * n + i], im[k * n + i]);
            re[k * n + i] = ar.mul_add(qr, -(ai * qi));
            im[k * n + i] = ar.mul_add(qi, ai * qr);
        }
        let (left_r, right_r) = re.split_at_mut((k + 1) * n);
        let (left_i, right_i) = im.split_at_mut((k + 1) * n);
        let (fr, fi) = (&left_r[k * n + k + 1..], &left_i[k * n + k + 1..]);
        for (cr, ci) in right_r.chunks_exact_mut(n).zip(right_i.chunks_exact_mut(n)) {
            let (ur, ui) = (cr[k], ci[k]);
            if ur == 0.0 && ui == 0.0 {
                continue;
            }
            axpy_neg(&mut cr[k + 1..], &mut ci[k + 1..], fr, fi, ur, ui);
        }
    }
}

/// `x ← A⁻¹ x` in place, for the factors of [`factor`]; `tr`, `ti` hold `n` entries.
/// Inlined as [`factor`].
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve(
    re: &[f64],
    im: &[f64],
    n: usize,
    perm: &[usize],
    xr: &mut [f64],
    xi: &mut [f64],
    tr: &mut [f64],
    ti: &mut [f64],
) {
    let (tr, ti) = (&mut tr[..n], &mut ti[..n]);
    for (k, &p) in perm[..n].iter().enumerate() {
        (tr[k], ti[k]) = (xr[p], xi[p]);
    }
    // L (unit lower), column by column
    for k in 0..n {
        let (ur, ui) = (tr[k], ti[k]);
        if ur == 0.0 && ui == 0.0 {
            continue;
        }
        let col = k * n;
        let (lr, li) = (&re[col + k + 1..col + n], &im[col + k + 1..col + n]);
        let (hr, hi) = (&mut tr[k + 1..], &mut ti[k + 1..]);
        axpy_neg(hr, hi, lr, li, ur, ui);
    }
    // U, column by column from the last
    for k in (0..n).rev() {
        let col = k * n;
        let (pr, pi) = (re[col + k], im[col + k]);
        let d = pr.mul_add(pr, pi * pi);
        let (qr, qi) = (pr / d, -pi / d);
        let (vr, vi) = (tr[k], ti[k]);
        let (ur, ui) = (vr.mul_add(qr, -(vi * qi)), vr.mul_add(qi, vi * qr));
        (tr[k], ti[k]) = (ur, ui);
        if k > 0 {
            let (cr, ci) = (&re[col..col + k], &im[col..col + k]);
            axpy_neg(&mut tr[..k], &mut ti[..k], cr, ci, ur, ui);
        }
    }
    xr[..n].copy_from_slice(tr);
    xi[..n].copy_from_slice(ti);
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};
    use num_complex::Complex64;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random(n: usize, seed: u64) -> DMatrix<Complex64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        DMatrix::from_fn(n, n, |_, _| {
            Complex64::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
        })
    }

    fn split(a: &DMatrix<Complex64>) -> (Vec<f64>, Vec<f64>) {
        (
            a.iter().map(|v| v.re).collect(),
            a.iter().map(|v| v.im).collect(),
        )
    }

    /// Solves `A x = b` by the split LU.
    fn solved(a: &DMatrix<Complex64>, b: &DVector<Complex64>, floor: f64) -> DVector<Complex64> {
        let n = a.nrows();
        let (mut re, mut im) = split(a);
        let mut perm = vec![0; n];
        factor(&mut re, &mut im, n, &mut perm, floor);
        let (mut xr, mut xi): (Vec<f64>, Vec<f64>) = (
            b.iter().map(|v| v.re).collect(),
            b.iter().map(|v| v.im).collect(),
        );
        let (mut tr, mut ti) = (vec![0.0; n], vec![0.0; n]);
        solve(&re, &im, n, &perm, &mut xr, &mut xi, &mut tr, &mut ti);
        DVector::from_fn(n, |i, _| Complex64::new(xr[i], xi[i]))
    }

    #[test]
    fn solves_match_nalgebra_and_leave_a_small_residual() {
        for (n, seed) in [
            (1, 1),
            (2, 2),
            (3, 3),
            (5, 4),
            (8, 5),
            (12, 6),
            (13, 7),
            (30, 8),
        ] {
            let a = random(n, seed);
            let b = DVector::from_fn(n, |i, _| Complex64::new(1.0 + i as f64, -0.5 * i as f64));
            let x = solved(&a, &b, 0.0);
            let reference = a.clone().lu().solve(&b).expect("regular");
            let scale = reference.norm();
            assert!((&x - &reference).norm() <= 1e-11 * scale, "n = {n}");
            let residual = (&a * &x - &b).norm();
            assert!(
                residual <= 1e-12 * a.norm() * x.norm(),
                "n = {n}: {residual:e}"
            );
        }
    }

    #[test]
    fn rows_are_pivoted() {
        // a zero leading entry needs the row swap
        let a = DMatrix::from_row_slice(
            2,
            2,
            &[
                Complex64::new(0.0, 0.0),
                Complex64::new(1.0, 1.0),
                Complex64::new(2.0, -1.0),
                Complex64::new(0.5, 0.0),
            ],
        );
        let b = DVector::from_vec(vec![Complex64::new(1.0, 0.0), Complex64::new(0.0, 2.0)]);
        let x = solved(&a, &b, 0.0);
        assert!((&a * &x - &b).norm() < 1e-15);
    }

    #[test]
    fn a_singular_matrix_with_a_floor_gives_its_null_vector() {
        // rank one: [1, 2; 2, 4] (1 + i); inverse iteration from any start lands on the
        // null vector (2, −1)/√5 up to scale
        let c = Complex64::new(1.0, 1.0);
        let a = DMatrix::from_row_slice(2, 2, &[c, 2.0 * c, 2.0 * c, 4.0 * c]);
        let b = DVector::from_vec(vec![Complex64::new(1.0, 0.3), Complex64::new(0.2, 0.0)]);
        let x = solved(&a, &b, f64::EPSILON);
        assert!(x.iter().all(|v| v.is_finite()));
        let x = &x / Complex64::new(x.norm(), 0.0);
        assert!((&a * &x).norm() < 1e-12 * a.norm(), "{x}");
    }
}

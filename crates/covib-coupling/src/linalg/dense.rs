//! Small dense helpers of the fast path on column-major slices: the dot product and the
//! Frobenius norm, and the product `C = A Bᵀ` of `n x n` matrices, register-tiled (4 x 4
//! tiles of `C`, the sum over `k` kept in registers). Each entry of the product is summed
//! over `k` in ascending order whatever the tile, so the result does not depend on where a
//! tile boundary falls.

/// Dot product with four independent accumulators (lets the compiler use SIMD lanes).
#[inline(always)]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0_f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        acc[0] = x[0].mul_add(y[0], acc[0]);
        acc[1] = x[1].mul_add(y[1], acc[1]);
        acc[2] = x[2].mul_add(y[2], acc[2]);
        acc[3] = x[3].mul_add(y[3], acc[3]);
    }
    let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for (x, y) in ra.iter().zip(rb) {
        s = x.mul_add(*y, s);
    }
    s
}

/// Frobenius norm of a dense slice.
#[inline(always)]
pub(crate) fn frobenius(a: &[f64]) -> f64 {
    a.iter().map(|v| v * v).sum::<f64>().sqrt()
}

crate::simd::dispatch! {
    /// `C = A Bᵀ` (`n x n`, column-major). With `upper_only`, only the tiles on or above the
    /// diagonal are computed and the strict lower triangle is mirrored from the upper one (for a
    /// product known to be symmetric, such as `V X Vᵀ` or `Wᵀ W`).
    pub(crate) fn gemm_nt(c: &mut [f64], a: &[f64], b: &[f64], n: usize, upper_only: bool) = gemm_nt_impl;
}

/// The body of [`gemm_nt`].
#[inline(always)]
pub(crate) fn gemm_nt_impl(c: &mut [f64], a: &[f64], b: &[f64], n: usize, upper_only: bool) {
    let nn = n * n;
    let (c, a, b) = (&mut c[..nn], &a[..nn], &b[..nn]);
    let mut j0 = 0;
    while j0 < n {
        let nj = (n - j0).min(4);
        let mut i0 = 0;
        while i0 < n && (!upper_only || i0 < j0 + nj) {
            let ni = (n - i0).min(4);
            if ni == 4 && nj == 4 {
                let mut acc = [[0.0_f64; 4]; 4];
                for k in 0..n {
                    let ak: &[f64; 4] = a[k * n + i0..k * n + i0 + 4].try_into().expect("4");
                    let bk: &[f64; 4] = b[k * n + j0..k * n + j0 + 4].try_into().expect("4");
                    for (accj, &bkj) in acc.iter_mut().zip(bk) {
                        for (acc_ij, &aik) in accj.iter_mut().zip(ak) {
                            *acc_ij = aik.mul_add(bkj, *acc_ij);
                        }
                    }
                }
                for (jj, accj) in acc.iter().enumerate() {
                    c[(j0 + jj) * n + i0..(j0 + jj) * n + i0 + 4].copy_from_slice(accj);
                }
            } else {
                for jj in 0..nj {
                    for ii in 0..ni {
                        let mut s = 0.0;
                        for k in 0..n {
                            s = a[k * n + i0 + ii].mul_add(b[k * n + j0 + jj], s);
                        }
                        c[(j0 + jj) * n + i0 + ii] = s;
                    }
                }
            }
            i0 += 4;
        }
        j0 += 4;
    }
    if upper_only {
        mirror_upper(c, n);
    }
}

/// Copies the upper triangle of the column-major `n x n` `c` onto its lower triangle (for
/// products computed as symmetric); any entry type, also the lanes of
/// [`super::lanes`].
#[inline(always)]
pub(crate) fn mirror_upper<T: Copy>(c: &mut [T], n: usize) {
    for j in 0..n {
        for i in j + 1..n {
            c[j * n + i] = c[i * n + j];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    #[test]
    fn dot_and_frobenius_match_the_plain_sums() {
        // integer-valued entries: every partial sum is exact, whatever the order
        for n in 0..=13 {
            let a: Vec<f64> = (0..n).map(|i| (i as f64) - 4.0).collect();
            let b: Vec<f64> = (0..n).map(|i| (3 * i % 5) as f64 + 0.5).collect();
            let want: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            assert_eq!(dot(&a, &b), want, "n = {n}");
            // the shorter slice sets the length
            assert_eq!(dot(&a, &b[..n / 2]), dot(&a[..n / 2], &b[..n / 2]));
        }
        // ‖(3, 4)‖ = 5, ‖(1, 2, 2)‖ = 3
        assert_eq!(frobenius(&[3.0, 4.0]), 5.0);
        assert_eq!(frobenius(&[1.0, -2.0, 2.0]), 3.0);
        assert_eq!(frobenius(&[]), 0.0);
    }

    #[test]
    fn matches_nalgebra_for_every_tile_remainder() {
        for n in 1..=11 {
            let a = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 5) as f64 - 1.5);
            let b = DMatrix::from_fn(n, n, |i, j| ((i * 2 + j * 5) % 7) as f64 * 0.25);
            let mut c = vec![f64::NAN; n * n];
            gemm_nt(&mut c, a.as_slice(), b.as_slice(), n, false);
            let want = &a * b.transpose();
            assert_eq!(c.as_slice(), want.as_slice(), "n = {n}");
            // a symmetric product: only the upper tiles are computed, the rest mirrored
            let mut s = vec![f64::NAN; n * n];
            gemm_nt(&mut s, a.as_slice(), a.as_slice(), n, true);
            let want = &a * a.transpose();
            for j in 0..n {
                for i in 0..n {
                    assert_eq!(s[j * n + i], want[(i.min(j), i.max(j))], "n = {n}");
                }
            }
        }
    }
}

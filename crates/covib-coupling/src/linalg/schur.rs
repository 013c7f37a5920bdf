//! The real Schur form of a small dense matrix in upper Hessenberg form
//! ([`super::hessenberg`]): Francis double-shift QR, a port of LAPACK's `dlahqr` with
//! `wantt = true` and optional accumulation of the orthogonal factor, on contiguous
//! column-major storage. The 2x2 blocks are not standardized (see the end of [`hqr`]). The
//! iteration is capped; exceeding the cap is reported, never looped on. Also here: reading
//! the block structure and the eigenvalues off the quasi-triangular result.

// Index loops mirror the textbook (LAPACK) formulation of these kernels.
#![allow(clippy::needless_range_loop)]

use num_complex::Complex64;

use super::householder::{reflect2, reflect3, reflector3};

/// Size of the diagonal block of `t` that starts at `i` (1 or 2), or `None` if `t` is not
/// quasi-triangular there (two consecutive nonzero subdiagonal entries).
#[inline(always)]
pub(crate) fn block_size(t: &[f64], n: usize, i: usize) -> Option<usize> {
    if i + 1 < n && t[i * n + i + 1] != 0.0 {
        if i + 2 < n && t[(i + 1) * n + i + 2] != 0.0 {
            None
        } else {
            Some(2)
        }
    } else {
        Some(1)
    }
}

/// Checks that `t` is quasi-upper-triangular: zero below the first subdiagonal and no two
/// consecutive nonzero subdiagonal entries.
pub(crate) fn is_quasi_triangular(t: &[f64], n: usize) -> bool {
    for j in 0..n {
        for i in j + 2..n {
            if t[j * n + i] != 0.0 {
                return false;
            }
        }
    }
    let mut i = 0;
    while i < n {
        match block_size(t, n, i) {
            Some(s) => i += s,
            None => return false,
        }
    }
    true
}

/// Calls `f` with every eigenvalue of the quasi-triangular `t` (a 2x2 block gives a pair).
#[inline(always)]
pub(crate) fn for_each_eigenvalue(t: &[f64], n: usize, mut f: impl FnMut(Complex64)) {
    let mut i = 0;
    while i < n {
        if block_size(t, n, i) == Some(2) {
            let (a, b, c, d) = (
                t[i * n + i],
                t[(i + 1) * n + i],
                t[i * n + i + 1],
                t[(i + 1) * n + i + 1],
            );
            let half_tr = 0.5 * (a + d);
            let p = 0.5 * (a - d);
            let disc = p * p + b * c;
            if disc >= 0.0 {
                let r = disc.sqrt();
                f(Complex64::new(half_tr + r, 0.0));
                f(Complex64::new(half_tr - r, 0.0));
            } else {
                let r = (-disc).sqrt();
                f(Complex64::new(half_tr, r));
                f(Complex64::new(half_tr, -r));
            }
            i += 2;
        } else {
            f(Complex64::new(t[i * n + i], 0.0));
            i += 1;
        }
    }
}

crate::simd::dispatch! {
    /// Francis double-shift QR on the upper Hessenberg `h` (`n x n`, column-major), in place,
    /// to real Schur form (quasi-upper-triangular, exact zeros below; 2x2 blocks not standardized).
    /// `max_iter` caps the iterations spent on each deflation (LAPACK uses `30·max(10, n)`).
    /// Returns `false` if the cap is reached.
    pub(crate) fn hqr(h: &mut [f64], n: usize, max_iter: usize, z: Option<&mut [f64]>) -> bool = hqr_full;
}

crate::simd::dispatch! {
    /// The eigenvalues only: [`hqr`] with every transform restricted to the active block
    /// (LAPACK's `dlahqr` with `wantt = false`), about half the work. Afterwards only the
    /// diagonal blocks of `h` (and its zero subdiagonal entries between them) are the Schur
    /// form's: read them with [`for_each_eigenvalue`]. The same cap and result as [`hqr`].
    pub(crate) fn hqr_eigenvalues(h: &mut [f64], n: usize, max_iter: usize) -> bool = hqr_active;
}

/// The body of [`hqr`].
#[inline(always)]
fn hqr_full(h: &mut [f64], n: usize, max_iter: usize, z: Option<&mut [f64]>) -> bool {
    hqr_impl(h, n, max_iter, z, true)
}

/// The body of [`hqr_eigenvalues`].
#[inline(always)]
fn hqr_active(h: &mut [f64], n: usize, max_iter: usize) -> bool {
    hqr_impl(h, n, max_iter, None, false)
}

/// Francis double-shift QR: with `full`, the transforms reach the whole of `h` (the Schur
/// form `T`) and `z`; without, the active block only (the eigenvalues).
#[inline(always)]
fn hqr_impl(
    h: &mut [f64],
    n: usize,
    max_iter: usize,
    mut z: Option<&mut [f64]>,
    full: bool,
) -> bool {
    if n == 0 {
        return true;
    }
    let idx = |i: usize, j: usize| i + j * n;
    for j in 0..n.saturating_sub(2) {
        for i in j + 2..n {
            h[idx(i, j)] = 0.0;
        }
    }
    if n == 1 {
        return true;
    }
    const DAT1: f64 = 0.75;
    const DAT2: f64 = -0.4375;
    const KEXSH: usize = 10;
    let safmin = f64::MIN_POSITIVE;
    let ulp = f64::EPSILON;
    let smlnum = safmin * (n as f64 / ulp);
    let mut kdefl = 0usize;
    // i: last row of the active block (inclusive), 0-based; loop until i < 0.
    let mut i_opt: Option<usize> = Some(n - 1);
    while let Some(i) = i_opt {
        let mut l = 0usize;
        let mut converged = false;
        for _its in 0..=max_iter {
            // look for a single small subdiagonal element
            let mut k = i;
            while k > l {
                let hkk1 = h[idx(k, k - 1)].abs();
                if hkk1 <= smlnum {
                    break;
                }
                let mut tst = h[idx(k - 1, k - 1)].abs() + h[idx(k, k)].abs();
                if tst == 0.0 {
                    if k >= 2 {
                        tst += h[idx(k - 1, k - 2)].abs();
                    }
                    if k < n - 1 {
                        tst += h[idx(k + 1, k)].abs();
                    }
                }
                if hkk1 <= ulp * tst {
                    let hk1k = h[idx(k - 1, k)].abs();
                    let ab = hkk1.max(hk1k);
                    let ba = hkk1.min(hk1k);
                    let hkk = h[idx(k, k)].abs();
                    let dif = (h[idx(k - 1, k - 1)] - h[idx(k, k)]).abs();
                    let aa = hkk.max(dif);
                    let bb = hkk.min(dif);
                    let s = aa + ab;
                    if ba * (ab / s) <= smlnum.max(ulp * (bb * (aa / s))) {
                        break;
                    }
                }
                k -= 1;
            }
            l = k;
            if l > 0 {
                h[idx(l, l - 1)] = 0.0;
            }
            if l + 1 >= i {
                converged = true;
                break;
            }
            kdefl += 1;
            // the rows and columns the transforms reach
            let (i1, i2) = if full { (0usize, n - 1) } else { (l, i) };
            let (mut h11, mut h12, mut h21, mut h22);
            if kdefl.is_multiple_of(2 * KEXSH) {
                let s = h[idx(i, i - 1)].abs() + h[idx(i - 1, i - 2)].abs();
                h11 = DAT1 * s + h[idx(i, i)];
                h12 = DAT2 * s;
                h21 = s;
                h22 = h11;
            } else if kdefl.is_multiple_of(KEXSH) {
                let s = h[idx(l + 1, l)].abs() + h[idx(l + 2, l + 1)].abs();
                h11 = DAT1 * s + h[idx(l, l)];
                h12 = DAT2 * s;
                h21 = s;
                h22 = h11;
            } else {
                h11 = h[idx(i - 1, i - 1)];
                h21 = h[idx(i, i - 1)];
                h12 = h[idx(i - 1, i)];
                h22 = h[idx(i, i)];
            }
            let s = h11.abs() + h12.abs() + h21.abs() + h22.abs();
            let (rt1r, rt1i, rt2r, rt2i);
            if s == 0.0 {
                rt1r = 0.0;
                rt1i = 0.0;
                rt2r = 0.0;
                rt2i = 0.0;
            } else {
                h11 /= s;
                h21 /= s;
                h12 /= s;
                h22 /= s;
                let tr = (h11 + h22) / 2.0;
                let det = (h11 - tr) * (h22 - tr) - h12 * h21;
                let rtdisc = det.abs().sqrt();
                if det >= 0.0 {
                    rt1r = tr * s;
                    rt2r = rt1r;
                    rt1i = rtdisc * s;
                    rt2i = -rt1i;
                } else {
                    let a1 = tr + rtdisc;
                    let a2 = tr - rtdisc;
                    let r = if (a1 - h22).abs() <= (a2 - h22).abs() {
                        a1 * s
                    } else {
                        a2 * s
                    };
                    rt1r = r;
                    rt2r = r;
                    rt1i = 0.0;
                    rt2i = 0.0;
                }
            }
            // look for two consecutive small subdiagonal elements. The test is homogeneous
            // in v, so it uses the unscaled first column; LAPACK's scaled one is formed once.
            let mut m = i - 2;
            while m > l {
                let (hmm, h21) = (h[idx(m, m)], h[idx(m + 1, m)]);
                let v0 = h21 * h[idx(m, m + 1)] + (hmm - rt1r) * (hmm - rt2r) - rt1i * rt2i;
                let v1 = h21 * (hmm + h[idx(m + 1, m + 1)] - rt1r - rt2r);
                let v2 = h21 * h[idx(m + 2, m + 1)];
                let h00 = h[idx(m, m - 1)].abs() * (v1.abs() + v2.abs());
                let h01 = ulp
                    * v0.abs()
                    * (h[idx(m - 1, m - 1)].abs() + hmm.abs() + h[idx(m + 1, m + 1)].abs());
                if h00 <= h01 {
                    break;
                }
                m -= 1;
            }
            let mut v = [0.0_f64; 3];
            {
                let h21s = h[idx(m + 1, m)];
                let s = (h[idx(m, m)] - rt2r).abs() + rt2i.abs() + h21s.abs();
                let h21s = h[idx(m + 1, m)] / s;
                v[0] = h21s * h[idx(m, m + 1)]
                    + (h[idx(m, m)] - rt1r) * ((h[idx(m, m)] - rt2r) / s)
                    - rt1i * (rt2i / s);
                v[1] = h21s * (h[idx(m, m)] + h[idx(m + 1, m + 1)] - rt1r - rt2r);
                v[2] = h21s * h[idx(m + 2, m + 1)];
                let s = v[0].abs() + v[1].abs() + v[2].abs();
                v[0] /= s;
                v[1] /= s;
                v[2] /= s;
            }
            // double-shift QR step
            for k in m..i {
                let nr = 3.min(i - k + 1);
                if k > m {
                    for (jj, vj) in v.iter_mut().enumerate().take(nr) {
                        *vj = h[idx(k + jj, k - 1)];
                    }
                }
                let t1 = reflector3(&mut v, nr);
                if k > m {
                    h[idx(k, k - 1)] = v[0];
                    h[idx(k + 1, k - 1)] = 0.0;
                    if k < i - 1 {
                        h[idx(k + 2, k - 1)] = 0.0;
                    }
                } else if m > l {
                    h[idx(k, k - 1)] *= 1.0 - t1;
                }
                let v2 = v[1];
                let t2 = t1 * v2;
                if nr == 3 {
                    let v3 = v[2];
                    let t3 = t1 * v3;
                    for col in h[idx(0, k)..idx(0, i2 + 1)].chunks_exact_mut(n) {
                        let c = &mut col[k..k + 3];
                        let [c0, c1, c2] = c else { unreachable!() };
                        reflect3(c0, c1, c2, v2, v3, t1, t2, t3);
                    }
                    let jmax = (k + 3).min(i);
                    let (ck, rest) = h.split_at_mut(idx(0, k + 1));
                    let ck = &mut ck[idx(i1, k)..idx(jmax + 1, k)];
                    let (ck1, rest) = rest.split_at_mut(n);
                    let ck1 = &mut ck1[i1..=jmax];
                    let ck2 = &mut rest[i1..=jmax];
                    // bottom rows first: they feed the next reflector
                    for ((a0, a1), a2) in
                        ck.iter_mut().zip(ck1.iter_mut()).zip(ck2.iter_mut()).rev()
                    {
                        reflect3(a0, a1, a2, v2, v3, t1, t2, t3);
                    }
                    if let Some(z) = z.as_deref_mut() {
                        // Z ← Z (I - τ v vᵀ) on columns k..k+2, all rows
                        let (zk, rest) = z.split_at_mut(idx(0, k + 1));
                        let zk = &mut zk[idx(0, k)..];
                        let (zk1, zk2) = rest.split_at_mut(n);
                        for ((a0, a1), a2) in
                            zk.iter_mut().zip(zk1.iter_mut()).zip(zk2[..n].iter_mut())
                        {
                            reflect3(a0, a1, a2, v2, v3, t1, t2, t3);
                        }
                    }
                } else if nr == 2 {
                    for col in h[idx(0, k)..idx(0, i2 + 1)].chunks_exact_mut(n) {
                        let [c0, c1] = &mut col[k..k + 2] else {
                            unreachable!()
                        };
                        reflect2(c0, c1, v2, t1, t2);
                    }
                    let (ck, ck1) = h.split_at_mut(idx(0, k + 1));
                    for (a0, a1) in ck[idx(i1, k)..=idx(i, k)].iter_mut().zip(&mut ck1[i1..=i]) {
                        reflect2(a0, a1, v2, t1, t2);
                    }
                    if let Some(z) = z.as_deref_mut() {
                        let (zk, zk1) = z.split_at_mut(idx(0, k + 1));
                        for (a0, a1) in zk[idx(0, k)..].iter_mut().zip(&mut zk1[..n]) {
                            reflect2(a0, a1, v2, t1, t2);
                        }
                    }
                }
            }
        }
        if !converged {
            return false;
        }
        // A 1x1 or 2x2 block has split off. A 2x2 block is left as the iteration delivered
        // it: LAPACK's standardization (`dlanv2`, equal diagonal entries) makes the blocks
        // of these unbalanced state matrices strongly non-normal, and Bartels-Stewart on
        // the standardized form then loses up to three digits (seen on a lightly damped
        // 6x6 body block: residual 2000x larger, ‖H‖₂ off by 1e-9). The eigenvalues of a
        // 2x2 block are computed from it directly ([`for_each_eigenvalue`]).
        kdefl = 0;
        i_opt = l.checked_sub(1);
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::hessenberg::hessenberg;
    use nalgebra::DMatrix;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// `(T, U)` of `a` by the own kernels: Hessenberg reduction and Francis QR, `U`
    /// accumulated from the identity.
    fn schur_of(a: &DMatrix<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = a.nrows();
        let mut t = a.as_slice().to_vec();
        let mut u = DMatrix::<f64>::identity(n, n);
        let (mut v, mut w) = (vec![0.0; n], vec![0.0; n]);
        hessenberg(&mut t, n, &mut v, &mut w, Some(u.as_mut_slice()));
        assert!(hqr(&mut t, n, 30 * n.max(10), Some(u.as_mut_slice())));
        (DMatrix::from_column_slice(n, n, &t), u)
    }

    fn eigenvalues(t: &DMatrix<f64>) -> Vec<Complex64> {
        let mut out = Vec::new();
        for_each_eigenvalue(t.as_slice(), t.nrows(), |s| out.push(s));
        out
    }

    /// Every eigenvalue of `want` is within `tol` of one of `got`, each used once.
    fn same_spectrum(got: &[Complex64], want: &[Complex64], tol: f64) -> bool {
        let mut free = vec![true; got.len()];
        got.len() == want.len()
            && want.iter().all(|w| {
                let best = (0..got.len())
                    .filter(|&k| free[k])
                    .min_by(|&a, &b| (got[a] - w).norm().total_cmp(&(got[b] - w).norm()));
                match best {
                    Some(k) if (got[k] - w).norm() <= tol => {
                        free[k] = false;
                        true
                    }
                    _ => false,
                }
            })
    }

    /// On seeded random matrices of several sizes and scales: `T` quasi-triangular, `U`
    /// orthogonal, `U T Uᵀ = A` to a small multiple of `n ε ‖A‖`, the same `T` with and
    /// without `U`, the same eigenvalues from [`hqr_eigenvalues`], and the eigenvalues those of nalgebra's Schur form (an independent
    /// implementation) to `1e-10 ‖A‖`.
    #[test]
    fn schur_form_is_an_orthogonal_similarity_with_nalgebras_eigenvalues() {
        let mut rng = ChaCha8Rng::seed_from_u64(1968);
        for n in [1usize, 2, 3, 4, 6, 9, 12, 18, 25, 36] {
            for scale in [1e-4, 1.0, 1e6] {
                let a = DMatrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0) * scale);
                let (t, u) = schur_of(&a);
                assert!(is_quasi_triangular(t.as_slice(), n), "n = {n}");
                let eps = n as f64 * f64::EPSILON;
                let orth = (u.transpose() * &u - DMatrix::identity(n, n)).norm();
                assert!(orth < 8.0 * eps, "n = {n}: ‖UᵀU − I‖ = {orth:e}");
                let back = (&u * &t * u.transpose() - &a).norm() / a.norm();
                assert!(back < 16.0 * eps, "n = {n}: ‖UTUᵀ − A‖/‖A‖ = {back:e}");
                let mut t_only = a.as_slice().to_vec();
                let (mut v, mut w) = (vec![0.0; n], vec![0.0; n]);
                hessenberg(&mut t_only, n, &mut v, &mut w, None);
                assert!(hqr(&mut t_only, n, 30 * n.max(10), None));
                assert_eq!(&t_only[..], t.as_slice(), "n = {n}");
                // the eigenvalues-only iteration: the active blocks evolve as in the full
                // one, so the eigenvalues are the same bits
                let mut active = a.as_slice().to_vec();
                hessenberg(&mut active, n, &mut v, &mut w, None);
                assert!(hqr_eigenvalues(&mut active, n, 30 * n.max(10)));
                let mut from_active = Vec::new();
                for_each_eigenvalue(&active, n, |s| from_active.push(s));
                assert_eq!(from_active, eigenvalues(&t), "n = {n}");
                let theirs = nalgebra::Schur::new(a.clone()).complex_eigenvalues();
                let theirs: Vec<Complex64> = theirs.iter().copied().collect();
                let ours = eigenvalues(&t);
                assert!(
                    same_spectrum(&ours, &theirs, 1e-10 * a.norm()),
                    "n = {n}: {ours:?} vs {theirs:?}"
                );
            }
        }
    }

    /// A matrix with a known spectrum, `V diag(blocks) V⁻¹` with the real 2x2 blocks
    /// `[a, b; −b, a]` (eigenvalues `a ± ib`) and real eigenvalues, `V` well conditioned.
    #[test]
    fn eigenvalues_of_a_constructed_spectrum() {
        let want = [
            Complex64::new(-0.5, 3.0),
            Complex64::new(-0.5, -3.0),
            Complex64::new(-2.0, 0.0),
            Complex64::new(-1e-3, 40.0),
            Complex64::new(-1e-3, -40.0),
            Complex64::new(-7.0, 0.0),
        ];
        let mut block = DMatrix::<f64>::zeros(6, 6);
        block
            .view_mut((0, 0), (2, 2))
            .copy_from(&DMatrix::from_row_slice(2, 2, &[-0.5, 3.0, -3.0, -0.5]));
        block[(2, 2)] = -2.0;
        block
            .view_mut((3, 3), (2, 2))
            .copy_from(&DMatrix::from_row_slice(2, 2, &[-1e-3, 40.0, -40.0, -1e-3]));
        block[(5, 5)] = -7.0;
        let v = DMatrix::from_fn(6, 6, |i, j| {
            if i == j {
                2.0
            } else {
                0.1 * (i + 2 * j) as f64 / 6.0
            }
        });
        let a = &v * block * v.clone().try_inverse().unwrap();
        let (t, _) = schur_of(&a);
        let got = eigenvalues(&t);
        assert!(same_spectrum(&got, &want, 1e-12 * a.norm()), "{got:?}");
    }

    #[test]
    fn block_structure_and_two_by_two_eigenvalues() {
        // [a, b; c, d] with (a − d)² + 4bc < 0: s = (a + d)/2 ± i √(−(a − d)²/4 − bc)
        let t = DMatrix::from_row_slice(3, 3, &[1.0, 4.0, 0.5, -2.0, 3.0, 1.0, 0.0, 0.0, -5.0]);
        assert!(is_quasi_triangular(t.as_slice(), 3));
        assert_eq!(block_size(t.as_slice(), 3, 0), Some(2));
        assert_eq!(block_size(t.as_slice(), 3, 2), Some(1));
        let s = eigenvalues(&t);
        let im = (8.0_f64 - 1.0).sqrt();
        assert_eq!(s.len(), 3);
        assert!((s[0] - Complex64::new(2.0, im)).norm() < 1e-15);
        assert!((s[1] - Complex64::new(2.0, -im)).norm() < 1e-15);
        assert_eq!(s[2], Complex64::new(-5.0, 0.0));
        // a real pair inside a 2x2 block: [2, 1; 1, 2] has 3 and 1
        let t = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 2.0]);
        assert_eq!(
            eigenvalues(&t),
            vec![Complex64::new(3.0, 0.0), Complex64::new(1.0, 0.0)]
        );
        // two consecutive subdiagonal entries, or an entry below the subdiagonal
        let mut h = DMatrix::<f64>::identity(3, 3);
        h[(1, 0)] = 1.0;
        h[(2, 1)] = 1.0;
        assert!(!is_quasi_triangular(h.as_slice(), 3));
        assert_eq!(block_size(h.as_slice(), 3, 0), None);
        let mut h = DMatrix::<f64>::identity(3, 3);
        h[(2, 0)] = 1e-300;
        assert!(!is_quasi_triangular(h.as_slice(), 3));
    }

    #[test]
    fn iteration_cap_is_reported() {
        let a = covib_testkit::dense_hurwitz(8, 3);
        let mut t = a.as_slice().to_vec();
        let (mut v, mut w) = (vec![0.0; 8], vec![0.0; 8]);
        hessenberg(&mut t, 8, &mut v, &mut w, None);
        let h = t.clone();
        assert!(!hqr(&mut t, 8, 0, None));
        t.copy_from_slice(&h);
        assert!(hqr(&mut t, 8, 300, None));
        // 0x0 and 1x1 need no iteration at all
        assert!(hqr(&mut [], 0, 0, None));
        assert!(hqr(&mut [4.0], 1, 0, None));
    }
}

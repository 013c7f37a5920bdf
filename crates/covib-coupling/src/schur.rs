//! A real Schur kernel for small dense matrices: Householder reduction to upper Hessenberg
//! form, then Francis double-shift QR (a port of LAPACK's `dlahqr` with `wantt = true` and
//! optional accumulation of the orthogonal factor; the 2x2 blocks are not standardized, see
//! [`hqr`]), on contiguous column-major storage. The iteration is capped; exceeding the cap
//! is reported, never looped on.

// Index loops mirror the textbook (LAPACK) formulation of these kernels.
#![allow(clippy::needless_range_loop)]

/// `x` with the sign of `y` (Fortran `SIGN`).
#[inline(always)]
fn sign(x: f64, y: f64) -> f64 {
    if y >= 0.0 { x.abs() } else { -x.abs() }
}

/// `sqrt(a² + b² + c²)`, without the cost of `hypot` unless over- or underflow threatens.
#[inline(always)]
fn norm3(a: f64, b: f64, c: f64) -> f64 {
    let m = a.abs().max(b.abs()).max(c.abs());
    if m > 1e-150 && m < 1e150 {
        (a * a + b * b + c * c).sqrt()
    } else {
        a.hypot(b).hypot(c)
    }
}

/// Applies the 3-element reflector `I − τ v vᵀ`, `v = (1, v2, v3)`, to `(a0, a1, a2)`, with
/// `(t1, t2, t3) = τ v`: the update of one row or column in the double-shift sweep.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn reflect3(a0: &mut f64, a1: &mut f64, a2: &mut f64, v2: f64, v3: f64, t1: f64, t2: f64, t3: f64) {
    let sum = v3.mul_add(*a2, v2.mul_add(*a1, *a0));
    *a0 = (-sum).mul_add(t1, *a0);
    *a1 = (-sum).mul_add(t2, *a1);
    *a2 = (-sum).mul_add(t3, *a2);
}

/// `sqrt(α² + ‖x‖²)`, the norm of a Householder column `(α, x)`: the plain sum of squares,
/// unless it over- or underflows, then a scaled sum (as LAPACK's `dnrm2`). Returns the
/// norm and whether `x` is zero.
#[inline(always)]
pub(crate) fn column_norm(alpha: f64, x: &[f64]) -> (f64, bool) {
    let xx: f64 = x.iter().map(|v| v * v).sum();
    if xx == 0.0 && x.iter().all(|v| *v == 0.0) {
        return (alpha.abs(), true);
    }
    let ss = alpha * alpha + xx;
    if ss.is_finite() && ss > 1e-290 && xx > 1e-290 {
        return (ss.sqrt(), false);
    }
    let scale = x.iter().fold(alpha.abs(), |m, v| m.max(v.abs()));
    let sum: f64 = std::iter::once(alpha)
        .chain(x.iter().copied())
        .map(|v| (v / scale) * (v / scale))
        .sum();
    (scale * sum.sqrt(), false)
}

crate::simd::dispatch! {
    /// Reduces the `n x n` column-major `a` in place to upper Hessenberg form by Householder
    /// similarity transforms (entries below the subdiagonal are set to zero). `v` needs `n`
    /// entries, `w` needs `n` entries.
    pub(crate) fn hessenberg(a: &mut [f64], n: usize, v: &mut [f64], w: &mut [f64], q: Option<&mut [f64]>) = hessenberg_impl;
}

/// The body of [`hessenberg`].
#[inline(always)]
fn hessenberg_impl(
    a: &mut [f64],
    n: usize,
    v: &mut [f64],
    w: &mut [f64],
    mut q: Option<&mut [f64]>,
) {
    if n < 3 {
        return;
    }
    for k in 0..n - 2 {
        // Householder vector for a[k+1.., k]
        let m = n - k - 1;
        let col = &a[k * n + k + 1..k * n + n];
        let alpha = col[0];
        let (norm, x_is_zero) = column_norm(alpha, &col[1..]);
        if x_is_zero {
            continue;
        }
        let beta = -sign(norm, alpha);
        let tau = (beta - alpha) / beta;
        let scal = 1.0 / (alpha - beta);
        let v = &mut v[..m];
        v[0] = 1.0;
        for (vi, ci) in v[1..].iter_mut().zip(&col[1..]) {
            *vi = ci * scal;
        }
        a[k * n + k + 1] = beta;
        for i in k + 2..n {
            a[k * n + i] = 0.0;
        }
        // left: A[k+1.., j] -= tau v (vᵀ A[k+1.., j]) for j > k
        for j in k + 1..n {
            let c = &mut a[j * n + k + 1..j * n + n];
            let s = tau * crate::bartels_stewart::dot(c, v);
            for (ci, vi) in c.iter_mut().zip(v.iter()) {
                *ci = (-s).mul_add(*vi, *ci);
            }
        }
        // right: A[.., k+1..] -= tau (A[.., k+1..] v) vᵀ
        let w = &mut w[..n];
        w.fill(0.0);
        for (jj, vj) in v.iter().enumerate() {
            let c = &a[(k + 1 + jj) * n..(k + 2 + jj) * n];
            for (wi, ci) in w.iter_mut().zip(c) {
                *wi = ci.mul_add(*vj, *wi);
            }
        }
        for (jj, vj) in v.iter().enumerate() {
            let f = tau * vj;
            let c = &mut a[(k + 1 + jj) * n..(k + 2 + jj) * n];
            for (ci, wi) in c.iter_mut().zip(w.iter()) {
                *ci = (-f).mul_add(*wi, *ci);
            }
        }
        if let Some(q) = q.as_deref_mut() {
            // Q ← Q (I - τ v vᵀ) on columns k+1..
            w.fill(0.0);
            for (jj, vj) in v.iter().enumerate() {
                let c = &q[(k + 1 + jj) * n..(k + 2 + jj) * n];
                for (wi, ci) in w.iter_mut().zip(c) {
                    *wi = ci.mul_add(*vj, *wi);
                }
            }
            for (jj, vj) in v.iter().enumerate() {
                let f = tau * vj;
                let c = &mut q[(k + 1 + jj) * n..(k + 2 + jj) * n];
                for (ci, wi) in c.iter_mut().zip(w.iter()) {
                    *ci = (-f).mul_add(*wi, *ci);
                }
            }
        }
    }
}

crate::simd::dispatch! {
    /// Francis double-shift QR on the upper Hessenberg `h` (`n x n`, column-major), in place,
    /// to real Schur form (quasi-upper-triangular, exact zeros below; 2x2 blocks not standardized).
    /// `max_iter` caps the iterations spent on each deflation (LAPACK uses `30·max(10, n)`).
    /// Returns `false` if the cap is reached.
    pub(crate) fn hqr(h: &mut [f64], n: usize, max_iter: usize, z: Option<&mut [f64]>) -> bool = hqr_impl;
}

/// The body of [`hqr`].
#[inline(always)]
fn hqr_impl(h: &mut [f64], n: usize, max_iter: usize, mut z: Option<&mut [f64]>) -> bool {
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
    let (i1, i2) = (0usize, n - 1);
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
                // dlarfg(nr, v[0], v[1..nr])
                let alpha = v[0];
                let x2 = if nr == 3 { v[2] } else { 0.0 };
                let t1;
                if v[1] == 0.0 && x2 == 0.0 {
                    t1 = 0.0;
                } else {
                    let beta = -sign(norm3(alpha, v[1], x2), alpha);
                    // one division: with r = 1/(β(α-β)), τ = (β-α)/β = -(α-β)² r and the
                    // scale 1/(α-β) = β r (shortens the sweep's serial dependency chain)
                    let amb = alpha - beta;
                    let r = 1.0 / (beta * amb);
                    t1 = -(amb * amb) * r;
                    let sc = beta * r;
                    v[1] *= sc;
                    if nr == 3 {
                        v[2] *= sc;
                    }
                    v[0] = beta;
                }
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
                    for j in k..=i2 {
                        let sum = v2.mul_add(h[idx(k + 1, j)], h[idx(k, j)]);
                        h[idx(k, j)] = (-sum).mul_add(t1, h[idx(k, j)]);
                        h[idx(k + 1, j)] = (-sum).mul_add(t2, h[idx(k + 1, j)]);
                    }
                    for j in i1..=i {
                        let sum = v2.mul_add(h[idx(j, k + 1)], h[idx(j, k)]);
                        h[idx(j, k)] = (-sum).mul_add(t1, h[idx(j, k)]);
                        h[idx(j, k + 1)] = (-sum).mul_add(t2, h[idx(j, k + 1)]);
                    }
                    if let Some(z) = z.as_deref_mut() {
                        for j in 0..n {
                            let sum = v2.mul_add(z[idx(j, k + 1)], z[idx(j, k)]);
                            z[idx(j, k)] = (-sum).mul_add(t1, z[idx(j, k)]);
                            z[idx(j, k + 1)] = (-sum).mul_add(t2, z[idx(j, k + 1)]);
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
        // 2x2 block are computed from it directly (`bartels_stewart::for_each_eigenvalue`).
        kdefl = 0;
        i_opt = l.checked_sub(1);
    }
    true
}

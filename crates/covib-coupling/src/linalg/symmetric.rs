//! Largest eigenvalue of a dense symmetric matrix: Householder tridiagonalization, then
//! Laguerre's method from the Gershgorin bound, with Sturm-sequence multisection and Newton
//! as the fallback. Used for `‖H‖₂ = λ_max(H)` of the SPD inspection matrix.

// Index loops mirror the textbook (LAPACK) formulation of these kernels.
#![allow(clippy::needless_range_loop)]

use super::householder::reflector;

crate::simd::dispatch! {
    /// Largest eigenvalue of the symmetric `n x n` column-major `a` (destroyed). `v`, `p`, `d`,
    /// `e` need `n` entries each. No allocation. The error is of the order of `n·ε·‖a‖₂`, the
    /// backward error of the tridiagonalization.
    pub(crate) fn max_eigenvalue(a: &mut [f64], n: usize, v: &mut [f64], p: &mut [f64], d: &mut [f64], e: &mut [f64]) -> f64 = max_eigenvalue_impl;
}

/// The body of [`max_eigenvalue`].
#[inline(always)]
fn max_eigenvalue_impl(
    a: &mut [f64],
    n: usize,
    v: &mut [f64],
    p: &mut [f64],
    d: &mut [f64],
    e: &mut [f64],
) -> f64 {
    tridiagonalize_impl(a, n, v, p, d, e);
    max_eigenvalue_tridiagonal_impl(&d[..n], &e[..n])
}

crate::simd::dispatch! {
    /// Householder tridiagonalization `T = Qᵀ A Q` of the symmetric `n x n` column-major `a`
    /// (destroyed): the diagonal of `T` to `d[..n]`, its subdiagonal to `e[..n − 1]`. `v`
    /// and `p` are workspace of `n` entries. The Smith solvers tridiagonalize several
    /// matrices at once (`lanes::tridiagonalize`, held to this one by its test, and
    /// calling it for a single matrix).
    pub(crate) fn tridiagonalize(a: &mut [f64], n: usize, v: &mut [f64], p: &mut [f64], d: &mut [f64], e: &mut [f64]) = tridiagonalize_impl;
}

/// The body of [`tridiagonalize`].
#[inline(always)]
fn tridiagonalize_impl(
    a: &mut [f64],
    n: usize,
    v: &mut [f64],
    p: &mut [f64],
    d: &mut [f64],
    e: &mut [f64],
) {
    if n == 0 {
        return;
    }
    // Tridiagonalize: T = Qᵀ A Q, diagonal d, subdiagonal e.
    for k in 0..n.saturating_sub(2) {
        let m = n - k - 1;
        d[k] = a[k * n + k];
        let alpha = a[k * n + k + 1];
        let Some((beta, tau)) = reflector(alpha, &a[k * n + k + 2..k * n + n], v) else {
            e[k] = alpha;
            continue;
        };
        let v = &v[..m];
        e[k] = beta;
        // p = tau A22 v
        let p = &mut p[..m];
        a22_times_v(&a[(k + 1) * n + k + 1..], n, v, p);
        for pi in p.iter_mut() {
            *pi *= tau;
        }
        // w = p - (tau/2)(pᵀv) v, stored in p
        let alpha2 = -0.5 * tau * p.iter().zip(v.iter()).map(|(x, y)| x * y).sum::<f64>();
        for (pi, vi) in p.iter_mut().zip(v.iter()) {
            *pi = alpha2.mul_add(*vi, *pi);
        }
        // A22 -= v wᵀ + w vᵀ
        for jj in 0..m {
            let (vj, wj) = (v[jj], p[jj]);
            let c = &mut a[(k + 1 + jj) * n + k + 1..(k + 1 + jj) * n + n];
            for ((ci, vi), wi) in c.iter_mut().zip(v.iter()).zip(p.iter()) {
                *ci = (-vi).mul_add(wj, (-wi).mul_add(vj, *ci));
            }
        }
    }
    if n >= 2 {
        d[n - 2] = a[(n - 2) * n + n - 2];
        e[n - 2] = a[(n - 2) * n + n - 1];
    }
    d[n - 1] = a[(n - 1) * n + n - 1];
}

/// `p = A22 v` for the trailing block `A22` that starts at `a[0]` (leading dimension `n`,
/// `p.len()` rows and columns): each `p_i` summed over the columns in ascending order, one
/// multiply-add each from zero (so the bits are those of the column-by-column `axpy`
/// form), with the sums of eight rows, then four, in registers across the columns
/// instead of stored and reloaded after every column.
#[inline(always)]
fn a22_times_v(a: &[f64], n: usize, v: &[f64], p: &mut [f64]) {
    #[inline(always)]
    fn rows<const R: usize>(a: &[f64], n: usize, v: &[f64], i0: usize) -> [f64; R] {
        let mut acc = [0.0f64; R];
        for (jj, vj) in v.iter().enumerate() {
            let c: &[f64; R] = a[jj * n + i0..jj * n + i0 + R].try_into().expect("R rows");
            for (x, cij) in acc.iter_mut().zip(c) {
                *x = cij.mul_add(*vj, *x);
            }
        }
        acc
    }
    let m = p.len();
    let mut i0 = 0;
    while i0 + 8 <= m {
        p[i0..i0 + 8].copy_from_slice(&rows::<8>(a, n, v, i0));
        i0 += 8;
    }
    if i0 + 4 <= m {
        p[i0..i0 + 4].copy_from_slice(&rows::<4>(a, n, v, i0));
        i0 += 4;
    }
    while i0 < m {
        p[i0] = rows::<1>(a, n, v, i0)[0];
        i0 += 1;
    }
}

crate::simd::dispatch! {
    /// The largest eigenvalue of the symmetric tridiagonal matrix with diagonal `d` and
    /// subdiagonal `e[..n − 1]` (`n = d.len()`, `e` at least `n` long). Built with FMA where
    /// the CPU has it: without, every `mul_add` of Laguerre's sums is a call to libm's `fma`.
    pub(crate) fn max_eigenvalue_tridiagonal(d: &[f64], e: &[f64]) -> f64 = max_eigenvalue_tridiagonal_impl;
}

/// The number of eigenvalues below `x` of the symmetric tridiagonal matrix with diagonal
/// `d` and subdiagonal `e[..n − 1]`: the negative pivots of `T − xI = L D Lᵀ` (Sylvester's
/// law of inertia; a zero pivot is replaced by `−pivmin`, as in LAPACK's `dstebz`). The
/// fast path counts several matrices at once (`lanes::counts_below_tridiagonal`, held to
/// this one by its test).
#[cfg(test)]
pub(crate) fn count_below(d: &[f64], e: &[f64], x: f64) -> usize {
    let n = d.len();
    if n == 0 {
        return 0;
    }
    let scale = d
        .iter()
        .chain(&e[..n - 1])
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let pivmin = f64::MIN_POSITIVE * scale.max(1.0);
    let mut q = d[0] - x;
    if q.abs() < pivmin {
        q = -pivmin;
    }
    let mut count = (q < 0.0) as usize;
    for i in 1..n {
        q = d[i] - x - e[i - 1] * e[i - 1] / q;
        if q.abs() < pivmin {
            q = -pivmin;
        }
        count += (q < 0.0) as usize;
    }
    count
}

/// The body of [`max_eigenvalue_tridiagonal`].
#[inline(always)]
fn max_eigenvalue_tridiagonal_impl(d: &[f64], e: &[f64]) -> f64 {
    let n = d.len();
    if n == 0 {
        return 0.0;
    }
    if n == 1 {
        return d[0];
    }
    // Gershgorin interval
    let (mut glo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..n {
        let r = if i > 0 { e[i - 1].abs() } else { 0.0 } + if i + 1 < n { e[i].abs() } else { 0.0 };
        glo = glo.min(d[i] - r);
        hi = hi.max(d[i] + r);
    }
    let norm = glo.abs().max(hi.abs());
    if norm == 0.0 {
        return 0.0;
    }
    let pivmin = f64::MIN_POSITIVE * norm.max(1.0);
    // λ_max ≥ max d_i (a Rayleigh quotient) and ≤ the Gershgorin bound.
    let mut lo = d[..n].iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v));
    let tol = 2.0 * f64::EPSILON * norm;
    lo -= tol;
    hi += tol;
    // Laguerre's method from the upper end converges in a few steps (see below); should it
    // not, multisection with four points per pass: four independent Sturm sequences run
    // interleaved (the divisions pipeline), and each pass shrinks the bracket five-fold.
    // A few passes, then Newton from the upper end, then multisection again should Newton
    // not have converged.
    if let Some(x) = descend_from_above(&d[..n], &e[..n], hi, lo, pivmin, tol, true, 12) {
        return x;
    }
    let mut passes = 0;
    let mut newton_done = false;
    while passes < 100 {
        if hi - lo <= tol {
            break;
        }
        if passes == 3 && !newton_done {
            newton_done = true;
            if let Some(x) = descend_from_above(&d[..n], &e[..n], hi, lo, pivmin, tol, false, 30) {
                return x;
            }
        }
        passes += 1;
        let h = (hi - lo) / 5.0;
        let x = [lo + h, lo + 2.0 * h, lo + 3.0 * h, lo + 4.0 * h];
        let mut q = [d[0] - x[0], d[0] - x[1], d[0] - x[2], d[0] - x[3]];
        let mut c = [0usize; 4];
        for lane in 0..4 {
            if q[lane].abs() < pivmin {
                q[lane] = -pivmin;
            }
            c[lane] += (q[lane] < 0.0) as usize;
        }
        for i in 1..n {
            let e2 = e[i - 1] * e[i - 1];
            for lane in 0..4 {
                q[lane] = d[i] - x[lane] - e2 / q[lane];
                if q[lane].abs() < pivmin {
                    q[lane] = -pivmin;
                }
                c[lane] += (q[lane] < 0.0) as usize;
            }
        }
        // c[lane] = number of eigenvalues below x[lane]; λ_max is in the first subinterval
        // whose right end has all n below.
        let (mut new_lo, mut new_hi) = (x[3], hi);
        for lane in 0..4 {
            if c[lane] == n {
                new_hi = x[lane];
                new_lo = if lane == 0 { lo } else { x[lane - 1] };
                break;
            }
        }
        if new_hi - new_lo >= hi - lo {
            break;
        }
        lo = new_lo;
        hi = new_hi;
    }
    0.5 * (lo + hi)
}

/// Descent from `x0 > λ_max` to the largest root of `f(x) = det(T − xI)`, by Laguerre's
/// method (`laguerre`) or Newton's. `f` has only real roots, so from above both decrease
/// monotonically to the largest one: Newton quadratically near a simple root, Laguerre
/// cubically, and its first step from far above already lands near the root (it is exact
/// for `(x − a)ⁿ`). With `G = f'/f` and `K = G² − f''/f`, Newton steps by `1/G` and
/// Laguerre by `n / (G + sign(G)·√((n−1)(nK − G²)))`. Both sums come from the `LDLᵀ`
/// pivots `q_i = d_i − x − r`, `r = e_{i−1}²/q_{i−1}`: `G = Σ q_i'/q_i` and
/// `K = Σ ((q_i'/q_i)² − q_i''/q_i)`, with `q_i' = −1 + r q_{i−1}'/q_{i−1}` and
/// `q_i'' = (r/q_{i−1}) (q_{i−1}'' − 2 q_{i−1}'²/q_{i−1})`. Returns `None` if an iterate
/// leaves the bracket `(lo, x0]` or `max_steps` steps do not converge (a multiple largest
/// eigenvalue slows both to linear convergence); the caller then bisects.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn descend_from_above(
    d: &[f64],
    e: &[f64],
    x0: f64,
    lo: f64,
    pivmin: f64,
    tol: f64,
    laguerre: bool,
    max_steps: usize,
) -> Option<f64> {
    let n = d.len();
    let nf = n as f64;
    let mut x = x0;
    for _ in 0..max_steps {
        let mut q = d[0] - x;
        if q.abs() < pivmin {
            q = -pivmin;
        }
        let (mut dq, mut ddq) = (-1.0_f64, 0.0_f64);
        let mut inv = 1.0 / q;
        let mut g = dq * inv;
        let mut k = g * g;
        for i in 1..n {
            let r = e[i - 1] * e[i - 1] * inv;
            if laguerre {
                ddq = r * inv * (-2.0 * dq * dq).mul_add(inv, ddq);
            }
            dq = (r * dq).mul_add(inv, -1.0);
            q = d[i] - x - r;
            if q.abs() < pivmin {
                q = -pivmin;
            }
            inv = 1.0 / q;
            let gi = dq * inv;
            g += gi;
            if laguerre {
                k += gi.mul_add(gi, -(ddq * inv));
            }
        }
        if !g.is_finite() || g == 0.0 {
            return None;
        }
        let step = if laguerre {
            let disc = (nf - 1.0) * nf.mul_add(k, -(g * g));
            if !disc.is_finite() {
                return None;
            }
            let root = disc.max(0.0).sqrt();
            nf / if g > 0.0 { g + root } else { g - root }
        } else {
            1.0 / g
        };
        let next = x - step;
        if !(next > lo && next <= x) {
            // converged to round-off (the step changed sign) or left the bracket
            return if step.abs() <= tol { Some(x) } else { None };
        }
        if step.abs() <= 0.5 * tol {
            return Some(next);
        }
        x = next;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    fn lcg(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }

    fn check(a: &DMatrix<f64>) {
        let n = a.nrows();
        let want = a.clone().symmetric_eigenvalues().max();
        let mut buf = a.as_slice().to_vec();
        let (mut v, mut p, mut d, mut e) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let got = max_eigenvalue(&mut buf, n, &mut v, &mut p, &mut d, &mut e);
        assert!(
            (got - want).abs() <= 1e-13 * want.abs().max(1e-300),
            "n = {n}: {got} vs {want}"
        );
    }

    #[test]
    fn largest_eigenvalue_matches_nalgebra() {
        let mut s = 42u64;
        for n in 1..=30 {
            let g = DMatrix::from_fn(n, n, |_, _| lcg(&mut s));
            // SPD with a wide spread, like an inspection matrix
            let a = &g * g.transpose() * 1e4 + DMatrix::identity(n, n) * 1e-3;
            check(&a);
            // a repeated largest eigenvalue (Newton converges only linearly there)
            let q = g.clone().qr().q();
            let mut diag = nalgebra::DVector::from_fn(n, |i, _| 1.0 + i as f64);
            diag[n - 1] = diag[n.saturating_sub(2).min(n - 1)].max(1.0);
            if n >= 2 {
                diag[n - 2] = diag[n - 1];
            }
            check(&(&q * DMatrix::from_diagonal(&diag) * q.transpose()));
            // diagonal and identity matrices (no reflections needed)
            check(&DMatrix::from_diagonal(&diag));
            check(&DMatrix::identity(n, n));
            // the inertia: eigenvalues below a few points, against nalgebra's eigenvalues
            let sym = &g + g.transpose();
            let eigs = sym.clone().symmetric_eigenvalues();
            let mut buf = sym.as_slice().to_vec();
            let (mut v, mut p, mut d, mut e) =
                (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            tridiagonalize(&mut buf, n, &mut v, &mut p, &mut d, &mut e);
            for x in [-0.7, -0.1, 0.0, 0.3, 1.1] {
                // skip points within round-off of an eigenvalue
                if eigs.iter().any(|s| (s - x).abs() < 1e-9) {
                    continue;
                }
                let want = eigs.iter().filter(|s| **s < x).count();
                assert_eq!(count_below(&d, &e, x), want, "n = {n}, x = {x}");
            }
            let top = max_eigenvalue_tridiagonal(&d, &e);
            assert!((top - eigs.max()).abs() <= 1e-13 * eigs.abs().max());
        }
    }
}

//! Householder tridiagonalization of [`LANES`] symmetric matrices of one size at once:
//! `symmetric::tridiagonalize` on every lane, with the same operations in the same order
//! (the same bits; the test holds every lane to it), for the checks of the Smith solvers,
//! which tridiagonalize the `H` of up to [`LANES`] matrices before their largest
//! eigenvalues ([`super::max_eigenvalues_tridiagonal`]).

use super::{LANES, Lane, fma};
use crate::linalg::householder::{column_norm, sign};
use crate::linalg::symmetric;

crate::simd::dispatch! {
    /// `T = Qᵀ A Q` of each lane `l` with `used[l]` of the symmetric `n x n` lane matrix
    /// `a` (destroyed): its diagonal to `d[..n]` and subdiagonal to `e[..n − 1]`, the
    /// numbers of `symmetric::tridiagonalize` on that lane, bit for bit (lanes not used
    /// get garbage). With one lane used, that kernel itself runs on it (it is vectorized
    /// down the rows: the lanes would do four matrices' work for one). `v` and `p` are
    /// workspace of `n` lane entries, `x` of `n² + 4n` numbers.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn tridiagonalize(a: &mut [Lane], n: usize, used: [bool; LANES], v: &mut [Lane], p: &mut [Lane], x: &mut [f64], d: &mut [Lane], e: &mut [Lane]) = tridiagonalize_impl;
}

/// The body of [`tridiagonalize`].
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn tridiagonalize_impl(
    a: &mut [Lane],
    n: usize,
    used: [bool; LANES],
    v: &mut [Lane],
    p: &mut [Lane],
    x: &mut [f64],
    d: &mut [Lane],
    e: &mut [Lane],
) {
    if n == 0 {
        return;
    }
    if let Some(l) = only_lane(used) {
        let (h, rest) = x[..n * n + 4 * n].split_at_mut(n * n);
        let (sv, rest) = rest.split_at_mut(n);
        let (sp, rest) = rest.split_at_mut(n);
        let (sd, se) = rest.split_at_mut(n);
        for (h, a) in h.iter_mut().zip(&a[..n * n]) {
            *h = a[l];
        }
        symmetric::tridiagonalize(h, n, sv, sp, sd, se);
        for i in 0..n {
            d[i][l] = sd[i];
            e[i][l] = se[i];
        }
        return;
    }
    // the start of a sum of floats (the empty sum), as the scalar kernel's sums start
    let sum0: f64 = std::iter::empty::<f64>().sum();
    for k in 0..n.saturating_sub(2) {
        let m = n - k - 1;
        d[k] = a[k * n + k];
        let alpha = a[k * n + k + 1];
        // the reflector of each lane (householder::reflector), the usual case of its norm
        // side by side, the rare ones lane by lane
        let (xx, zero) = {
            let xs = &a[k * n + k + 2..k * n + n];
            let mut xx = [sum0; LANES];
            let mut zero = [true; LANES];
            for xi in xs {
                for l in 0..LANES {
                    xx[l] += xi[l] * xi[l];
                    zero[l] &= xi[l] == 0.0;
                }
            }
            (xx, zero)
        };
        // the norm of the usual case in every lane at once, the rare cases lane by lane
        let ss: Lane = std::array::from_fn(|l| alpha[l] * alpha[l] + xx[l]);
        let mut norm: Lane = std::array::from_fn(|l| ss[l].sqrt());
        let mut active = [false; LANES];
        for l in 0..LANES {
            if !used[l] || (xx[l] == 0.0 && zero[l]) {
                // no reflection: this step leaves the lane's matrix as it is
                continue;
            }
            active[l] = true;
            if !(ss[l].is_finite() && ss[l] > 1e-290 && xx[l] > 1e-290) {
                for (xi, src) in x.iter_mut().zip(&a[k * n + k + 2..k * n + n]) {
                    *xi = src[l];
                }
                norm[l] = column_norm(alpha[l], &x[..m - 1]).0;
            }
        }
        let beta: Lane = std::array::from_fn(|l| -sign(norm[l], alpha[l]));
        let tau: Lane = std::array::from_fn(|l| (beta[l] - alpha[l]) / beta[l]);
        let scal: Lane = std::array::from_fn(|l| 1.0 / (alpha[l] - beta[l]));
        e[k] = std::array::from_fn(|l| if active[l] { beta[l] } else { alpha[l] });
        if !active.contains(&true) {
            continue;
        }
        let v = &mut v[..m];
        v[0] = [1.0; LANES];
        for (vi, xi) in v[1..].iter_mut().zip(&a[k * n + k + 2..k * n + n]) {
            *vi = std::array::from_fn(|l| xi[l] * scal[l]);
        }
        // p = tau A22 v, each p_i summed over the columns in ascending order from zero
        let p = &mut p[..m];
        a22_times_v(&a[(k + 1) * n + k + 1..], n, v, p);
        for pi in p.iter_mut() {
            *pi = std::array::from_fn(|l| pi[l] * tau[l]);
        }
        // w = p - (tau/2)(pᵀv) v, stored in p
        let mut dot = [sum0; LANES];
        for (pi, vi) in p.iter().zip(v.iter()) {
            for l in 0..LANES {
                dot[l] += pi[l] * vi[l];
            }
        }
        let alpha2: Lane = std::array::from_fn(|l| -0.5 * tau[l] * dot[l]);
        for (pi, vi) in p.iter_mut().zip(v.iter()) {
            *pi = fma(alpha2, *vi, *pi);
        }
        // A22 -= v wᵀ + w vᵀ, in the lanes that reflected (every lane where all used ones
        // did: the others hold garbage)
        let all = (0..LANES).all(|l| active[l] || !used[l]);
        for jj in 0..m {
            let (vj, wj) = (v[jj], p[jj]);
            let c = &mut a[(k + 1 + jj) * n + k + 1..(k + 1 + jj) * n + n];
            if all {
                rank2(c, v, p, vj, wj);
            } else {
                for ((ci, vi), wi) in c.iter_mut().zip(v.iter()).zip(p.iter()) {
                    let new = update(*ci, *vi, *wi, vj, wj);
                    *ci = std::array::from_fn(|l| if active[l] { new[l] } else { ci[l] });
                }
            }
        }
    }
    if n >= 2 {
        d[n - 2] = a[(n - 2) * n + n - 2];
        e[n - 2] = a[(n - 2) * n + n - 1];
    }
    d[n - 1] = a[(n - 1) * n + n - 1];
}

/// The lane `l` when it is the only one with `used[l]`.
#[inline(always)]
fn only_lane(used: [bool; LANES]) -> Option<usize> {
    let mut lanes = (0..LANES).filter(|&l| used[l]);
    match (lanes.next(), lanes.next()) {
        (Some(l), None) => Some(l),
        _ => None,
    }
}

/// `c − v_i w_j − w_i v_j` as the scalar kernel rounds it: `(−v_i)·w_j + ((−w_i)·v_j + c)`.
#[inline(always)]
fn update(c: Lane, vi: Lane, wi: Lane, vj: Lane, wj: Lane) -> Lane {
    let neg_v: Lane = std::array::from_fn(|l| -vi[l]);
    let neg_w: Lane = std::array::from_fn(|l| -wi[l]);
    fma(neg_v, wj, fma(neg_w, vj, c))
}

/// One column `c` of `A22 −= v wᵀ + w vᵀ` in every lane.
#[inline(always)]
fn rank2(c: &mut [Lane], v: &[Lane], w: &[Lane], vj: Lane, wj: Lane) {
    for ((ci, vi), wi) in c.iter_mut().zip(v).zip(w) {
        *ci = update(*ci, *vi, *wi, vj, wj);
    }
}

/// `p = A22 v` for the trailing block `A22` that starts at `a[0]` (leading dimension `n`,
/// `p.len()` rows and columns), every lane: each `p_i` summed over the columns in ascending
/// order, one multiply-add each from zero (as the scalar kernel), the sums of four rows,
/// then one, in registers across the columns.
#[inline(always)]
fn a22_times_v(a: &[Lane], n: usize, v: &[Lane], p: &mut [Lane]) {
    #[inline(always)]
    fn rows<const R: usize>(a: &[Lane], n: usize, v: &[Lane], i0: usize) -> [Lane; R] {
        let mut acc = [[0.0f64; LANES]; R];
        for (jj, vj) in v.iter().enumerate() {
            let c: &[Lane; R] = a[jj * n + i0..jj * n + i0 + R].try_into().expect("R rows");
            for (x, cij) in acc.iter_mut().zip(c) {
                *x = fma(*cij, *vj, *x);
            }
        }
        acc
    }
    let m = p.len();
    let mut i0 = 0;
    while i0 + 4 <= m {
        p[i0..i0 + 4].copy_from_slice(&rows::<4>(a, n, v, i0));
        i0 += 4;
    }
    while i0 < m {
        p[i0] = rows::<1>(a, n, v, i0)[0];
        i0 += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::symmetric;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Symmetric `n x n` column-major, the entries from `draw`.
    fn symmetric_from(n: usize, mut draw: impl FnMut(usize, usize) -> f64) -> Vec<f64> {
        let mut a = vec![0.0; n * n];
        for j in 0..n {
            for i in j..n {
                let x = draw(i, j);
                a[j * n + i] = x;
                a[i * n + j] = x;
            }
        }
        a
    }

    /// Every lane's `d` and `e` are the scalar kernel's to the bit: dense random matrices
    /// of every size up to 20, lanes that skip a reflection where others do not (a zero
    /// column below the subdiagonal: tridiagonal and block-diagonal lanes), a lane whose
    /// column norm takes the scaled branch (entries near 1e-160), and an unused lane.
    #[test]
    fn lanes_equal_the_scalar_kernel() {
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        for n in 0..=20 {
            let dense = symmetric_from(n, |_, _| rng.random_range(-1.0..1.0));
            let tridiagonal = symmetric_from(n, |i, j| {
                if i - j <= 1 {
                    1.0 + (i + j) as f64
                } else {
                    0.0
                }
            });
            let blocks = symmetric_from(n, |i, j| {
                if i / 3 == j / 3 {
                    0.5 + (i * j) as f64
                } else {
                    0.0
                }
            });
            let tiny = symmetric_from(n, |i, j| 1e-160 * (1.0 + ((i + 2 * j) % 5) as f64));
            for (mats, used) in [
                ([&dense, &tridiagonal, &blocks, &tiny], [true; LANES]),
                ([&tiny, &dense, &dense, &blocks], [true, true, false, true]),
                (
                    [&blocks, &dense, &tiny, &dense],
                    [false, false, true, false],
                ),
            ] {
                let mut a: Vec<Lane> = (0..n * n)
                    .map(|k| std::array::from_fn(|l| mats[l][k]))
                    .collect();
                let (mut v, mut p) = (vec![[0.0; LANES]; n], vec![[0.0; LANES]; n]);
                let mut x = vec![0.0; n * n + 4 * n];
                let (mut d, mut e) = (vec![[0.0; LANES]; n], vec![[0.0; LANES]; n]);
                tridiagonalize(&mut a, n, used, &mut v, &mut p, &mut x, &mut d, &mut e);
                for l in (0..LANES).filter(|&l| used[l]) {
                    let mut s = mats[l].clone();
                    let (mut sv, mut sp) = (vec![0.0; n], vec![0.0; n]);
                    let (mut sd, mut se) = (vec![0.0; n], vec![0.0; n]);
                    symmetric::tridiagonalize(&mut s, n, &mut sv, &mut sp, &mut sd, &mut se);
                    for i in 0..n {
                        assert_eq!(
                            d[i][l].to_bits(),
                            sd[i].to_bits(),
                            "n = {n}, lane {l}, d[{i}]"
                        );
                    }
                    for i in 0..n.saturating_sub(1) {
                        assert_eq!(
                            e[i][l].to_bits(),
                            se[i].to_bits(),
                            "n = {n}, lane {l}, e[{i}]"
                        );
                    }
                }
            }
        }
    }
}

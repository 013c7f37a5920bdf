//! Bartels-Stewart back substitution for `Tᵀ X + X T = C` with `T` in real Schur form.
//!
//! If `D = U T Uᵀ` (real Schur form, `U` orthogonal, `T` quasi-upper-triangular with 1x1 and
//! 2x2 diagonal blocks) and `H = U X Uᵀ`, then
//! `Dᵀ H + H D = G` holds exactly when `Tᵀ X + X T = Uᵀ G U`. The diagonal blocks are solved
//! through their small Kronecker systems, the rest by block back substitution. All matrices
//! here are dense column-major slices of an `n x n` matrix.

// Index loops mirror the textbook (LAPACK) formulation of these kernels.
#![allow(clippy::needless_range_loop)]

use num_complex::Complex64;

/// Size of the diagonal block of `t` that starts at `i` (1 or 2), or `None` if `t` is not
/// quasi-triangular there (two consecutive nonzero subdiagonal entries).
#[inline]
fn block_size(t: &[f64], n: usize, i: usize) -> Option<usize> {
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

/// Gaussian elimination with partial pivoting on a fixed-size system; a pivot below `smin`
/// is replaced by `smin` (as LAPACK's `dlasy2` does).
#[inline(always)]
fn gauss<const M: usize>(mut a: [[f64; M]; M], mut r: [f64; M]) -> [f64; M] {
    let mut amax = 0.0_f64;
    for row in &a {
        for v in row {
            amax = amax.max(v.abs());
        }
    }
    let smin = (f64::EPSILON * amax).max(f64::MIN_POSITIVE);
    let mut perm = [0usize; M];
    for (i, p) in perm.iter_mut().enumerate() {
        *p = i;
    }
    for k in 0..M {
        // complete pivoting: the 2x2-by-2x2 systems can be strongly non-normal
        let (mut pi, mut pj) = (k, k);
        for i in k..M {
            for j in k..M {
                if a[i][j].abs() > a[pi][pj].abs() {
                    pi = i;
                    pj = j;
                }
            }
        }
        a.swap(pi, k);
        r.swap(pi, k);
        if pj != k {
            for row in a.iter_mut() {
                row.swap(pj, k);
            }
            perm.swap(pj, k);
        }
        if a[k][k].abs() < smin {
            a[k][k] = smin;
        }
        let inv = 1.0 / a[k][k];
        for i in k + 1..M {
            let f = a[i][k] * inv;
            for j in k + 1..M {
                a[i][j] -= f * a[k][j];
            }
            r[i] -= f * r[k];
        }
    }
    let mut y = [0.0_f64; M];
    for k in (0..M).rev() {
        let mut s = r[k];
        for j in k + 1..M {
            s -= a[k][j] * y[j];
        }
        y[k] = s / a[k][k];
    }
    let mut out = [0.0_f64; M];
    for k in 0..M {
        out[perm[k]] = y[k];
    }
    out
}

/// Solves the `p x q` Sylvester equation `Aᵀ Y + Y B = R` (`p, q ∈ {1, 2}`) where `A` is the
/// `p x p` block of `t` at `(k0, k0)` and `B` the `q x q` block at `(l0, l0)`, through its
/// `pq x pq` Kronecker form `(I_q ⊗ Aᵀ + Bᵀ ⊗ I_p) vec(Y) = vec(R)`. `r` holds `R`
/// column-major (`p` rows) and receives `Y`. With a Hurwitz `T` the system is nonsingular
/// (its eigenvalues are the sums `λ_k + λ_l`, all with negative real part).
#[inline]
fn small_sylvester(
    t: &[f64],
    n: usize,
    k0: usize,
    p: usize,
    l0: usize,
    q: usize,
    r: &mut [f64; 4],
) {
    let a = |i: usize, j: usize| t[(k0 + j) * n + k0 + i];
    let b = |i: usize, j: usize| t[(l0 + j) * n + l0 + i];
    match (p, q) {
        (1, 1) => {
            let s = a(0, 0) + b(0, 0);
            let smin = (f64::EPSILON * s.abs()).max(f64::MIN_POSITIVE);
            r[0] /= if s.abs() < smin { smin } else { s };
        }
        (2, 1) => {
            // Aᵀ y + y b = r, y a 2-vector
            let bb = b(0, 0);
            let m = [[a(0, 0) + bb, a(1, 0)], [a(0, 1), a(1, 1) + bb]];
            let y = gauss(m, [r[0], r[1]]);
            r[0] = y[0];
            r[1] = y[1];
        }
        (1, 2) => {
            // a yᵀ + yᵀ B = rᵀ, y a row: (a I + Bᵀ) yᵀ = rᵀ
            let aa = a(0, 0);
            let m = [[aa + b(0, 0), b(1, 0)], [b(0, 1), aa + b(1, 1)]];
            let y = gauss(m, [r[0], r[1]]);
            r[0] = y[0];
            r[1] = y[1];
        }
        _ => {
            // unknowns y = (Y00, Y10, Y01, Y11); row (i, j) of Aᵀ Y + Y B:
            // Σ_c A[c, i] Y[c, j] + Σ_d Y[i, d] B[d, j]
            let mut m = [[0.0_f64; 4]; 4];
            for j in 0..2 {
                for i in 0..2 {
                    let row = i + 2 * j;
                    for c in 0..2 {
                        m[row][c + 2 * j] += a(c, i);
                    }
                    for d in 0..2 {
                        m[row][i + 2 * d] += b(d, j);
                    }
                }
            }
            *r = gauss(m, *r);
        }
    }
}

/// Solves `Tᵀ X + X T + I = 0` for the symmetric `X` (written to `x`, `n x n`), `T`
/// quasi-upper-triangular in `t`. Returns `false` if `t` is not quasi-triangular. Cost
/// about `n³` flops; no allocation.
#[cfg_attr(not(test), allow(dead_code))]
pub(crate) fn solve(t: &[f64], n: usize, x: &mut [f64]) -> bool {
    solve_impl(t, n, x, |i, j| if i == j { -1.0 } else { 0.0 })
}

/// Solves `Tᵀ X + X T = C` for a symmetric right-hand side `c` (`n x n`, column-major).
pub(crate) fn solve_with_rhs(t: &[f64], n: usize, c: &[f64], x: &mut [f64]) -> bool {
    solve_impl(t, n, x, |i, j| c[j * n + i])
}

#[inline(always)]
fn solve_impl(t: &[f64], n: usize, x: &mut [f64], rhs: impl Fn(usize, usize) -> f64) -> bool {
    x[..n * n].fill(0.0);
    let mut l0 = 0;
    while l0 < n {
        let Some(q) = block_size(t, n, l0) else {
            return false;
        };
        let mut k0 = 0;
        while k0 <= l0 {
            let Some(p) = block_size(t, n, k0) else {
                return false;
            };
            let mut r = [0.0_f64; 4];
            for b in 0..q {
                let j = l0 + b;
                for a in 0..p {
                    let i = k0 + a;
                    let mut s = rhs(i, j);
                    // Σ_{m < k0} T[m, i] X[m, j]
                    s -= dot(&t[i * n..i * n + k0], &x[j * n..j * n + k0]);
                    // Σ_{m < l0} X[i, m] T[m, j] = Σ X[m, i] T[m, j] (X symmetric)
                    s -= dot(&x[i * n..i * n + l0], &t[j * n..j * n + l0]);
                    r[a + b * p] = s;
                }
            }
            small_sylvester(t, n, k0, p, l0, q, &mut r);
            for b in 0..q {
                for a in 0..p {
                    let (i, j) = (k0 + a, l0 + b);
                    x[j * n + i] = r[a + b * p];
                    x[i * n + j] = r[a + b * p];
                }
            }
            if k0 == l0 && p == 2 {
                // the diagonal block is symmetric in exact arithmetic
                let s = 0.5 * (x[(k0 + 1) * n + k0] + x[k0 * n + k0 + 1]);
                x[(k0 + 1) * n + k0] = s;
                x[k0 * n + k0 + 1] = s;
            }
            k0 += p;
        }
        l0 += q;
    }
    true
}

/// Dot product with four independent accumulators (lets the compiler use SIMD lanes).
#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0_f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        acc[0] += x[0] * y[0];
        acc[1] += x[1] * y[1];
        acc[2] += x[2] * y[2];
        acc[3] += x[3] * y[3];
    }
    let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}

/// Frobenius norm of a dense slice.
pub(crate) fn frobenius(a: &[f64]) -> f64 {
    a.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// `‖Tᵀ X + X T − C‖_F` for quasi-triangular `t` (entries below the first subdiagonal are
/// zero), symmetric `x` and `c`. With `P = Tᵀ X`, `X T = (Tᵀ X)ᵀ = Pᵀ` because `X = Xᵀ`, so
/// the residual is `‖P + Pᵀ − C‖_F` and only `P` is formed (`n³` flops, no allocation).
pub(crate) fn residual_with_rhs(t: &[f64], n: usize, x: &[f64], c: &[f64]) -> f64 {
    let mut acc = 0.0;
    for j in 0..n {
        for i in 0..=j {
            let len_i = (i + 2).min(n);
            let len_j = (j + 2).min(n);
            let pij = dot(&t[i * n..i * n + len_i], &x[j * n..j * n + len_i]);
            let pji = dot(&t[j * n..j * n + len_j], &x[i * n..i * n + len_j]);
            let r = pij + pji - c[j * n + i];
            acc += if i == j { r * r } else { 2.0 * r * r };
        }
    }
    acc.sqrt()
}

//! Bartels-Stewart back substitution for `Tᵀ X + X T = C` with `T` in real Schur form
//! (Bartels & Stewart, "Solution of the matrix equation AX + XB = C", CACM 15, 1972), and the
//! residual of a solution.
//!
//! If `D = U T Uᵀ` (real Schur form, `U` orthogonal, `T` quasi-upper-triangular with 1x1 and
//! 2x2 diagonal blocks) and `H = U X Uᵀ`, then
//! `Dᵀ H + H D = G` holds exactly when `Tᵀ X + X T = Uᵀ G U`. The diagonal blocks are solved
//! through their small Kronecker systems, the rest by block back substitution. All matrices
//! here are dense column-major slices of an `n x n` matrix; the solver and the residual
//! write only into the buffers they are given.

// Index loops mirror the textbook (LAPACK) formulation of these kernels.
#![allow(clippy::needless_range_loop)]

use super::dense::dot;
use super::schur::block_size;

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
    let mut inv = [0.0_f64; M];
    for k in 0..M {
        // partial (row) pivoting: for these at most 4x4 systems the growth factor is at
        // most 2^(M-1), and the residual of every Lyapunov solve is checked anyway
        let mut pi = k;
        for i in k + 1..M {
            if a[i][k].abs() > a[pi][k].abs() {
                pi = i;
            }
        }
        a.swap(pi, k);
        r.swap(pi, k);
        if a[k][k].abs() < smin {
            a[k][k] = smin;
        }
        inv[k] = 1.0 / a[k][k];
        for i in k + 1..M {
            let f = a[i][k] * inv[k];
            for j in k + 1..M {
                a[i][j] = (-f).mul_add(a[k][j], a[i][j]);
            }
            r[i] = (-f).mul_add(r[k], r[i]);
        }
    }
    let mut y = [0.0_f64; M];
    for k in (0..M).rev() {
        let mut s = r[k];
        for j in k + 1..M {
            s = (-a[k][j]).mul_add(y[j], s);
        }
        y[k] = s * inv[k];
    }
    y
}

/// Solves the `p x q` Sylvester equation `Aᵀ Y + Y B = R` (`p, q ∈ {1, 2}`) where `A` is the
/// `p x p` block of `t` at `(k0, k0)` and `B` the `q x q` block at `(l0, l0)`, through its
/// `pq x pq` Kronecker form `(I_q ⊗ Aᵀ + Bᵀ ⊗ I_p) vec(Y) = vec(R)`. `r` holds `R`
/// column-major (`p` rows) and receives `Y`. With a Hurwitz `T` the system is nonsingular
/// (its eigenvalues are the sums `λ_k + λ_l`, all with negative real part).
#[inline(always)]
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
/// about `n³` flops. Allocates its `n x n` workspace: for the tests only (the fast path
/// calls [`solve_with_rhs`] with its own buffers).
#[cfg(test)]
pub(crate) fn solve(t: &[f64], n: usize, x: &mut [f64]) -> bool {
    let mut tt = vec![0.0; n * n];
    solve_impl(t, n, x, &mut tt, |i, j| if i == j { -1.0 } else { 0.0 })
}

crate::simd::dispatch! {
    /// Solves `Tᵀ X + X T = C` for a symmetric right-hand side `c` (`n x n`, column-major)
    /// into `x`; `tt` is workspace of `n * n` entries, which holds `Tᵀ` on return. Returns
    /// `false` if `t` is not quasi-triangular.
    pub(crate) fn solve_with_rhs(t: &[f64], n: usize, c: &[f64], x: &mut [f64], tt: &mut [f64]) -> bool = solve_with_rhs_impl;
}

/// The body of [`solve_with_rhs`].
#[inline(always)]
fn solve_with_rhs_impl(t: &[f64], n: usize, c: &[f64], x: &mut [f64], tt: &mut [f64]) -> bool {
    solve_impl(t, n, x, tt, |i, j| c[j * n + i])
}

/// Column-block Bartels-Stewart. For block column `l` (columns `j` of `X` from `l0`), the
/// upper part `X[0..l0, j]` is found by forward substitution over the row blocks `k`:
/// `T_kkᵀ X_kl + X_kl T_ll = C_kl − Σ_{m<k0} T[m, k]ᵀ X[m, j] − Σ_{m<l0} X[k, m] T[m, j]`.
/// The last sum involves only the finished leading block `X[0..l0, 0..l0]`, so it is
/// subtracted first, for all rows at once, by contiguous column updates (in the storage of
/// `X[0..l0, j]` itself); the first is subtracted as each block `X_kl` is found, along the
/// rows of `T`, which `tt` holds as columns (`tt = Tᵀ`). The diagonal block is symmetric
/// and comes last. `X` is kept full (both triangles).
#[inline(always)]
fn solve_impl(
    t: &[f64],
    n: usize,
    x: &mut [f64],
    tt: &mut [f64],
    rhs: impl Fn(usize, usize) -> f64,
) -> bool {
    let nn = n * n;
    let (x, t, tt) = (&mut x[..nn], &t[..nn], &mut tt[..nn]);
    for j in 0..n {
        for i in 0..n {
            tt[i * n + j] = t[j * n + i];
        }
    }
    let mut l0 = 0;
    while l0 < n {
        let Some(q) = block_size(t, n, l0) else {
            return false;
        };
        let l1 = l0 + q;
        // R[0..l1, j] = C[0..l1, j] − X[0..l0, 0..l0] T[0..l0, j] (rows < l0), in X[.., j]
        for b in 0..q {
            let j = l0 + b;
            let (done, rest) = x.split_at_mut(l0 * n);
            let col = &mut rest[b * n..b * n + l1];
            for (i, ci) in col.iter_mut().enumerate() {
                *ci = rhs(i, j);
            }
            let col = &mut col[..l0];
            for (m, &f) in t[j * n..j * n + l0].iter().enumerate() {
                if f != 0.0 {
                    for (ci, xi) in col.iter_mut().zip(&done[m * n..m * n + l0]) {
                        *ci = (-f).mul_add(*xi, *ci);
                    }
                }
            }
        }
        let mut k0 = 0;
        while k0 < l0 {
            let Some(p) = block_size(t, n, k0) else {
                return false;
            };
            let k1 = k0 + p;
            let mut r = [0.0_f64; 4];
            for b in 0..q {
                for a in 0..p {
                    r[a + b * p] = x[(l0 + b) * n + k0 + a];
                }
            }
            small_sylvester(t, n, k0, p, l0, q, &mut r);
            for b in 0..q {
                let j = l0 + b;
                for a in 0..p {
                    let (i, y) = (k0 + a, r[a + b * p]);
                    x[j * n + i] = y;
                    x[i * n + j] = y;
                    // rows k1..l1 of column j: − T[i, k1..l1]ᵀ y
                    let trow = &tt[i * n + k1..i * n + l1];
                    for (ci, ti) in x[j * n + k1..j * n + l1].iter_mut().zip(trow) {
                        *ci = (-ti).mul_add(y, *ci);
                    }
                }
            }
            k0 = k1;
        }
        // the diagonal block: T_llᵀ X_ll + X_ll T_ll = C_ll − (known sums), X_ll symmetric
        let mut r = [0.0_f64; 4];
        for b in 0..q {
            let j = l0 + b;
            for a in 0..=b {
                let i = l0 + a;
                r[a + b * q] = x[j * n + i] - dot(&x[i * n..i * n + l0], &t[j * n..j * n + l0]);
            }
        }
        let y = symmetric_diagonal_block(t, n, l0, q, &r);
        for b in 0..q {
            for a in 0..q {
                x[(l0 + b) * n + l0 + a] = y[a.min(b) + a.max(b) * q];
            }
        }
        l0 = l1;
    }
    true
}

/// Solves `Aᵀ Y + Y A = R` for the symmetric `q x q` `Y` (`q ∈ {1, 2}`), `A` the diagonal
/// block of `t` at `(l0, l0)`; `r` holds the upper triangle of `R` column-major (`q` rows)
/// and the result comes back the same way. For `q = 2` the unknowns `(y00, y01, y11)` solve
/// `[2a00, 2a10, 0; a01, a00 + a11, a10; 0, 2a01, 2a11] y = (r00, r01, r11)`.
#[inline(always)]
fn symmetric_diagonal_block(t: &[f64], n: usize, l0: usize, q: usize, r: &[f64; 4]) -> [f64; 4] {
    if q == 1 {
        let mut y = *r;
        small_sylvester(t, n, l0, 1, l0, 1, &mut y);
        return y;
    }
    let a = |i: usize, j: usize| t[(l0 + j) * n + l0 + i];
    let m = [
        [2.0 * a(0, 0), 2.0 * a(1, 0), 0.0],
        [a(0, 1), a(0, 0) + a(1, 1), a(1, 0)],
        [0.0, 2.0 * a(0, 1), 2.0 * a(1, 1)],
    ];
    let y = gauss(m, [r[0], r[2], r[3]]);
    [y[0], 0.0, y[1], y[2]]
}

crate::simd::dispatch! {
    /// `‖Tᵀ X + X T − C‖_F` for quasi-triangular `t` (entries below the first subdiagonal are
    /// zero), symmetric `x` and `c`. With `P = Tᵀ X`, `X T = (Tᵀ X)ᵀ = Pᵀ` because `X = Xᵀ`, so
    /// the residual is `‖P + Pᵀ − C‖_F`: each entry of `P` is a dot product along a
    /// quasi-triangular row of `T` (`n³` flops). The tests' independent check of
    /// [`residual_tiled`].
    #[cfg(test)]
    pub(crate) fn residual_with_rhs(t: &[f64], n: usize, x: &[f64], c: &[f64]) -> f64 = residual_with_rhs_impl;
}

crate::simd::dispatch! {
    /// `‖P + Pᵀ − C‖_F` for `P = Tᵀ X` formed in `p` by the register-tiled product of
    /// [`super::dense`] from `tt = Tᵀ` (as [`solve_with_rhs`] leaves it) and the symmetric
    /// `x`: the residual `‖Tᵀ X + X T − C‖_F` of `residual_with_rhs` (the tests' reference), computed without
    /// the dot products along the quasi-triangular rows (twice the flops, three times
    /// faster at 18 states).
    pub(crate) fn residual_tiled(tt: &[f64], n: usize, x: &[f64], c: &[f64], p: &mut [f64]) -> f64 = residual_tiled_impl;
}

/// The body of [`residual_tiled`].
#[inline(always)]
fn residual_tiled_impl(tt: &[f64], n: usize, x: &[f64], c: &[f64], p: &mut [f64]) -> f64 {
    // gemm_nt forms A Bᵀ: with A = Tᵀ and B = X (= Xᵀ) that is Tᵀ X
    super::dense::gemm_nt_impl(p, tt, x, n, false);
    let mut acc = 0.0;
    for j in 0..n {
        for i in 0..=j {
            let r = p[j * n + i] + p[i * n + j] - c[j * n + i];
            acc += if i == j { r * r } else { 2.0 * r * r };
        }
    }
    acc.sqrt()
}

/// The body of [`residual_with_rhs`].
#[cfg(test)]
#[inline(always)]
fn residual_with_rhs_impl(t: &[f64], n: usize, x: &[f64], c: &[f64]) -> f64 {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{hessenberg::hessenberg, schur::hqr};
    use covib_testkit::{dense_hurwitz, kronecker_lyapunov_rhs};
    use nalgebra::DMatrix;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The real Schur form `T` of a seeded Hurwitz matrix, by the own kernels.
    fn schur_t(n: usize, seed: u64) -> DMatrix<f64> {
        let mut t = dense_hurwitz(n, seed).as_slice().to_vec();
        let (mut v, mut w) = (vec![0.0; n], vec![0.0; n]);
        hessenberg(&mut t, n, &mut v, &mut w, None);
        assert!(hqr(&mut t, n, 30 * n.max(10), None));
        DMatrix::from_column_slice(n, n, &t)
    }

    /// `X` against the Kronecker-form solve of `Tᵀ X + X T = C` (dense LU, no back
    /// substitution), for seeded symmetric `C`, on quasi-triangular `T` of several sizes with
    /// both 1x1 and 2x2 blocks; and the two residual forms against each other.
    #[test]
    fn solution_matches_the_kronecker_solve() {
        let mut rng = ChaCha8Rng::seed_from_u64(1972);
        for n in [1usize, 2, 3, 4, 5, 8, 13, 20] {
            let t = schur_t(n, 100 + n as u64);
            let g = DMatrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
            let c = &g + g.transpose();
            let mut x = vec![0.0; n * n];
            let mut tt = vec![0.0; n * n];
            assert!(solve_with_rhs(
                t.as_slice(),
                n,
                c.as_slice(),
                &mut x,
                &mut tt
            ));
            let x = DMatrix::from_column_slice(n, n, &x);
            let want = kronecker_lyapunov_rhs(&t, &c);
            let err = (&x - &want).norm() / want.norm();
            assert!(err < 1e-13, "n = {n}: relative error {err:e}");
            assert_eq!(x, x.transpose(), "X is kept exactly symmetric");
            // tt holds Tᵀ on return
            assert_eq!(DMatrix::from_column_slice(n, n, &tt), t.transpose());
            // both residual forms: small, and equal to the residual formed by nalgebra
            let direct = (t.transpose() * &x + &x * &t - &c).norm();
            let dots = residual_with_rhs(t.as_slice(), n, x.as_slice(), c.as_slice());
            let mut p = vec![0.0; n * n];
            let tiled = residual_tiled(&tt, n, x.as_slice(), c.as_slice(), &mut p);
            let scale = t.norm() * x.norm() + c.norm();
            assert!(direct < 4.0 * n as f64 * f64::EPSILON * scale, "n = {n}");
            for r in [dots, tiled] {
                assert!(
                    (r - direct).abs() <= 1e-3 * direct + 1e-16 * scale,
                    "n = {n}"
                );
            }
        }
    }

    /// `T = diag(t_i)` gives `x_ij = c_ij / (t_i + t_j)`; and eq 29's right-hand side `−I`
    /// through [`solve`].
    #[test]
    fn diagonal_closed_form() {
        let d = [-1.0, -0.25, -3.0];
        let t = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&d));
        let c = DMatrix::from_fn(3, 3, |i, j| 1.0 + (i + j) as f64);
        let mut x = vec![0.0; 9];
        let mut tt = vec![0.0; 9];
        assert!(solve_with_rhs(
            t.as_slice(),
            3,
            c.as_slice(),
            &mut x,
            &mut tt
        ));
        for j in 0..3 {
            for i in 0..3 {
                let want = c[(i, j)] / (d[i] + d[j]);
                assert!(
                    (x[j * 3 + i] - want).abs() <= 1e-16 * want.abs(),
                    "({i}, {j})"
                );
            }
        }
        let mut x = vec![0.0; 9];
        assert!(solve(t.as_slice(), 3, &mut x));
        for i in 0..3 {
            assert_eq!(x[i * 3 + i], -1.0 / (2.0 * d[i]));
        }
    }

    #[test]
    fn a_matrix_that_is_not_quasi_triangular_is_refused() {
        let mut t = DMatrix::<f64>::identity(3, 3) * -1.0;
        t[(1, 0)] = 1.0;
        t[(2, 1)] = 1.0;
        let mut x = vec![0.0; 9];
        assert!(!solve(t.as_slice(), 3, &mut x));
    }
}

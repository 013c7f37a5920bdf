//! In-place inverses of [`LANES`] matrices at once by Gauss-Jordan elimination with
//! partial pivoting (Golub & Van Loan, *Matrix Computations*, 4th ed., §3.2 and §3.4).

use super::{LANES, Lane, fma};

crate::simd::dispatch! {
    /// Inverts the `LANES` matrices of `a` (`m x m`) in place by Gauss-Jordan elimination
    /// with partial pivoting, lane by lane. On return `ok[l]` is `false` where lane `l` met a zero or non-finite pivot (its `a` is then
    /// garbage). `piv` is workspace of `m` entries (the pivot rows), `work` of `2m`.
    pub(crate) fn gauss_jordan_inverse(a: &mut [Lane], m: usize, piv: &mut [[usize; LANES]], work: &mut [Lane], ok: &mut [bool; LANES]) = gauss_jordan_inverse_impl;
}

/// Partial pivoting for column `k`: per lane, the row `p ≥ k` with the largest `|a[p, k]|`
/// (the first on ties) is swapped with row `k` in every column. Returns the rows. The
/// search runs on whole lane arrays (compare and select, no branch per lane).
#[inline(always)]
fn pivot_rows(a: &mut [Lane], m: usize, k: usize) -> [usize; LANES] {
    let col = &a[k * m..(k + 1) * m];
    let mut best: Lane = std::array::from_fn(|l| col[k][l].abs());
    let mut row_f = [k as f64; LANES];
    for (i, v) in col.iter().enumerate().skip(k + 1) {
        for l in 0..LANES {
            let x = v[l].abs();
            let gt = x > best[l];
            best[l] = if gt { x } else { best[l] };
            row_f[l] = if gt { i as f64 } else { row_f[l] };
        }
    }
    let row: [usize; LANES] = std::array::from_fn(|l| row_f[l] as usize);
    swap_rows(a, m, k, row);
    row
}

/// Swaps row `k` with row `row[l]` in lane `l`, every column (whole lane arrays where all
/// lanes agree).
#[inline(always)]
fn swap_rows(a: &mut [Lane], m: usize, k: usize, row: [usize; LANES]) {
    if row.iter().all(|&r| r == row[0]) {
        let p = row[0];
        if p != k {
            for col in a.chunks_exact_mut(m) {
                col.swap(k, p);
            }
        }
    } else {
        // per column: row k gathers each lane's pivot entry, then each lane's old row-k
        // entry goes to its pivot row (a lane with p = k gets its own entry back)
        for col in a.chunks_exact_mut(m) {
            let old = col[k];
            col[k] = std::array::from_fn(|l| col[row[l]][l]);
            for (l, &p) in row.iter().enumerate() {
                col[p][l] = old[l];
            }
        }
    }
}

/// Marks in `ok` the lanes whose pivot `p` is zero or not finite.
#[inline(always)]
fn check_pivot(ok: &mut [bool; LANES], p: Lane) {
    for l in 0..LANES {
        ok[l] &= p[l] != 0.0 && p[l].is_finite();
    }
}

/// Negation in every lane.
#[inline(always)]
fn neg(x: Lane) -> Lane {
    std::array::from_fn(|l| -x[l])
}

/// Product in every lane.
#[inline(always)]
fn mul(x: Lane, y: Lane) -> Lane {
    std::array::from_fn(|l| x[l] * y[l])
}

/// One Gauss-Jordan step `k` on all columns (the single last step of an odd size).
#[inline(always)]
fn single_step(a: &mut [Lane], m: usize, k: usize, inv: Lane) {
    let (before, rest) = a.split_at_mut(k * m);
    let (col_k, after) = rest.split_at_mut(m);
    for part in [before, after] {
        for col in part.chunks_exact_mut(m) {
            // row k of the eliminated matrix, scaled by the pivot
            let r = mul(col[k], inv);
            col[k] = r;
            let neg_r = neg(r);
            for (ci, fi) in col[..k].iter_mut().zip(&col_k[..k]) {
                *ci = fma(*fi, neg_r, *ci);
            }
            for (ci, fi) in col[k + 1..].iter_mut().zip(&col_k[k + 1..]) {
                *ci = fma(*fi, neg_r, *ci);
            }
        }
    }
    for (i, ci) in col_k.iter_mut().enumerate() {
        *ci = if i == k { inv } else { mul(neg(*ci), inv) };
    }
}

/// The rank-2 part of steps `k` and `k + 1` (`k` even) on `cols`, a run of whole columns
/// outside the pair, the first of them column `j_start` (even): every entry off rows `k`,
/// `k + 1` of column `j` loses `f_i r_j + g_i s_j`, `f` and `g` being the two columns of
/// `pair` (columns `k` and `k + 1` after step `k`), and `nr`, `ns` holding `−r_j`, `−s_j`.
/// The columns go four by four (then two, then one), so `f_i` and `g_i` are loaded once for
/// four columns.
#[inline(always)]
fn rank2_update(
    cols: &mut [Lane],
    j_start: usize,
    k: usize,
    pair: &[Lane],
    nr: &[Lane],
    ns: &[Lane],
) {
    let m = pair.len() / 2;
    let (f, g) = pair.split_at(m);
    let (f0, f1) = (&f[..k], &f[k + 2..m]);
    let (g0, g1) = (&g[..k], &g[k + 2..m]);
    // four columns at a time where they go (f_i and g_i loaded once for four), then
    // two, then one: every entry gets the same two multiply-adds in the same order
    let n_quads = cols.len() / (4 * m);
    let mut quads = cols.chunks_exact_mut(4 * m);
    for (p, quad) in (&mut quads).enumerate() {
        let j = j_start + 4 * p;
        let (c01, c23) = quad.split_at_mut(2 * m);
        let (c0, c1) = c01.split_at_mut(m);
        let (c2, c3) = c23.split_at_mut(m);
        let (nr0, nr1, nr2, nr3) = (nr[j], nr[j + 1], nr[j + 2], nr[j + 3]);
        let (ns0, ns1, ns2, ns3) = (ns[j], ns[j + 1], ns[j + 2], ns[j + 3]);
        let (c0_lo, c0_hi) = c0.split_at_mut(k);
        let (c1_lo, c1_hi) = c1.split_at_mut(k);
        let (c2_lo, c2_hi) = c2.split_at_mut(k);
        let (c3_lo, c3_hi) = c3.split_at_mut(k);
        let parts = [
            (c0_lo, c1_lo, c2_lo, c3_lo, f0, g0),
            (
                &mut c0_hi[2..],
                &mut c1_hi[2..],
                &mut c2_hi[2..],
                &mut c3_hi[2..],
                f1,
                g1,
            ),
        ];
        for (c0, c1, c2, c3, f, g) in parts {
            let rows = c0
                .iter_mut()
                .zip(c1.iter_mut())
                .zip(c2.iter_mut().zip(c3.iter_mut()))
                .zip(f.iter().zip(g));
            for (((x0, x1), (x2, x3)), (fi, gi)) in rows {
                *x0 = fma(*gi, ns0, fma(*fi, nr0, *x0));
                *x1 = fma(*gi, ns1, fma(*fi, nr1, *x1));
                *x2 = fma(*gi, ns2, fma(*fi, nr2, *x2));
                *x3 = fma(*gi, ns3, fma(*fi, nr3, *x3));
            }
        }
    }
    let rest = quads.into_remainder();
    let j_rest = j_start + 4 * n_quads;
    let mut pairs = rest.chunks_exact_mut(2 * m);
    for (p, pair) in (&mut pairs).enumerate() {
        let (j0, j1) = (j_rest + 2 * p, j_rest + 2 * p + 1);
        let (c0, c1) = pair.split_at_mut(m);
        let (nr0, nr1, ns0, ns1) = (nr[j0], nr[j1], ns[j0], ns[j1]);
        let (c0_lo, c0_hi) = c0.split_at_mut(k);
        let (c1_lo, c1_hi) = c1.split_at_mut(k);
        let parts = [
            (c0_lo, c1_lo, f0, g0),
            (&mut c0_hi[2..], &mut c1_hi[2..], f1, g1),
        ];
        for (c0, c1, f, g) in parts {
            for ((x0, x1), (fi, gi)) in c0.iter_mut().zip(c1.iter_mut()).zip(f.iter().zip(g)) {
                *x0 = fma(*gi, ns0, fma(*fi, nr0, *x0));
                *x1 = fma(*gi, ns1, fma(*fi, nr1, *x1));
            }
        }
    }
    let last = pairs.into_remainder();
    if !last.is_empty() {
        let j = m - 1;
        let (nrj, nsj) = (nr[j], ns[j]);
        let (lo, hi) = last.split_at_mut(k);
        for (c, (f, g)) in [(lo, (f0, g0)), (&mut hi[2..], (f1, g1))] {
            for (x, (fi, gi)) in c.iter_mut().zip(f.iter().zip(g)) {
                *x = fma(*gi, nsj, fma(*fi, nrj, *x));
            }
        }
    }
}

/// The body of [`gauss_jordan_inverse`]: the steps in pairs (steps `k` and `k + 1` pass
/// over each other column once, two multiply-adds per entry loaded and stored, instead of
/// twice), with the same operations in the same order as one step at a time.
#[inline(always)]
fn gauss_jordan_inverse_impl(
    a: &mut [Lane],
    m: usize,
    piv: &mut [[usize; LANES]],
    work: &mut [Lane],
    ok: &mut [bool; LANES],
) {
    let a = &mut a[..m * m];
    *ok = [true; LANES];
    let mut k = 0;
    while k < m {
        piv[k] = pivot_rows(a, m, k);
        let p0 = a[k * m + k];
        check_pivot(ok, p0);
        let inv0: Lane = std::array::from_fn(|l| 1.0 / p0[l]);
        if k + 1 == m {
            single_step(a, m, k, inv0);
            break;
        }
        let k1 = k + 1;
        // step k on column k + 1 alone
        {
            let (col_k, col_k1) = a[k * m..(k + 2) * m].split_at_mut(m);
            let r = mul(col_k1[k], inv0);
            col_k1[k] = r;
            let neg_r = neg(r);
            for (i, (ci, fi)) in col_k1.iter_mut().zip(col_k.iter()).enumerate() {
                if i != k {
                    *ci = fma(*fi, neg_r, *ci);
                }
            }
        }
        // the pivot of step k + 1, then both steps on every other column
        piv[k1] = pivot_rows(a, m, k1);
        let p1 = a[k1 * m + k1];
        check_pivot(ok, p1);
        let inv1: Lane = std::array::from_fn(|l| 1.0 / p1[l]);
        // f = column k, g = column k + 1 (after step k), read in place: the other columns
        // come before and after the pair. r_j, s_j of every other column, rows k and
        // k + 1 of those columns, then the rank-2 update of the rest
        let (before, rest) = a.split_at_mut(k * m);
        let (pair, after) = rest.split_at_mut(2 * m);
        let (nr, ns) = work.split_at_mut(m);
        {
            let (f, g) = pair.split_at(m);
            let (fk1, gk) = (f[k1], g[k]);
            for (cols, j_start) in [(&mut *before, 0), (&mut *after, k + 2)] {
                let nr = &mut nr[j_start..];
                let ns = &mut ns[j_start..];
                for ((col, nrj), nsj) in cols.chunks_exact_mut(m).zip(nr).zip(ns) {
                    let r = mul(col[k], inv0);
                    let s = mul(fma(fk1, neg(r), col[k1]), inv1);
                    col[k] = fma(gk, neg(s), r);
                    col[k1] = s;
                    *nrj = neg(r);
                    *nsj = neg(s);
                }
            }
            rank2_update(before, 0, k, pair, nr, ns);
            rank2_update(after, k + 2, k, pair, nr, ns);
        }
        // column k: step k makes it −f/p0 (and 1/p0 at row k), step k + 1 updates it
        let (col_k, col_k1) = pair.split_at_mut(m);
        let s = mul(mul(neg(col_k[k1]), inv0), inv1);
        let neg_s = neg(s);
        for (i, (ci, gi)) in col_k.iter_mut().zip(col_k1.iter()).enumerate() {
            let after_k = if i == k { inv0 } else { mul(neg(*ci), inv0) };
            *ci = if i == k1 { s } else { fma(*gi, neg_s, after_k) };
        }
        // column k + 1 after step k + 1
        for (i, gi) in col_k1.iter_mut().enumerate() {
            *gi = if i == k1 { inv1 } else { mul(neg(*gi), inv1) };
        }
        k += 2;
    }
    // undo the row interchanges: A⁻¹ = (P A)⁻¹ P, the column swaps in reverse order
    for k in (0..m).rev() {
        let row = piv[k];
        if row.iter().all(|&r| r == row[0]) {
            let p = row[0];
            if p != k {
                for i in 0..m {
                    a.swap(k * m + i, p * m + i);
                }
            }
        } else {
            for (l, &p) in row.iter().enumerate() {
                if p != k {
                    for i in 0..m {
                        let t = a[k * m + i][l];
                        a[k * m + i][l] = a[p * m + i][l];
                        a[p * m + i][l] = t;
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{lane, lanes_of};
    use super::*;
    use nalgebra::DMatrix;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The kernel on the `LANES` matrices `ms`: the inverses (lane matrix) and the lanes
    /// that met no zero or non-finite pivot.
    fn invert(ms: &[DMatrix<f64>]) -> (Vec<Lane>, [bool; LANES]) {
        let m = ms[0].nrows();
        let mut a = lanes_of(ms);
        let mut piv = vec![[0usize; LANES]; m];
        let mut work = vec![[0.0; LANES]; 2 * m];
        let mut ok = [false; LANES];
        gauss_jordan_inverse(&mut a, m, &mut piv, &mut work, &mut ok);
        (a, ok)
    }

    /// Inverses against nalgebra's LU, on seeded
    /// random matrices where the lanes pivot alike and where they do not (a permuted copy
    /// in one lane), and a singular lane that does not spoil the others.
    #[test]
    fn gauss_jordan_matches_nalgebra() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for m in [1usize, 2, 3, 5, 8, 13, 18, 31] {
            let mut ms: Vec<DMatrix<f64>> = (0..LANES)
                .map(|_| DMatrix::from_fn(m, m, |_, _| rng.random_range(-1.0..1.0)))
                .collect();
            // lane 1: lane 0 with its rows reversed (different pivots)
            ms[1] = DMatrix::from_fn(m, m, |i, j| ms[0][(m - 1 - i, j)]);
            let (a, ok) = invert(&ms);
            for (l, ml) in ms.iter().enumerate() {
                assert!(ok[l]);
                let want = ml.clone().try_inverse().unwrap();
                let got = lane(&a, m, l);
                let err = (&got - &want).norm() / want.norm();
                assert!(err < 1e-12, "m = {m}, lane {l}: {err:e}");
            }
        }
        // a singular lane is flagged and the others are untouched by it
        let m = 4;
        let good = DMatrix::from_fn(
            m,
            m,
            |i, j| if i == j { 2.0 } else { 0.25 * (i + j) as f64 },
        );
        let mut ms = vec![good.clone(); LANES];
        ms[2] = DMatrix::zeros(m, m);
        let (a, ok) = invert(&ms);
        assert_eq!(ok, std::array::from_fn(|l| l != 2));
        let alone = lane(&invert(&vec![good.clone(); LANES]).0, m, 0);
        assert_eq!(lane(&a, m, 3), alone);
    }

    /// The textbook elimination one step at a time on one matrix (column-major), in the
    /// operation order the lane kernel promises: step `k` divides row `k` of every other
    /// column by the pivot (`r = a_kj · (1/p)`), subtracts `a_ik r` from its other rows in
    /// one multiply-add each, and turns column `k` into `−a_ik/p` (`1/p` at row `k`); the
    /// row interchanges are undone as column interchanges at the end.
    fn one_step_at_a_time(a: &mut [f64], m: usize) {
        let mut piv = vec![0; m];
        for k in 0..m {
            let mut p = k;
            for i in k + 1..m {
                if a[k * m + i].abs() > a[k * m + p].abs() {
                    p = i;
                }
            }
            piv[k] = p;
            for j in 0..m {
                a.swap(j * m + k, j * m + p);
            }
            let inv = 1.0 / a[k * m + k];
            let f: Vec<f64> = a[k * m..(k + 1) * m].to_vec();
            for j in (0..m).filter(|&j| j != k) {
                let r = a[j * m + k] * inv;
                a[j * m + k] = r;
                for i in (0..m).filter(|&i| i != k) {
                    a[j * m + i] = f[i].mul_add(-r, a[j * m + i]);
                }
            }
            for i in 0..m {
                a[k * m + i] = if i == k { inv } else { -f[i] * inv };
            }
        }
        for k in (0..m).rev() {
            for i in 0..m {
                a.swap(k * m + i, piv[k] * m + i);
            }
        }
    }

    /// The paired kernel gives the bits of the textbook elimination one step at a time, for
    /// every size up to 14 and the systems' sizes, with lanes that pivot differently (each
    /// lane a differently row-permuted matrix).
    #[test]
    fn gauss_jordan_is_the_one_step_elimination_to_the_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for m in (1usize..=14).chain([18, 24, 36, 60]) {
            let base = DMatrix::from_fn(m, m, |_, _| rng.random_range(-1.0..1.0));
            let ms: Vec<DMatrix<f64>> = (0..LANES)
                .map(|l| {
                    DMatrix::from_fn(m, m, |i, j| base[((i + 3 * l) % m, j)] + l as f64 * 0.01)
                })
                .collect();
            let (a, _) = invert(&ms);
            for (l, ml) in ms.iter().enumerate() {
                let mut want = ml.as_slice().to_vec();
                one_step_at_a_time(&mut want, m);
                let got = lane(&a, m, l);
                for (g, w) in got.as_slice().iter().zip(&want) {
                    assert_eq!(g.to_bits(), w.to_bits(), "m = {m}, lane {l}");
                }
            }
        }
    }
}

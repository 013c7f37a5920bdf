//! `C = A Bᵀ` and `C = A B` of [`LANES`] matrices at once, register-tiled.

use super::{LANES, Lane, fma};

crate::simd::dispatch! {
    /// `C = A Bᵀ` for the `LANES` matrices of `m x m` `a`, `b` into `c`, each entry summed
    /// over `k` in ascending order (so the result does not depend on the tiling). With
    /// `upper_only`, only the entries on and above the diagonal are computed and the lower
    /// triangle is mirrored (for a product known to be symmetric).
    pub(crate) fn gemm_nt(c: &mut [Lane], a: &[Lane], b: &[Lane], m: usize, upper_only: bool) = gemm_nt_impl;
}

crate::simd::dispatch! {
    /// `C = A B` for the `LANES` matrices of `m x m` `a`, `b` into `c`, each entry summed
    /// over `k` in ascending order, by the tiles of [`gemm_nt`] reading `B` by columns
    /// (a square `A²` without a transpose of its own).
    pub(crate) fn gemm_nn(c: &mut [Lane], a: &[Lane], b: &[Lane], m: usize) = gemm_nn_impl;
}

/// Rows and columns of the main register tile of [`gemm_nt`]: twelve accumulators, and
/// sizes 6, 12, 18, 36 and 60 are whole numbers of tiles.
const TILE_I: usize = 6;
const TILE_J: usize = 2;

/// `C[i0.., j0..] = Σ_k A[i0.., k] B[j0.., k]ᵀ` for a `TI x TJ` tile, in registers (with
/// `NN`, `Σ_k A[i0.., k] B[k, j0..]`).
#[inline(always)]
fn tile<const TI: usize, const TJ: usize, const NN: bool>(
    c: &mut [Lane],
    a: &[Lane],
    b: &[Lane],
    m: usize,
    i0: usize,
    j0: usize,
) {
    // rows outer, columns inner: one entry of A in a register at a time (12 accumulators,
    // TJ entries of B and one of A fit the sixteen AVX2 registers)
    let mut acc = [[[0.0f64; LANES]; TJ]; TI];
    if NN {
        // B[k, j0 + jj] is entry k of column j0 + jj
        let b_cols: [&[Lane]; TJ] = std::array::from_fn(|jj| &b[(j0 + jj) * m..(j0 + jj + 1) * m]);
        for (k, ak) in a.chunks_exact(m).enumerate() {
            let ak: &[Lane; TI] = ak[i0..i0 + TI].try_into().expect("tile rows");
            let bk: [Lane; TJ] = std::array::from_fn(|jj| b_cols[jj][k]);
            accumulate(&mut acc, ak, &bk);
        }
    } else {
        for (ak, bk) in a.chunks_exact(m).zip(b.chunks_exact(m)) {
            let ak: &[Lane; TI] = ak[i0..i0 + TI].try_into().expect("tile rows");
            let bk: &[Lane; TJ] = bk[j0..j0 + TJ].try_into().expect("tile columns");
            accumulate(&mut acc, ak, bk);
        }
    }
    for (ii, acc_i) in acc.iter().enumerate() {
        for (jj, v) in acc_i.iter().enumerate() {
            c[(j0 + jj) * m + i0 + ii] = *v;
        }
    }
}

/// `acc[i][j] += a[i] b[j]`, one multiply-add each.
#[inline(always)]
fn accumulate<const TI: usize, const TJ: usize>(
    acc: &mut [[Lane; TJ]; TI],
    a: &[Lane; TI],
    b: &[Lane; TJ],
) {
    for (acc_i, aik) in acc.iter_mut().zip(a) {
        for (acc_ij, bkj) in acc_i.iter_mut().zip(b) {
            *acc_ij = fma(*aik, *bkj, *acc_ij);
        }
    }
}

/// Rows `0..i_end` of the `TJ` columns from `j0`: whole tiles, then single rows.
#[inline(always)]
fn tile_column<const TJ: usize, const NN: bool>(
    c: &mut [Lane],
    a: &[Lane],
    b: &[Lane],
    m: usize,
    j0: usize,
    i_end: usize,
) {
    let mut i0 = 0;
    while i0 + TILE_I <= i_end {
        tile::<TILE_I, TJ, NN>(c, a, b, m, i0, j0);
        i0 += TILE_I;
    }
    while i0 < i_end {
        tile::<1, TJ, NN>(c, a, b, m, i0, j0);
        i0 += 1;
    }
}

/// The body of [`gemm_nt`].
#[inline(always)]
fn gemm_nt_impl(c: &mut [Lane], a: &[Lane], b: &[Lane], m: usize, upper_only: bool) {
    gemm_tiles::<false>(c, a, b, m, upper_only);
}

/// The body of [`gemm_nn`].
#[inline(always)]
fn gemm_nn_impl(c: &mut [Lane], a: &[Lane], b: &[Lane], m: usize) {
    gemm_tiles::<true>(c, a, b, m, false);
}

/// Both products by column tiles: `A Bᵀ`, or `A B` with `NN`; `upper_only` as in
/// [`gemm_nt`].
#[inline(always)]
fn gemm_tiles<const NN: bool>(c: &mut [Lane], a: &[Lane], b: &[Lane], m: usize, upper_only: bool) {
    let mm = m * m;
    let (c, a, b) = (&mut c[..mm], &a[..mm], &b[..mm]);
    // rows needed for the columns from j0: all, or (upper triangle) up to the diagonal,
    // rounded up to whole tiles (the extra entries are overwritten by the mirroring)
    let rows = |j_end: usize| {
        if upper_only {
            j_end.div_ceil(TILE_I).saturating_mul(TILE_I).min(m)
        } else {
            m
        }
    };
    let mut j0 = 0;
    while j0 + TILE_J <= m {
        tile_column::<TILE_J, NN>(c, a, b, m, j0, rows(j0 + TILE_J));
        j0 += TILE_J;
    }
    while j0 < m {
        tile_column::<1, NN>(c, a, b, m, j0, rows(j0 + 1));
        j0 += 1;
    }
    if upper_only {
        crate::linalg::dense::mirror_upper(c, m);
    }
}

#[cfg(test)]
mod tests {
    use super::super::{lane, lanes_of};
    use super::*;
    use nalgebra::DMatrix;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn products_match_nalgebra_for_every_tile_remainder() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        for m in (1..=14).chain([18, 36]) {
            let a: Vec<DMatrix<f64>> = (0..LANES)
                .map(|_| DMatrix::from_fn(m, m, |_, _| rng.random_range(-1.0..1.0)))
                .collect();
            let b: Vec<DMatrix<f64>> = (0..LANES)
                .map(|_| DMatrix::from_fn(m, m, |_, _| rng.random_range(-1.0..1.0)))
                .collect();
            let mut c = vec![[f64::NAN; LANES]; m * m];
            gemm_nt(&mut c, &lanes_of(&a), &lanes_of(&b), m, false);
            let mut s = vec![[f64::NAN; LANES]; m * m];
            gemm_nt(&mut s, &lanes_of(&a), &lanes_of(&a), m, true);
            let mut p = vec![[f64::NAN; LANES]; m * m];
            gemm_nn(&mut p, &lanes_of(&a), &lanes_of(&b), m);
            for l in 0..LANES {
                let want = &a[l] * b[l].transpose();
                assert!((lane(&c, m, l) - &want).norm() <= 1e-14 * want.norm() * m as f64);
                let want = &a[l] * a[l].transpose();
                let got = lane(&s, m, l);
                assert!((&got - &want).norm() <= 1e-14 * want.norm() * m as f64);
                assert_eq!(got, got.transpose());
                let want = &a[l] * &b[l];
                assert!((lane(&p, m, l) - &want).norm() <= 1e-14 * want.norm() * m as f64);
            }
        }
    }
}

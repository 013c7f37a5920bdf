//! `C = A Bᵀ` and `C = A B` of one quad matrix, register-tiled.

use super::{get, quads, splat};
use crate::linalg::lanes::{LANES, Lane, fma};

crate::simd::dispatch_wide! {
    /// `C = A Bᵀ` for the `m x m` quad matrices `a`, `b` into `c`, each entry summed over
    /// `k` in ascending order by one multiply-add each from zero (the bits of
    /// `lanes::gemm_nt` on one lane). With `upper_only`, only the entries on and above the
    /// diagonal are computed and the lower triangle is mirrored (for a product known to be
    /// symmetric).
    pub(crate) fn gemm_nt(c: &mut [Lane], a: &[Lane], b: &[Lane], m: usize, upper_only: bool) = gemm_nt_wide, gemm_nt_impl;
}

crate::simd::dispatch_wide! {
    /// `C = A B` for the `m x m` quad matrices `a`, `b` into `c`, each entry summed over `k`
    /// in ascending order (the bits of `lanes::gemm_nn` on one lane).
    pub(crate) fn gemm_nn(c: &mut [Lane], a: &[Lane], b: &[Lane], m: usize) = gemm_nn_wide, gemm_nn_impl;
}

/// Quads and columns of the main register tile of the AVX2 build: twelve accumulators,
/// three quads of `A` and one broadcast entry of `B` fill its sixteen registers.
const TILE_Q: usize = 3;
const TILE_J: usize = 4;

/// The same for the AVX-512 build, whose 32 registers hold five quads (two 512-bit halves
/// and a 256-bit one) of `TILE_J_WIDE` columns: a whole column of the 18-state matrices.
const TILE_Q_WIDE: usize = 5;
const TILE_J_WIDE: usize = 4;

/// `C[q0.., j0..] = Σ_k A[q0.., k] B[j0.., k]` for `TQ` quads of `TJ` columns, in
/// registers (with `NN`, `Σ_k A[q0.., k] B[k, j0..]`).
#[inline(always)]
fn tile<const TQ: usize, const TJ: usize, const NN: bool>(
    c: &mut [Lane],
    a: &[Lane],
    b: &[Lane],
    m: usize,
    q0: usize,
    j0: usize,
) {
    let q = quads(m);
    let mut acc = [[[0.0f64; LANES]; TQ]; TJ];
    for (k, ak) in a.chunks_exact(q).enumerate() {
        let ak: &[Lane; TQ] = ak[q0..q0 + TQ].try_into().expect("tile quads");
        for (jj, acc_j) in acc.iter_mut().enumerate() {
            let bkj = splat(if NN {
                get(b, q, k, j0 + jj)
            } else {
                get(b, q, j0 + jj, k)
            });
            for (acc_ij, aik) in acc_j.iter_mut().zip(ak) {
                *acc_ij = fma(*aik, bkj, *acc_ij);
            }
        }
    }
    for (jj, acc_j) in acc.iter().enumerate() {
        c[(j0 + jj) * q + q0..(j0 + jj) * q + q0 + TQ].copy_from_slice(acc_j);
    }
}

/// Quads `0..q_end` of the `TJ` columns from `j0`: whole tiles of `TQ` quads, then the
/// rest.
#[inline(always)]
fn tile_column<const TQ: usize, const TJ: usize, const NN: bool>(
    c: &mut [Lane],
    a: &[Lane],
    b: &[Lane],
    m: usize,
    j0: usize,
    q_end: usize,
) {
    // the remainders below cover up to four quads
    const { assert!(TQ >= 1 && TQ <= 5) };
    let mut q0 = 0;
    while q0 + TQ <= q_end {
        tile::<TQ, TJ, NN>(c, a, b, m, q0, j0);
        q0 += TQ;
    }
    match q_end - q0 {
        4 => tile::<4, TJ, NN>(c, a, b, m, q0, j0),
        3 => tile::<3, TJ, NN>(c, a, b, m, q0, j0),
        2 => tile::<2, TJ, NN>(c, a, b, m, q0, j0),
        1 => tile::<1, TJ, NN>(c, a, b, m, q0, j0),
        _ => {}
    }
}

/// The body of [`gemm_nt`].
#[inline(always)]
fn gemm_nt_impl(c: &mut [Lane], a: &[Lane], b: &[Lane], m: usize, upper_only: bool) {
    gemm_tiles::<false, TILE_Q, TILE_J>(c, a, b, m, upper_only);
}

/// The body of [`gemm_nn`].
#[inline(always)]
fn gemm_nn_impl(c: &mut [Lane], a: &[Lane], b: &[Lane], m: usize) {
    gemm_tiles::<true, TILE_Q, TILE_J>(c, a, b, m, false);
}

/// The body of [`gemm_nt`]'s AVX-512 build.
#[inline(always)]
fn gemm_nt_wide(c: &mut [Lane], a: &[Lane], b: &[Lane], m: usize, upper_only: bool) {
    gemm_tiles::<false, TILE_Q_WIDE, TILE_J_WIDE>(c, a, b, m, upper_only);
}

/// The body of [`gemm_nn`]'s AVX-512 build.
#[inline(always)]
fn gemm_nn_wide(c: &mut [Lane], a: &[Lane], b: &[Lane], m: usize) {
    gemm_tiles::<true, TILE_Q_WIDE, TILE_J_WIDE>(c, a, b, m, false);
}

/// Both products by column tiles of `TQ` quads and `TJ` columns (then four, two and one
/// columns): `A Bᵀ`, or `A B` with `NN`; `upper_only` as in [`gemm_nt`]. The tiling does
/// not change an entry's operations.
#[inline(always)]
fn gemm_tiles<const NN: bool, const TQ: usize, const TJ: usize>(
    c: &mut [Lane],
    a: &[Lane],
    b: &[Lane],
    m: usize,
    upper_only: bool,
) {
    let q = quads(m);
    let (c, a, b) = (&mut c[..q * m], &a[..q * m], &b[..q * m]);
    // quads needed for the columns up to j_end: all, or (upper triangle) those that reach
    // the diagonal (the extra entries are overwritten by the mirroring)
    let quads_to = |j_end: usize| {
        if upper_only {
            j_end.div_ceil(LANES).min(q)
        } else {
            q
        }
    };
    let mut j0 = 0;
    while j0 + TJ <= m {
        tile_column::<TQ, TJ, NN>(c, a, b, m, j0, quads_to(j0 + TJ));
        j0 += TJ;
    }
    if TJ > 4 && j0 + 4 <= m {
        tile_column::<TQ, 4, NN>(c, a, b, m, j0, quads_to(j0 + 4));
        j0 += 4;
    }
    if j0 + 2 <= m {
        tile_column::<TQ, 2, NN>(c, a, b, m, j0, quads_to(j0 + 2));
        j0 += 2;
    }
    if j0 < m {
        tile_column::<TQ, 1, NN>(c, a, b, m, j0, quads_to(j0 + 1));
    }
    if upper_only {
        mirror_upper(c, m);
    }
}

/// Copies the upper triangle of the quad matrix `c` onto its lower triangle and zeroes the
/// padding of every column (the quads below the diagonal that were not computed).
#[inline(always)]
fn mirror_upper(c: &mut [Lane], m: usize) {
    let q = quads(m);
    for j in 0..m {
        for i in j + 1..q * LANES {
            let v = if i < m { get(c, q, j, i) } else { 0.0 };
            c[j * q + i / LANES][i % LANES] = v;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{from_column_major, padding_is_zero, to_column_major};
    use super::*;
    use crate::linalg::lanes;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Every product equals lane 0 of the lane kernel's to the bit, for every size up to 22
    /// (each remainder of both builds' tiles) and the systems' sizes, in every build this
    /// CPU runs (AVX-512, AVX2/FMA, baseline); padding stays zero even where the output
    /// buffer held garbage.
    #[test]
    fn products_equal_one_lane_of_the_lane_kernels() {
        for (avx2, baseline) in [(false, false), (true, false), (false, true)] {
            crate::simd::FORCE_AVX2.with(|f| f.set(avx2));
            crate::simd::FORCE_BASELINE.with(|f| f.set(baseline));
            products_in_this_build();
        }
        crate::simd::FORCE_AVX2.with(|f| f.set(false));
        crate::simd::FORCE_BASELINE.with(|f| f.set(false));
    }

    fn products_in_this_build() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for m in (1..=22).chain([36, 60]) {
            let mm = m * m;
            let a: Vec<f64> = (0..mm).map(|_| rng.random_range(-1.0..1.0)).collect();
            let b: Vec<f64> = (0..mm).map(|_| rng.random_range(-1.0..1.0)).collect();
            let (qa, qb) = (from_column_major(&a, m), from_column_major(&b, m));
            let la: Vec<Lane> = a.iter().map(|&x| [x, 1.0, -2.0, 0.5]).collect();
            let lb: Vec<Lane> = b.iter().map(|&x| [x, 3.0, 0.25, -1.0]).collect();
            for (nn, upper) in [(false, false), (false, true), (true, false)] {
                let right = if upper { &qa } else { &qb };
                let mut got = vec![[f64::NAN; LANES]; qa.len()];
                let mut want = vec![[f64::NAN; LANES]; mm];
                if nn {
                    gemm_nn(&mut got, &qa, right, m);
                    lanes::gemm_nn(&mut want, &la, &lb, m);
                } else {
                    gemm_nt(&mut got, &qa, right, m, upper);
                    lanes::gemm_nt(&mut want, &la, if upper { &la } else { &lb }, m, upper);
                }
                assert!(padding_is_zero(&got, m), "m = {m}");
                let got = to_column_major(&got, m);
                for (g, w) in got.iter().zip(&want) {
                    assert_eq!(
                        g.to_bits(),
                        w[0].to_bits(),
                        "m = {m}, nn {nn}, upper {upper}"
                    );
                }
            }
        }
    }
}

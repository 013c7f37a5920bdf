//! Dense kernels on one matrix stored as columns of quads: the rows of an `m x m`
//! column-major matrix in groups of four, [`Lane`] arrays, so that the operations along a
//! column run four rows to a SIMD register. Column `j` is `a[j·q..(j + 1)·q]` with
//! `q = ⌈m/4⌉` quads, entry `(i, j)` is `a[j·q + i/4][i mod 4]` ([`LANES`] = 4), and the rows from
//! `m` to `4q` are zero padding that every kernel keeps zero.
//!
//! These are the single-matrix counterparts of [`super::lanes`]: each computes every entry
//! by the operations of one lane there, in the same order (the same bits), so that one
//! problem solved alone ([`crate::lyapunov::smith::SmithSingle`]) gives what it gives in a
//! batch. The tests hold them to the lane kernels bit for bit.
//!
//! - [`gemm_nt`] ([`gemm`]): `C = A Bᵀ`, optionally the upper triangle only (mirrored), and
//!   [`gemm_nn`]: `C = A B`, register-tiled;
//! - [`gauss_jordan_inverse`] ([`gauss_jordan`]): the in-place inverse with partial
//!   pivoting.

use super::lanes::{LANES, Lane};

mod gauss_jordan;
mod gemm;

pub(crate) use gauss_jordan::gauss_jordan_inverse;
pub(crate) use gemm::{gemm_nn, gemm_nt};

/// Quads per column of an `m x m` matrix.
#[inline(always)]
pub(crate) fn quads(m: usize) -> usize {
    m.div_ceil(LANES)
}

/// Entry `(i, j)` of a matrix of `q` quads per column.
#[inline(always)]
pub(crate) fn get(a: &[Lane], q: usize, i: usize, j: usize) -> f64 {
    a[j * q + i / LANES][i % LANES]
}

/// Sets entry `(i, j)` of a matrix of `q` quads per column.
#[inline(always)]
pub(crate) fn set(a: &mut [Lane], q: usize, i: usize, j: usize, v: f64) {
    a[j * q + i / LANES][i % LANES] = v;
}

/// `x` in every lane.
#[inline(always)]
pub(crate) fn splat(x: f64) -> Lane {
    [x; LANES]
}

/// The quad matrix of the column-major `m x m` `src` (tests only).
#[cfg(test)]
pub(crate) fn from_column_major(src: &[f64], m: usize) -> Vec<Lane> {
    let q = quads(m);
    let mut out = vec![[0.0; LANES]; q * m];
    for j in 0..m {
        for i in 0..m {
            set(&mut out, q, i, j, src[j * m + i]);
        }
    }
    out
}

/// The column-major `m x m` entries of the quad matrix `a` (tests only).
#[cfg(test)]
pub(crate) fn to_column_major(a: &[Lane], m: usize) -> Vec<f64> {
    let q = quads(m);
    let mut out = vec![0.0; m * m];
    for j in 0..m {
        for i in 0..m {
            out[j * m + i] = get(a, q, i, j);
        }
    }
    out
}

/// Whether every padding row of the quad matrix `a` is zero (tests only).
#[cfg(test)]
pub(crate) fn padding_is_zero(a: &[Lane], m: usize) -> bool {
    let q = quads(m);
    (0..m).all(|j| (m..LANES * q).all(|i| get(a, q, i, j) == 0.0))
}

//! Dense kernels on `L` matrices of one size at once, one matrix per SIMD lane: the entry
//! `(i, j)` of all `L` matrices is the array `[f64; L]` at position `j·m + i` (column-major
//! `m x m` matrices of lane arrays). Every operation acts on each lane on its own, in the
//! same order whatever the other lanes hold, so a lane's result does not depend on its
//! lane-mates (the tests check this to the bit); the control flow is the same for every
//! lane except where pivoting differs, which is handled lane by lane.
//!
//! - [`gauss_jordan_inverse`] ([`gauss_jordan`]): in-place inverse by Gauss-Jordan elimination with partial
//!   pivoting (Golub & Van Loan, *Matrix Computations*, 4th ed., §3.2 and §3.4);
//! - [`tridiagonalize`] ([`householder`]): the Householder tridiagonalization of symmetric
//!   matrices, the scalar kernel's operations in every lane;
//! - [`max_eigenvalues_tridiagonal`] ([`tridiagonal`]): the largest eigenvalue of symmetric
//!   tridiagonal matrices, Laguerre's descent of every lane in lock-step, and
//!   [`counts_below_tridiagonal`], their Sturm counts;
//! - [`gemm_nt`] ([`gemm`]): `C = A Bᵀ`, register-tiled, optionally the upper triangle only of a
//!   product known to be symmetric; [`gemm_nn`]: `C = A B` by the same tiles.

/// Lanes per batch: four `f64` fill one AVX2 register.
pub(crate) const LANES: usize = 4;

/// One entry of [`LANES`] matrices.
pub(crate) type Lane = [f64; LANES];

/// `a · b + c` in every lane (one rounding each).
#[inline(always)]
pub(crate) fn fma(a: Lane, b: Lane, c: Lane) -> Lane {
    std::array::from_fn(|l| a[l].mul_add(b[l], c[l]))
}

mod gauss_jordan;
mod gemm;
mod householder;
mod tridiagonal;

pub(crate) use gauss_jordan::gauss_jordan_inverse;
pub(crate) use gemm::{gemm_nn, gemm_nt};
pub(crate) use householder::tridiagonalize;
pub(crate) use tridiagonal::{counts_below_tridiagonal, max_eigenvalues_tridiagonal};

/// Packs lane `l` of a lane matrix from the column-major `m x m` `src`.
#[cfg(test)]
pub(crate) fn pack(dst: &mut [Lane], l: usize, src: &[f64]) {
    for (d, s) in dst.iter_mut().zip(src) {
        d[l] = *s;
    }
}

/// Unpacks lane `l` of a lane matrix into `dst`.
#[cfg(test)]
pub(crate) fn unpack(dst: &mut [f64], l: usize, src: &[Lane]) {
    for (d, s) in dst.iter_mut().zip(src) {
        *d = s[l];
    }
}

/// The lane matrix of `LANES` `m x m` matrices.
#[cfg(test)]
pub(crate) fn lanes_of(ms: &[nalgebra::DMatrix<f64>]) -> Vec<Lane> {
    let m = ms[0].nrows();
    let mut out = vec![[0.0; LANES]; m * m];
    for (l, a) in ms.iter().enumerate() {
        pack(&mut out, l, a.as_slice());
    }
    out
}

/// Lane `l` of a lane matrix.
#[cfg(test)]
pub(crate) fn lane(v: &[Lane], m: usize, l: usize) -> nalgebra::DMatrix<f64> {
    let mut out = vec![0.0; m * m];
    unpack(&mut out, l, v);
    nalgebra::DMatrix::from_column_slice(m, m, &out)
}

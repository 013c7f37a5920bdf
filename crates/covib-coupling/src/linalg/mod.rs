//! The dense kernels of the fast path, on contiguous column-major `n x n` slices, one
//! algorithm per module (in reading order):
//!
//! - [`dense`]: dot products, Frobenius norms and the register-tiled product `C = A Bᵀ`;
//! - [`householder`]: Householder reflectors, their construction and application;
//! - [`balancing`]: the diagonal power-of-two similarity that equalizes row and column norms;
//! - [`components`]: the split of a matrix into exactly decoupled subsystems;
//! - [`hessenberg`]: the orthogonal reduction to upper Hessenberg form;
//! - [`schur`]: Francis double-shift QR to the real Schur form, and reading its eigenvalues;
//! - [`bartels_stewart`]: the back substitution for `Tᵀ X + X T = C` with `T` quasi-triangular;
//! - [`symmetric`]: the largest eigenvalue of a symmetric matrix;
//! - [`split_lu`]: complex LU on split real and imaginary parts (the modal solve's inverse
//!   iteration);
//! - [`lanes`]: kernels on several matrices of one size at once, one per SIMD lane;
//! - [`quads`]: their counterparts on one matrix, four rows to a SIMD register.
//!
//! [`crate::lyapunov`] puts them together. Each kernel that matters for speed is compiled
//! twice and picked at run time ([`crate::simd`]), with the same bits either way.

pub(crate) mod balancing;
pub(crate) mod bartels_stewart;
pub(crate) mod components;
pub(crate) mod dense;
pub(crate) mod hessenberg;
pub(crate) mod householder;
pub(crate) mod lanes;
pub(crate) mod quads;
pub(crate) mod schur;
pub(crate) mod split_lu;
pub(crate) mod symmetric;

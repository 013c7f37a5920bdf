//! The assembled second-order system `M q̈ + C q̇ + K q = F` (paper eqs 14-15).

use nalgebra::DMatrix;

/// Where one body's generalized coordinates sit in the global vector `q`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BodyBlock {
    /// The body's name, as given when it was added.
    pub name: String,
    /// Index of the body's first coordinate in `q`.
    pub offset: usize,
    /// Number of coordinates the body keeps.
    pub ndof: usize,
}

impl BodyBlock {
    /// The index range of the body's coordinates in `q`.
    pub fn range(&self) -> std::ops::Range<usize> {
        self.offset..self.offset + self.ndof
    }
}

/// The global mass, damping and stiffness matrices of a multi-supported system.
///
/// Sign convention (MODEL.md §1): the diagonal block `(s, s)` of `k` is `K_ss`, which holds
/// every mount touching body `s`; an off-diagonal block `(s, b)` of `k` is `-K_sb`, because
/// the coupling term `K_sb q_b` of eq 15 stands on the right-hand side with a plus sign.
/// The same holds for `c`. So `M q̈ + C q̇ + K q = F` with these global matrices.
#[derive(Debug, Clone, PartialEq)]
pub struct Assembly {
    /// The bodies in the order of their coordinates in `q`.
    pub bodies: Vec<BodyBlock>,
    /// Global mass matrix `M = blockdiag(M_b)`.
    pub m: DMatrix<f64>,
    /// Global damping matrix `C`.
    pub c: DMatrix<f64>,
    /// Global stiffness matrix `K`.
    pub k: DMatrix<f64>,
}

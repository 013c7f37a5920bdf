//! Errors of the analyses.

use covib_coupling::CouplingError;

/// An analysis of a built system failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The mass matrix is not positive definite.
    #[error("the mass matrix is not positive definite")]
    MassNotPositiveDefinite,
    /// A zero-frequency mode: these coordinates are not held by any mount.
    #[error(
        "the system has a zero-frequency (free) mode: nothing holds {}; add a mount that \
         holds it, or drop the DOF from the body's `dofs`",
        coordinates.join(", ")
    )]
    FreeMode {
        /// The coordinates (`body.dof`) the free mode moves.
        coordinates: Vec<String>,
        /// Its `ω²` (zero up to round-off).
        omega_squared: f64,
    },
    /// The system could not be assembled.
    #[error("the system cannot be assembled: {0}")]
    Assembly(String),
    /// A coupling analysis was asked of a system without a `[coupling]` section.
    #[error("the system has no [coupling] section: name a base and its subsystems to get γ and λ")]
    NoCoupling,
    /// The coupling algebra failed.
    #[error(transparent)]
    Coupling(#[from] CouplingError),
}

/// `Result` with [`AnalysisError`].
pub type Result<T> = std::result::Result<T, AnalysisError>;

//! The crate's error type.

use covib_system::{Problems, SystemError};

/// Errors of `covib-vehicle`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VehicleError {
    /// A parameter name or value is invalid (every problem listed).
    #[error(transparent)]
    Params(#[from] Problems),
    /// The truck could not be built or analysed at these values.
    #[error(transparent)]
    System(#[from] SystemError),
}

impl From<covib_coupling::CouplingError> for VehicleError {
    fn from(e: covib_coupling::CouplingError) -> Self {
        VehicleError::System(e.into())
    }
}

/// `Result` with [`VehicleError`].
pub type Result<T> = std::result::Result<T, VehicleError>;

//! covib-coupling (docs to come)
#![warn(missing_docs)]

mod analyzer;
mod bartels_stewart;
mod complex_lu;
mod error;
mod layout;
mod lyapunov;
mod modes;
pub mod schur;
mod state_space;
mod symmetric;
mod transfer;

pub use analyzer::{Analyzer, Coefficients, analyze};
pub use error::{CouplingError, Result};
pub use lyapunov::{
    LyapunovWorkspace, RESIDUAL_FACTOR, inspection_matrix, inspection_norm, spectral_norm_spd,
};
pub use modes::Mode;
pub use state_space::{StateBody, StateSpace};
pub use transfer::BasisTransfer;

//! The three-axle truck of Zhang, Guo, Lin & Wang (2015), §2.4 and Table 1.
//!
//! Work in progress (issue 4): the parameter registry is here; the assembly and the
//! coupling analysis follow.
#![warn(missing_docs)]

mod error;
mod params;
pub mod registry;

pub use error::{ParamError, Result, VehicleError};
pub use params::Params;
pub use registry::{ParamSpec, Quantity, REGISTRY, Role};

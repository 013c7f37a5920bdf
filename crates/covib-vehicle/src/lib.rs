//! The three-axle truck of Zhang, Guo, Lin & Wang (2015), §2.4 and Table 1.
//!
//! Work in progress (issue 4): the parameter registry, the layout and the assembly are
//! here; the coupling analysis follows.
#![warn(missing_docs)]

pub mod analysis;
mod error;
pub mod layout;
mod params;
pub mod registry;
pub mod sweep;
pub mod truck;

pub use analysis::{Analysis, TruckAnalyzer, TruckCoefficients, analyze};
pub use error::{ParamError, Result, VehicleError};
pub use layout::{BodyId, Element, Layout};
pub use params::Params;
pub use registry::{ParamSpec, Quantity, REGISTRY, Role};
pub use sweep::{Curve, FIGURE_GROUPS, FigureGroup, Sweep, SweepPoint, sweep};

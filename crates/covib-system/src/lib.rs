//! System description files (placeholder docs, written below).
#![warn(missing_docs)]

mod analysis;
mod build;
mod error;
mod expr;
mod model;
mod modes;
mod params;
mod problem;
mod read;
mod statics;
mod sweep;
mod tree;

pub use analysis::{Analysis, CouplingAnalysis, CouplingRunner, SystemError};
pub use build::{BodyValues, Evaluated, MountValues};
pub use error::AnalysisError;
pub use expr::{Expr, ExprError, Function};
pub use model::{
    BodyDef, CouplingDef, EndDef, Field, InertiaDef, MountDef, PointDef, SubsystemDef, SystemModel,
    WheelTrack,
};
pub use modes::{
    FREE_MODE_RTOL, NormalMode, complex_energy_shares, damped_modes, energy_distribution,
    normal_modes,
};
pub use params::{Overrides, Parameter, Parameters, Quantity, Role};
pub use problem::{Problem, Problems, closest};
pub use read::{dof_name, read};
pub use statics::{GRAVITY, MountLoad, Static, offsets, static_deflection};
pub use sweep::{Sweep, SweepPoint};
pub use tree::{Format, Position};

//! covib-road (work in progress).
#![warn(missing_docs)]

mod class;
mod error;
mod harmonic;
mod newmark;
mod psd;
mod ride;
mod road;
mod truck;
mod weighting;

pub use class::{N0, RoadClass, RoadSpectrum};
pub use error::{Result, RoadError};
pub use harmonic::{HarmonicPlan, eval_direct};
pub use newmark::{Newmark, NewmarkParams};
pub use psd::{Psd, welch};
pub use ride::{DEFAULT_SETTLING, FD_INTERVALS, FrequencyDomainRms, OutputSummary, Output, RideConfig, RideResponse, RideSummary, TruckIntegrator, TyreInputs, frequency_domain_rms, integrate, simulate, track_response};
pub use road::{MAX_COMPONENTS, MAX_SAMPLES, Profile, Road, RoadSpec, Sampler, Track};
pub use truck::{AXLE_Z, CAB_Z, CARRIAGE_Z, CHASSIS_Z, DOF_NAMES, Mat15, NDOF, Tyre, TruckModel, Vec15};
pub use weighting::{W_K, Weighting};

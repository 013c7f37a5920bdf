//! covib-road (work in progress).
#![warn(missing_docs)]

mod class;
mod error;
mod harmonic;
mod newmark;
mod psd;
mod road;
mod weighting;

pub use class::{N0, RoadClass, RoadSpectrum};
pub use error::{Result, RoadError};
pub use harmonic::{HarmonicPlan, eval_direct};
pub use newmark::{Newmark, NewmarkParams};
pub use psd::{Psd, welch};
pub use road::{MAX_COMPONENTS, MAX_SAMPLES, Profile, Road, RoadSpec, Sampler, Track};
pub use weighting::{W_K, Weighting};

//! covib-doe (docs to be written).
#![warn(missing_docs)]

mod bpnn;
mod contribution;
mod error;
mod interval;
mod lhs;
mod mapminmax;
mod mlp;
mod quadratic;
mod split;
pub mod study;
mod trainlm;

pub use bpnn::{BpnnConfig, Split, TrainedNet, train_bpnn};
pub use contribution::{contributions, ranks};
pub use error::{DoeError, Result};
pub use interval::Interval;
pub use lhs::{Design, MaximinReport, latin_hypercube, maximin_improve};
pub use mapminmax::MinMax;
pub use mlp::{Mlp, n_weights};
pub use quadratic::{
    HeldOut, QuadraticOptions, QuadraticSurface, fit_quadratic, n_quadratic_terms,
    quadratic_features,
};
pub use trainlm::{LmParams, StopReason, TrainReport};

//! covib-doe (docs to be written).
#![warn(missing_docs)]

mod contribution;
mod error;
mod interval;
mod lhs;
mod quadratic;
mod split;

pub use contribution::{contributions, ranks};
pub use error::{DoeError, Result};
pub use interval::Interval;
pub use lhs::{Design, MaximinReport, latin_hypercube, maximin_improve};
pub use quadratic::{
    HeldOut, QuadraticOptions, QuadraticSurface, fit_quadratic, n_quadratic_terms,
    quadratic_features,
};

//! Generic multi-supported mount model (paper §2.1, eqs 1-15).
//!
//! Work in progress: see issue 2.

mod assembly;

pub use assembly::{Assembly, BodyBlock};

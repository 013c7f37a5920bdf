//! Design studies of any system described in a file (paper §4.2-4.4, §4.8; docs/MODEL.md
//! §5): the generic design-of-experiments pieces of `covib-doe` applied to the coupling
//! analysis of a `covib-system` model.
//!
//! - The study space is every parameter with `study = true`, uniform on its `bounds`
//!   ([`StudySpace`]).
//! - [`sample`]: a seeded Latin hypercube over the space and, per design, `γ_i` and `λ_i`
//!   of every subsystem of the `[coupling]` section (the fast path of `covib-coupling`), in
//!   parallel; the same seed gives the same numbers for any number of threads.
//! - [`contribution_study`]: a full quadratic surface of each `γ_i` over the scaled
//!   variables `u ∈ [−1, 1]`, and each variable's contribution
//!   `C_i = (|b_i| + |b_ii| + ½ Σ_{j≠i} |b_ij|) / Σ |b| × 100 %` (docs/MODEL.md §5 choice).
//!   The contributions come from a fit on all samples, as the paper's; the held-out error
//!   from a separate fit on 80 % of them.
//! - [`attenuation_network`]: the paper's BPNN from all `γ` to all `λ` (2-10-2 for the
//!   truck), trained by Levenberg-Marquardt as MATLAB's `trainlm`.
//!
//! # Example
//!
//! ```
//! use covib_study::{StudyConfig, sample};
//!
//! let truck = covib_vehicle::model();
//! let s = sample(truck, &truck.parameters.baseline(), &StudyConfig { samples: 8, seed: 1 }, &|_| {})?;
//! assert_eq!(s.responses, ["gamma_cab", "gamma_car", "lambda_cab", "lambda_car"]);
//! assert_eq!(s.len(), 8);
//! # Ok::<(), covib_study::StudyError>(())
//! ```
#![warn(missing_docs)]

mod contributions;
mod error;
mod network;
mod sample;
mod space;

pub use contributions::{ContributionRow, ContributionStudy, contribution_study};
pub use error::{Result, StudyError};
pub use network::attenuation_network;
pub use sample::{StudyConfig, StudySamples, sample};
pub use space::StudySpace;

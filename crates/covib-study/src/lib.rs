//! Design studies of any system described in a file (paper §4.2-4.4, §4.8; docs/MODEL.md
//! §5): the generic design-of-experiments pieces of `covib-doe` applied to the coupling
//! analysis of a `covib-system` model.
//!
//! - The study space is every parameter with `study = true`, uniform on its `bounds`
//!   ([`StudySpace`]).
//! - [`sample()`]: a seeded Latin hypercube over the space and, per design, `γ_i` and `λ_i`
//!   of every subsystem of the `[coupling]` section (the fast path of `covib-coupling`), in
//!   parallel; the same seed gives the same numbers for any number of threads.
//! - [`contribution_study`]: a full quadratic surface of each `γ_i` over the scaled
//!   variables `u ∈ [−1, 1]`, and each variable's contribution
//!   `C_i = (|b_i| + |b_ii| + ½ Σ_{j≠i} |b_ij|) / Σ |b| × 100 %` (docs/MODEL.md §5 choice).
//!   The contributions come from a fit on all samples, as the paper's; the held-out error
//!   from a separate fit on 80 % of them.
//! - [`attenuation_network`]: the paper's BPNN from all `γ` to all `λ` (2-10-2 for the
//!   truck), trained by Levenberg-Marquardt as MATLAB's `trainlm`.
//! - [`sensitivity()`]: variance-based (Sobol) indices of every `γ_i` and `λ_i` over the
//!   space, from covib-doe's Saltelli design: first order
//!   `S1_i = (1/N) Σ_j f(B)_j (f(A_B^(i))_j − f(A)_j) / V` (Saltelli et al. 2010) and total
//!   `ST_i = (1/2N) Σ_j (f(A)_j − f(A_B^(i))_j)² / V` (Jansen 1999), with bootstrap
//!   intervals; `N (d + 2)` coupling analyses for base size `N`.
//! - [`optimize()`]: NSGA-II over the space on any outputs ([`OutputSet`]: every `γ_i`,
//!   `λ_i` and the normal-mode frequencies `f1, f2, …`), minimized or maximized, with
//!   constraints `OUT <= V` and `OUT >= V` by constrained domination; the Pareto front
//!   and its hypervolume against a stated reference point.
//! - [`Shard`]: shard `K` of `N` of a design is a contiguous range of its rows
//!   ([`sample_rows`], [`evaluate_saltelli`]); concatenated, the shards' rows are the
//!   single run's, bit for bit, so a merged study writes the same files.
//! - [`charts`]: the SVG charts of the indices and of a front.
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

pub mod charts;
mod contributions;
mod error;
mod evaluate;
mod network;
mod optimize;
mod outputs;
mod sample;
mod sensitivity;
mod shard;
mod space;

pub use contributions::{ContributionRow, ContributionStudy, contribution_study};
pub use error::{Result, StudyError};
pub use network::attenuation_network;
pub use optimize::{Constraint, Goals, Objective, Optimum, Relation, Sense, optimize};
pub use outputs::{Output, OutputSet};
pub use sample::{
    OnRows, StudyConfig, StudySamples, csv_header, csv_rows, design, sample, sample_rows,
    sample_streaming,
};
pub use sensitivity::{
    Sensitivity, SensitivityConfig, evaluate_saltelli, saltelli_design, sensitivity, sobol,
};
pub use shard::{Shard, parse_rows_csv, rows_csv, rows_header, shard_range};
pub use space::StudySpace;

/// The seed of every covib command (`--seed`) and of `cargo xtask reproduce` unless told
/// otherwise: one default, so that a number in the report is the number a user gets from
/// the command line without a `--seed`.
pub const DEFAULT_SEED: u64 = 1;

//! System description files: any multi-supported system read from a TOML or JSON file,
//! built on `covib-mount`, and analysed with `covib-coupling` (docs/SYSTEM.md is the format).
//!
//! A file describes rigid bodies (mass, CoG, inertia tensor, kept DOFs), mounts between them
//! or to the ground (a joint point, principal stiffness and damping along axes given by
//! z-x-z Euler angles in degrees, optionally a lever end over several bodies and a road
//! input), response points and a `[coupling]` set. Every number may be an expression over
//! the file's `[parameters]`, compiled once ([`Expr`]) so that a study evaluates thousands of
//! designs without reading text again. [`read()`] checks the whole file and reports every
//! problem at once, each with its line and column where the format gives them.
//!
//! # From the file to the model (paper §2.1, eqs 1-15)
//!
//! Positions in the file are global (`x` forward, `y` left, `z` up); a mount point relative to
//! a body is `r = at − cg`, and a mount deforms by
//!
//! ```text
//! Δ = Σ_from w_j E(r_j) q_j − Σ_to w_j E(r_j) q_j                 (eq 7; w = 1 for a plain end)
//! ```
//!
//! with `E(r)` the displacement transform of eqs 5-6 restricted to each body's DOFs and
//! `K_g = T K_M Tᵀ` (eqs 8-13) for the mount's axes `T = R_z(ψ) R_x(θ) R_z(φ)` (eq 11).
//! [`SystemModel::evaluate`] turns every field into a number at given parameter values and
//! checks the rules that hold for any values; [`SystemModel::mount_system`] builds the
//! whole `covib-mount` system, [`SystemModel::system_of`] the system of some bodies with
//! the others held fixed (a mount to a held body acts as a mount to the ground at the same
//! point), and [`SystemModel::coupling_assembly`] the coupling set's assembly with one block
//! per group (base, then each subsystem).
//!
//! # What every system gets ([`SystemModel::analyze`])
//!
//! - Undamped normal modes of the whole system, `K φ = ω² M φ`, ascending, with the
//!   kinetic-energy distribution `E_kj = 100 φ_kj (M φ_j)_k / (φ_jᵀ M φ_j)` % ([`normal_modes`]);
//!   a zero-frequency mode is an error naming the coordinates nothing holds.
//! - Damped modes: the eigenvalues of `[−M⁻¹C, −M⁻¹K; I, 0]` ([`damped_modes`]); when the
//!   coupling set holds every body, these are the modes of `D_coupled` (the same matrix with
//!   its states in another order), which are then computed once.
//! - The static deflection under gravity `g = 9.80665 m/s²` along `−z`, and every mount's
//!   deformation `Δ` in its own axes and force `K_M Δ` ([`static_deflection`]).
//! - With `[coupling]`: `γ_i = ‖A_i‖_F / ‖D_coupled‖_F` (eq 26) and
//!   `λ_i = ‖H(D_coupled)‖₂ / ‖H(D_coupled − A_i)‖₂` (eqs 27-30) for every subsystem, and the
//!   modes of `D_coupled` (γ and the modes from `covib-coupling`'s `StateSpace`, λ by its
//!   fast path, the numbers [`CouplingRunner::coefficients`] gives); a coupling set that is
//!   not stable keeps γ and its modes, with λ's reason instead of λ. [`CouplingRunner`] is the
//!   fast path for studies, [`SystemModel::sweep`] the paper's one-at-a-time sweeps.
//!
//! # Choices
//!
//! - The mount point is one global point for both ends (docs/SYSTEM.md); lever weights need not
//!   sum to one, but only then does a common rigid motion leave the lever mount undeformed.
//! - A free mode is judged by `ω² ≤ 1e-10 · max ω²` ([`FREE_MODE_RTOL`]).
//! - A parameter's `quantity` (length, mass, inertia, stiffness, damping, coordinate, angle)
//!   decides what `--config` may set it to; the file's own values are checked as they enter
//!   the model (a mass `> 0`, a stiffness `>= 0`, an inertia positive definite on the kept
//!   rotations).
//!
//! # Example: a machine on four springs on a frame on four isolators
//!
//! ```
//! use covib_system::{Format, read};
//!
//! let text = r#"
//! [parameters]
//! k = { value = 6.0e5, quantity = "stiffness" }
//!
//! [coupling]
//! base = "frame"
//! subsystems = { machine = ["machine"] }
//!
//! [[body]]
//! name = "machine"
//! mass = 400
//! cg = [0, 0, 0.9]
//! inertia = [40, 60, 70]
//!
//! [[body]]
//! name = "frame"
//! mass = 1500
//! cg = [0, 0, 0.3]
//! inertia = [300, 500, 700]
//! "#;
//! let mut text = text.to_string();
//! let corners = [(0.5, 0.35), (0.5, -0.35), (-0.5, 0.35), (-0.5, -0.35)];
//! for (i, (x, y)) in corners.iter().enumerate() {
//!     let (xl, yl) = (1.8 * x, 1.7 * y);
//!     text += &format!(
//!         r#"
//! [[mount]]
//! name = "upper_{i}"
//! from = "machine"
//! to = "frame"
//! at = [{x}, {y}, 0.6]
//! stiffness = ["k / 3", "k / 3", "k"]
//! damping = [300, 300, 900]
//!
//! [[mount]]
//! name = "lower_{i}"
//! from = "frame"
//! to = "ground"
//! at = [{xl}, {yl}, 0]
//! stiffness = [3e5, 3e5, 1e6]
//! damping = [1500, 1500, 4000]
//! "#
//!     );
//! }
//! let model = read(&text, Format::Toml, "two_stage.toml")?;
//! let a = model.analyze(&model.parameters.baseline())?;
//! assert_eq!(a.normal_modes.len(), 12);
//! for mode in &a.normal_modes {
//!     assert!((mode.energy_pct.iter().sum::<f64>() - 100.0).abs() < 1e-9);
//! }
//! let c = a.coupling.unwrap();
//! assert!(c.gamma[0] > 0.0 && c.lambda.unwrap()[0] > 0.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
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
/// γ and λ of one design, as [`CouplingRunner`] gives them (`covib-coupling`'s type).
pub use covib_coupling::Coefficients;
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

//! The three-axle truck of Zhang, Guo, Lin & Wang (2015), §2.4 and Table 1, as data.
//!
//! The truck is the system description file `examples/systems/truck.toml`, embedded here
//! with `include_str!` ([`TRUCK_TOML`]) and read once by `covib-system` ([`model`]). No
//! position, mass or stiffness of the truck is written in code: this crate gives the file a
//! typed face for the paper's reproduction (the cab and carriage coefficients by name, the
//! parameter values by name, the paper's figure groups), and everything else is the generic
//! machinery of `covib-system`.
//!
//! # The model (paper §2.4, eqs 31-62; docs/MODEL.md §3)
//!
//! Three rigid bodies with bounce, roll and pitch `q = (z, α, β)` at their CoGs: the
//! chassis (the basis `B`), the cab (`S1`) and the carriage (`S2`); for the ride also three
//! axles with bounce and roll on six tyres. Axes: `x` forward, `y` left, `z` up, origin at
//! the chassis CoG. Every mount, suspension and tyre is vertical. For the coupling analysis
//! the axles are held, so the chassis stands on the ground through its four suspensions
//! (the paper's eq 37: `K_cha = E_susᵀK_susE_sus + E_cha,cabᵀK_cabE_cha,cab +
//! E_cha,carᵀK_carE_cha,car`).
//!
//! | element | index | position | relative to |
//! |---|---|---|---|
//! | suspension | 1, 2 (front left, right) | `( l1, ±l3)` | chassis CoG |
//! | suspension | 3, 4 (rear left, right) | `(−l2, ±l4)` | chassis CoG |
//! | cab CoG | | `( l5, 0)` | chassis CoG |
//! | cab mount | 1, 2 (front) | `( l11, ±l13)` | cab CoG |
//! | cab mount | 3, 4 (rear) | `(−l12, ±l14)` | cab CoG |
//! | carriage CoG | | `(−l6, 0)` | chassis CoG |
//! | carriage mount | 1, 2 (front) | `( l23, ±l25)` | carriage CoG |
//! | carriage mount | 3, 4 (middle front) | `( l21, ±l26)` | carriage CoG |
//! | carriage mount | 5, 6 (middle rear) | `(−l22, ±l27)` | carriage CoG |
//! | carriage mount | 7, 8 (rear) | `(−l24, ±l28)` | carriage CoG |
//!
//! ```text
//! γ_i = ‖A_i‖_F / ‖D_coupled‖_F                                        (eq 26)
//! λ_i = ‖H(D_coupled)‖₂ / ‖H(D_coupled − A_i)‖₂,  DᵀH + HD + I = 0    (eqs 28-29)
//! ```
//!
//! # Modelling choices (docs/MODEL.md; they matter when comparing with the paper)
//!
//! - **Length numbering.** The names follow Table 1. The paper's eqs 38-50 number the same
//!   lengths differently: eq `l15`→`l5`, `l20`→`l6`, `l16`→`l23`, `l17`→`l24`, `l18`→`l25`,
//!   eq `l23`→`l26`, eq `l24`→`l27`, `l19`→`l28`. The paper's Table 2 uses the equation
//!   numbering. The assignment of `l25..l28` to the four carriage mount pairs, front to rear,
//!   is a choice.
//! - **Baseline = midpoint.** Table 1 gives ranges of ±10 %; the baseline is their midpoint.
//! - **Assumed values.** The paper uses but never gives the chassis mass and inertias and the
//!   suspension damping: `m_cha = 3500 kg`, `ix_cha = 800 kg m²`, `iy_cha = 20000 kg m²`,
//!   `c_sus1,2 = 12000 N s/m`, `c_sus3,4 = 24000 N s/m` (role `assumed`). The ride model's
//!   axle, tyre and tandem values are assumed too (role `ride-assumed`); the rear
//!   suspensions act on a massless balance beam moving with the mean of the middle and rear
//!   axles.
//! - **55 study variables.** The paper's §4.7 (Fig 14) and Table 2 vary chassis inertia although
//!   its 52 design variables leave it out, so the study treats `m_cha, ix_cha, iy_cha` as
//!   design variables too (±10 %): 55 in all. This changes the denominator of every
//!   contribution.
//! - **λ as written.** Eq 28 is kept as printed, although the paper's prose calls a high λ
//!   good and says λ lies in 0..1: `‖H‖₂` is the worst-case `∫‖x‖² dt` over unit initial
//!   states, so λ > 1 means the coupling raises the response.
//! - **Units.** SI throughout, radians for angles, states unscaled: γ and λ depend on units.
//!
//! # Example
//!
//! ```
//! use covib_vehicle::{Params, analyze};
//!
//! let mut p = Params::baseline();
//! let base = analyze(&p)?.coefficients;
//! assert!(base.gamma_car > 10.0 * base.gamma_cab); // paper §4.5
//!
//! p.set("l11", 1.1 * p["l11"])?; // move the front cab mounts forward by 10 %
//! let moved = analyze(&p)?.coefficients;
//! assert!(moved.gamma_cab > base.gamma_cab); // paper Fig 5
//! # Ok::<(), covib_vehicle::VehicleError>(())
//! ```
#![warn(missing_docs)]

pub mod analysis;
mod error;
mod figures;
mod params;
pub mod registry;
pub mod truck;

pub use analysis::{Analysis, TruckAnalyzer, TruckCoefficients, analyze};
pub use error::{Result, VehicleError};
pub use figures::{Curve, FIGURE_GROUPS, FigureGroup};
pub use params::Params;

use std::sync::OnceLock;

use covib_system::{Format, SystemModel};

/// The truck's system description file, `examples/systems/truck.toml`, as embedded.
pub const TRUCK_TOML: &str = include_str!("../../../examples/systems/truck.toml");

/// The name the embedded truck goes by in messages.
pub const ORIGIN: &str = "examples/systems/truck.toml";

/// The truck, read from [`TRUCK_TOML`] once.
///
/// # Panics
/// If the embedded file does not read (the test suite reads it, so a release cannot ship
/// with a broken file).
pub fn model() -> &'static SystemModel {
    static MODEL: OnceLock<SystemModel> = OnceLock::new();
    MODEL.get_or_init(
        || match covib_system::read(TRUCK_TOML, Format::Toml, ORIGIN) {
            Ok(m) => m,
            Err(e) => panic!("the embedded truck does not read:\n{e}"),
        },
    )
}

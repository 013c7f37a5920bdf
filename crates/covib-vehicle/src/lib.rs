//! The three-axle truck of Zhang, Guo, Lin & Wang (2015), §2.4 and Table 1, built on
//! [`covib_mount`] and analysed with [`covib_coupling`].
//!
//! # The model (paper §2.4, eqs 31-62; MODEL.md §3)
//!
//! Three rigid bodies, each with bounce, roll and pitch `q = (z, α, β)` at its CoG:
//! the chassis (the basis `B`), the cab (`S1`) and the carriage (`S2`). Axes: `x` forward,
//! `y` left, `z` up, origin at the chassis CoG. Every mount and suspension is a vertical
//! spring-damper; for the coupling analysis the chassis stands on the ground through four
//! suspensions. A vertical element at plan point `(x, y)` relative to a body's CoG has the
//! displacement row `e = (1, y, −x)` (eqs 38-40, 45, 50), and adds `k eᵀe` to that body's
//! stiffness block.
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
//! Odd index = left (`+y`), even = right. The chassis block holds every element touching
//! it (eq 37: `K_cha = E_susᵀK_susE_sus + E_cha,cabᵀK_cabE_cha,cab + E_cha,carᵀK_carE_cha,car`).
//! The state space (eqs 58-62) has states `(ż, α̇, β̇, z, α, β)` per body in the order
//! chassis, cab, carriage; coupling 1 is chassis-cab, coupling 2 chassis-carriage, and
//!
//! ```text
//! γ_i = ‖A_i‖_F / ‖D_coupled‖_F                                        (eq 26)
//! λ_i = ‖H(D_coupled)‖₂ / ‖H(D_coupled − A_i)‖₂,  DᵀH + HD + I = 0    (eqs 28-29)
//! ```
//!
//! # Modelling choices (from MODEL.md; they matter when comparing with the paper)
//!
//! - **Length numbering.** The names follow Table 1. The paper's eqs 38-50 number the same
//!   lengths differently: eq `l15`→`l5`, `l20`→`l6`, `l16`→`l23`, `l17`→`l24`, `l18`→`l25`,
//!   eq `l23`→`l26`, eq `l24`→`l27`, `l19`→`l28`. The paper's Table 2 uses the equation
//!   numbering. The assignment of `l25..l28` to the four carriage mount pairs, front to rear,
//!   is a choice.
//! - **Baseline = midpoint.** Table 1 gives ranges of ±10 %; the baseline is their midpoint.
//! - **Assumed values.** The paper uses but never gives the chassis mass and inertias and the
//!   suspension damping: `m_cha = 3500 kg`, `ix_cha = 800 kg m²`, `iy_cha = 20000 kg m²`,
//!   `c_sus1,2 = 12000 N s/m`, `c_sus3,4 = 24000 N s/m` (role [`Role::Assumed`]). The
//!   15-DOF ride model's axle, tyre and tandem values are assumed too
//!   ([`Role::RideAssumed`]).
//! - **55 study variables.** The paper's §4.7 (Fig 14) and Table 2 vary chassis inertia although
//!   its 52 design variables leave it out, so the study treats `m_cha, ix_cha, iy_cha` as
//!   design variables too (±10 %): 55 in all. This changes the denominator of every
//!   contribution.
//! - **λ as written.** Eq 28 is kept as printed, although the paper's prose calls a high λ
//!   good and says λ lies in 0..1: `‖H‖₂` is the worst-case `∫‖x‖² dt` over unit initial
//!   states, so λ > 1 means the coupling raises the response. In `D_coupled − A_i` the mounts
//!   of coupling `i` stay in both bodies' own blocks, as springs to a fixed base.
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
pub mod layout;
mod params;
pub mod registry;
pub mod sweep;
pub mod truck;

pub use analysis::{Analysis, TruckAnalyzer, TruckCoefficients, analyze};
pub use error::{ParamError, Result, VehicleError};
pub use layout::{BodyId, Element, Layout};
pub use params::Params;
pub use registry::{ParamSpec, Quantity, REGISTRY, Role};
pub use sweep::{Curve, FIGURE_GROUPS, FigureGroup, Sweep, SweepPoint, sweep};

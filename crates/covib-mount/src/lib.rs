//! Generic multi-supported mount model (paper §2.1, eqs 1-15; docs/MODEL.md §1).
//!
//! A system is a set of rigid [`Body`]s joined by [`Mount`]s (spring-damper elements) to
//! each other or to the fixed ground. This crate builds the bodies' mass matrices, the
//! mounts' global stiffness and damping, and assembles the second-order equations of
//! motion `M q̈ + C q̇ + K q = F` of the whole [`System`] into an [`Assembly`].
//!
//! # Coordinates and displacement transform (eqs 1-7)
//!
//! Body `b` has coordinates `q_b = (x, y, z, α, β, γ)` at its centre of gravity (CoG):
//! translations, then small rotations about x, y, z. It may keep any non-empty subset
//! ([`Dof`], [`DofSet`]); kept DOFs are always ordered canonically. Its mass matrix is
//! `M_b = diag(m, m, m, I)` restricted to the kept DOFs, `I` the 3x3 inertia tensor about
//! the CoG. A point `r = (r_x, r_y, r_z)` relative to the CoG moves by `u = E(r) q_b =
//! t + θ × r` (eqs 5-6):
//!
//! ```text
//!         | 1 0 0   0    r_z  -r_y |
//! E(r) =  | 0 1 0  -r_z  0     r_x |
//!         | 0 0 1   r_y -r_x   0   |
//! ```
//!
//! restricted to the kept DOF columns ([`displacement_transform`]); for `(z, α, β)` the
//! vertical row is `(1, r_y, −r_x)`. A mount joining point `r_s` of body `s` to point `r_b`
//! of body `b` deforms by
//!
//! ```text
//! Δ = E_s q_s − E_b q_b                                              (eq 7)
//! ```
//!
//! with `E_b q_b = 0` for a mount to the ground.
//!
//! # Mount stiffness and damping (eqs 8-13)
//!
//! A mount has principal stiffness `K_M = diag(k_x, k_y, k_z)` (eq 8) and damping
//! `C_M = diag(c_x, c_y, c_z)` (eq 9) along its local axes. The local axes follow from
//! z-x-z Euler angles, precession `ψ`, nutation `θ`, rotation `φ` (eq 11, [`Orientation`]):
//!
//! ```text
//! T = R_z(ψ) R_x(θ) R_z(φ),   R_z(a) = | cos a  −sin a  0 |,  R_x(a) = | 1    0       0    |
//!                                      | sin a   cos a  0 |            | 0  cos a  −sin a  |
//!                                      |   0       0    1 |            | 0  sin a   cos a  |
//! ```
//!
//! `T` maps local to global axes (its columns are the local axes), and
//!
//! ```text
//! K_g = T K_M Tᵀ,   C_g = T C_M Tᵀ                                   (eqs 10-13)
//! ```
//!
//! (the paper writes the transpose pair the other way round, with its `T` global-to-local:
//! the same matrices).
//!
//! # Equations of motion (eqs 14-15) and the sign convention
//!
//! Each mount adds `K_ss += E_sᵀ K_g E_s`, `K_bb += E_bᵀ K_g E_b`, `K_sb += E_sᵀ K_g E_b`,
//! `K_bs += E_bᵀ K_g E_s`, and the same with `C_g` for `C`. Then, for every body `s`,
//!
//! ```text
//! M_s q̈_s + C_ss q̇_s + K_ss q_s = F_s + Σ_b (C_sb q̇_b + K_sb q_b)     (eqs 14-15)
//! ```
//!
//! summed over the bodies `b` joined to `s`. `K_ss` holds *every* mount touching `s`,
//! including mounts to other bodies. The couplings stand on the right-hand side with a plus
//! sign, so in the global matrices of [`Assembly`] (`M q̈ + C q̇ + K q = F`) the diagonal
//! block `(s, s)` is `K_ss` and the off-diagonal block `(s, b)` is `−K_sb`.
//! [`Assembly::stiffness_block`] and [`Assembly::damping_block`] return the blocks with the
//! paper's sign.
//!
//! # Choices
//!
//! - Kept DOFs are ordered canonically `x, y, z, α, β, γ` whatever order they are listed in.
//! - Choice: the inertia tensor must be finite and symmetric, but only its restriction to
//!   the kept rotations must be positive definite (docs/MODEL.md restricts `I` to the kept DOFs),
//!   so a `(z, α, β)` body may leave `I_z` at zero.
//! - A body's global CoG position ([`Body::at`]) is optional and does not enter the
//!   assembly: attachment points are relative to each body's CoG (eq 6). It serves
//!   [`System::rigid_motion`].
//!
//! # Re-evaluating a built system
//!
//! A design study assembles one system at thousands of parameter values. Instead of
//! building it again each time, [`System::set_body_numbers`] and
//! [`System::set_mount_numbers`] give a built system new numbers (masses, inertia tensors,
//! positions, orientations, rates, attachment points, lever weights), checked by the same
//! rules as [`Body::new`] and [`Mount::new`], and [`System::assemble_into`] assembles into
//! an earlier [`Assembly`]'s matrices. The result is bit for bit the assembly of a system
//! built with those numbers.
//!
//! # Example: a body on four vertical springs
//!
//! ```
//! use covib_mount::{Body, Dof, End, Mount, System};
//!
//! # fn main() -> covib_mount::Result<()> {
//! let mut sys = System::new();
//! // Bounce, roll and pitch only, as the vehicle bodies; I_z is unused and may be zero.
//! let dofs = [Dof::Z, Dof::Alpha, Dof::Beta];
//! sys.add_body(Body::with_principal_inertia("plate", 100.0, [8.0, 20.0, 0.0], &dofs)?)?;
//! let (a, b, k, c) = (1.5, 0.5, 1.0e4, 1.0e2);
//! for (i, (x, y)) in [(a, b), (a, -b), (-a, b), (-a, -b)].into_iter().enumerate() {
//!     let spring = End::body("plate", [x, y, 0.0]);
//!     sys.add_mount(Mount::vertical(format!("spring{i}"), spring, End::ground(), k, c)?)?;
//! }
//! let asm = sys.assemble()?;
//! println!("K = {}", asm.k);
//! // Bounce Σk, roll Σk y², pitch Σk x², no cross terms for a symmetric layout.
//! assert_eq!(asm.k[(0, 0)], 4.0 * k);
//! assert_eq!(asm.k[(1, 1)], 4.0 * k * b * b);
//! assert_eq!(asm.k[(2, 2)], 4.0 * k * a * a);
//! assert_eq!(asm.k[(0, 2)], 0.0);
//! assert_eq!(asm.c[(0, 0)], 4.0 * c);
//! # Ok(())
//! # }
//! ```
#![warn(missing_docs)]

mod assembly;
mod body;
mod dof;
mod error;
mod mount;
mod orientation;
mod system;
mod transform;

pub use assembly::{Assembly, BodyBlock};
pub use body::Body;
pub use dof::{Dof, DofSet};
pub use error::{Error, Result};
pub use mount::{End, LeverPart, Mount};
pub use orientation::Orientation;
pub use system::System;
pub use transform::{
    displacement_transform, displacement_transform_full, displacement_transform_set,
};

//! State-space coupling algebra of a multi-supported system: state and interaction
//! matrices, coupling and attenuation coefficients, the Lyapunov inspection matrix,
//! transfer functions and modes (Zhang, Guo, Lin & Wang 2015, §2.2-2.3 and §2.4(4)-(5);
//! docs/MODEL.md §2).
//!
//! # Model
//!
//! The input is a [`covib_mount::Assembly`], `M q̈ + C q̇ + K q = F`, whose diagonal block
//! `(s, s)` of `K` is `K_ss` (every mount touching body `s`) and whose off-diagonal block
//! `(s, b)` is `−K_sb` (likewise `C`). One body is the *basis* `B`, the others are *sprung*
//! bodies `S_i`; coupling `i` is the pair `(B, S_i)`.
//!
//! - States per body `Q_b = (q̇_b, q_b)`, velocities first (eq 16); the state vector lists
//!   the basis first, then the sprung bodies in the order given (eq 22).
//! - State matrix (eqs 18-19): `D_b = [ −M_b⁻¹C_bb , −M_b⁻¹K_bb ; I , 0 ]`.
//! - Interaction matrix (eqs 20-21): `A_rs = [ M_r⁻¹C_rs , M_r⁻¹K_rs ; 0 , 0 ]`, with the
//!   paper-sign coupling blocks `C_rs = −C(r, s)`, `K_rs = −K(r, s)` of the global matrices.
//! - `A_i` holds `A_{Si,B}` in block `(S_i, B)` and `A_{B,Si}` in block `(B, S_i)` (eq 25);
//!   `D_uncoupled = blockdiag(D_b)` (eq 24); `D_coupled` is the first-order form of the whole
//!   system, exactly `[ −M⁻¹C , −M⁻¹K ; I , 0 ]` after reordering the states: eq 23's
//!   `D_uncoupled + Σ_i A_i`, plus the blocks `A_rs` between two sprung bodies that
//!   interact (see "Interactions between sprung bodies").
//! - Coupling coefficient (eq 26): `γ_i = ‖A_i‖_F / ‖D_coupled‖_F`.
//! - Inspection matrix (eqs 27, 29): `H(D) = ∫₀^∞ exp(Dᵀt) exp(Dt) dt`, the solution of
//!   `DᵀH + HD + I = 0`, by Bartels-Stewart on the real Schur form. It exists only for a
//!   Hurwitz `D`; see "Stability" for how that is judged. Every solve's residual is checked:
//!   `‖DᵀH + HD + I‖_F ≤ 64·n·ε·‖D‖_F·‖H‖_F` (the fast path checks the equivalent
//!   quasi-triangular equation).
//! - Attenuation coefficient (eqs 28, 30):
//!   `λ_i = ‖H(D_coupled)‖₂ / ‖H(D_coupled − A_i)‖₂`, `‖H‖₂` the largest eigenvalue of the
//!   SPD `H`. In `D_coupled − A_i` the mounts of coupling `i` stay in both bodies' own
//!   blocks, as springs to a fixed base: only the interaction is removed.
//!   **Choice** (docs/MODEL.md §2): eq 28 is kept as written, although the paper's prose calls a
//!   high λ good and says λ lies in 0..1. `‖H‖₂` is the worst-case `∫‖x‖² dt` over unit
//!   initial states, so λ > 1 means the coupling raises the response. The 0..1 range of the
//!   paper's Fig 15 is the min-max scaled λ over the study. λ is not inverted.
//! - Transfer functions (eqs 63-64): `G(s) = (sI − D_coupled)⁻¹ B`,
//!   `B = blockdiag([M_b⁻¹ ; 0])` (eqs 55-57, 61). For forces on the basis only, eq 65 is
//!   the Schur complement
//!   `G_B→B = (sI − D_B − Σ_i A_{B,Si} (sI − D_Si)⁻¹ A_{Si,B})⁻¹ B_B`, and the paper's
//!   eqs 66-67, which as printed invert the singular `A_{Si,B}`, are implemented in their
//!   correct form `G_B→Si = (sI − D_Si)⁻¹ A_{Si,B} G_B→B` ([`StateSpace::basis_transfer`];
//!   sprung bodies that interact with each other enter these sums as one block).
//! - Modes: eigenvalues `s` of `D_coupled`. `|Im s| > √ε·|s|` is an oscillatory pair (one
//!   entry, natural frequency `|s|/2π` Hz, damping ratio `−Re s/|s|`, mode shape); any
//!   other eigenvalue is real (one entry each, corner frequency `|s|/2π`, damping ratio 1,
//!   time constant `1/|s|`, not oscillatory). Sorted by frequency ([`StateSpace::modes`]).
//!   **Choice:** a pair with `|Re s| ≤ 64·n·ε·‖D_coupled‖_F` (round-off) has damping ratio 0.
//!   The shape is the null vector of `s²M + sC + K`, by inverse iteration on
//!   `s²I − s D_vv − D_vq` (the velocity rows of eqs 18-21).
//!
//! Every body of the assembly must be listed (basis or sprung).
//!
//! # Interactions between sprung bodies
//!
//! **Choice** (this crate): two sprung bodies may interact through `C` and `K` (a mount
//! between them). Coupling `i` is the pair `(B, S_i)` and `A_i` holds only the blocks
//! between the basis and `S_i`; an interaction between `S_i` and `S_j` belongs to no
//! coupling, so it is part of `D_coupled` and stays in every `D_coupled − A_i`. `λ_i` is then
//! computed on the whole `D_coupled − A_i`, which falls apart into independent blocks exactly
//! when `S_i` touches the basis only (the fast path finds such blocks and solves them one
//! by one, see below). Earlier versions refused such systems; there is no error for them
//! any more.
//!
//! # Stability
//!
//! `H(D)` exists only if every eigenvalue of `D` has a negative real part. **Rule** (this
//! crate): every computed eigenvalue `s` must have `Re(s) < −√ε·|s|`, that is a damping
//! ratio `−Re(s)/|s|` above `√ε ≈ 1.5e-8`, each eigenvalue judged on its own scale;
//! otherwise the solve is [`CouplingError::NotHurwitz`], naming the eigenvalue with the
//! smallest damping ratio. In floating point the real part of an undamped mode is round-off,
//! observed below `1e3·ε·|s|` after balancing even when the eigenvalues spread over many
//! decades, so an undamped system is always an error; a real structure's smallest damping
//! ratio is orders of magnitude above `√ε`, and a mode at the limit still leaves about half
//! the digits of `H`. A test against the largest eigenvalue (`Re(s) < −√ε·max|s|`, the rule
//! before) rejected clearly stable systems: a mode with damping ratio 0.13 next to an
//! overdamped eigenvalue of `−2.3e13`.
//!
//! # Two paths
//!
//! [`StateSpace`] builds the matrices by the equations above and computes λ by the reference
//! path ([`inspection_matrix`]: nalgebra's real Schur form with an iteration cap, then
//! Bartels-Stewart; full-size solves of `D_coupled − A_i`). [`Analyzer`] (and the one-call
//! [`fast_coefficients`]) is the fast path for design studies, with a reusable workspace:
//! every `D` is first split into the connected components of its zero pattern (exactly
//! decoupled subsystems: `S_i` and the rest in `D_coupled − A_i` when `S_i` touches only
//! the basis; in a vehicle that is symmetric left to right, also the roll motions), each
//! solved on its own, `‖H‖₂` being the largest of the blocks' norms.
//! [`Analyzer::analyze_into`] and [`Analyzer::analyze_batch`] solve each block by the
//! squared Smith iteration after a Cayley transform (dense products of fixed control
//! flow): one design's blocks one matrix at a time, four rows to a SIMD register, or a
//! batch's blocks four matrices at a time, one per lane, with the same operations on each
//! matrix either way, so that a design gets the same bits alone and in a study. A block
//! whose residual or stability certificate fails goes to the crate's own Schur path
//! (Hessenberg reduction and Francis double-shift QR on contiguous storage, then
//! Bartels-Stewart), which [`Analyzer::analyze_schur_into`] takes for every block and
//! which gives the verdict and the error where there is one. Both paths balance `D` first
//! (a diagonal power-of-two similarity): SI state matrices are badly scaled, and
//! unbalanced solves were off by up to 8e-8 on truck matrices. Tests hold the two paths to `1e-10` relative and to an independent Kronecker
//! solve.
//!
//! # The modal solve
//!
//! [`Analyzer::analyze_with_shapes_into`] (what `covib analyze` runs: one analysis that
//! reports its modes) solves each block of `D_coupled` from its modes instead of its Schur
//! vectors, and keeps the eigenvectors for the mode shapes, so that the modes cost no second
//! inverse iteration. With `D = V Λ V⁻¹`, `G = Vᵀ H V` turns eq 29 into
//! `Λ G + G Λ = −Vᵀ V`, so `G_ij = −z_iᵀ z_j / (s_i + s_j)` and
//! `H = Σ_ij G_ij y_i y_jᵀ / (c_i c_j)` over the right eigenvectors `z_k = (s_k φ_k, φ_k)`,
//! with `(s_k² M + s_k C + K) φ_k = 0` (inverse iteration, as the mode shapes), and the
//! left ones `y_k = (M φ_k, M (s_k φ_k − D_vv φ_k))`, which the symmetric `M`, `C`, `K` give
//! without a second solve (`c_k = y_kᵀ z_k`). The eigenvalues come from the Schur iteration
//! without vectors (about 40 % cheaper than with them). **Choice** (this crate): a block's
//! modal `H` is accepted only if it passes the Schur path's own residual test on the
//! balanced equation; otherwise (nearly repeated eigenvalues, whose eigenvectors are no
//! basis; a block not of the second-order form) the block is solved on its Schur form.
//! λ from the modal solve agrees with the Schur path's to rounding (about `1e-13` relative
//! on the examples), not to the bit; studies, `covib sweep` and [`Analyzer::analyze_into`]
//! take the Smith solver, and its fallback the Schur form.
//!
//! Units are whatever the assembly uses (SI in this project); γ and λ depend on them.
//!
//! # Example
//!
//! A chassis on a ground spring-damper carrying one sprung mass:
//!
//! ```
//! use covib_coupling::{Analyzer, StateSpace};
//! use covib_mount::{Assembly, BodyBlock};
//! use nalgebra::DMatrix;
//!
//! let (m1, m2, k1, c1, k2, c2) = (300.0, 50.0, 2.0e4, 900.0, 8.0e3, 150.0);
//! let asm = Assembly {
//!     bodies: vec![
//!         BodyBlock { name: "chassis".into(), offset: 0, ndof: 1 },
//!         BodyBlock { name: "mass".into(), offset: 1, ndof: 1 },
//!     ],
//!     m: DMatrix::from_row_slice(2, 2, &[m1, 0.0, 0.0, m2]),
//!     c: DMatrix::from_row_slice(2, 2, &[c1 + c2, -c2, -c2, c2]),
//!     k: DMatrix::from_row_slice(2, 2, &[k1 + k2, -k2, -k2, k2]),
//! };
//! let ss = StateSpace::new(&asm, "chassis", &["mass"])?;
//! // A_1 holds M_S⁻¹ K_SB = k2/m2 in row ż2, column z1 (states ż1, z1, ż2, z2)
//! assert_eq!(ss.a(0).unwrap()[(2, 1)], k2 / m2);
//! let gamma = ss.coupling_coefficients();
//! let lambda = ss.attenuation_coefficients()?;
//! let fast = Analyzer::new().analyze(&asm, "chassis", &["mass"])?;
//! assert!((fast.lambda[0] - lambda[0]).abs() < 1e-10 * lambda[0]);
//! assert!((fast.gamma[0] - gamma[0]).abs() < 1e-14);
//! let modes = ss.modes()?;
//! assert_eq!(modes.len(), 2);
//! # Ok::<(), covib_coupling::CouplingError>(())
//! ```
#![warn(missing_docs)]

mod analyzer;
mod batch;
mod complex_lu;
mod error;
mod layout;
mod linalg;
mod lyapunov;
mod modes;
mod simd;
mod state_space;
mod transfer;

pub use analyzer::{Analyzer, Coefficients, fast_coefficients};
pub use error::{CouplingError, Result};
pub use lyapunov::{
    LyapunovWorkspace, RESIDUAL_FACTOR, inspection_matrix, inspection_norm, spectral_norm_spd,
};
pub use modes::Mode;
pub use state_space::{StateBody, StateSpace};
pub use transfer::BasisTransfer;

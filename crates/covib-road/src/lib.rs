//! Road excitation and ride simulation for the three-axle truck of Zhang, Guo, Lin & Wang
//! (2015), paper §4.1 (MODEL.md §4).
//!
//! # Road (ISO 8608)
//!
//! One-sided displacement PSD, class geometric means `G_d(n0)` = 16, 64, …, 262144 ×1e-6 m³
//! for A..H ([`RoadClass::g_d_n0`]), `n0 = 0.1` cycles/m, waviness `w` (default 2):
//!
//! ```text
//! G_d(n) = G_d(n0) (n/n0)^-w,    n_lo ≤ n ≤ n_hi   (default 0.011 … 2.83 cycles/m)
//! ```
//!
//! Harmonic superposition, as the paper generates its road ([`Road`]):
//!
//! ```text
//! w(x) = Σ_{k<K} a_k cos(2π n_k x + φ_k),   a_k = sqrt(2 G_d(n_k) Δn),
//! n_k = n_lo + (k + ½)Δn,   Δn = (n_hi − n_lo)/K,   K = ceil((n_hi − n_lo)·L) by default
//! ```
//!
//! with `φ_k` uniform in `[0, 2π)` from a seeded ChaCha20 generator, independent on the
//! two tracks (left phases first, then right). On a grid `x_m = x0 + m·dx` the sum is a
//! chirp-z transform, evaluated exactly in `O((N + K) log(N + K))` by Bluestein's FFT
//! convolution ([`HarmonicPlan`]); tests check it against the direct `O(N K)` double loop to
//! 1e-12. Sampled profiles must have `dx ≤ 1/(4 n_hi)` (choice: four samples per shortest
//! wavelength). Choice: no left-right coherence option is offered; the tracks are always
//! independent, as MODEL.md's default.
//!
//! # Newmark-β ([`Newmark`])
//!
//! For `M q̈ + C q̇ + K q = f(t)`, step `h`, `β = ¼, γ = ½` by default (average
//! acceleration):
//!
//! ```text
//! q_{n+1} = q_n + h q̇_n + h² ((½ − β) q̈_n + β q̈_{n+1})
//! q̇_{n+1} = q̇_n + h ((1 − γ) q̈_n + γ q̈_{n+1})
//! M q̈_{n+1} + C q̇_{n+1} + K q_{n+1} = f_{n+1}
//! ```
//!
//! solved as `K̂ q_{n+1} = f_{n+1} + M(a0 q_n + a2 q̇_n + a3 q̈_n) + C(a1 q_n + a4 q̇_n + a5 q̈_n)`
//! with `K̂ = K + M/(βh²) + γC/(βh)` inverted once; any size (`Const<N>` or `Dyn`), no
//! allocation per step.
//!
//! # The 15-DOF truck ([`TruckModel`])
//!
//! DOFs: chassis, cab, carriage × `(z, α roll, β pitch)` (0-8), front, middle, rear axle ×
//! `(z, α)` (9-14). Masses `diag(m, I_x, I_y)` and `diag(m_ax, ix_ax)`. Every element is
//! vertical; a point `(x, y)` of a body moves `e q` with `e = (1, y, −x)` (paper eqs 5-6,
//! MODEL.md §1), of an axle with `e = (1, y)`. An element of stiffness `k` between rows `e_s`
//! and `e_b` adds `k gᵀg`, `g = e_s − e_b`, to `K` (paper eq 7, 14-15), likewise `C`.
//!
//! - cab mounts at `(l11, ±l13)`, `(−l12, ±l14)` from the cab CoG (at `(l5, 0)`);
//!   carriage mounts 1-8 at `(l23, ±l25)`, `(l21, ±l26)`, `(−l22, ±l27)`, `(−l24, ±l28)` from
//!   the carriage CoG (at `(−l6, 0)`), MODEL.md §3;
//! - front suspensions: chassis `(l1, ±l3)` to the front axle at `y = ±l3`;
//! - rear suspensions (choice, MODEL.md §4): chassis `(−l2, ±l4)` to a massless balance
//!   beam whose pivot moves with the mean of middle and rear axle (row `½(1, ±l4)` on each);
//! - axles at `x = l1`, `−l2 + b_tandem`, `−l2 − b_tandem`; tyres at `y = ±y_tyre`, force
//!   `k_j (w_j − g_j q) + c_j (ẇ_j − g_j q̇)` (the paper: springs only, `c_tyre = 0`).
//!
//! The values the paper does not give (`b_tandem`, `y_tyre`, axle masses and inertias,
//! tyre stiffness and damping) are the assumed values of the `covib-vehicle` registry
//! (MODEL.md §4 choice). With `c_tyre = 0` the tandem axles' anti-phase bounce and roll are
//! undamped; they do not reach the bodies through the balance beam.
//!
//! # Ride response ([`simulate`], [`frequency_domain_rms`])
//!
//! Tyre `j` sits at road position `s_j(t) = v t + (x_j − x_rear)`, so it sees the front
//! tyre's road delayed by `τ_j = (x_front − x_j)/v`; left tyres run on the left track.
//! Choice: the road under each tyre is the harmonic sum itself at the time steps
//! (`dx = v h`, no interpolation), and `ẇ = v dw/dx` its exact derivative. The run starts
//! at static equilibrium on the road at `t = 0`. Outputs: `z̈` of the carriage (carriage
//! floor centre) and of the cab (cab floor), at their CoG plan points `(0, 0)`.
//! Statistics use `t ≥` the settling time, 5 s by default (choice: over five time
//! constants of the slowest body mode). Rules: `h ≤ 1/(10·v·n_hi)`; duration > settling.
//!
//! - RMS of the Newmark history; PSD by Welch ([`welch`]: periodic Hann window, 50 %
//!   overlap, segment mean removed, one-sided density);
//! - ISO 2631-1:1997 `W_k` ([`W_K`], Annex A: band limiting 0.4-100 Hz, a-v transition
//!   12.5 Hz, upward step 2.37/3.35 Hz) applied in the frequency domain;
//! - frequency domain (MODEL.md §4), with `H_aj = −ω² o (K − ω²M + iωC)⁻¹ g_jᵀ (k_j + iωc_j)`:
//!
//! ```text
//! S_a(f) = Σ_tracks |Σ_{j on track} H_aj(f) e^{−i2πfτ_j}|² G_d(f/v)/v,
//! a_rms² = ∫_{v n_lo}^{v n_hi} S_a(f) df   (composite Simpson in ln f, 4096 intervals)
//! ```
//!
//! A 120 s run agrees with it within 3 % (tested).
//!
//! # Example
//!
//! ```
//! use covib_road::{Output, RideConfig, RideSummary, RoadClass, RoadSpec, TruckModel, simulate};
//!
//! // A 200 m class-C profile at 5 cm.
//! let road = RoadSpec::new(RoadClass::C, 200.0).with_seed(7).build()?;
//! let p = road.profile(0.05)?;
//! assert_eq!(p.len(), 4001);
//!
//! // 10 s at 50 km/h on a B road.
//! let model = TruckModel::baseline();
//! let cfg = RideConfig { duration: 10.0, ..RideConfig::kmh(RoadClass::B, 50.0) };
//! let response = simulate(&model, &cfg)?;
//! let s = RideSummary::new(&model, &cfg, &response)?;
//! assert!(s.carriage_floor.rms_m_s2 > 0.0);
//! assert!((response.rms(Output::CabFloor) - s.cab_floor.rms_m_s2).abs() < 1e-15);
//! # Ok::<(), covib_road::RoadError>(())
//! ```
#![warn(missing_docs)]

mod class;
mod error;
mod harmonic;
mod newmark;
mod psd;
mod ride;
mod road;
mod truck;
mod weighting;

pub use class::{N0, RoadClass, RoadSpectrum};
pub use error::{Result, RoadError};
pub use harmonic::{HarmonicPlan, eval_direct};
pub use newmark::{Newmark, NewmarkParams};
pub use psd::{Psd, welch};
pub use ride::{
    DEFAULT_SETTLING, FD_INTERVALS, FrequencyDomainRms, Output, OutputSummary, RideConfig,
    RideResponse, RideSummary, TruckIntegrator, TyreInputs, frequency_domain_rms, integrate,
    simulate, track_response,
};
pub use road::{MAX_COMPONENTS, MAX_SAMPLES, Profile, Road, RoadSpec, Sampler, Track};
pub use truck::{
    AXLE_Z, CAB_Z, CARRIAGE_Z, CHASSIS_Z, DOF_NAMES, Mat15, NDOF, TruckModel, Tyre, Vec15,
};
pub use weighting::{W_K, Weighting};

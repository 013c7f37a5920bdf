//! Road excitation and the ride response of any multi-supported system on the road, with
//! the three-axle truck of Zhang, Guo, Lin & Wang (2015), paper §4.1 (MODEL.md §4), as the
//! built-in example.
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
//! # The 15-DOF truck ([`TruckModel`], to be replaced by a system file)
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
//! [`RideModel::from`] turns the truck into the generic ride model below: tyre `j` is
//! the road input `s_j = k_j g_j`, `d_j = c_j g_j` at its axle's `x`, and the response
//! points `carriage_floor` and `cab_floor` are `z̈` of the carriage and cab CoG plan
//! points `(0, 0)` (rows `e_6`, `e_3`).
//!
//! # The generic ride model ([`RideModel`])
//!
//! Any linear system `M q̈ + C q̇ + K q = f(t)` on the road, `n` DOFs, with `K` and `C`
//! holding its road-input mounts, and
//!
//! ```text
//! f(t) = Σ_j (s_j w_j(t) + d_j ẇ_j(t)),   s_j = E_jᵀ K_g,j e_z,   d_j = E_jᵀ C_g,j e_z
//! ```
//!
//! for input `j` ([`RoadInput`]: a mount to ground whose ground point rises by the road
//! height `w_j` under it, vertically; `K_g`, `C_g` its global stiffness and damping, `E_j`
//! the displacement transform of its body end, paper eqs 5-7; a vertical tyre gives
//! `k g`, `c g`). A response point ([`ResponsePoint`]) moves `row · q` vertically, so it
//! accelerates `a_p = row_p · q̈`. The model is checked once ([`RideModel::validate`]:
//! sizes, finite values, symmetric `M, C, K` within `1e-10·max|a|`, `M` positive
//! definite, at least one input and one point, unique names) and by every ride function.
//!
//! Input `j` at `x_j` is at road position `s_j(t) = v t + (x_j − x_rear)`, so it sees the
//! front-most input's road delayed by `τ_j = (x_front − x_j)/v`; inputs on the left track
//! run on the left track. Choice: the road under each input is the harmonic sum itself at
//! the time steps (`dx = v h`, no interpolation), and `ẇ = v dw/dx` its exact derivative.
//!
//! # Time domain ([`simulate`], [`integrate`])
//!
//! Newmark-β on `Dyn` matrices, nothing allocated per step; the run starts at static
//! equilibrium on the road at `t = 0` (`K q_0 = f_0`, `q̇_0 = 0`). Rules:
//! `h ≤ 1/(10·v·n_hi)`, duration > settling (5 s by default, [`DEFAULT_SETTLING`]),
//! at least 16 samples after it. The road is `L = v T + (x_front − x_rear)` long with the
//! profile-length rule's `K` components (at most [`MAX_COMPONENTS`]: a one-hour run at
//! 120 km/h needs 338 294).
//!
//! Streaming, memory independent of the duration for statistics-only runs:
//!
//! - the road under the inputs is generated in blocks of `B = max(K, 16384)` steps as the
//!   integration advances ([`RoadInputs`]): block `b` of input `j` is the chirp-z sum on
//!   `x0 + m·dx`, `x0 = x_j − x_rear + b·B·dx`, the components' phases shifted to `x0`
//!   (`φ_k + 2π n_k x0`, reduced with an error-free product), cost
//!   `O((B + K) log(B + K))` per block, at most about twice the whole-record cost per
//!   sample; memory: the `K` components and one plan of length about `B + K`;
//! - every response point accumulates ([`PointAccumulator`]) from the settling step on:
//!   `Σ a²` (RMS), `Σ a_w²` (`W_k` RMS), `max |a|` (peak: the CLI warns beyond `g`, where
//!   the linear model's contacts would have to pull) and, if asked
//!   ([`RideConfig::psd_segment`]), Welch's PSD ([`Welch`]: the same segments and sums,
//!   in the same order, as [`welch`] over the kept history, so the same bits);
//! - `W_k` in the time domain is a recursive filter ([`Weighting::digital`]): ISO 2631-1
//!   Annex A's four analog sections (band limiting high pass 0.4 Hz and low pass 100 Hz,
//!   a-v transition 12.5 Hz, upward step 2.37/3.35 Hz), each discretized by the bilinear
//!   transform pre-warped at its corner (or at `fs/10` if higher), run from `t = 0` at
//!   rest. Its gain is `|W_k(f)|` within the warping, `≈ |(ωh)² − (ω_w h)²|/12` in
//!   frequency: at 1 ms, `2e-4` up to 16 Hz, `2.3e-3` at 31.5 Hz, `7.5e-3` at 63 Hz
//!   (tested). The previous weighting multiplied the FFT of the settled record by
//!   `|W_k|`, which is the filter's response to the record repeated periodically (its end
//!   wraps onto its start); the streaming one is causal and starts 5 s before the
//!   statistics (the 0.4 Hz pole, `e^{−1.78 t}`, has decayed to `1.4e-4` by then). On a
//!   115 s truck record the two differ by `4e-5` (carriage floor) and `2e-4` (cab floor);
//! - the time history is kept only by an [`Observer`] that asks for it ([`History`]; the
//!   CLI's CSV output); observers see every step's whole state ([`Step`]) and the
//!   fraction done (for a progress bar).
//!
//! # Frequency domain ([`point_response`], [`frequency_domain_rms`])
//!
//! MODEL.md §4, with the time dependence `e^{+iωt}`, `ω = 2πf`:
//!
//! ```text
//! H_p,track(f) = −ω² row_p (K − ω²M + iωC)⁻¹ Σ_{j on track} (s_j + iω d_j) e^{−iωτ_j},
//! S_a,p(f) = Σ_tracks |H_p,track(f)|² G_d(f/v)/v,
//! a_rms² = ∫_{v n_lo}^{v n_hi} S_a(f) df,   a_w,rms² = ∫ S_a |W_k(f)|² df
//! ```
//!
//! (independent tracks), by composite Simpson in `ln f` with 4096 intervals. A 120 s truck
//! run agrees within 3 % (tested); a quarter car matches its closed-form transfer
//! function to 1e-12 and its closed-form integral to 1e-7.
//!
//! # Example
//!
//! ```
//! use covib_road::{
//!     CARRIAGE_FLOOR, RideConfig, RideModel, RideSummary, RoadClass, RoadSpec, TruckModel,
//!     simulate,
//! };
//!
//! // A 200 m class-C profile at 5 cm.
//! let road = RoadSpec::new(RoadClass::C, 200.0).with_seed(7).build()?;
//! let p = road.profile(0.05)?;
//! assert_eq!(p.len(), 4001);
//!
//! // 10 s at 50 km/h on a B road, the truck as a generic ride model.
//! let model = RideModel::from(&TruckModel::baseline());
//! let cfg = RideConfig { duration: 10.0, ..RideConfig::kmh(RoadClass::B, 50.0) };
//! let stats = simulate(&model, &cfg)?;
//! let s = RideSummary::new(&model, &cfg, &stats)?;
//! let car = s.point(CARRIAGE_FLOOR).unwrap();
//! assert!(car.rms_m_s2 > 0.0 && car.wk_rms_m_s2 < car.rms_m_s2);
//! assert_eq!(car.rms_m_s2, stats.point(CARRIAGE_FLOOR).unwrap().rms);
//! # Ok::<(), covib_road::RoadError>(())
//! ```
#![warn(missing_docs)]

mod class;
mod config;
mod error;
mod excitation;
mod frequency;
mod harmonic;
mod iir;
mod model;
mod newmark;
mod psd;
mod ride;
mod road;
mod stats;
mod summary;
mod truck;
mod weighting;

pub use class::{N0, RoadClass, RoadSpectrum};
pub use config::{DEFAULT_SETTLING, RideConfig};
pub use error::{Result, RoadError};
pub use excitation::{Excitation, MIN_BLOCK, RoadInputs, SampledInputs};
pub use frequency::{FD_INTERVALS, FrequencyDomainRms, frequency_domain_rms, point_response};
pub use harmonic::{HarmonicPlan, eval_direct};
pub use iir::DigitalWeighting;
pub use model::{
    CAB_FLOOR, CARRIAGE_FLOOR, ResponsePoint, RideModel, RoadInput, SYMMETRY_TOLERANCE, TYRE_NAMES,
};
pub use newmark::{Newmark, NewmarkParams};
pub use psd::{Psd, Welch, welch};
pub use ride::{History, Observer, Step, integrate, simulate, simulate_observed};
pub use road::{MAX_COMPONENTS, MAX_SAMPLES, Profile, Road, RoadSpec, Sampler, Track};
pub use stats::{PointAccumulator, PointStats, RideStats};
pub use summary::{PointSummary, RideSummary};
pub use truck::{
    AXLE_Z, CAB_Z, CARRIAGE_Z, CHASSIS_Z, DOF_NAMES, Mat15, NDOF, TruckModel, Tyre, Vec15,
};
pub use weighting::{W_K, Weighting};

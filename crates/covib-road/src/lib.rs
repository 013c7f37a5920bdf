//! Road excitation and the ride response of any multi-supported system on the road (a
//! `covib-system` file with road inputs and response points), with the three-axle truck of
//! Zhang, Guo, Lin & Wang (2015), paper §4.1 (MODEL.md §4), as the worked example.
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
//! # From a system file ([`RideModel::from_system`])
//!
//! Any `covib-system` file with road inputs and response points is a ride model:
//!
//! - `M, C, K`: the whole system's assembly (every body, every kept DOF, file order; paper
//!   eqs 12-15), the road-input mounts included; DOF names `body.dof`.
//! - road input `j`: a mount whose ground end carries `input = "left"` or `"right"`. Its
//!   ground point rises by the road height `w_j` along global `z`, so the mount deforms by
//!   `Δ = S q − σ w e_z` (eq 7, `S = Σ_parts ±w_p E(r_p)` its signed displacement transform,
//!   `σ = +1` for a ground second end), and the energy `½ Δᵀ K_g Δ` gives
//!   `s_j = σ Sᵀ K_g e_z`, `d_j = σ Sᵀ C_g e_z` (for a body on the first end, `Eᵀ K_g e_z`);
//!   `x_j` is the joint's global `x`, the front-most input the largest `x` (`x` forward);
//! - response point `p` on body `b` at global `at`: `row_p` is the `z` row of the
//!   displacement transform `E(at − cg_b)` (eqs 5-6) in body `b`'s columns.
//!
//! A system without a road input, without a response point, or without any damping (its
//! frequency-domain response is infinite at its resonances) is an error saying so. The
//! embedded truck (`examples/systems/truck.toml`: 15 DOFs, chassis, cab, carriage ×
//! `(z, α, β)`, three axles × `(z, α)`, six tyres, the rear suspensions on a balance-beam
//! lever; MODEL.md §4) built this way gives the hand-written assembly's `M, C, K` and ride
//! RMS to round-off (tests/system.rs); its points are [`CARRIAGE_FLOOR`] and [`CAB_FLOOR`].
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
//!     CARRIAGE_FLOOR, RideConfig, RideModel, RideSummary, RoadClass, RoadSpec, simulate,
//! };
//!
//! // A 200 m class-C profile at 5 cm.
//! let road = RoadSpec::new(RoadClass::C, 200.0).with_seed(7).build()?;
//! let p = road.profile(0.05)?;
//! assert_eq!(p.len(), 4001);
//!
//! // 10 s at 50 km/h on a B road: the truck's system file as a ride model.
//! let truck = covib_vehicle::model();
//! let model = RideModel::from_system(truck, &truck.parameters.baseline())?;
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
mod system;
mod weighting;

pub use class::{N0, RoadClass, RoadSpectrum};
pub use config::{DEFAULT_SETTLING, RideConfig};
pub use error::{Result, RoadError};
pub use excitation::{Excitation, MIN_BLOCK, RoadInputs, SampledInputs};
pub use frequency::{FD_INTERVALS, FrequencyDomainRms, frequency_domain_rms, point_response};
pub use harmonic::{HarmonicPlan, eval_direct};
pub use iir::DigitalWeighting;
pub use model::{
    CAB_FLOOR, CARRIAGE_FLOOR, ResponsePoint, RideModel, RoadInput, SYMMETRY_TOLERANCE,
};
pub use newmark::{Newmark, NewmarkParams};
pub use psd::{Psd, Welch, welch};
pub use ride::{History, Observer, Step, integrate, simulate, simulate_observed};
pub use road::{MAX_COMPONENTS, MAX_SAMPLES, Profile, Road, RoadSpec, Sampler, Track};
pub use stats::{PointAccumulator, PointStats, RideStats};
pub use summary::{PointSummary, RideSummary};
pub use weighting::{W_K, Weighting};

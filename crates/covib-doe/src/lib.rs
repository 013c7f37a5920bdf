//! Design of experiments for the covib design study (Zhang, Guo, Lin & Wang 2015,
//! §4.2-4.4 and §4.8; docs/MODEL.md §5): Latin hypercube sampling, a full quadratic
//! response surface with the contribution of each variable, and a small
//! back-propagation neural network (BPNN) trained by Levenberg-Marquardt as MATLAB's
//! `trainlm` does it; beyond the paper, variance-based sensitivity (Sobol indices) and
//! multi-objective design by NSGA-II. Everything here is generic: the crate depends on
//! no other covib crate and knows nothing about trucks (`covib-study` applies it to the
//! systems of `covib-system`). The paper states its steps in words (§4.2
//! sampling, §4.3 BPNN, §4.4 contributions) without equation numbers; the equations
//! below are docs/MODEL.md §5's reconstruction.
//!
//! # Latin hypercube ([`latin_hypercube`], [`maximin_improve`])
//!
//! `n` samples in `[0, 1)^d`: `x_ij = (π_j(i) + U_ij)/n` with independent random
//! permutations `π_j` of `0..n` and `U_ij ~ U[0, 1)`, so every stratum
//! `[k/n, (k+1)/n)` of every dimension holds exactly one sample. Seeded ChaCha8
//! (portable: the same design on every machine). [`maximin_improve`] raises the
//! minimum pairwise distance by a bounded number of stratification-preserving column
//! swaps (cost `O(n²d)` once, then `O(nd)` per swap). [`Design::map_to`] maps to
//! per-variable bounds `x = lo + t (hi − lo)`; docs/MODEL.md §5 uses ±10 % of baseline,
//! [`Interval::relative`]`(b, 0.1)`.
//!
//! # Quadratic response surface ([`fit_quadratic`])
//!
//! Variables are scaled to `u_i = 2 (x_i − lo_i)/(hi_i − lo_i) − 1 ∈ [-1, 1]` and
//!
//! `ŷ = b_0 + Σ_i b_i u_i + Σ_i b_ii u_i² + Σ_{i<j} b_ij u_i u_j`,
//!
//! `1 + d + d + d(d−1)/2` terms (1596 for the paper's `d = 55`), fitted by least
//! squares: faer Cholesky of `AᵀA` with iterative refinement on the least-squares
//! residual (corrected semi-normal equations, Björck 1987; `A` formed in row blocks,
//! never stored), falling back to faer's Householder QR when `AᵀA` is numerically
//! singular; bit-identical for any thread count. Reported: `R²`
//! on the fitted samples and RMSE and `R²` on held-out samples (choice: a seeded
//! random 20 % held out by default, [`QuadraticOptions`]; the coefficients are those
//! of the fit to the other 80 %). A study that wants the contributions from all
//! samples fits twice: [`QuadraticOptions::ALL_SAMPLES`] for the coefficients and
//! [`QuadraticOptions::holdout`] for the held-out error
//! ([`QuadraticOptions::held_out_indices`] names those samples,
//! [`QuadraticSurface::score`] scores any samples).
//!
//! Contribution of variable `i` (docs/MODEL.md §5, **choice**; the paper does not give its
//! formula):
//!
//! `C_i = (|b_i| + |b_ii| + ½ Σ_{j≠i} |b_ij|) / Σ_terms |b| × 100 %`,
//!
//! the intercept excluded from the denominator, so the `C_i` sum to 100 %
//! ([`contributions`], [`ranks`]).
//!
//! # BPNN ([`train_bpnn`])
//!
//! An `n_in − n_hidden − n_out` network (2-10-2 in the paper, inputs
//! `(γ_cab, γ_car)`, outputs `(λ_cab, λ_car)`):
//!
//! `a = tansig(W1 x̂ + b1)`, `ŷ = W2 a + b2`, `tansig z = 2/(1 + e^{−2z}) − 1 = tanh z`,
//!
//! on data scaled by MATLAB `mapminmax` to `[-1, 1]` per input and output
//! ([`MinMax`], settings from all samples as MATLAB's `configure` takes them).
//! Initial weights: Nguyen-Widrow as in MATLAB `initnw` ([`Mlp::nguyen_widrow`],
//! seeded). Training: Levenberg-Marquardt with `trainlm` semantics — performance
//! `E = mean(e²)` over all outputs of the scaled training targets, `e = t − ŷ`,
//! `J = ∂ŷ/∂w` analytic, step `(JᵀJ + μI) δ = Jᵀe` (nalgebra Cholesky of the small
//! normal matrix, 52 × 52 for 2-10-2), `w ← w + δ` and `μ ← max(μ·μ_dec, 1e-20)` if
//! `E` decreases, else `μ ← μ·μ_inc` and retry while `μ ≤ μ_max`. Stops, in
//! `trainlm`'s order: `E ≤ goal`, epoch limit, `‖Jᵀe‖ < min_grad`, `μ > μ_max`,
//! `max_fail` consecutive validation failures; with a validation set the weights of
//! the best validation `E` are returned ([`LmParams`], [`StopReason`]). Defaults are
//! `trainlm`'s (`μ = 1e-3`, `μ_dec = 0.1`, `μ_inc = 10`, `μ_max = 1e10`, 1000 epochs,
//! `min_grad = 1e-7`, `max_fail = 6`) except the goal: **1e-8, the paper's value;
//! `trainlm`'s own default is 0** (docs/MODEL.md §5).
//!
//! Split (docs/MODEL.md §5, **choice**, [`Split`]): a seeded random 10 % of the samples
//! are the test set (1000 of 10 000), never seen in training; of the rest, 15 %
//! (1350) are the validation set for early stopping and 85 % (7650) the training set.
//! Reported: test MSE per output on the `[0, 1]` min-max scale, a quarter of the MSE
//! on `[-1, 1]` (the paper's 0.0898 cab and 0.0537 carriage "mean square fitting
//! error" does not say on which set). The trained net is written and read as JSON
//! ([`TrainedNet::to_json`], [`TrainedNet::from_json`]), predicts in original units
//! ([`TrainedNet::predict`]) and keeps its split, so that its test samples
//! ([`Split::indices`]) and test error can be recomputed from the samples alone.
//! Training is deterministic: fixed seeds, and the parallel sums over samples use
//! fixed chunks added in a fixed order, so the weights are bit-identical whatever the
//! number of threads.
//!
//! # Sobol indices ([`SaltelliDesign`], [`sobol_indices()`])
//!
//! Saltelli's design (Saltelli et al. 2010, Comput. Phys. Commun. 181, §3): from one
//! `2d`-dimensional Owen-scrambled Sobol' sequence (seeded), `A` and `B` (`N × d`) and
//! the `A_B^(i)` (`A` with column `i` from `B`), `N (d + 2)` rows in the order
//! `A_j, A_B^(1)_j … A_B^(d)_j, B_j` for `j = 0..N`, uniform in the bounds. Any row range
//! is generated alone ([`SaltelliDesign::rows`]), so shards merge by concatenation.
//! With `V` the variance of the `f(A)` and `f(B)` values together:
//!
//! `S1_i = (1/N) Σ_j f(B)_j (f(A_B^(i))_j − f(A)_j) / V` (Saltelli 2010, Table 2 (b)),
//!
//! `ST_i = (1/2N) Σ_j (f(A)_j − f(A_B^(i))_j)² / V` (Jansen 1999; Table 2 (f)),
//!
//! the values centred first (as SALib does). Confidence: `S1_conf`, `ST_conf` are
//! `1.96 ×` the standard deviation over `B` (default 1000) bootstrap resamples of the
//! base points, SALib's convention, each resample on its own seeded stream.
//!
//! # NSGA-II ([`nsga2()`], [`hypervolume()`])
//!
//! Deb, Pratap, Agarwal & Meyarivan 2002 (IEEE Trans. Evol. Comput. 6(2)): fast
//! non-dominated sort (§III-A), crowding distance (§III-B), binary tournaments by the
//! crowded comparison and elitist survival of the best `N` of parents and offspring
//! (§III-C), constrained domination for `g_k(x) ≤ 0` (§VI), simulated binary crossover
//! (`p_c = 0.9`, `η_c = 20`) and polynomial mutation (`p_m = 1/n`, `η_m = 20`) in their
//! bounded forms. The caller's function evaluates a whole generation in parallel, one
//! design per call or, through [`nsga2_blocks`], blocks of designs per call;
//! failures are typed errors naming the design ([`Nsga2Error`]); the result, the
//! final non-dominated feasible designs ([`ParetoFront`]), is the same for any number of
//! threads. [`hypervolume()`] measures a front against a stated reference point, exactly
//! (a sweep for two objectives, slicing for more).
//!
//! # Example
//!
//! ```
//! use covib_doe::{
//!     BpnnConfig, Interval, LmParams, QuadraticOptions, fit_quadratic, latin_hypercube,
//!     train_bpnn,
//! };
//!
//! // 200 LHS samples of two variables within ±10 % of (1, 2).
//! let bounds = [Interval::relative(1.0, 0.1)?, Interval::relative(2.0, 0.1)?];
//! let x = latin_hypercube(200, 2, 7)?.map_to(&bounds)?;
//! // A response that is quadratic in the scaled variables u:
//! // y = 3 + 2 u1 + u2² (u1 = (x1 − 1)/0.1, u2 = (x2 − 2)/0.2).
//! let y: Vec<f64> = x
//!     .chunks_exact(2)
//!     .map(|r| 3.0 + 2.0 * (r[0] - 1.0) / 0.1 + ((r[1] - 2.0) / 0.2).powi(2))
//!     .collect();
//! let rs = fit_quadratic(&x, &y, &bounds, &QuadraticOptions::default())?;
//! assert!((rs.linear(0) - 2.0).abs() < 1e-9 && (rs.square(1) - 1.0).abs() < 1e-9);
//! let c = rs.contributions()?; // |2| and |1| of a total 3: 66.7 % and 33.3 %
//! assert!((c[0] - 200.0 / 3.0).abs() < 1e-6 && (c[1] - 100.0 / 3.0).abs() < 1e-6);
//!
//! // A 2-10-2 BPNN on (y, x1·x2), short training for the example.
//! let t: Vec<f64> = x.chunks_exact(2).zip(&y).flat_map(|(r, &v)| [v, r[0] * r[1]]).collect();
//! let cfg = BpnnConfig { lm: LmParams { epochs: 50, ..Default::default() }, ..Default::default() };
//! let net = train_bpnn(&x, &t, 2, 2, &cfg)?;
//! let pred = net.predict(&[1.0, 2.0])?;
//! assert!((pred[0] - 3.0).abs() < 0.05 && (pred[1] - 2.0).abs() < 0.05);
//! println!("test MSE on [0, 1]: {:?}", net.test_mse());
//! # Ok::<(), covib_doe::DoeError>(())
//! ```
#![warn(missing_docs)]

mod basis;
mod bpnn;
mod contribution;
mod error;
mod faer_kernels;
mod hypervolume;
mod interval;
mod lhs;
mod lstsq;
mod mapminmax;
mod mlp;
mod nsga2;
mod quadratic;
mod saltelli;
mod simd_state;
mod sobol_indices;
mod split;
mod trainlm;

pub use basis::{n_quadratic_terms, quadratic_features};
pub use bpnn::{BpnnConfig, Split, SplitIndices, TrainedNet, train_bpnn};
pub use contribution::{contributions, ranks};
pub use error::{DoeError, Result};
pub use hypervolume::hypervolume;
pub use interval::Interval;
pub use lhs::{Design, MaximinReport, latin_hypercube, maximin_improve};
pub use mapminmax::MinMax;
pub use mlp::{Mlp, n_weights, tansig};
pub use nsga2::{Nsga2Config, Nsga2Error, ParetoFront, Problem, nsga2, nsga2_blocks};
pub use quadratic::{HeldOut, QuadraticOptions, QuadraticSurface, fit_quadratic};
pub use saltelli::{MAX_BASE_SAMPLES, RowKind, SaltelliDesign};
pub use sobol_indices::{SobolIndices, SobolOptions, sobol_indices};
pub use trainlm::{LmParams, StopReason, TrainReport};

//! The ride response: Newmark time history of the 15-DOF truck on a two-track road,
//! and the frequency-domain RMS of the same model (MODEL.md §4).

use crate::class::{RoadClass, RoadSpectrum};
use crate::error::{Result, RoadError};
use crate::newmark::{Newmark, NewmarkParams};
use crate::psd::{Psd, welch};
use crate::road::{MAX_SAMPLES, Road, RoadSpec, Track};
use crate::truck::{CAB_Z, CARRIAGE_Z, Mat15, NDOF, TruckModel, Vec15};
use crate::weighting::W_K;
use nalgebra::SMatrix;
use num_complex::Complex64;
use std::f64::consts::TAU;

/// Default settling time (choice): 5 s. The slowest decaying body mode of the baseline
/// truck has `|Re s| > 1 /s`, so 5 s is over five time constants; the tandem axles'
/// anti-phase bounce and roll are undamped when `c_tyre = 0` but do not reach the bodies.
pub const DEFAULT_SETTLING: f64 = 5.0;

/// Number of intervals of the frequency-domain quadrature (composite Simpson in `ln f`).
pub const FD_INTERVALS: usize = 4096;

/// One output point of the ride model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Output {
    /// Vertical acceleration at the carriage floor centre (carriage CoG plan point): `z̈_car`.
    CarriageFloor,
    /// Vertical acceleration at the cab floor (cab CoG plan point): `z̈_cab`.
    CabFloor,
}

impl Output {
    /// Both outputs.
    pub const BOTH: [Output; 2] = [Output::CarriageFloor, Output::CabFloor];

    /// The DOF whose acceleration this output is.
    pub fn dof(self) -> usize {
        match self {
            Output::CarriageFloor => CARRIAGE_Z,
            Output::CabFloor => CAB_Z,
        }
    }
}

/// A ride simulation's inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RideConfig {
    /// Road spectrum (class, band, waviness).
    pub spectrum: RoadSpectrum,
    /// Speed `v`, m/s.
    pub speed: f64,
    /// Simulated duration `T`, s.
    pub duration: f64,
    /// Time step `h`, s.
    pub dt: f64,
    /// Road seed.
    pub seed: u64,
    /// Time discarded before statistics, s.
    pub settling: f64,
    /// Newmark parameters.
    pub newmark: NewmarkParams,
}

impl RideConfig {
    /// An ISO 8608 class at `speed` m/s: 60 s, 1 ms steps, seed 1, 5 s settling,
    /// average acceleration.
    pub fn new(class: RoadClass, speed: f64) -> Self {
        RideConfig {
            spectrum: RoadSpectrum::iso8608(class),
            speed,
            duration: 60.0,
            dt: 1e-3,
            seed: 1,
            settling: DEFAULT_SETTLING,
            newmark: NewmarkParams::default(),
        }
    }

    /// The same at a speed in km/h.
    pub fn kmh(class: RoadClass, speed_kmh: f64) -> Self {
        Self::new(class, speed_kmh / 3.6)
    }

    /// Checks every input: speed, duration, step, band, the step rule
    /// `h ≤ 1/(10·v·n_hi)` (ten steps per period of the highest excitation frequency),
    /// settling time and the sample count.
    pub fn validate(&self) -> Result<()> {
        self.spectrum.validate()?;
        if !(self.speed.is_finite() && self.speed > 0.0) {
            return Err(RoadError::InvalidSpeed { value: self.speed });
        }
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(RoadError::InvalidDuration {
                value: self.duration,
            });
        }
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(RoadError::InvalidTimeStep { value: self.dt });
        }
        let f_max = self.speed * self.spectrum.n_hi;
        let limit = 1.0 / (10.0 * f_max);
        if self.dt > limit {
            return Err(RoadError::TimeStepTooCoarse {
                dt: self.dt,
                f_max,
                limit,
            });
        }
        if !(self.settling.is_finite() && self.settling >= 0.0) {
            return Err(RoadError::InvalidSettling {
                value: self.settling,
            });
        }
        if self.duration <= self.settling {
            return Err(RoadError::DurationShorterThanSettling {
                duration: self.duration,
                settling: self.settling,
            });
        }
        let n = self.duration / self.dt;
        if n + 1.0 > MAX_SAMPLES as f64 {
            return Err(RoadError::TooManySamples {
                what: "the time history",
                value: if n >= usize::MAX as f64 {
                    usize::MAX
                } else {
                    n as usize + 1
                },
                max: MAX_SAMPLES,
            });
        }
        if (n - self.settling / self.dt) < 16.0 {
            return Err(RoadError::SignalTooShort {
                what: "the time after settling",
                got: (n - self.settling / self.dt).max(0.0) as usize,
                needed: 16,
            });
        }
        Ok(())
    }

    /// Number of steps `round(T/h)`.
    pub fn steps(&self) -> usize {
        (self.duration / self.dt).round() as usize
    }
}

/// Road heights and velocities under each tyre at `t_n = n h`, `n = 0..=steps`.
#[derive(Debug, Clone, PartialEq)]
pub struct TyreInputs {
    /// `w_j(t_n)`, m, per tyre (the model's tyre order).
    pub height: [Vec<f64>; 6],
    /// `ẇ_j(t_n) = v·dw/dx`, m/s, per tyre.
    pub velocity: [Vec<f64>; 6],
}

impl TyreInputs {
    /// The exact harmonic sum under each tyre (no interpolation): tyre `j` is at road
    /// position `s_j(t) = v t + (x_j − x_rear)`, so it sees the front tyre's road delayed
    /// by `τ_j = (x_front − x_j)/v`; left tyres on the left track, right on the right.
    /// `ẇ = v·dw/dx` uses the exact derivative of the sum.
    pub fn generate(model: &TruckModel, cfg: &RideConfig) -> Result<Self> {
        cfg.validate()?;
        let v = cfg.speed;
        let steps = cfg.steps();
        let span = model.x_front() - model.x_rear();
        let length = v * steps as f64 * cfg.dt + span;
        let road = Road::new(&RoadSpec {
            spectrum: cfg.spectrum,
            length,
            components: None,
            seed: cfg.seed,
        })?;
        Self::from_road(model, &road, v, cfg.dt, steps)
    }

    /// As [`TyreInputs::generate`], on a given road.
    pub fn from_road(
        model: &TruckModel,
        road: &Road,
        v: f64,
        dt: f64,
        steps: usize,
    ) -> Result<Self> {
        let mut sampler = road.sampler(v * dt, steps + 1)?;
        let x_rear = model.x_rear();
        let need_velocity = model.tyres.iter().any(|t| t.c != 0.0);
        let mut height: [Vec<f64>; 6] = Default::default();
        let mut velocity: [Vec<f64>; 6] = Default::default();
        for (j, t) in model.tyres.iter().enumerate() {
            let x0 = t.x - x_rear;
            height[j] = vec![0.0; steps + 1];
            sampler.heights(t.track, x0, &mut height[j])?;
            velocity[j] = vec![0.0; steps + 1];
            if need_velocity {
                sampler.slopes(t.track, x0, &mut velocity[j])?;
                velocity[j].iter_mut().for_each(|s| *s *= v);
            }
        }
        Ok(TyreInputs { height, velocity })
    }
}

/// A simulated time history of both outputs.
#[derive(Debug, Clone, PartialEq)]
pub struct RideResponse {
    /// Time step, s.
    pub dt: f64,
    /// Settling time discarded by the statistics, s.
    pub settling: f64,
    /// `z̈` of the carriage at `t_n = n h`, m/s².
    pub carriage_floor: Vec<f64>,
    /// `z̈` of the cab at `t_n`, m/s².
    pub cab_floor: Vec<f64>,
}

impl RideResponse {
    /// The full history of an output.
    pub fn history(&self, out: Output) -> &[f64] {
        match out {
            Output::CarriageFloor => &self.carriage_floor,
            Output::CabFloor => &self.cab_floor,
        }
    }

    /// The history after the settling time (`t_n ≥ settling`).
    pub fn settled(&self, out: Output) -> &[f64] {
        let start = ((self.settling / self.dt).ceil() as usize).min(self.carriage_floor.len());
        &self.history(out)[start..]
    }

    /// RMS after settling, m/s².
    pub fn rms(&self, out: Output) -> f64 {
        let s = self.settled(out);
        (s.iter().map(|a| a * a).sum::<f64>() / s.len() as f64).sqrt()
    }

    /// ISO 2631-1 `W_k`-weighted RMS after settling (weighting applied in the frequency
    /// domain), m/s².
    pub fn wk_rms(&self, out: Output) -> Result<f64> {
        W_K.weighted_rms(self.settled(out), 1.0 / self.dt)
    }

    /// Welch PSD after settling (Hann, 50 % overlap, segments of `nseg` samples; see
    /// [`welch`]), (m/s²)²/Hz.
    pub fn psd(&self, out: Output, nseg: usize) -> Result<Psd> {
        welch(self.settled(out), 1.0 / self.dt, nseg)
    }
}

/// The Newmark integrator specialised to the truck (stack matrices).
pub type TruckIntegrator = Newmark<nalgebra::Const<NDOF>>;

/// Integrates the truck over the given tyre inputs, starting at static equilibrium on the
/// road heights at `t = 0` with zero velocity. Allocates only the output histories.
pub fn integrate(
    model: &TruckModel,
    inputs: &TyreInputs,
    dt: f64,
    settling: f64,
    newmark: NewmarkParams,
) -> Result<RideResponse> {
    let n = inputs.height[0].len();
    let mut nm = Newmark::new(model.m, model.c, model.k, dt, newmark)?;
    let rows: Vec<(usize, f64, f64, f64)> = model
        .tyres
        .iter()
        .map(|t| (crate::truck::AXLE_Z[t.axle], t.y, t.k, t.c))
        .collect();
    let force = |i: usize, f: &mut Vec15| {
        f.fill(0.0);
        for (j, &(d, y, k, c)) in rows.iter().enumerate() {
            let p = k * inputs.height[j][i] + c * inputs.velocity[j][i];
            f[d] += p;
            f[d + 1] += y * p;
        }
    };
    let mut f = Vec15::zeros();
    force(0, &mut f);
    let q0 = model.k.lu().solve(&f).ok_or(RoadError::Singular {
        what: "the stiffness matrix K",
    })?;
    nm.set_state(0.0, &q0, &Vec15::zeros(), &f)?;
    let mut carriage = Vec::with_capacity(n);
    let mut cab = Vec::with_capacity(n);
    carriage.push(nm.acceleration()[CARRIAGE_Z]);
    cab.push(nm.acceleration()[CAB_Z]);
    for i in 1..n {
        force(i, &mut f);
        nm.step(&f)?;
        let a = nm.acceleration();
        carriage.push(a[CARRIAGE_Z]);
        cab.push(a[CAB_Z]);
    }
    Ok(RideResponse {
        dt,
        settling,
        carriage_floor: carriage,
        cab_floor: cab,
    })
}

/// Generates the road under each tyre and integrates (see [`TyreInputs::generate`] and
/// [`integrate`]).
pub fn simulate(model: &TruckModel, cfg: &RideConfig) -> Result<RideResponse> {
    let inputs = TyreInputs::generate(model, cfg)?;
    integrate(model, &inputs, cfg.dt, cfg.settling, cfg.newmark)
}

/// Output acceleration per unit road height on each track at `f` Hz:
/// `H_track = −ω² o (K − ω²M + iωC)⁻¹ Σ_{j on track} g_jᵀ (k_j + iωc_j) e^{−iωτ_j}`,
/// for both outputs: `[[carriage_left, carriage_right], [cab_left, cab_right]]`.
pub fn track_response(model: &TruckModel, v: f64, f: f64) -> Result<[[Complex64; 2]; 2]> {
    let w = TAU * f;
    let to_c = |m: &Mat15| m.map(|x| Complex64::new(x, 0.0));
    let a: SMatrix<Complex64, NDOF, NDOF> =
        to_c(&(model.k - model.m * (w * w))) + to_c(&model.c) * Complex64::new(0.0, w);
    let lu = a.lu();
    let mut out = [[Complex64::new(0.0, 0.0); 2]; 2];
    for (ti, track) in Track::BOTH.iter().enumerate() {
        let mut rhs = SMatrix::<Complex64, NDOF, 1>::zeros();
        for t in model.tyres.iter().filter(|t| t.track == *track) {
            let g = t.row();
            let s =
                Complex64::new(t.k, w * t.c) * Complex64::from_polar(1.0, -w * model.delay(t, v));
            rhs += g.map(|x| Complex64::new(x, 0.0)) * s;
        }
        let x = lu.solve(&rhs).ok_or(RoadError::Singular {
            what: "the dynamic stiffness K − ω²M + iωC",
        })?;
        for (oi, o) in Output::BOTH.iter().enumerate() {
            out[oi][ti] = x[o.dof()] * (-w * w);
        }
    }
    Ok(out)
}

/// Frequency-domain statistics of one output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrequencyDomainRms {
    /// `sqrt(∫ S_a df)`, m/s².
    pub rms: f64,
    /// `sqrt(∫ S_a |W_k|² df)`, m/s².
    pub wk_rms: f64,
}

/// The RMS of both outputs from the frequency domain (MODEL.md §4):
/// `S_a(f) = Σ_tracks |H_track(f)|² G_d(f/v)/v` (independent tracks), integrated over
/// `v·n_lo ≤ f ≤ v·n_hi` by composite Simpson in `ln f` with [`FD_INTERVALS`] intervals.
/// Returns `[carriage floor, cab floor]`.
pub fn frequency_domain_rms(
    model: &TruckModel,
    cfg: &RideConfig,
) -> Result<[FrequencyDomainRms; 2]> {
    cfg.spectrum.validate()?;
    if !(cfg.speed.is_finite() && cfg.speed > 0.0) {
        return Err(RoadError::InvalidSpeed { value: cfg.speed });
    }
    let v = cfg.speed;
    let (a, b) = ((v * cfg.spectrum.n_lo).ln(), (v * cfg.spectrum.n_hi).ln());
    let h = (b - a) / FD_INTERVALS as f64;
    let mut acc = [[0.0; 2]; 2];
    for i in 0..=FD_INTERVALS {
        let f = if i == FD_INTERVALS {
            v * cfg.spectrum.n_hi
        } else {
            (a + i as f64 * h).exp()
        };
        let wgt = if i == 0 || i == FD_INTERVALS {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let n = (f / v).clamp(cfg.spectrum.n_lo, cfg.spectrum.n_hi);
        let g = cfg.spectrum.g_d(n) / v;
        let resp = track_response(model, v, f)?;
        let wk2 = W_K.magnitude(f).powi(2);
        for (oi, r) in resp.iter().enumerate() {
            let s = (r[0].norm_sqr() + r[1].norm_sqr()) * g * f * wgt; // d f = f d(ln f)
            acc[oi][0] += s;
            acc[oi][1] += s * wk2;
        }
    }
    let fin = |x: f64| (x * h / 3.0).sqrt();
    Ok([
        FrequencyDomainRms {
            rms: fin(acc[0][0]),
            wk_rms: fin(acc[0][1]),
        },
        FrequencyDomainRms {
            rms: fin(acc[1][0]),
            wk_rms: fin(acc[1][1]),
        },
    ])
}

/// Time- and frequency-domain statistics of one output.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct OutputSummary {
    /// RMS of the Newmark history after settling, m/s².
    pub rms_m_s2: f64,
    /// RMS from the frequency-domain formula, m/s².
    pub rms_frequency_domain_m_s2: f64,
    /// ISO 2631-1 `W_k`-weighted RMS of the Newmark history after settling, m/s².
    pub wk_rms_m_s2: f64,
    /// `W_k`-weighted RMS from the frequency domain, m/s².
    pub wk_rms_frequency_domain_m_s2: f64,
}

/// A ride run's statistics at both outputs.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RideSummary {
    /// Carriage floor centre.
    pub carriage_floor: OutputSummary,
    /// Cab floor.
    pub cab_floor: OutputSummary,
}

impl RideSummary {
    /// Combines a time history with the frequency-domain result for the same config.
    pub fn new(model: &TruckModel, cfg: &RideConfig, response: &RideResponse) -> Result<Self> {
        let fd = frequency_domain_rms(model, cfg)?;
        let one = |o: Output, f: &FrequencyDomainRms| -> Result<OutputSummary> {
            Ok(OutputSummary {
                rms_m_s2: response.rms(o),
                rms_frequency_domain_m_s2: f.rms,
                wk_rms_m_s2: response.wk_rms(o)?,
                wk_rms_frequency_domain_m_s2: f.wk_rms,
            })
        };
        Ok(RideSummary {
            carriage_floor: one(Output::CarriageFloor, &fd[0])?,
            cab_floor: one(Output::CabFloor, &fd[1])?,
        })
    }
}

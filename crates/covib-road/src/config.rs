//! The inputs of a ride run and their checks.

use crate::class::{RoadClass, RoadSpectrum};
use crate::error::{Result, RoadError};
use crate::newmark::NewmarkParams;
use crate::road::{MAX_COMPONENTS, RoadSpec};

/// Default settling time (choice): 5 s. The slowest decaying body mode of the baseline
/// truck has `|Re s| > 1 /s`, so 5 s is over five time constants; the tandem axles'
/// anti-phase bounce and roll are undamped when `c_tyre = 0` but do not reach the bodies.
/// The streaming `W_k` filter's slowest pole (the 0.4 Hz high pass, `|Re s| = 1.78 /s`)
/// has decayed to `1.4e-4` of its start by then.
pub const DEFAULT_SETTLING: f64 = 5.0;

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
    /// Welch segment length (samples) of the PSD accumulated per response point; `None`:
    /// no PSD.
    pub psd_segment: Option<usize>,
}

impl RideConfig {
    /// An ISO 8608 class at `speed` m/s: 60 s, 1 ms steps, seed 1, 5 s settling,
    /// average acceleration, no PSD.
    pub fn new(class: RoadClass, speed: f64) -> Self {
        RideConfig {
            spectrum: RoadSpectrum::iso8608(class),
            speed,
            duration: 60.0,
            dt: 1e-3,
            seed: 1,
            settling: DEFAULT_SETTLING,
            newmark: NewmarkParams::default(),
            psd_segment: None,
        }
    }

    /// The same at a speed in km/h.
    pub fn kmh(class: RoadClass, speed_kmh: f64) -> Self {
        Self::new(class, speed_kmh / 3.6)
    }

    /// Checks every input: speed, duration, step, band, the step rule
    /// `h ≤ 1/(10·v·n_hi)` (ten steps per period of the highest excitation frequency),
    /// settling time, at least 16 samples after settling, the Welch segment (even, ≥ 8,
    /// at most the samples after settling) and the road's component count for a road of
    /// length `v T` (see [`RideConfig::road_spec`]).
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
        self.road_spec(0.0)?;
        let settled = self.settled_samples();
        if settled < 16 {
            return Err(RoadError::SignalTooShort {
                what: "the time after settling",
                got: settled,
                needed: 16,
            });
        }
        if let Some(nseg) = self.psd_segment
            && (nseg < 8 || nseg % 2 == 1 || nseg > settled)
        {
            return Err(RoadError::SignalTooShort {
                what: "Welch PSD (segment length must be even and >= 8)",
                got: settled,
                needed: nseg.max(8) + nseg % 2,
            });
        }
        Ok(())
    }

    /// Number of steps `round(T/h)`; the record holds `steps + 1` samples, `t_n = n h`.
    pub fn steps(&self) -> usize {
        (self.duration / self.dt).round() as usize
    }

    /// The first sample used by the statistics, `ceil(settling/h)`.
    pub fn settling_step(&self) -> usize {
        ((self.settling / self.dt).ceil() as usize).min(self.steps() + 1)
    }

    /// Samples after settling, `steps + 1 − ceil(settling/h)`.
    pub fn settled_samples(&self) -> usize {
        self.steps() + 1 - self.settling_step()
    }

    /// The road of a run for a system whose inputs span `span = x_front − x_rear`: length
    /// `L = v·steps·h + span`, `K = ceil((n_hi − n_lo)·L)` (MODEL.md §4), this seed.
    ///
    /// Errors: `K` above [`MAX_COMPONENTS`] (a road too long for the duration).
    pub fn road_spec(&self, span: f64) -> Result<RoadSpec> {
        let length = self.speed * self.steps() as f64 * self.dt + span;
        let k = ((self.spectrum.n_hi - self.spectrum.n_lo) * length).ceil();
        if k.is_nan() || k > MAX_COMPONENTS as f64 {
            return Err(RoadError::RoadTooLong {
                duration: self.duration,
                speed: self.speed,
                length,
                components: k,
                max: MAX_COMPONENTS,
            });
        }
        Ok(RoadSpec {
            spectrum: self.spectrum,
            length,
            components: None,
            seed: self.seed,
        })
    }
}

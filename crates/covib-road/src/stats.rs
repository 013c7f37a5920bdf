//! Statistics of a response point, accumulated sample by sample as the integration runs:
//! memory independent of the duration.

use crate::error::Result;
use crate::iir::DigitalWeighting;
use crate::psd::{Psd, Welch};
use crate::weighting::W_K;

/// The running sums of one response point. Every sample goes through the `W_k` filter
/// (it starts at rest at `t = 0`); samples from the settling step on count in the sums.
#[derive(Debug)]
pub struct PointAccumulator {
    wk: DigitalWeighting,
    sum_sq: f64,
    wk_sum_sq: f64,
    peak: f64,
    count: usize,
    welch: Option<Welch>,
}

impl PointAccumulator {
    /// An empty accumulator at sampling rate `fs`, with a Welch PSD of `psd_segment`
    /// samples if asked.
    ///
    /// Errors: `fs` not finite and > 0; a bad segment length (see [`Welch::new`]).
    pub fn new(fs: f64, psd_segment: Option<usize>) -> Result<Self> {
        Ok(PointAccumulator {
            wk: W_K.digital(fs)?,
            sum_sq: 0.0,
            wk_sum_sq: 0.0,
            peak: 0.0,
            count: 0,
            welch: psd_segment.map(|n| Welch::new(fs, n)).transpose()?,
        })
    }

    /// Adds one sample `a`; `settled` says whether it counts in the statistics.
    #[inline]
    pub fn push(&mut self, a: f64, settled: bool) {
        let aw = self.wk.filter(a);
        if settled {
            self.sum_sq += a * a;
            self.wk_sum_sq += aw * aw;
            self.peak = self.peak.max(a.abs());
            self.count += 1;
            if let Some(w) = &mut self.welch {
                w.push(a);
            }
        }
    }

    /// The statistics so far.
    ///
    /// Errors: a PSD asked for with fewer samples than one segment.
    pub fn finish(&self, name: &str) -> Result<PointStats> {
        let n = self.count as f64;
        Ok(PointStats {
            name: name.to_string(),
            rms: (self.sum_sq / n).sqrt(),
            wk_rms: (self.wk_sum_sq / n).sqrt(),
            peak: self.peak,
            samples: self.count,
            psd: self.welch.as_ref().map(Welch::psd).transpose()?,
        })
    }
}

/// The time-domain statistics of one response point after settling.
#[derive(Debug, Clone, PartialEq)]
pub struct PointStats {
    /// The point's name.
    pub name: String,
    /// RMS of the vertical acceleration, `sqrt(Σ a_n² / N)`, m/s².
    pub rms: f64,
    /// RMS of the ISO 2631-1 `W_k`-weighted acceleration (recursive filter running from
    /// `t = 0`, see [`Weighting::digital`](crate::Weighting::digital)), m/s².
    pub wk_rms: f64,
    /// Largest `|a_n|`, m/s².
    pub peak: f64,
    /// Samples `N` in the statistics.
    pub samples: usize,
    /// Welch PSD of the acceleration, (m/s²)²/Hz, if asked for.
    pub psd: Option<Psd>,
}

/// The statistics of a ride run, one entry per response point (the model's order).
#[derive(Debug, Clone, PartialEq)]
pub struct RideStats {
    /// Time step, s.
    pub dt: f64,
    /// Settling time discarded by the statistics, s.
    pub settling: f64,
    /// Steps integrated.
    pub steps: usize,
    /// Per response point.
    pub points: Vec<PointStats>,
}

impl RideStats {
    /// The statistics of the point named `name`.
    pub fn point(&self, name: &str) -> Option<&PointStats> {
        self.points.iter().find(|p| p.name == name)
    }
}

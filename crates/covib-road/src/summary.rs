//! A ride run's time- and frequency-domain statistics side by side, per response point.

use crate::config::RideConfig;
use crate::error::{Result, RoadError};
use crate::frequency::frequency_domain_rms;
use crate::model::RideModel;
use crate::stats::RideStats;

/// Time- and frequency-domain statistics of one response point.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PointSummary {
    /// The point's name.
    pub name: String,
    /// RMS of the Newmark history after settling, m/s².
    pub rms_m_s2: f64,
    /// RMS from the frequency-domain formula, m/s².
    pub rms_frequency_domain_m_s2: f64,
    /// ISO 2631-1 `W_k`-weighted RMS of the Newmark history after settling (recursive
    /// filter), m/s².
    pub wk_rms_m_s2: f64,
    /// `W_k`-weighted RMS from the frequency domain, m/s².
    pub wk_rms_frequency_domain_m_s2: f64,
    /// Largest `|a|` of the Newmark history after settling, m/s².
    pub peak_m_s2: f64,
}

/// A ride run's statistics at every response point (the model's order).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RideSummary {
    /// Per response point.
    pub points: Vec<PointSummary>,
}

impl RideSummary {
    /// Combines a run's statistics with the frequency-domain result for the same model
    /// and config.
    ///
    /// Errors: as [`frequency_domain_rms`]; `stats` of another model (other points).
    pub fn new(model: &RideModel, cfg: &RideConfig, stats: &RideStats) -> Result<Self> {
        let fd = frequency_domain_rms(model, cfg)?;
        if stats.points.len() != model.points.len() {
            return Err(RoadError::DimensionMismatch {
                what: "the statistics' response points",
                expected: model.points.len(),
                got: stats.points.len(),
            });
        }
        let points = stats
            .points
            .iter()
            .zip(&fd)
            .map(|(t, f)| PointSummary {
                name: t.name.clone(),
                rms_m_s2: t.rms,
                rms_frequency_domain_m_s2: f.rms,
                wk_rms_m_s2: t.wk_rms,
                wk_rms_frequency_domain_m_s2: f.wk_rms,
                peak_m_s2: t.peak,
            })
            .collect();
        Ok(RideSummary { points })
    }

    /// The summary of the point named `name`.
    pub fn point(&self, name: &str) -> Option<&PointSummary> {
        self.points.iter().find(|p| p.name == name)
    }
}

//! Paper Fig 4 and row T1: the carriage floor acceleration on a B-class road.

use anyhow::Result;
use covib_vehicle::Params;

use crate::Settings;
use crate::verdict::{Row, Verdict};

/// Fig 4's files, row T1 and a summary paragraph for the report.
pub struct RideOut {
    /// Generated files.
    pub files: Vec<(String, String)>,
    /// Row T1.
    pub row: Row,
    /// What was run.
    pub summary: String,
}

/// Runs the ride simulations.
pub fn run(_base: &Params, _s: &Settings) -> Result<RideOut> {
    Ok(RideOut {
        files: vec![],
        row: Row {
            id: "T1".into(),
            figure: "4".into(),
            paper: "carriage floor acceleration, B road, 40-80 km/h, agrees with a road test".into(),
            ours: "-".into(),
            verdict: Verdict::NotYetAvailable("the 15-DOF ride model is not committed yet".into()),
            note: String::new(),
        },
        summary: String::new(),
    })
}

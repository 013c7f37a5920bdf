//! The design study: Table 2 (contributions), Fig 15 (the network) and rows N1-N4.

use anyhow::Result;

use crate::Settings;
use crate::verdict::Row;

/// The study's files, rows and a summary paragraph.
pub struct StudyOut {
    /// Generated files.
    pub files: Vec<(String, String)>,
    /// Table 2 rows.
    pub table2_rows: Vec<Row>,
    /// N1-N4.
    pub n_rows: Vec<Row>,
    /// What was run.
    pub summary: String,
}

/// Runs the study.
pub fn run(_s: &Settings) -> Result<StudyOut> {
    Ok(StudyOut { files: vec![], table2_rows: vec![], n_rows: vec![], summary: String::new() })
}

//! The crate's error type.

use covib_doe::DoeError;
use covib_system::SystemError;

/// Errors of a study.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The system cannot be studied as described (no study parameters, no `[coupling]`).
    #[error("{0}")]
    Space(String),
    /// A design-of-experiments step failed (sampling, fit or network).
    #[error(transparent)]
    Doe(#[from] DoeError),
    /// The system could not be analysed at one sample.
    #[error("sample {index} of the study (row {row} of samples.csv): {source}")]
    Sample {
        /// The sample's index (0-based).
        index: usize,
        /// Its row in `samples.csv` (1-based, after the header).
        row: usize,
        /// What went wrong.
        source: SystemError,
    },
}

/// `Result` with [`StudyError`].
pub type Result<T> = std::result::Result<T, StudyError>;

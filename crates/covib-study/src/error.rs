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
    /// The system could not be analysed at one row of the Saltelli design.
    #[error("row {index} of the Saltelli design ({what}): {source}")]
    DesignRow {
        /// The row's index in the design (0-based).
        index: usize,
        /// Which matrix and base point the row comes from.
        what: String,
        /// What went wrong.
        source: SystemError,
    },
    /// The system could not be analysed at a design of the optimization.
    #[error("design {index} of generation {generation} of the optimization: {source}")]
    Design {
        /// Generation (0: the initial population).
        generation: usize,
        /// The design's position in that generation.
        index: usize,
        /// What went wrong.
        source: SystemError,
    },
    /// The Sobol indices of one output could not be computed.
    #[error("the Sobol indices of {output}: {source}")]
    Indices {
        /// The output (`gamma_cab`, ...).
        output: String,
        /// Why.
        source: DoeError,
    },
    /// A shard that is not `K/N` with `1 ≤ K ≤ N`, or more shards than rows.
    #[error("shard `{text}`: {rule}")]
    Shard {
        /// The shard as given.
        text: String,
        /// The rule it breaks.
        rule: String,
    },
    /// A shard's rows file does not hold what its run says.
    #[error("{file}, line {line}: {rule}")]
    ShardRows {
        /// The file.
        file: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        rule: String,
    },
    /// An output name that the system does not have.
    #[error(
        "unknown output `{name}`{}; the outputs of this system are {valid}",
        suggestion.as_ref().map_or(String::new(), |s| format!("; did you mean `{s}`?"))
    )]
    UnknownOutput {
        /// The name as given.
        name: String,
        /// The closest valid name.
        suggestion: Option<String>,
        /// The valid names, as a list for people.
        valid: String,
    },
    /// An objective or constraint set that cannot be optimized.
    #[error("{0}")]
    Objectives(String),
    /// A constraint that is not `OUT <= V` or `OUT >= V`.
    #[error("constraint `{text}`: {rule}")]
    Constraint {
        /// The constraint as given.
        text: String,
        /// The rule it breaks.
        rule: String,
    },
    /// No design of the last generation satisfies every constraint.
    #[error(
        "no design of the last generation satisfies every constraint ({constraints}): relax \
         them, or raise the population or the generations"
    )]
    Infeasible {
        /// The constraints, as typed.
        constraints: String,
    },
    /// A chart could not be drawn.
    #[error("drawing {what} failed: {reason}")]
    Chart {
        /// Which chart.
        what: String,
        /// Why.
        reason: String,
    },
}

/// `Result` with [`StudyError`].
pub type Result<T> = std::result::Result<T, StudyError>;

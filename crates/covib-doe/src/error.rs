//! The crate's error type.

/// Everything that can go wrong in `covib-doe`; every message says what was wrong and
/// what is allowed.
#[derive(Debug, thiserror::Error)]
pub enum DoeError {
    /// A size that must be positive was zero.
    #[error("{what} must be at least 1, got 0")]
    ZeroSize {
        /// Which size.
        what: &'static str,
    },
    /// Two sizes that must agree do not.
    #[error("{what}: expected {expected}, got {got}")]
    SizeMismatch {
        /// Which quantity.
        what: &'static str,
        /// The size required.
        expected: usize,
        /// The size given.
        got: usize,
    },
    /// A value that must be finite was NaN or infinite.
    #[error("{what}[{index}] must be finite, got {value}")]
    NonFinite {
        /// Which array.
        what: &'static str,
        /// Flat index of the offending value.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A variable's bounds are not an interval of positive width.
    #[error("bounds of variable {index} must be finite with lo < hi, got [{lo}, {hi}]")]
    InvalidBounds {
        /// Variable index.
        index: usize,
        /// Lower bound given.
        lo: f64,
        /// Upper bound given.
        hi: f64,
    },
    /// Not enough samples for the requested fit.
    #[error("too few samples for {what}: need at least {needed}, got {got}")]
    TooFewSamples {
        /// What the samples are for.
        what: &'static str,
        /// The minimum.
        needed: usize,
        /// The number available.
        got: usize,
    },
    /// A numerical parameter is outside its allowed range.
    #[error("parameter {name} must be {allowed}, got {value}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Value given.
        value: f64,
        /// The rule broken, e.g. "in [0, 1)".
        allowed: &'static str,
    },
    /// The regression matrix has (numerically) dependent columns.
    #[error(
        "regression matrix is rank deficient: |R[{column},{column}]| = {pivot:e} is below the \
         tolerance {tolerance:e}; the samples do not determine all {terms} coefficients"
    )]
    RankDeficient {
        /// Column of the first negligible pivot.
        column: usize,
        /// The pivot's magnitude.
        pivot: f64,
        /// The tolerance used.
        tolerance: f64,
        /// The number of model terms.
        terms: usize,
    },
    /// An input or output column is constant, so min-max scaling is undefined.
    #[error("{what} column {index} is constant ({value}); min-max scaling needs min < max")]
    ConstantColumn {
        /// "input" or "output".
        what: &'static str,
        /// Column index.
        index: usize,
        /// The constant value.
        value: f64,
    },
    /// All non-intercept coefficients are zero, so contributions are undefined.
    #[error("all non-intercept coefficients are zero: contributions are undefined (0/0)")]
    DegenerateContributions,
    /// A serialized network could not be read or written.
    #[error("network JSON: {0}")]
    Json(#[from] serde_json::Error),
}

/// Result type of this crate.
pub type Result<T> = std::result::Result<T, DoeError>;

/// Checks that every value of `values` is finite.
pub(crate) fn check_finite(what: &'static str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(DoeError::NonFinite {
            what,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

//! The crate's error type.

use std::fmt;

/// One problem with one parameter value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// The name is not registered.
    #[error("unknown parameter `{name}`{}", suggestion_text(.suggestion))]
    Unknown {
        /// The name given.
        name: String,
        /// The closest registered name, if any is close.
        suggestion: Option<&'static str>,
    },
    /// The JSON value is not a number.
    #[error("parameter `{name}` must be a number, got {found}")]
    NotANumber {
        /// The parameter.
        name: String,
        /// What was found instead, e.g. `a string ("abc")`.
        found: String,
    },
    /// The value breaks the parameter's physical rule.
    #[error("parameter `{name}` = {value}: {rule}")]
    OutOfRange {
        /// The parameter.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// The rule broken, e.g. "a mass must be finite and > 0".
        rule: &'static str,
    },
}

fn suggestion_text(s: &Option<&'static str>) -> String {
    match s {
        Some(n) => format!(" (did you mean `{n}`? `covib params` lists every name)"),
        None => " (`covib params` lists every name)".to_string(),
    }
}

/// Errors of `covib-vehicle`.
#[derive(Debug, thiserror::Error)]
pub enum VehicleError {
    /// One or more parameter values are invalid; every problem is listed.
    #[error("{}", ProblemList(.0))]
    Params(Vec<ParamError>),
    /// The configuration text is not valid JSON.
    #[error("the configuration is not valid JSON: {0}")]
    Json(String),
    /// The configuration is valid JSON but not an object of name → number.
    #[error("the configuration must be a JSON object of parameter name -> number, got {0}")]
    NotAnObject(&'static str),
    /// A sweep was asked for with invalid settings.
    #[error("{0}")]
    Sweep(String),
    /// The system could not be built (a mount-model error).
    #[error(transparent)]
    Mount(#[from] covib_mount::Error),
    /// The coupling analysis failed (for example the system is not asymptotically stable).
    #[error(transparent)]
    Coupling(#[from] covib_coupling::CouplingError),
}

struct ProblemList<'a>(&'a [ParamError]);

impl fmt::Display for ProblemList<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, p) in self.0.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{p}")?;
        }
        Ok(())
    }
}

/// `Result` with [`VehicleError`].
pub type Result<T> = std::result::Result<T, VehicleError>;

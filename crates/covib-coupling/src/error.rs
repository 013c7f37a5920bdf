//! The crate's error type.

use num_complex::Complex64;

/// Everything that can go wrong in the coupling analysis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CouplingError {
    /// A global matrix of the assembly does not have the size implied by its bodies.
    #[error(
        "matrix {matrix} is {rows}x{cols}, but the bodies have {expected} DOFs in all, so it must be {expected}x{expected}"
    )]
    DimensionMismatch {
        /// Which matrix (`"M"`, `"C"` or `"K"`).
        matrix: &'static str,
        /// Rows found.
        rows: usize,
        /// Columns found.
        cols: usize,
        /// The total number of DOFs.
        expected: usize,
    },
    /// The body blocks do not tile `0..n` in order without gaps or overlaps, or a body has no DOF.
    #[error(
        "body '{body}' covers coordinates {start}..{end}, but it must start at {expected_start} and keep at least one DOF (body blocks tile the coordinate vector in order)"
    )]
    BodyLayout {
        /// The body at fault.
        body: String,
        /// First coordinate it claims.
        start: usize,
        /// One past its last coordinate.
        end: usize,
        /// Where it should start.
        expected_start: usize,
    },
    /// A matrix entry is NaN or infinite.
    #[error(
        "matrix {matrix} has a non-finite entry {value} at ({row}, {col}); all entries must be finite"
    )]
    NonFinite {
        /// Which matrix.
        matrix: &'static str,
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
        /// The value found.
        value: f64,
    },
    /// A body name is not in the assembly.
    #[error("unknown body '{name}'; the assembly has: {valid}")]
    UnknownBody {
        /// The name asked for.
        name: String,
        /// The names that exist, comma separated.
        valid: String,
    },
    /// A body is named twice among the basis and the sprung bodies.
    #[error(
        "body '{name}' is listed more than once; the basis and each sprung body must be distinct"
    )]
    DuplicateBody {
        /// The repeated name.
        name: String,
    },
    /// A body of the assembly is neither the basis nor a sprung body.
    #[error(
        "body '{name}' is neither the basis nor a sprung body; every body of the assembly must be listed"
    )]
    UnlistedBody {
        /// The body left out.
        name: String,
    },
    /// A body's mass block is not symmetric positive definite.
    #[error("mass block of body '{body}' is not symmetric positive definite; M_b must be")]
    MassNotPositiveDefinite {
        /// The body.
        body: String,
    },
    /// The mass matrix couples two bodies (an off-diagonal block is nonzero).
    #[error(
        "the mass matrix couples bodies '{a}' and '{b}' (largest entry {magnitude:e}); M must be block diagonal, bodies interact through C and K only"
    )]
    MassCoupling {
        /// First body.
        a: String,
        /// Second body.
        b: String,
        /// Largest absolute entry of the offending block.
        magnitude: f64,
    },
    /// Two bodies interact through `C` or `K`, but they are not a listed (basis, sprung) pair.
    #[error(
        "bodies '{a}' and '{b}' interact through {matrix} (largest entry {magnitude:e}), but no listed coupling covers the pair; only the basis and a sprung body may interact, otherwise D_uncoupled + ΣA_i would not be the whole system"
    )]
    UncoveredInteraction {
        /// First body.
        a: String,
        /// Second body.
        b: String,
        /// `"C"` or `"K"`.
        matrix: &'static str,
        /// Largest absolute entry of the offending block.
        magnitude: f64,
    },
    /// A matrix handed to a Lyapunov solve is not square or is empty.
    #[error("matrix must be square and non-empty, got {rows}x{cols}")]
    NotSquare {
        /// Rows found.
        rows: usize,
        /// Columns found.
        cols: usize,
    },
    /// The state matrix is not Hurwitz (within the margin), so `H` does not exist.
    #[error(
        "state matrix is not Hurwitz: eigenvalue {eigenvalue} has real part {re:e}, but every real part must be below -√ε·max|s| = {margin:e}",
        re = eigenvalue.re
    )]
    NotHurwitz {
        /// The eigenvalue with the largest real part.
        eigenvalue: Complex64,
        /// The margin `-√ε·max|s|` it had to be below.
        margin: f64,
    },
    /// The real Schur (or symmetric eigen) iteration did not converge within its cap.
    #[error("{what} of a {n}x{n} matrix did not converge within {max_iterations} iterations")]
    NoConvergence {
        /// Which iteration (`"real Schur form"`, `"symmetric eigenvalues"`).
        what: &'static str,
        /// Matrix size.
        n: usize,
        /// The iteration cap.
        max_iterations: usize,
    },
    /// The Lyapunov solution does not satisfy its equation to working accuracy.
    #[error("Lyapunov residual ‖DᵀH + HD + I‖_F = {residual:e} exceeds the bound {bound:e}")]
    LyapunovResidual {
        /// The residual found.
        residual: f64,
        /// The bound `c·n·ε·‖D‖_F·‖H‖_F` it had to meet.
        bound: f64,
    },
    /// A complex frequency `s` or a frequency in Hz is NaN or infinite.
    #[error("frequency must be finite, got {value}")]
    NonFiniteFrequency {
        /// The value found (for a frequency in Hz the imaginary part is zero).
        value: Complex64,
    },
    /// `sI - D` is singular (to working precision) at the requested `s`.
    #[error("sI - D is singular at s = {s}: s is (numerically) an eigenvalue of the state matrix")]
    SingularAtS {
        /// The complex frequency.
        s: Complex64,
    },
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, CouplingError>;

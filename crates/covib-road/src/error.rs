//! The crate's error type.

/// Errors of `covib-road`: every invalid input is reported with the value given and the
/// rule it breaks.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RoadError {
    /// The road class is not one of ISO 8608's A..H.
    #[error("unknown road class `{given}`: ISO 8608 classes are A, B, C, D, E, F, G, H")]
    UnknownClass {
        /// What was given.
        given: String,
    },
    /// The vehicle speed is not finite and > 0.
    #[error("speed must be finite and > 0 m/s, got {value}")]
    InvalidSpeed {
        /// The speed given, m/s.
        value: f64,
    },
    /// The simulated duration is not finite and > 0.
    #[error("duration must be finite and > 0 s, got {value}")]
    InvalidDuration {
        /// The duration given, s.
        value: f64,
    },
    /// The time step is not finite and > 0.
    #[error("time step must be finite and > 0 s, got {value}")]
    InvalidTimeStep {
        /// The step given, s.
        value: f64,
    },
    /// The time step cannot resolve the highest excitation frequency `v·n_hi`.
    #[error(
        "time step {dt} s is too coarse: the road band reaches v·n_hi = {f_max} Hz, and the rule \
         dt <= 1/(10·v·n_hi) allows at most {limit} s"
    )]
    TimeStepTooCoarse {
        /// The step given, s.
        dt: f64,
        /// The highest excitation frequency `v·n_hi`, Hz.
        f_max: f64,
        /// The largest admissible step `1/(10·v·n_hi)`, s.
        limit: f64,
    },
    /// The profile length is not finite and > 0.
    #[error("profile length must be finite and > 0 m, got {value}")]
    InvalidLength {
        /// The length given, m.
        value: f64,
    },
    /// The sample spacing is not finite and > 0.
    #[error("sample spacing dx must be finite and > 0 m, got {value}")]
    InvalidSpacing {
        /// The spacing given, m.
        value: f64,
    },
    /// The sample spacing cannot resolve the shortest wavelength `1/n_hi`.
    #[error(
        "sample spacing dx = {dx} m is too coarse for the band's n_hi = {n_hi} cycles/m: the rule \
         dx <= 1/(4·n_hi) allows at most {limit} m"
    )]
    SpacingTooCoarse {
        /// The spacing given, m.
        dx: f64,
        /// The upper band edge, cycles/m.
        n_hi: f64,
        /// The largest admissible spacing `1/(4·n_hi)`, m.
        limit: f64,
    },
    /// The spatial-frequency band is not `0 < n_lo < n_hi`, both finite.
    #[error(
        "road band must satisfy 0 < n_lo < n_hi (finite, cycles/m), got n_lo = {n_lo}, n_hi = {n_hi}"
    )]
    InvalidBand {
        /// Lower edge given.
        n_lo: f64,
        /// Upper edge given.
        n_hi: f64,
    },
    /// The waviness exponent is not finite and > 0.
    #[error("waviness exponent w must be finite and > 0, got {value}")]
    InvalidWaviness {
        /// The exponent given.
        value: f64,
    },
    /// The number of harmonic components is zero or too large.
    #[error("number of harmonic components must be between 1 and {max}, got {value}")]
    InvalidComponents {
        /// The count given (or implied by the length).
        value: usize,
        /// The largest count allowed.
        max: usize,
    },
    /// A profile or time history would have too many samples.
    #[error("{what} would need {value} samples; at most {max} are allowed")]
    TooManySamples {
        /// What was being sampled.
        what: &'static str,
        /// The number of samples needed.
        value: usize,
        /// The largest count allowed.
        max: usize,
    },
    /// The simulated duration does not exceed the settling time.
    #[error(
        "duration {duration} s must exceed the settling time {settling} s (statistics use only \
         the time after settling)"
    )]
    DurationShorterThanSettling {
        /// The duration given, s.
        duration: f64,
        /// The settling time, s.
        settling: f64,
    },
    /// The settling time is not finite and >= 0.
    #[error("settling time must be finite and >= 0 s, got {value}")]
    InvalidSettling {
        /// The settling time given, s.
        value: f64,
    },
    /// Newmark parameters outside the implicit family.
    #[error(
        "Newmark parameters must satisfy beta > 0 and gamma >= 0 (finite), got beta = {beta}, gamma = {gamma}"
    )]
    InvalidNewmark {
        /// β given.
        beta: f64,
        /// γ given.
        gamma: f64,
    },
    /// Matrices or vectors of mismatched sizes.
    #[error("{what} has size {got}, expected {expected}")]
    DimensionMismatch {
        /// Which input.
        what: &'static str,
        /// The size expected.
        expected: usize,
        /// The size given.
        got: usize,
    },
    /// A matrix that must be inverted is singular or not finite.
    #[error("{what} is singular (or not finite) and cannot be inverted")]
    Singular {
        /// Which matrix.
        what: &'static str,
    },
    /// A signal is too short for the requested analysis.
    #[error("{what}: signal has {got} samples, at least {needed} are needed")]
    SignalTooShort {
        /// Which analysis.
        what: &'static str,
        /// Samples given.
        got: usize,
        /// Samples needed.
        needed: usize,
    },
    /// A value of the ride model is NaN or infinite.
    #[error("{what} holds a value that is not finite")]
    NotFinite {
        /// Which part of the model.
        what: String,
    },
    /// A matrix or vector of the ride model has the wrong size.
    #[error("{what} has size {got}, expected {expected} (the number of DOFs)")]
    ModelSize {
        /// Which part of the model.
        what: String,
        /// The size expected.
        expected: usize,
        /// The size given.
        got: usize,
    },
    /// A matrix of the ride model that must be symmetric is not.
    #[error(
        "the matrix {what} must be symmetric: entry ({row}, {col}) is {value} but ({col}, {row}) is \
         {transposed}"
    )]
    NotSymmetric {
        /// Which matrix.
        what: &'static str,
        /// Row of the offending entry.
        row: usize,
        /// Column of the offending entry.
        col: usize,
        /// `a[row, col]`.
        value: f64,
        /// `a[col, row]`.
        transposed: f64,
    },
    /// A matrix that must be positive definite is not.
    #[error("{what} must be symmetric positive definite")]
    NotPositiveDefinite {
        /// Which matrix.
        what: &'static str,
    },
    /// The ride model has no road input.
    #[error(
        "the system has no road input, so it cannot be simulated on a road: give a mount to the \
         ground `input = \"left\"` or `\"right\"`"
    )]
    NoRoadInput,
    /// A mount carries a road input but has no ground end (or no body end).
    #[error(
        "mount `{mount}` carries a road input but does not join a body to the ground: the road \
         moves a ground point, so `input` needs `to = \"ground\"` (or `from`) and a body at the \
         other end"
    )]
    InputWithoutGround {
        /// The mount's name.
        mount: String,
    },
    /// Every damping of the system is zero.
    #[error(
        "{origin}: every damping of the system is zero, and the ride needs damping (the \
         frequency-domain response is infinite at the resonances and the time response never \
         settles): give its mounts a damping"
    )]
    Undamped {
        /// The system file.
        origin: String,
    },
    /// A rule of the system file's values is broken (every problem, each naming its entry).
    #[error(transparent)]
    System(#[from] covib_system::Problems),
    /// The system's bodies could not be assembled.
    #[error("{origin}: the system cannot be assembled: {message}")]
    Assembly {
        /// The system file.
        origin: String,
        /// What `covib-mount` said.
        message: String,
    },
    /// The ride model has no response point.
    #[error(
        "the system has no response point, so a ride simulation has nothing to report: add a \
         `[[point]]` (a body and a point on it)"
    )]
    NoResponsePoint,
    /// Two inputs or two points share a name.
    #[error("two {kind}s are named `{name}`: names must be unique")]
    DuplicateName {
        /// `"road input"` or `"response point"`.
        kind: &'static str,
        /// The repeated name.
        name: String,
    },
    /// The road a ride run needs has more harmonic components than allowed.
    #[error(
        "a {duration} s run at {speed} m/s needs a road of {length} m, whose K = \
         ceil((n_hi − n_lo)·L) = {components} harmonic components exceed the {max} allowed: \
         shorten the duration"
    )]
    RoadTooLong {
        /// The duration given, s.
        duration: f64,
        /// The speed given, m/s.
        speed: f64,
        /// The road length `v T + (x_front − x_rear)`, m.
        length: f64,
        /// The components it would need.
        components: f64,
        /// The largest count allowed.
        max: usize,
    },
    /// The sampling rate is not finite and > 0.
    #[error("sampling rate must be finite and > 0 Hz, got {value}")]
    InvalidSampleRate {
        /// The rate given, Hz.
        value: f64,
    },
}

/// `Result` with [`RoadError`].
pub type Result<T> = std::result::Result<T, RoadError>;

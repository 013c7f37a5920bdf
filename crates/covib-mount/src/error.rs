//! The crate's error type: every rule that a body, mount or system can break.

use crate::Dof;

/// Result type of this crate.
pub type Result<T> = std::result::Result<T, Error>;

/// What was wrong with a body, a mount, an orientation or a system.
///
/// Each variant names the offending item and value and states the rule that was broken.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A body or mount was given an empty name.
    #[error("{what} name must not be empty")]
    EmptyName {
        /// `"body"` or `"mount"`.
        what: &'static str,
    },
    /// The mass is not finite or not strictly positive.
    #[error("mass of body `{body}` must be finite and > 0 kg, got {value}")]
    InvalidMass {
        /// The body's name.
        body: String,
        /// The mass given.
        value: f64,
    },
    /// An entry of the inertia tensor is NaN or infinite.
    #[error("inertia of body `{body}` must be finite, got {value} at entry ({row}, {col})")]
    NonFiniteInertia {
        /// The body's name.
        body: String,
        /// Row of the entry (0 = x).
        row: usize,
        /// Column of the entry (0 = x).
        col: usize,
        /// The entry given.
        value: f64,
    },
    /// The inertia tensor is not symmetric.
    #[error(
        "inertia of body `{body}` must be symmetric, got I[{row}][{col}] = {upper} \
         but I[{col}][{row}] = {lower}"
    )]
    AsymmetricInertia {
        /// The body's name.
        body: String,
        /// Row of the upper entry.
        row: usize,
        /// Column of the upper entry.
        col: usize,
        /// The entry `I[row][col]`.
        upper: f64,
        /// The entry `I[col][row]`.
        lower: f64,
    },
    /// The inertia tensor restricted to the kept rotational DOFs is not positive definite.
    #[error(
        "inertia of body `{body}` restricted to its kept rotations ({rotations}) must be \
         positive definite, but its smallest eigenvalue is {min_eigenvalue} kg m²"
    )]
    InertiaNotPositiveDefinite {
        /// The body's name.
        body: String,
        /// The kept rotational DOFs, e.g. `"alpha, beta"`.
        rotations: String,
        /// The smallest eigenvalue of the restricted tensor.
        min_eigenvalue: f64,
    },
    /// A body keeps none of the six rigid DOFs.
    #[error("body `{body}` must keep at least one of the DOFs x, y, z, alpha, beta, gamma")]
    NoDofs {
        /// The body's name.
        body: String,
    },
    /// A DOF appears more than once in a body's DOF list.
    #[error("body `{body}` lists DOF {dof} more than once; each DOF may appear at most once")]
    DuplicateDof {
        /// The body's name.
        body: String,
        /// The repeated DOF.
        dof: Dof,
    },
    /// A body's global position has a NaN or infinite coordinate.
    #[error("global position of body `{body}` must be finite, got {value:?} m")]
    NonFinitePosition {
        /// The body's name.
        body: String,
        /// The position given.
        value: [f64; 3],
    },
    /// An Euler angle is NaN or infinite.
    #[error("Euler angle {angle} must be finite (radians), got {value}")]
    NonFiniteAngle {
        /// `"psi"` (precession), `"theta"` (nutation) or `"phi"` (rotation).
        angle: &'static str,
        /// The angle given.
        value: f64,
    },
    /// A principal stiffness is negative, NaN or infinite.
    #[error("stiffness k_{axis} of mount `{mount}` must be finite and >= 0 N/m, got {value}")]
    InvalidStiffness {
        /// The mount's name.
        mount: String,
        /// The local axis, `'x'`, `'y'` or `'z'`.
        axis: char,
        /// The stiffness given.
        value: f64,
    },
    /// A principal damping is negative, NaN or infinite.
    #[error("damping c_{axis} of mount `{mount}` must be finite and >= 0 N s/m, got {value}")]
    InvalidDamping {
        /// The mount's name.
        mount: String,
        /// The local axis, `'x'`, `'y'` or `'z'`.
        axis: char,
        /// The damping given.
        value: f64,
    },
    /// A mount's attachment point has a NaN or infinite coordinate.
    #[error("attachment point of mount `{mount}` on body `{body}` must be finite, got {value:?} m")]
    NonFinitePoint {
        /// The mount's name.
        mount: String,
        /// The body the point lies on.
        body: String,
        /// The point given.
        value: [f64; 3],
    },
    /// A lever end lists no body.
    #[error("mount `{mount}` has a lever end with no bodies; a lever needs at least one body")]
    EmptyLever {
        /// The mount's name.
        mount: String,
    },
    /// A lever weight is NaN or infinite.
    #[error("lever weight of body `{body}` in mount `{mount}` must be finite, got {value}")]
    InvalidLeverWeight {
        /// The mount's name.
        mount: String,
        /// The body whose weight is wrong.
        body: String,
        /// The weight given.
        value: f64,
    },
    /// Both ends of a mount are the same body, or both are the ground, or a body appears
    /// twice among the parts of its ends.
    #[error("mount `{mount}` must join two distinct ends, but both ends are {end}")]
    SameEnds {
        /// The mount's name.
        mount: String,
        /// `"the ground"` or `"body `name`"`.
        end: String,
    },
    /// New numbers for a built mount or system do not match its parts (one point per
    /// part of both ends, one weight per lever part), or name an index it does not have.
    #[error("{what}: expected {expected}, got {got}")]
    CountMismatch {
        /// What was counted, with the mount or system it belongs to.
        what: String,
        /// How many there are.
        expected: usize,
        /// How many were given.
        got: usize,
    },
    /// A body with this name is already in the system.
    #[error("body `{name}` is already in the system; body names must be unique")]
    DuplicateBody {
        /// The repeated name.
        name: String,
    },
    /// A mount with this name is already in the system.
    #[error("mount `{name}` is already in the system; mount names must be unique")]
    DuplicateMount {
        /// The repeated name.
        name: String,
    },
    /// A mount refers to a body that has not been added to the system.
    #[error(
        "mount `{mount}` refers to body `{body}`, which is not in the system \
         (add bodies before their mounts; known bodies: [{known}])"
    )]
    UnknownBody {
        /// The mount's name.
        mount: String,
        /// The missing body's name.
        body: String,
        /// The names of the bodies in the system, comma-separated.
        known: String,
    },
    /// A system without bodies was assembled.
    #[error("system has no bodies; add at least one body before assembling")]
    EmptySystem,
    /// A body index passed to an [`Assembly`](crate::Assembly) accessor is out of range.
    #[error("body index {index} is out of range; the assembly has {count} bodies")]
    BodyIndexOutOfRange {
        /// The index given.
        index: usize,
        /// The number of bodies.
        count: usize,
    },
    /// An [`Assembly`](crate::Assembly) whose body blocks do not fit its matrices.
    #[error(
        "assembly is inconsistent: body `{body}` occupies coordinates up to {end}, \
         but the matrices are {size}x{size}"
    )]
    InconsistentAssembly {
        /// The body whose block does not fit.
        body: String,
        /// One past the body's last coordinate.
        end: usize,
        /// The size of the global matrices.
        size: usize,
    },
}

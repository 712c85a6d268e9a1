//! What can be wrong with robot parameters, and where.

use std::path::PathBuf;

use crate::Leg;

/// Why robot parameters could not be read, written or accepted.
///
/// `field` names the offending parameter by its dotted path in [`RobotParams`](super::RobotParams)
/// and in the TOML file, with 0-based indices: `"proximal.mass"`, `"platform.inertia"`,
/// `"leg_azimuths[1]"`, `"platform.inertia[0][2]"`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParamsError {
    /// A file could not be read or written.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What failed and the operating system's reason.
        message: String,
    },
    /// The text is not valid TOML, or does not describe `RobotParams` (wrong type, array of
    /// the wrong length, unknown field, or a missing field of an inline table).
    #[error("invalid robot parameters at line {line}, column {column}: {message}")]
    Toml {
        /// 1-based line of the error in the text.
        line: usize,
        /// 1-based column (in characters) of the error in its line.
        column: usize,
        /// The TOML parser's description of the error.
        message: String,
    },
    /// A TOML text longer than the limit for a robot file.
    #[error("robot parameters of {bytes} bytes exceed the limit of {limit} bytes (1 MiB); a robot file is a few KB")]
    TooLarge {
        /// Length of the text \[bytes\].
        bytes: usize,
        /// The limit, [`MAX_ROBOT_FILE_BYTES`](crate::MAX_ROBOT_FILE_BYTES) \[bytes\].
        limit: usize,
    },
    /// A required field is absent from the TOML text.
    #[error("invalid robot parameters: missing field `{field}`")]
    MissingField {
        /// Its dotted path: `"theta_b"`, or `"distal.mass"` for a field of a body table.
        field: String,
    },
    /// A number is NaN or infinite.
    #[error("{field} must be a finite number")]
    NonFinite {
        /// The offending parameter.
        field: String,
    },
    /// A body mass is zero or negative \[kg\].
    #[error("{field} must be positive, got {value}")]
    NonPositiveMass {
        /// The offending mass, e.g. `"proximal.mass"`.
        field: String,
        /// Its value \[kg\].
        value: f64,
    },
    /// A length that must be positive (the link radius `r`) is zero or negative \[m\].
    #[error("{field} must be positive, got {value}")]
    NonPositive {
        /// The offending parameter.
        field: String,
        /// Its value \[m\].
        value: f64,
    },
    /// An inertia tensor differs from its transpose by more than 1e-12 of its largest entry.
    #[error("{field} must be symmetric (J[i][j] == J[j][i])")]
    InertiaNotSymmetric {
        /// The offending tensor, e.g. `"platform.inertia"`.
        field: String,
    },
    /// An inertia tensor is not positive definite (Sylvester's criterion fails).
    #[error("{field} must be positive definite (every body has positive moments of inertia about every axis)")]
    InertiaNotPositiveDefinite {
        /// The offending tensor.
        field: String,
    },
    /// The principal moments of an inertia tensor break the triangle inequality: one exceeds
    /// the sum of the other two, which no distribution of mass can produce.
    #[error("{field} is not physically possible: a principal moment of inertia exceeds the sum of the other two")]
    InertiaTriangleInequality {
        /// The offending tensor.
        field: String,
    },
    /// The inertia about O is less than a body of this mass and centre of mass must have: the
    /// inertia about the centre of mass, `J - m (|c|^2 I - c c^T)`, is not a valid tensor.
    #[error("{field}: the inertia about O is impossible for this mass and centre of mass (the inertia about the centre of mass, J - m (|c|^2 I - c c^T), breaks the triangle inequality or is negative)")]
    InertiaInconsistentWithCentreOfMass {
        /// The offending body, e.g. `"platform"`.
        field: String,
    },
    /// A number lies outside the range the model supports (see
    /// [`RobotParams::validate`](super::RobotParams::validate) for the ranges and why).
    #[error("{field} must lie in {allowed}, got {value}")]
    OutOfRange {
        /// The offending parameter, e.g. `"beta"`, `"leg_azimuths[1]"`, `"gravity[2]"`.
        field: String,
        /// Its value, in the unit of the field.
        value: f64,
        /// The allowed range with its unit, e.g. `"[0.001, pi - 0.001] rad"`.
        allowed: &'static str,
    },
    /// The geometry is degenerate: every pose would be a parallel singularity (see
    /// [`limits::DEGENERATE_ANGLE_MARGIN`](crate::limits::DEGENERATE_ANGLE_MARGIN)).
    #[error("{field} = {value} makes every pose singular: {reason}")]
    Degenerate {
        /// The offending parameter, `"theta_p"` or `"leg_azimuths[j]"`.
        field: String,
        /// Its value \[rad\].
        value: f64,
        /// What coincides, and the allowed range.
        reason: &'static str,
    },
    /// A working mode is neither +1 nor -1.
    #[error("modes[{}] (leg {leg}) must be 1 or -1, got {value}", leg.index())]
    InvalidMode {
        /// The leg whose mode is wrong (`modes[leg.index()]`).
        leg: Leg,
        /// The mode found.
        value: i8,
    },
}

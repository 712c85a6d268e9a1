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
    /// The text is not valid TOML, or does not describe `RobotParams` (wrong type, missing or
    /// unknown field).
    #[error("invalid robot parameters at line {line}, column {column}: {message}")]
    Toml {
        /// 1-based line of the error in the text.
        line: usize,
        /// 1-based column (in characters) of the error in its line.
        column: usize,
        /// The TOML parser's description of the error.
        message: String,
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
    /// A link angle (beta or gamma) is not strictly between 0 and pi \[rad\].
    #[error("{field} must lie strictly between 0 and pi rad, got {value}")]
    AngleOutOfRange {
        /// The offending angle, `"beta"` or `"gamma"`.
        field: String,
        /// Its value \[rad\].
        value: f64,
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

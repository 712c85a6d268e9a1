//! Errors of the kinematic and dynamic model: what was wrong with the input and where.

use crate::Leg;

/// Largest deviation `max |R^T R - I|` (entry-wise) for a matrix to count as a rotation.
pub const ROTATION_TOLERANCE: f64 = 1e-9;

/// A leg is singular when `|det Z| < LEG_SINGULARITY_TOLERANCE` (det Z of unit axes lies in
/// [-1, 1]; the rates scale like `1 / det Z`), or when `rho < LEG_SINGULARITY_TOLERANCE`
/// (platform axis on the actuator axis, phi10 undetermined).
pub const LEG_SINGULARITY_TOLERANCE: f64 = 1e-7;

/// The mechanism is in a parallel (type-2) singularity when
/// `|det K * det Z_A * det Z_B * det Z_C| < PARALLEL_SINGULARITY_TOLERANCE`.
///
/// The product is `det [z2_i x z3_i]` (rows), the determinant of the unnormalised actuator
/// directions, which stays bounded near leg singularities where det K itself blows up.
pub const PARALLEL_SINGULARITY_TOLERANCE: f64 = 1e-7;

/// Largest angular velocity component `|w_i|` \[rad/s\] the engines accept; beyond it they
/// report `Overflow`, decided on the input so that both engines agree. Within it and the
/// singularity tolerances no intermediate result of either engine overflows for robots with
/// masses and inertias of everyday size (powers grow at most like `1e42 |w|^3` near the
/// thresholds, 1e192 at the bound).
pub const MAX_RATE: f64 = 1e50;

/// Largest angular acceleration component `|e_i|` \[rad/s^2\] the engines accept (see
/// [`MAX_RATE`]; torques grow at most like `1e21 |e|`, powers like `1e28 |e| |w|`).
pub const MAX_ACCELERATION: f64 = 1e100;

/// Why the model could not be evaluated for an input.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// An input number is NaN or infinite; `input` names it (`"R"`, `"w"`, `"e"`).
    #[error("input {input} contains a non-finite number")]
    NonFinite {
        /// Name of the offending input.
        input: &'static str,
    },
    /// The platform orientation is not a rotation matrix.
    #[error(
        "platform orientation is not a rotation: max |R^T R - I| = {orthonormality_error:e}, det R = {determinant}"
    )]
    NotARotation {
        /// `max |R^T R - I|` over the entries.
        orthonormality_error: f64,
        /// `det R` (must be +1).
        determinant: f64,
    },
    /// The orientation cannot be reached by this leg: `|D| > rho` (docs/model.md section 4).
    #[error("orientation unreachable by leg {leg}")]
    Unreachable {
        /// The leg that cannot reach.
        leg: Leg,
    },
    /// Leg in a serial (type-1) singularity: `det Z` (or rho) below tolerance.
    #[error("leg {leg} is singular (det Z or rho below tolerance)")]
    LegSingular {
        /// The singular leg.
        leg: Leg,
    },
    /// The rates or accelerations are too large: a component of w beyond [`MAX_RATE`] or of
    /// e beyond [`MAX_ACCELERATION`] (decided on the inputs, identically in both engines), or
    /// a returned number is not finite (the last guard: no NaN or infinity leaves an engine).
    #[error("the rates or accelerations are too large, or a result overflowed")]
    Overflow,
    /// The mechanism is in a parallel (type-2) singularity: `det K` vanishes.
    #[error("the mechanism is in a parallel singularity (det K below tolerance)")]
    ParallelSingular,
}

//! Errors of the kinematic and dynamic model: what was wrong with the input and where.

use crate::Leg;

// The thresholds of the validity decision are defined once, in `agile_wrist_params::validity`,
// which the generator renders into the generated Rust and C (docs/model.md section 12).
pub use agile_wrist_params::validity::{
    LEG_SINGULARITY_TOLERANCE, MAX_ACCELERATION, MAX_RATE, PARALLEL_SINGULARITY_TOLERANCE,
    ROTATION_TOLERANCE,
};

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

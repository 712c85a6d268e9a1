//! The one decision of both engines: input bounds, validity figures into typed errors, and
//! the finiteness of results (docs/model.md section 12).
//!
//! The generated functions never branch: they always return numbers, together with the
//! figures below. The reference computes the same figures by the same formulas (bit for bit
//! for reach, rho^2 and det Z) and both engines pass them through [`check`], so they report
//! the same error for an input.

use crate::error::{
    ModelError, LEG_SINGULARITY_TOLERANCE, MAX_ACCELERATION, MAX_RATE,
    PARALLEL_SINGULARITY_TOLERANCE,
};
use crate::{Leg, PlatformMotion};
use nalgebra::{Matrix3, Vector3};

/// Largest closure residual `max_i |z2_i . z3_i - cos(gamma)|` (dimensionless) of an accepted
/// platform orientation for given actuated angles: the threshold of both engines' direct
/// kinematics (the reference's assemblies after Newton polishing, the generated tracker).
/// Regular solutions reach a few 1e-16.
pub const RESIDUAL_TOLERANCE: f64 = 1e-10;

/// The validity figures every generated entry point with rates reports, per leg A, B, C:
/// reach margins rho^2 - D^2, rho^2, det Z and det K (model sections 4 and 5). The generated
/// crate's own type, so that the figures have one name everywhere.
pub use agile_wrist_generated::Validity;

/// Checks the reach figures of inverse kinematics, leg by leg: `LegSingular` when rho and |D|
/// are both below `LEG_SINGULARITY_TOLERANCE` (the platform axis on the actuator axis), then
/// `Unreachable` when `rho^2 - D^2 < 0`.
///
/// NaN figures count as singular: a NaN figure means a degenerate state.
///
/// ```
/// use agile_wrist::{validity::check_reach, Leg, ModelError};
/// assert_eq!(check_reach(&[0.5, 0.5, 0.5], &[1.0, 1.0, 1.0]), Ok(()));
/// assert_eq!(
///     check_reach(&[0.5, -0.1, 0.5], &[1.0, 1.0, 1.0]),
///     Err(ModelError::Unreachable { leg: Leg::B })
/// );
/// ```
pub fn check_reach(reach: &[f64; 3], rho_sq: &[f64; 3]) -> Result<(), ModelError> {
    for leg in Leg::ALL {
        let i = leg.index();
        let tol_sq = LEG_SINGULARITY_TOLERANCE * LEG_SINGULARITY_TOLERANCE;
        // D^2 = rho^2 - (rho^2 - D^2).
        let d_sq = rho_sq[i] - reach[i];
        if below(rho_sq[i], tol_sq) && below(d_sq, tol_sq) {
            return Err(ModelError::LegSingular { leg });
        }
        if reach[i] < 0.0 {
            return Err(ModelError::Unreachable { leg });
        }
    }
    Ok(())
}

/// Checks all figures: [`check_reach`], then per leg `LegSingular` when
/// `|det Z| < LEG_SINGULARITY_TOLERANCE`, then `ParallelSingular` when
/// `|det K det Z_A det Z_B det Z_C| < PARALLEL_SINGULARITY_TOLERANCE`.
///
/// ```
/// use agile_wrist::validity::{check, Validity};
/// use agile_wrist::{Leg, ModelError};
/// let ok = Validity { reach: [0.5; 3], rho_sq: [1.0; 3], det_z: [0.9; 3], det_k: 1.2 };
/// assert_eq!(check(&ok), Ok(()));
/// let singular = Validity { det_z: [0.9, 0.9, 1e-9], ..ok };
/// assert_eq!(check(&singular), Err(ModelError::LegSingular { leg: Leg::C }));
/// ```
pub fn check(v: &Validity) -> Result<(), ModelError> {
    check_legs(v)?;
    let scaled = v.det_k * v.det_z[0] * v.det_z[1] * v.det_z[2];
    if below(scaled.abs(), PARALLEL_SINGULARITY_TOLERANCE) {
        return Err(ModelError::ParallelSingular);
    }
    Ok(())
}

/// The leg figures of [`check`] only: [`check_reach`], then per leg `LegSingular` when
/// `|det Z| < LEG_SINGULARITY_TOLERANCE`; no test of det K. For the mass matrix, which stays
/// finite at a parallel singularity (see `reference::forward`).
///
/// ```
/// use agile_wrist::validity::{check_legs, Validity};
/// use agile_wrist::{Leg, ModelError};
/// let parallel = Validity { reach: [0.5; 3], rho_sq: [1.0; 3], det_z: [0.9; 3], det_k: 0.0 };
/// assert_eq!(check_legs(&parallel), Ok(()));
/// let singular = Validity { det_z: [1e-9, 0.9, 0.9], ..parallel };
/// assert_eq!(check_legs(&singular), Err(ModelError::LegSingular { leg: Leg::A }));
/// ```
pub fn check_legs(v: &Validity) -> Result<(), ModelError> {
    check_reach(&v.reach, &v.rho_sq)?;
    for leg in Leg::ALL {
        if below(v.det_z[leg.index()].abs(), LEG_SINGULARITY_TOLERANCE) {
            return Err(ModelError::LegSingular { leg });
        }
    }
    Ok(())
}

/// Validates a motion for the entry points with rates: [`PlatformMotion::validate`], then
/// `Overflow` when a component of w exceeds [`MAX_RATE`] or one of e exceeds
/// [`MAX_ACCELERATION`] in magnitude. Both engines call it, so they agree on huge inputs
/// whatever their different formulas would round to.
///
/// ```
/// use agile_wrist::{validity::check_motion, ModelError, PlatformMotion};
/// let mut m = PlatformMotion::at_rest(nalgebra::Matrix3::identity());
/// assert_eq!(check_motion(&m), Ok(()));
/// m.w.x = 1.5e154;
/// assert_eq!(check_motion(&m), Err(ModelError::Overflow));
/// ```
pub fn check_motion(motion: &PlatformMotion) -> Result<(), ModelError> {
    motion.validate()?;
    let large = |v: &nalgebra::Vector3<f64>, max: f64| v.iter().any(|x| x.abs() > max);
    if large(&motion.w, MAX_RATE) || large(&motion.e, MAX_ACCELERATION) {
        return Err(ModelError::Overflow);
    }
    Ok(())
}

/// Validates the state of the forward problems (mass matrix, forward dynamics): R a rotation
/// and w finite, as [`PlatformMotion::validate`] (`NonFinite` for `"R"`, then `"w"`;
/// `NotARotation`). The acceleration is not an input there.
///
/// ```
/// use agile_wrist::{validity::check_state, ModelError};
/// use nalgebra::{Matrix3, Vector3};
/// assert_eq!(check_state(&Matrix3::identity(), &Vector3::zeros()), Ok(()));
/// assert_eq!(
///     check_state(&Matrix3::identity(), &Vector3::new(0.0, f64::NAN, 0.0)),
///     Err(ModelError::NonFinite { input: "w" })
/// );
/// ```
pub fn check_state(r: &Matrix3<f64>, w: &Vector3<f64>) -> Result<(), ModelError> {
    PlatformMotion {
        r: *r,
        w: *w,
        e: Vector3::zeros(),
    }
    .validate()
}

/// Validates the inputs of forward dynamics (both engines): [`check_state`], then
/// `NonFinite { input: "tau" }` for a non-finite torque.
///
/// ```
/// use agile_wrist::{validity::check_forward_inputs, ModelError};
/// use nalgebra::{Matrix3, Vector3};
/// let (r, w) = (Matrix3::identity(), Vector3::zeros());
/// assert_eq!(check_forward_inputs(&r, &w, &Vector3::new(1.0, 2.0, 3.0)), Ok(()));
/// assert_eq!(
///     check_forward_inputs(&r, &w, &Vector3::new(f64::INFINITY, 0.0, 0.0)),
///     Err(ModelError::NonFinite { input: "tau" })
/// );
/// ```
pub fn check_forward_inputs(
    r: &Matrix3<f64>,
    w: &Vector3<f64>,
    tau: &Vector3<f64>,
) -> Result<(), ModelError> {
    check_state(r, w)?;
    if !tau.iter().all(|x| x.is_finite()) {
        return Err(ModelError::NonFinite { input: "tau" });
    }
    Ok(())
}

/// `x < threshold`, with NaN counting as below: a NaN figure means a degenerate state.
fn below(x: f64, threshold: f64) -> bool {
    x.is_nan() || x < threshold
}

/// `Ok(())` when every value is finite, else `Overflow`.
///
/// ```
/// use agile_wrist::{validity::all_finite, ModelError};
/// assert_eq!(all_finite(&[1.0, 2.0]), Ok(()));
/// assert_eq!(all_finite(&[f64::NAN]), Err(ModelError::Overflow));
/// ```
pub fn all_finite<'a>(values: impl IntoIterator<Item = &'a f64>) -> Result<(), ModelError> {
    if values.into_iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(ModelError::Overflow)
    }
}

/// `Ok(values)` when every value is finite, else `Overflow`: the last guard, so that no NaN or
/// infinity ever leaves an engine.
///
/// ```
/// use agile_wrist::{validity::finite, ModelError};
/// assert_eq!(finite([1.0, 2.0]), Ok([1.0, 2.0]));
/// assert_eq!(finite([1.0, f64::INFINITY]), Err(ModelError::Overflow));
/// ```
pub fn finite<const N: usize>(values: [f64; N]) -> Result<[f64; N], ModelError> {
    if values.iter().all(|x| x.is_finite()) {
        Ok(values)
    } else {
        Err(ModelError::Overflow)
    }
}

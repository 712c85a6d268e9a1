//! Turns the validity figures of the branch-free generated code into typed errors.
//!
//! The generated functions never branch: they always return numbers, together with the
//! figures below. This module applies the same tests, in the same order and with the same
//! thresholds, as the reference implementation, so both report the same error for an input.

use crate::error::{ModelError, LEG_SINGULARITY_TOLERANCE, PARALLEL_SINGULARITY_TOLERANCE};
use crate::Leg;

/// The figures every generated entry point reports, per leg A, B, C.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Figures {
    /// Reach margin rho^2 - D^2 (SPEC section 4).
    pub reach: [f64; 3],
    /// rho^2.
    pub rho_sq: [f64; 3],
    /// det Z (SPEC section 5), `None` for inverse kinematics alone.
    pub det_z: Option<[f64; 3]>,
    /// det K, `None` for inverse kinematics alone.
    pub det_k: Option<f64>,
}

/// Checks the figures: per leg `Unreachable` when `rho^2 - D^2 < 0`, then `LegSingular`
/// when `rho < LEG_SINGULARITY_TOLERANCE`; then per leg `LegSingular` when
/// `|det Z| < LEG_SINGULARITY_TOLERANCE`; then `ParallelSingular` when
/// `|det K det Z_A det Z_B det Z_C| < PARALLEL_SINGULARITY_TOLERANCE`.
///
/// NaN figures count as singular: every comparison is written so that NaN fails it.
pub fn check(f: &Figures) -> Result<(), ModelError> {
    for leg in Leg::ALL {
        let i = leg.index();
        if f.reach[i] < 0.0 {
            return Err(ModelError::Unreachable { leg });
        }
        if !(f.rho_sq[i] >= LEG_SINGULARITY_TOLERANCE * LEG_SINGULARITY_TOLERANCE) {
            return Err(ModelError::LegSingular { leg });
        }
    }
    let Some(det_z) = f.det_z else {
        return Ok(());
    };
    for leg in Leg::ALL {
        if !(det_z[leg.index()].abs() >= LEG_SINGULARITY_TOLERANCE) {
            return Err(ModelError::LegSingular { leg });
        }
    }
    if let Some(det_k) = f.det_k {
        let scaled = det_k * det_z[0] * det_z[1] * det_z[2];
        if !(scaled.abs() >= PARALLEL_SINGULARITY_TOLERANCE) {
            return Err(ModelError::ParallelSingular);
        }
    }
    Ok(())
}

/// `Ok(values)` when every value is finite; a last guard so that no NaN ever leaves a wrapper.
pub fn finite<const N: usize>(
    values: [f64; N],
    what: &'static str,
) -> Result<[f64; N], ModelError> {
    if values.iter().all(|x| x.is_finite()) {
        Ok(values)
    } else {
        Err(ModelError::NonFinite { input: what })
    }
}

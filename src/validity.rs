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

/// Checks the figures: per leg `LegSingular` when rho and |D| are both below
/// `LEG_SINGULARITY_TOLERANCE`, then `Unreachable` when `rho^2 - D^2 < 0`; then per leg `LegSingular` when
/// `|det Z| < LEG_SINGULARITY_TOLERANCE`; then `ParallelSingular` when
/// `|det K det Z_A det Z_B det Z_C| < PARALLEL_SINGULARITY_TOLERANCE`.
///
/// NaN figures count as singular: a NaN figure means a degenerate state.
pub fn check(f: &Figures) -> Result<(), ModelError> {
    for leg in Leg::ALL {
        let i = leg.index();
        let tol_sq = LEG_SINGULARITY_TOLERANCE * LEG_SINGULARITY_TOLERANCE;
        // D^2 = rho^2 - (rho^2 - D^2).
        let d_sq = f.rho_sq[i] - f.reach[i];
        if below(f.rho_sq[i], tol_sq) && below(d_sq, tol_sq) {
            return Err(ModelError::LegSingular { leg });
        }
        if f.reach[i] < 0.0 {
            return Err(ModelError::Unreachable { leg });
        }
    }
    let Some(det_z) = f.det_z else {
        return Ok(());
    };
    for leg in Leg::ALL {
        if below(det_z[leg.index()].abs(), LEG_SINGULARITY_TOLERANCE) {
            return Err(ModelError::LegSingular { leg });
        }
    }
    if let Some(det_k) = f.det_k {
        let scaled = det_k * det_z[0] * det_z[1] * det_z[2];
        if below(scaled.abs(), PARALLEL_SINGULARITY_TOLERANCE) {
            return Err(ModelError::ParallelSingular);
        }
    }
    Ok(())
}

/// `x < threshold`, with NaN counting as below: a NaN figure means a degenerate state.
fn below(x: f64, threshold: f64) -> bool {
    x.is_nan() || x < threshold
}

/// `Ok(values)` when every value is finite, else `Overflow`: the last guard, so that no NaN or
/// infinity ever leaves an engine.
pub fn finite<const N: usize>(values: [f64; N]) -> Result<[f64; N], ModelError> {
    if values.iter().all(|x| x.is_finite()) {
        Ok(values)
    } else {
        Err(ModelError::Overflow)
    }
}

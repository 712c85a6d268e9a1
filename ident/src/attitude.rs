//! The platform's attitude at every sample of a log, from the encoder angles alone (docs/model.md
//! section 11, "Direct kinematics").
//!
//! The first sample gets the full direct kinematics (every assembly mode) and keeps the one
//! nearest the home pose, or nearest the log's measured attitude (`qw,qx,qy,qz`) when it has
//! one. Every later sample is tracked from the previous one: the generated Newton tracker when
//! the generated code models the robot ([`crate::example::generated_models`]), otherwise the
//! reference's nearest assembly. A step that turns the platform by more than [`MAX_STEP`]
//! between two samples is a jump to another assembly mode (or encoders that lost counts), not
//! a motion, and is refused like a sample with no assembly: with its line.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion};

use agile_wrist::generated::direct_kinematics_track;
use agile_wrist::reference::direct_kinematics;
use agile_wrist::RobotParams;

use crate::example::generated_models;
use crate::log::Log;

/// Largest rotation \[rad\] of the platform between two samples that tracking accepts (10
/// rad/s at 100 Hz; a real log at 1 kHz moves a thousandth of that).
pub const MAX_STEP: f64 = 0.1;

/// Why a sample has no attitude.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AttitudeError {
    /// The first sample's encoder angles have no assembly (or the direct kinematics failed).
    #[error("line {line}, columns phi10_A,phi10_B,phi10_C: the encoder angles ({}, {}, {}) rad are unreachable: {reason}", phi10[0], phi10[1], phi10[2])]
    Unreachable {
        /// Line of the log.
        line: u64,
        /// The encoder angles \[rad\].
        phi10: [f64; 3],
        /// What the direct kinematics said.
        reason: String,
    },
    /// Tracking from the previous sample failed.
    #[error("line {line}, columns phi10_A,phi10_B,phi10_C: the encoder angles ({}, {}, {}) rad cannot be tracked from the previous sample: {reason}", phi10[0], phi10[1], phi10[2])]
    Lost {
        /// Line of the log.
        line: u64,
        /// The encoder angles \[rad\].
        phi10: [f64; 3],
        /// What went wrong.
        reason: String,
    },
}

/// The rotation angle \[rad\] between two orientations R = a_P0.
fn angle_between(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let c = (((a.transpose() * b).trace() - 1.0) / 2.0).clamp(-1.0, 1.0);
    c.acos()
}

/// The orientation R = a_P0 of the platform at every sample of `log` (module documentation).
///
/// # Errors
/// [`AttitudeError`] naming the line of the first sample without an attitude.
pub fn attitudes(params: &RobotParams, log: &Log) -> Result<Vec<Matrix3<f64>>, AttitudeError> {
    let near = log.attitude.as_ref().map(|q| {
        let [w, x, y, z] = q[0];
        UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z))
    });
    let phi10 = log.phi10[0];
    let unreachable = |reason: String| AttitudeError::Unreachable {
        line: log.lines[0],
        phi10,
        reason,
    };
    let first = direct_kinematics(params, phi10, near.as_ref())
        .map_err(|e| unreachable(e.to_string()))?
        .into_iter()
        .next()
        .ok_or_else(|| unreachable("no assembly closes the three legs".into()))?;
    let generated = generated_models(params);
    let mut out = Vec::with_capacity(log.len());
    out.push(first.r);
    for k in 1..log.len() {
        let previous = out[k - 1];
        let phi10 = log.phi10[k];
        let lost = |reason: String| AttitudeError::Lost {
            line: log.lines[k],
            phi10,
            reason,
        };
        let r = if generated {
            direct_kinematics_track(phi10, &previous)
                .map_err(|e| lost(e.to_string()))?
                .r
        } else {
            let q = UnitQuaternion::from_matrix(&previous.transpose());
            direct_kinematics(params, phi10, Some(&q))
                .map_err(|e| lost(e.to_string()))?
                .into_iter()
                .next()
                .ok_or_else(|| lost("no assembly closes the three legs".into()))?
                .r
        };
        let step = angle_between(&previous, &r);
        if step > MAX_STEP {
            return Err(lost(format!(
                "the nearest assembly is {step:.3} rad from the previous sample's, more than \
                 {MAX_STEP} rad (a jump to another assembly mode, or encoders that lost counts)"
            )));
        }
        out.push(r);
    }
    Ok(out)
}

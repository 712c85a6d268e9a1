//! Inverse kinematics: the nine joint angles from the platform orientation (docs/model.md section 4).

use std::f64::consts::PI;

use agile_wrist_params::trig::{cos_exact, sin_exact};
use nalgebra::{Matrix3, Vector3};

use crate::error::{ModelError, LEG_SINGULARITY_TOLERANCE};
use crate::platform::{ry_param, rz, rz_param, PlatformMotion};
use crate::{Leg, RobotParams};

/// Position of one leg: joint angles \[rad\], wrapped to (-pi, pi], and its rotation matrices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegPosition {
    /// Actuated angle phi10 \[rad\].
    pub phi10: f64,
    /// Elbow angle phi21 \[rad\].
    pub phi21: f64,
    /// Platform joint angle phi32 \[rad\].
    pub phi32: f64,
    /// a_10: T0 -> T1.
    pub a_10: Matrix3<f64>,
    /// a_21: T1 -> T2.
    pub a_21: Matrix3<f64>,
    /// a_32: T2 -> T3.
    pub a_32: Matrix3<f64>,
    /// a_20 = a_21 a_10: T0 -> T2.
    pub a_20: Matrix3<f64>,
    /// a_30 = a_32 a_20: T0 -> T3.
    pub a_30: Matrix3<f64>,
    /// a_3P: T_P -> T3 (constant, fixed in the platform).
    pub a_3p: Matrix3<f64>,
    /// Reach margin rho^2 - D^2 (negative when unreachable).
    pub reach: f64,
}

impl LegPosition {
    /// Joint axes z1, z2, z3 in T0 components (rows 3 of a_10, a_20, a_30).
    pub fn axes(&self) -> [Vector3<f64>; 3] {
        [
            self.a_10.row(2).transpose(),
            self.a_20.row(2).transpose(),
            self.a_30.row(2).transpose(),
        ]
    }
}

/// Inverse kinematics of the three legs, in the order A, B, C.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Positions {
    /// One entry per leg.
    pub legs: [LegPosition; 3],
}

/// Solves the inverse position problem for platform orientation `r` = a_P0.
///
/// Errors: `NonFinite` / `NotARotation` for a bad `r`; per leg, `LegSingular` when its platform
/// axis lies on its actuator axis (rho and |D| below `LEG_SINGULARITY_TOLERANCE`), then
/// `Unreachable` when `|D| > rho` (tested as `rho^2 - D^2 < 0`, the reach margin the generated
/// code reports). A reachable leg with rho below tolerance has |D| <= rho, so it is singular.
pub fn inverse_kinematics(params: &RobotParams, r: &Matrix3<f64>) -> Result<Positions, ModelError> {
    PlatformMotion::at_rest(*r).validate()?;
    let a = leg_position(params, r, Leg::A)?;
    let b = leg_position(params, r, Leg::B)?;
    let c = leg_position(params, r, Leg::C)?;
    Ok(Positions { legs: [a, b, c] })
}

/// Wraps an angle \[rad\] into (-pi, pi].
pub fn wrap_angle(x: f64) -> f64 {
    let y = x.rem_euclid(2.0 * PI);
    if y > PI {
        y - 2.0 * PI
    } else {
        y
    }
}

/// a_3P = ry(theta_p) rz(alpha_i + delta_p): T_P -> T3 of leg `leg` (exact parameter
/// trigonometry, docs/model.md section 12).
pub fn a_3p(params: &RobotParams, leg: Leg) -> Matrix3<f64> {
    ry_param(params.theta_p) * rz_param(params.leg_azimuths[leg.index()] + params.delta_p)
}

/// The constant part ry(theta_b) rz(alpha_i) of a_10 = rz(phi10) ry(theta_b) rz(alpha_i)
/// (exact parameter trigonometry, docs/model.md section 12).
pub fn actuator_base(params: &RobotParams, leg: Leg) -> Matrix3<f64> {
    ry_param(params.theta_b) * rz_param(params.leg_azimuths[leg.index()])
}

/// Inverse kinematics of one leg (docs/model.md section 4).
fn leg_position(
    params: &RobotParams,
    r: &Matrix3<f64>,
    leg: Leg,
) -> Result<LegPosition, ModelError> {
    let (beta, gamma) = (params.beta, params.gamma);
    let a_3p = a_3p(params, leg);
    // The target: a_32 a_21 a_10 = a_3P R; z3 in T0 is its third row.
    let target = a_3p * r;
    let z3: Vector3<f64> = target.row(2).transpose();
    let base = actuator_base(params, leg);
    let p = base * z3;
    // Sines and cosines of parameters from agile_wrist_params::trig, as in the generator.
    let a = sin_exact(beta) * p.x;
    let b = sin_exact(beta) * p.y;
    let d = cos_exact(gamma) - cos_exact(beta) * p.z;
    let rho = a.hypot(b);
    let reach = a * a + b * b - d * d;
    // rho = 0 with D = 0: the platform axis lies on the actuator axis, phi10 is undetermined
    // (singular, not unreachable, whatever the rounding of rho^2 - D^2 says).
    if rho < LEG_SINGULARITY_TOLERANCE && d.abs() < LEG_SINGULARITY_TOLERANCE {
        return Err(ModelError::LegSingular { leg });
    }
    if reach < 0.0 {
        return Err(ModelError::Unreachable { leg });
    }
    let mode = f64::from(params.modes[leg.index()]);
    let phi10 = wrap_angle(b.atan2(a) + mode * (d / rho).clamp(-1.0, 1.0).acos());
    let a_10 = rz(phi10) * base;
    let q = ry_param(beta) * a_10 * z3;
    let phi21 = q.y.atan2(q.x);
    let a_21 = rz(phi21) * ry_param(beta);
    let a_20 = a_21 * a_10;
    let m = target * a_20.transpose() * ry_param(gamma).transpose();
    let phi32 = m[(0, 1)].atan2(m[(0, 0)]);
    let a_32 = rz(phi32) * ry_param(gamma);
    let a_30 = a_32 * a_20;
    Ok(LegPosition {
        phi10,
        phi21,
        phi32,
        a_10,
        a_21,
        a_32,
        a_20,
        a_30,
        a_3p,
        reach,
    })
}

impl Positions {
    /// The nine joint angles, in the engine-independent form.
    pub fn angles(&self) -> crate::joints::JointAngles {
        crate::joints::JointAngles {
            phi10: self.legs.map(|l| l.phi10),
            phi21: self.legs.map(|l| l.phi21),
            phi32: self.legs.map(|l| l.phi32),
        }
    }
}

//! Velocities and accelerations by the recursive relations (docs/model.md section 5).

use nalgebra::{Matrix3, Vector3};

use super::positions::{inverse_kinematics, LegPosition, Positions};
use crate::error::{ModelError, LEG_SINGULARITY_TOLERANCE, PARALLEL_SINGULARITY_TOLERANCE};
use crate::validity::finite;
use crate::{Leg, PlatformMotion, RobotParams};

/// Rates and accelerations of one leg, and the angular motion of its bodies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegMotion {
    /// (omega10, omega21, omega32) \[rad/s\].
    pub omega: Vector3<f64>,
    /// (epsilon10, epsilon21, epsilon32) \[rad/s^2\].
    pub epsilon: Vector3<f64>,
    /// det Z = z1 . (z2 x z3).
    pub det_z: f64,
    /// Angular velocities w_10, w_20, w_30 of bodies T1, T2, T3, each in its own body frame
    /// (Staicu's recursion) \[rad/s\].
    pub w_body: [Vector3<f64>; 3],
    /// Angular accelerations e_10, e_20, e_30 in body frames \[rad/s^2\].
    pub e_body: [Vector3<f64>; 3],
    /// The same angular velocities in T0 components \[rad/s\].
    pub w_world: [Vector3<f64>; 3],
    /// The same angular accelerations in T0 components \[rad/s^2\].
    pub e_world: [Vector3<f64>; 3],
}

/// Complete kinematic state of the mechanism.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics {
    /// Joint angles and rotation matrices.
    pub positions: Positions,
    /// Rates and accelerations per leg, A, B, C.
    pub legs: [LegMotion; 3],
    /// K: row i is K_i, so (omega10_A, omega10_B, omega10_C) = K w.
    pub k_matrix: Matrix3<f64>,
    /// det K.
    pub det_k: f64,
    /// The platform motion the state was computed for.
    pub platform: PlatformMotion,
}

/// Solves the inverse kinematic problem (angles, rates, accelerations of all nine joints).
///
/// Errors: those of [`inverse_kinematics`] and of [`PlatformMotion::validate`], then
/// `LegSingular` when `|det Z| < LEG_SINGULARITY_TOLERANCE`, `ParallelSingular` when
/// `|det K det Z_A det Z_B det Z_C| < PARALLEL_SINGULARITY_TOLERANCE`, and `Overflow` when
/// finite but huge rates make a result non-finite.
pub fn kinematics(params: &RobotParams, motion: &PlatformMotion) -> Result<Kinematics, ModelError> {
    motion.validate()?;
    let positions = inverse_kinematics(params, &motion.r)?;
    let [pa, pb, pc] = &positions.legs;
    let legs = [
        leg_motion(pa, motion, Leg::A)?,
        leg_motion(pb, motion, Leg::B)?,
        leg_motion(pc, motion, Leg::C)?,
    ];
    let k_matrix = Matrix3::from_fn(|i, j| {
        let [_, z2, z3] = positions.legs[i].axes();
        z2.cross(&z3)[j] / legs[i].det_z
    });
    let det_k = k_matrix.determinant();
    let scaled = det_k * legs.iter().map(|m| m.det_z).product::<f64>();
    if scaled.abs() < PARALLEL_SINGULARITY_TOLERANCE {
        return Err(ModelError::ParallelSingular);
    }
    for m in &legs {
        finite(m.omega.into())?;
        finite(m.epsilon.into())?;
        for v in m
            .w_body
            .iter()
            .chain(&m.e_body)
            .chain(&m.w_world)
            .chain(&m.e_world)
        {
            finite((*v).into())?;
        }
    }
    Ok(Kinematics {
        positions,
        legs,
        k_matrix,
        det_k,
        platform: *motion,
    })
}

/// Rates and accelerations of one leg from the platform's w and e (docs/model.md section 5).
fn leg_motion(
    pos: &LegPosition,
    motion: &PlatformMotion,
    leg: Leg,
) -> Result<LegMotion, ModelError> {
    let [z1, z2, z3] = pos.axes();
    let z = Matrix3::from_columns(&[z1, z2, z3]);
    let det_z = z1.dot(&z2.cross(&z3));
    if det_z.abs() < LEG_SINGULARITY_TOLERANCE {
        return Err(ModelError::LegSingular { leg });
    }
    let z_inv = z.try_inverse().ok_or(ModelError::LegSingular { leg })?;
    // Z [omega10 omega21 omega32]^T = w.
    let omega = z_inv * motion.w;
    let w_10 = z1 * omega.x;
    let w_20 = w_10 + z2 * omega.y;
    // Z [epsilon]^T = e - omega21 (w_10 x z2) - omega32 (w_20 x z3).
    let rhs = motion.e - w_10.cross(&z2) * omega.y - w_20.cross(&z3) * omega.z;
    let epsilon = z_inv * rhs;

    // Staicu's recursion in body components, w_00 = e_00 = 0.
    let u3 = Vector3::z();
    let step =
        |a: &Matrix3<f64>, w_prev: &Vector3<f64>, e_prev: &Vector3<f64>, om: f64, ep: f64| {
            let aw = a * w_prev;
            (aw + u3 * om, a * e_prev + u3 * ep + aw.cross(&u3) * om)
        };
    let (w1, e1) = step(
        &pos.a_10,
        &Vector3::zeros(),
        &Vector3::zeros(),
        omega.x,
        epsilon.x,
    );
    let (w2, e2) = step(&pos.a_21, &w1, &e1, omega.y, epsilon.y);
    let (w3, e3) = step(&pos.a_32, &w2, &e2, omega.z, epsilon.z);
    let w_body = [w1, w2, w3];
    let e_body = [e1, e2, e3];
    let frames = [pos.a_10, pos.a_20, pos.a_30];
    Ok(LegMotion {
        omega,
        epsilon,
        det_z,
        w_body,
        e_body,
        w_world: [0, 1, 2].map(|k| frames[k].transpose() * w_body[k]),
        e_world: [0, 1, 2].map(|k| frames[k].transpose() * e_body[k]),
    })
}

impl Kinematics {
    /// Angles, rates and accelerations of the nine joints, in the engine-independent form.
    pub fn joints(&self) -> crate::joints::JointKinematics {
        crate::joints::JointKinematics {
            angles: self.positions.angles(),
            omega: [0, 1, 2].map(|k| self.legs.map(|l| l.omega[k])),
            epsilon: [0, 1, 2].map(|k| self.legs.map(|l| l.epsilon[k])),
        }
    }
}

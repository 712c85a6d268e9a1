//! Velocities and accelerations by the recursive relations (SPEC section 5).

use nalgebra::{Matrix3, Vector3};

use super::positions::Positions;
use crate::error::ModelError;
use crate::{PlatformMotion, RobotParams};

/// Rates and accelerations of one leg, and the angular motion of its bodies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegMotion {
    /// (omega10, omega21, omega32) [rad/s].
    pub omega: Vector3<f64>,
    /// (epsilon10, epsilon21, epsilon32) [rad/s^2].
    pub epsilon: Vector3<f64>,
    /// det Z = z1 . (z2 x z3).
    pub det_z: f64,
    /// Angular velocities w_10, w_20, w_30 of bodies T1, T2, T3, each in its own body frame
    /// (Staicu's recursion) [rad/s].
    pub w_body: [Vector3<f64>; 3],
    /// Angular accelerations e_10, e_20, e_30 in body frames [rad/s^2].
    pub e_body: [Vector3<f64>; 3],
    /// The same angular velocities in T0 components [rad/s].
    pub w_world: [Vector3<f64>; 3],
    /// The same angular accelerations in T0 components [rad/s^2].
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
pub fn kinematics(params: &RobotParams, motion: &PlatformMotion) -> Result<Kinematics, ModelError> {
    let _ = (params, motion);
    todo!()
}

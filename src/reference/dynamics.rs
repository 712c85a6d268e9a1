//! Inverse dynamics by the principle of virtual work (SPEC section 6).

use nalgebra::{Matrix3, Vector3};

use super::kinematics::Kinematics;
use crate::error::ModelError;
use crate::{Body, PlatformMotion, RobotParams};

/// Which dynamic model to evaluate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DynamicModel {
    /// All seven bodies with full inertia tensors.
    Complete,
    /// Distal links replaced by two point masses each (SPEC section 6).
    Simplified,
}

/// Actuator torques and powers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dynamics {
    /// tau_i: torque of motor i on its proximal link about +z1 [N m], legs A, B, C.
    pub tau: Vector3<f64>,
    /// p_i = tau_i omega10_i [W].
    pub power: Vector3<f64>,
    /// omega10_i, actuator rates [rad/s].
    pub omega10: Vector3<f64>,
}

/// One rigid body of a dynamic model in its current state.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyState {
    /// A label such as `"proximal A"`, `"distal B"`, `"platform"`.
    pub label: String,
    /// Mass, centre of mass and inertia in the body frame.
    pub body: Body,
    /// a_b0: T0 -> body frame.
    pub rotation: Matrix3<f64>,
    /// Angular velocity w_b, T0 components [rad/s].
    pub w: Vector3<f64>,
    /// Angular acceleration e_b, T0 components [rad/s^2].
    pub e: Vector3<f64>,
}

/// The bodies of `model` in the state `kin`: 3 proximal, 3 distal and the platform for the
/// complete model; 3 augmented proximal links and the augmented platform for the simplified.
pub fn bodies(params: &RobotParams, kin: &Kinematics, model: DynamicModel) -> Vec<BodyState> {
    let _ = (params, kin, model);
    todo!()
}

/// Actuator torques and powers for the platform motion `motion`.
pub fn inverse_dynamics(
    params: &RobotParams,
    motion: &PlatformMotion,
    model: DynamicModel,
) -> Result<Dynamics, ModelError> {
    let _ = (params, motion, model);
    todo!()
}

//! The one interface of both engines: the results they return and the [`Engine`] trait.
//!
//! The reference ([`ReferenceEngine`](crate::reference::ReferenceEngine): nalgebra, any robot)
//! and the generated code ([`GeneratedEngine`](crate::generated::GeneratedEngine): the example
//! robot's straight-line code) implement [`Engine`] with the same signatures, the same result
//! types (below) and the same errors, decided by [`crate::validity`] on the same figures.
//! Code written against `&dyn Engine` or `E: Engine` (the [`simulation`](crate::simulation),
//! the command line) runs on either; results agree to 1e-12 relative (tested in
//! `runtime/tests/generated_vs_reference.rs` and `runtime/tests/engines.rs`).
//!
//! Every method takes the platform state as a [`PlatformMotion`], built from a typed attitude
//! ([`PlatformMotion::from_attitude`] for a `UnitQuaternion`,
//! [`PlatformMotion::from_attitude_matrix`] for a `Rotation3`), from Euler angles or from
//! R = a_P0, and reads only what its problem needs, as each method says; the raw row-major arrays of the generated code stay inside
//! [`crate::generated`]. The reference's richer results (per-leg geometry, body states, every
//! assembly mode) remain its own functions in [`crate::reference`].
//!
//! ```
//! use agile_wrist::{DynamicModel, Engine, GeneratedEngine, PlatformMotion, ReferenceEngine};
//! let motion = PlatformMotion::from_euler([0.1, 0.05, 0.02], [0.3, 0.1, 0.0], [0.0, 0.0, 1.0]);
//! let reference = ReferenceEngine::new(agile_wrist::RobotParams::agile_wrist());
//! // Chosen at run time: both behind `&dyn Engine`.
//! let engines: [&dyn Engine; 2] = [&reference, &GeneratedEngine];
//! let [slow, fast] = engines.map(|e| e.inverse_dynamics(&motion, DynamicModel::Complete));
//! let (slow, fast) = (slow?, fast?);
//! for i in 0..3 {
//!     approx::assert_relative_eq!(fast.tau[i], slow.tau[i], max_relative = 1e-12);
//! }
//! # Ok::<(), agile_wrist::ModelError>(())
//! ```

use nalgebra::{Matrix3, Vector3};

use crate::error::ModelError;
use crate::validity::finite;
use crate::{DynamicModel, PlatformMotion};

/// The regressor Y: `y[(i, k)]` = d tau_i / d theta_k, actuators A, B, C by the standard
/// parameters in the order of `agile_wrist::params::standard::standard_parameters`.
pub type Regressor =
    nalgebra::SMatrix<f64, 3, { crate::params::standard::STANDARD_PARAMETER_COUNT }>;

/// The nine joint angles \[rad\], each wrapped to (-pi, pi].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointAngles {
    /// Actuated angles phi10 \[rad\].
    pub phi10: [f64; 3],
    /// Elbow angles phi21 \[rad\].
    pub phi21: [f64; 3],
    /// Platform joint angles phi32 \[rad\].
    pub phi32: [f64; 3],
}

/// Angles, rates and accelerations of all nine joints.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointKinematics {
    /// Joint angles \[rad\].
    pub angles: JointAngles,
    /// Rates (omega10, omega21, omega32) per leg: `omega[k][leg]` \[rad/s\].
    pub omega: [[f64; 3]; 3],
    /// Accelerations (epsilon10, epsilon21, epsilon32): `epsilon[k][leg]` \[rad/s^2\].
    pub epsilon: [[f64; 3]; 3],
}

/// Actuator torques and powers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dynamics {
    /// tau_i: torque of motor i on its proximal link about +z1 \[N m\], legs A, B, C.
    pub tau: Vector3<f64>,
    /// p_i = tau_i omega10_i \[W\].
    pub power: Vector3<f64>,
    /// omega10_i, actuator rates \[rad/s\].
    pub omega10: Vector3<f64>,
}

/// The velocity map at one platform orientation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityMap {
    /// K (dimensionless): row i is `K_i = (z2 x z3)_i / det Z_i`, so
    /// (omega10_A, omega10_B, omega10_C) = K w.
    pub k_matrix: Matrix3<f64>,
    /// K^-1: the platform's angular velocity (T0 components) from the actuator rates,
    /// `w = K^-1 omega10`.
    pub k_inverse: Matrix3<f64>,
    /// det K: zero at a parallel singularity.
    pub det_k: f64,
    /// det Z of legs A, B, C: zero at a leg singularity.
    pub det_z: [f64; 3],
    /// Singular values of K, largest first.
    pub singular_values: Vector3<f64>,
    /// The inverse condition number `sigma_min / sigma_max` in [0, 1]: 1 at an isotropic
    /// pose, 0 at a parallel singularity.
    pub inverse_condition: f64,
}

/// The forward-dynamics form of the virtual-work equation at one state (R, w):
/// `K^T tau = m e + h`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassMatrix {
    /// M: symmetric positive definite mass matrix about O in T0 components \[kg m^2\]; maps
    /// the platform's angular acceleration e \[rad/s^2\] to generalized moments \[N m\].
    pub m: Matrix3<f64>,
    /// h: velocity-product and gravity terms, T0 components \[N m\].
    pub h: Vector3<f64>,
    /// K: row i is K_i, so (omega10_A, omega10_B, omega10_C) = K w (dimensionless).
    pub k_matrix: Matrix3<f64>,
}

impl MassMatrix {
    /// The platform's angular acceleration under actuator torques `tau` \[N m\]:
    /// e = M^-1 (K^T tau - h) \[rad/s^2\], by Cholesky; `ParallelSingular` if M is not positive
    /// definite (which validated parameters exclude), `Overflow` if e is not finite. The one
    /// solve of both engines' `forward_dynamics`.
    ///
    /// ```
    /// use agile_wrist::reference::{mass_matrix, inverse_dynamics};
    /// use agile_wrist::{DynamicModel, PlatformMotion, RobotParams};
    /// let params = RobotParams::agile_wrist();
    /// let motion = PlatformMotion::from_euler([0.1, 0.2, -0.1], [0.5, -0.3, 0.2], [1.0, 2.0, -1.0]);
    /// let tau = inverse_dynamics(&params, &motion, DynamicModel::Complete)?.tau;
    /// let mm = mass_matrix(&params, &motion.r, &motion.w, DynamicModel::Complete)?;
    /// assert!((mm.acceleration(&tau)? - motion.e).amax() < 1e-11);
    /// # Ok::<(), agile_wrist::ModelError>(())
    /// ```
    pub fn acceleration(&self, tau: &Vector3<f64>) -> Result<Vector3<f64>, ModelError> {
        let rhs = self.k_matrix.transpose() * tau - self.h;
        let e = self
            .m
            .cholesky()
            .ok_or(ModelError::ParallelSingular)?
            .solve(&rhs);
        finite(e.into()).map(Vector3::from)
    }
}

/// An implementation of the model (docs/model.md sections 4 to 6 and 11): the same
/// signatures, result types and errors for the reference and the generated code.
///
/// Object safe, so that a program can choose its engine at run time (`&dyn Engine`).
pub trait Engine {
    /// A short name for reports: `"reference"` or `"generated"`.
    fn name(&self) -> &'static str;

    /// The nine joint angles at the orientation `motion.r` = a_P0 (model section 4); only
    /// `motion.r` is read.
    ///
    /// Errors: `NonFinite` (`"R"`), `NotARotation`, `LegSingular`, `Unreachable`
    /// ([`crate::validity::check_reach`]), `Overflow`.
    fn inverse_kinematics(&self, motion: &PlatformMotion) -> Result<JointAngles, ModelError>;

    /// Angles, rates and accelerations of all nine joints for `motion` (model section 5).
    ///
    /// Errors: those of [`crate::validity::check_motion`], then [`crate::validity::check`]
    /// (`Unreachable`, `LegSingular`, `ParallelSingular`), `Overflow`.
    fn kinematics(&self, motion: &PlatformMotion) -> Result<JointKinematics, ModelError>;

    /// Actuator torques and powers for `motion` with the complete or simplified `model`
    /// (model section 6); the errors of [`Engine::kinematics`].
    fn inverse_dynamics(
        &self,
        motion: &PlatformMotion,
        model: DynamicModel,
    ) -> Result<Dynamics, ModelError>;

    /// The torques tau \[N m\] (legs A, B, C) that hold the platform still at the orientation
    /// `motion.r` against gravity: the complete model at w = e = 0 (model section 6, "At
    /// rest"); only `motion.r` is read. The errors of [`Engine::kinematics`] at rest.
    fn gravity_torques(&self, motion: &PlatformMotion) -> Result<Vector3<f64>, ModelError>;

    /// The velocity map K, K^-1, det K, det Z and the singular values of K at the orientation
    /// `motion.r` (model sections 5 and 11); only `motion.r` is read. The errors of
    /// [`Engine::kinematics`] at rest (K^-1 does not exist at a singularity).
    fn jacobian(&self, motion: &PlatformMotion) -> Result<VelocityMap, ModelError>;

    /// The regressor Y of the complete inverse dynamics at `motion`, `tau = Y theta` for the
    /// standard parameter vector theta (model section 6, "Linear in the parameters";
    /// `crate::params::standard`). The errors of [`Engine::inverse_dynamics`].
    fn regressor(&self, motion: &PlatformMotion) -> Result<Regressor, ModelError>;

    /// M, h and K of `K^T tau = M e + h` at the orientation `motion.r` and angular velocity
    /// `motion.w` for `model` (model section 11); `motion.e` is not read (it is what the
    /// forward problem finds).
    ///
    /// Errors: [`crate::validity::check_state`], `Unreachable`, `LegSingular`
    /// ([`crate::validity::check_legs`]: a parallel singularity is not an error here, M stays
    /// positive definite), `Overflow`.
    fn mass_matrix(
        &self,
        motion: &PlatformMotion,
        model: DynamicModel,
    ) -> Result<MassMatrix, ModelError>;

    /// The platform's angular acceleration `e = M^-1 (K^T tau - h)` \[rad/s^2\] (T0
    /// components) under the motor torques `tau` \[N m\] (legs A, B, C) at the orientation
    /// `motion.r` and angular velocity `motion.w`; `motion.e` is not read.
    ///
    /// Errors: [`crate::validity::check_forward_inputs`], then those of
    /// [`Engine::mass_matrix`] and of [`MassMatrix::acceleration`].
    fn forward_dynamics(
        &self,
        motion: &PlatformMotion,
        tau: &Vector3<f64>,
        model: DynamicModel,
    ) -> Result<Vector3<f64>, ModelError>;
}

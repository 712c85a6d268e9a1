//! The reference as an [`Engine`]: any robot's parameters, the functions of this module
//! reduced to the shared result types.

use nalgebra::Vector3;

use crate::engine::{Dynamics, Engine, JointAngles, JointKinematics, MassMatrix, VelocityMap};
use crate::{DynamicModel, ModelError, PlatformMotion, RobotParams};

/// The reference implementation for the robot `params`, behind the [`Engine`] interface.
///
/// ```
/// use agile_wrist::{Engine, PlatformMotion, ReferenceEngine, RobotParams};
/// let engine = ReferenceEngine::new(RobotParams::non_orthogonal_wrist());
/// let angles = engine.inverse_kinematics(&PlatformMotion::at_rest(nalgebra::Matrix3::identity()))?;
/// let direct = agile_wrist::reference::inverse_kinematics(engine.params(), &nalgebra::Matrix3::identity())?;
/// assert_eq!(angles, direct.angles());
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceEngine {
    params: RobotParams,
}

impl ReferenceEngine {
    /// The reference for the robot `params` (validated parameters: `RobotParams::validate`).
    ///
    /// ```
    /// use agile_wrist::{Engine, ReferenceEngine, RobotParams};
    /// let engine = ReferenceEngine::new(RobotParams::non_orthogonal_wrist());
    /// assert_eq!(engine.name(), "reference");
    /// assert_eq!(engine, ReferenceEngine::from(RobotParams::non_orthogonal_wrist()));
    /// ```
    pub fn new(params: RobotParams) -> Self {
        Self { params }
    }

    /// The robot this engine evaluates.
    ///
    /// ```
    /// use agile_wrist::{ReferenceEngine, RobotParams};
    /// let engine = ReferenceEngine::new(RobotParams::agile_wrist());
    /// assert_eq!(engine.params(), &RobotParams::agile_wrist());
    /// ```
    pub fn params(&self) -> &RobotParams {
        &self.params
    }
}

impl From<RobotParams> for ReferenceEngine {
    fn from(params: RobotParams) -> Self {
        Self::new(params)
    }
}

impl Engine for ReferenceEngine {
    fn name(&self) -> &'static str {
        "reference"
    }

    fn inverse_kinematics(&self, motion: &PlatformMotion) -> Result<JointAngles, ModelError> {
        Ok(super::inverse_kinematics(&self.params, &motion.r)?.angles())
    }

    fn kinematics(&self, motion: &PlatformMotion) -> Result<JointKinematics, ModelError> {
        Ok(super::kinematics(&self.params, motion)?.joints())
    }

    fn inverse_dynamics(
        &self,
        motion: &PlatformMotion,
        model: DynamicModel,
    ) -> Result<Dynamics, ModelError> {
        super::inverse_dynamics(&self.params, motion, model)
    }

    fn gravity_torques(&self, motion: &PlatformMotion) -> Result<Vector3<f64>, ModelError> {
        super::gravity_torques(&self.params, &motion.r)
    }

    fn jacobian(&self, motion: &PlatformMotion) -> Result<VelocityMap, ModelError> {
        super::jacobian(&self.params, &motion.r)
    }

    fn regressor(&self, motion: &PlatformMotion) -> Result<super::Regressor, ModelError> {
        super::regressor(&self.params, motion)
    }

    fn mass_matrix(
        &self,
        motion: &PlatformMotion,
        model: DynamicModel,
    ) -> Result<MassMatrix, ModelError> {
        super::mass_matrix(&self.params, &motion.r, &motion.w, model)
    }

    fn forward_dynamics(
        &self,
        motion: &PlatformMotion,
        tau: &Vector3<f64>,
        model: DynamicModel,
    ) -> Result<Vector3<f64>, ModelError> {
        super::forward_dynamics(&self.params, &motion.r, &motion.w, tau, model)
    }
}

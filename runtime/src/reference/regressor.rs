//! The regressor of the complete inverse dynamics, `tau = Y theta` (docs/model.md section 6,
//! "Linear in the parameters"), by its definition: column k is the inverse dynamics of the
//! mechanism whose only inertial or actuator parameter is standard parameter k, set to 1.
//!
//! The kinematics does not depend on the inertial parameters, so it is computed once and the
//! 72 projections share it. This shares nothing with the generator's factored regressor
//! (`agile_wrist_codegen`'s `model::regressor`), which the tests compare with it.

use super::dynamics::torques;
use super::kinematics::kinematics;
use crate::error::ModelError;
use crate::params::standard::STANDARD_PARAMETER_COUNT;
use crate::validity::all_finite;
use crate::{DynamicModel, PlatformMotion, RobotParams};

pub use crate::engine::Regressor;

/// The regressor Y at `motion` for the geometry, gravity and sign rates of `params` (its
/// inertial and actuator parameters play no part).
///
/// Errors: those of [`kinematics`](super::kinematics()) (bad input, out of reach, singular),
/// and `Overflow` if an entry is not finite.
///
/// ```
/// use agile_wrist::reference::{inverse_dynamics, regressor};
/// use agile_wrist::{DynamicModel, PlatformMotion, RobotParams};
/// let params = RobotParams::non_orthogonal_wrist();
/// let motion = PlatformMotion::from_euler([0.1, -0.2, 0.05], [0.3, 0.2, -0.1], [1.0, 0.0, 2.0]);
/// let y = regressor(&params, &motion)?;
/// let theta = nalgebra::DVector::from_vec(params.standard_vector());
/// let tau = inverse_dynamics(&params, &motion, DynamicModel::Complete)?.tau;
/// assert!((y * theta - tau).amax() < 1e-12 * tau.amax());
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn regressor(params: &RobotParams, motion: &PlatformMotion) -> Result<Regressor, ModelError> {
    let kin = kinematics(params, motion)?;
    let mut y = Regressor::zeros();
    let mut unit = vec![0.0; STANDARD_PARAMETER_COUNT];
    for k in 0..STANDARD_PARAMETER_COUNT {
        unit[k] = 1.0;
        let only_k = params.with_standard_vector(&unit);
        unit[k] = 0.0;
        let tau = torques(&only_k, &kin, DynamicModel::Complete);
        y.set_column(k, &tau);
    }
    all_finite(y.as_slice())?;
    Ok(y)
}

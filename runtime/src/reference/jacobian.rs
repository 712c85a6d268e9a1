//! The velocity map `omega10 = K w` (docs/model.md sections 5 and 11): K, its inverse, and its
//! singular values by nalgebra's SVD.

use nalgebra::{Matrix3, Vector3};

use super::positions::inverse_kinematics;
use crate::engine::VelocityMap;
use crate::error::ModelError;
use crate::validity::{self, all_finite, Validity};
use crate::{PlatformMotion, RobotParams};

/// K, K^-1, det K, det Z and the singular values of K at platform orientation `r` = a_P0.
///
/// Errors: those of [`inverse_kinematics`], then [`validity::check`] on the same figures as
/// every entry point with rates (`LegSingular`, `ParallelSingular`: K^-1 does not exist
/// there), and `Overflow` when a result is not finite.
///
/// ```
/// use agile_wrist::reference::jacobian;
/// use agile_wrist::RobotParams;
/// use nalgebra::Matrix3;
/// // The Agile Wrist is isotropic at home: K is orthogonal, all singular values are 1.
/// let map = jacobian(&RobotParams::agile_wrist(), &Matrix3::identity())?;
/// assert!((map.k_matrix * map.k_matrix.transpose() - Matrix3::identity()).amax() < 1e-15);
/// assert!((map.inverse_condition - 1.0).abs() < 1e-15);
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn jacobian(params: &RobotParams, r: &Matrix3<f64>) -> Result<VelocityMap, ModelError> {
    PlatformMotion::at_rest(*r).validate()?;
    let positions = inverse_kinematics(params, r)?;
    let n = positions.legs.map(|p| {
        let [_, z2, z3] = p.axes();
        z2.cross(&z3)
    });
    let det_z = positions.legs.map(|p| p.figures.det_z);
    let k_matrix = Matrix3::from_fn(|i, j| n[i][j] / det_z[i]);
    let det_n = n[0].dot(&n[1].cross(&n[2]));
    let det_k = det_n / (det_z[0] * det_z[1] * det_z[2]);
    validity::check(&Validity {
        reach: positions.legs.map(|p| p.figures.reach),
        rho_sq: positions.legs.map(|p| p.figures.rho_sq),
        det_z,
        det_k,
    })?;
    let k_inverse = k_matrix.try_inverse().ok_or(ModelError::ParallelSingular)?;
    let mut sv: [f64; 3] = k_matrix.singular_values().into();
    sv.sort_by(|a, b| b.total_cmp(a));
    let singular_values = Vector3::from(sv);
    let inverse_condition = sv[2] / sv[0];
    all_finite(k_matrix.iter().chain(&k_inverse).chain(&sv))?;
    all_finite(&[det_k, inverse_condition])?;
    Ok(VelocityMap {
        k_matrix,
        k_inverse,
        det_k,
        det_z,
        singular_values,
        inverse_condition,
    })
}

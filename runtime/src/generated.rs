//! Safe wrappers over the generated, branch-free functions for the example robot.
//!
//! Each wrapper validates its inputs exactly as the reference does, calls the straight-line
//! code of `agile-wrist-generated`, and turns the validity figures it returns into the same
//! typed errors as the reference ([`crate::validity::check`]). Results are the same types as
//! the reference's, so the two engines are interchangeable.
//!
//! The generated code is specific to the robot it was generated for:
//! [`RobotParams::agile_wrist`](crate::RobotParams::agile_wrist). For another robot, generate
//! code with `agile_wrist_codegen::generate` from a build script (see `examples/custom-robot`).

use agile_wrist_generated as gen;
use nalgebra::{Matrix3, Vector3};

use crate::error::ModelError;
use crate::joints::{JointAngles, JointKinematics};
use crate::reference::Dynamics;
use crate::validity::{check, check_motion, check_reach, finite};
use crate::{DynamicModel, PlatformMotion};

/// R as the row-major array the generated code takes: `r[3 i + j] = R[i][j]`.
///
/// ```
/// use agile_wrist::generated::row_major;
/// let r = nalgebra::Matrix3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0);
/// assert_eq!(row_major(&r), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
/// ```
pub fn row_major(r: &Matrix3<f64>) -> [f64; 9] {
    [
        r[(0, 0)],
        r[(0, 1)],
        r[(0, 2)],
        r[(1, 0)],
        r[(1, 1)],
        r[(1, 2)],
        r[(2, 0)],
        r[(2, 1)],
        r[(2, 2)],
    ]
}

fn motion_arrays(motion: &PlatformMotion) -> ([f64; 9], [f64; 3], [f64; 3]) {
    (row_major(&motion.r), motion.w.into(), motion.e.into())
}

/// Inverse kinematics of the example robot (generated code).
///
/// ```
/// use agile_wrist::{generated, reference, RobotParams};
/// let r = agile_wrist::platform::euler_to_rotation([0.2, -0.1, 0.3]);
/// let fast = generated::inverse_kinematics(&r)?;
/// let slow = reference::inverse_kinematics(&RobotParams::agile_wrist(), &r)?.angles();
/// for i in 0..3 {
///     approx::assert_relative_eq!(fast.phi10[i], slow.phi10[i], max_relative = 1e-12);
/// }
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn inverse_kinematics(r: &Matrix3<f64>) -> Result<JointAngles, ModelError> {
    PlatformMotion::at_rest(*r).validate()?;
    let out = gen::inverse_kinematics(&row_major(r));
    check_reach(&out.reach, &out.rho_sq)?;
    Ok(JointAngles {
        phi10: finite(out.phi10)?,
        phi21: finite(out.phi21)?,
        phi32: finite(out.phi32)?,
    })
}

/// Angles, rates and accelerations of all nine joints of the example robot (generated code).
///
/// ```
/// use agile_wrist::{generated, reference, PlatformMotion, RobotParams};
/// let motion = PlatformMotion::from_euler([0.2, -0.1, 0.3], [0.5, 0.0, -0.4], [2.0, 1.0, 0.0]);
/// let fast = generated::kinematics(&motion)?;
/// let slow = reference::kinematics(&RobotParams::agile_wrist(), &motion)?.joints();
/// for (k, leg) in (0..3).flat_map(|k| (0..3).map(move |leg| (k, leg))) {
///     approx::assert_relative_eq!(fast.epsilon[k][leg], slow.epsilon[k][leg], max_relative = 1e-12);
/// }
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn kinematics(motion: &PlatformMotion) -> Result<JointKinematics, ModelError> {
    check_motion(motion)?;
    let (r, w, e) = motion_arrays(motion);
    let out = gen::kinematics(&r, &w, &e);
    check(&out.validity)?;
    Ok(JointKinematics {
        angles: JointAngles {
            phi10: finite(out.phi10)?,
            phi21: finite(out.phi21)?,
            phi32: finite(out.phi32)?,
        },
        omega: [
            finite(out.omega10)?,
            finite(out.omega21)?,
            finite(out.omega32)?,
        ],
        epsilon: [
            finite(out.epsilon10)?,
            finite(out.epsilon21)?,
            finite(out.epsilon32)?,
        ],
    })
}

/// Actuator torques and powers of the example robot (generated code).
///
/// ```
/// use agile_wrist::{generated, DynamicModel, Leg, ModelError, PlatformMotion};
/// let motion = PlatformMotion::from_euler([0.2, -0.1, 0.3], [0.5, 0.0, -0.4], [2.0, 1.0, 0.0]);
/// let d = generated::inverse_dynamics(&motion, DynamicModel::Simplified)?;
/// assert!(d.tau.iter().all(|t| t.is_finite()));
/// // Bad input is a typed error, never a NaN.
/// let bad = PlatformMotion { w: nalgebra::Vector3::new(f64::NAN, 0.0, 0.0), ..motion };
/// assert_eq!(
///     generated::inverse_dynamics(&bad, DynamicModel::Complete),
///     Err(ModelError::NonFinite { input: "w" })
/// );
/// # let _ = Leg::A;
/// # Ok::<(), ModelError>(())
/// ```
pub fn inverse_dynamics(
    motion: &PlatformMotion,
    model: DynamicModel,
) -> Result<Dynamics, ModelError> {
    check_motion(motion)?;
    let (r, w, e) = motion_arrays(motion);
    let out = match model {
        DynamicModel::Complete => gen::inverse_dynamics_complete(&r, &w, &e),
        DynamicModel::Simplified => gen::inverse_dynamics_simplified(&r, &w, &e),
    };
    check(&out.validity)?;
    Ok(Dynamics {
        tau: Vector3::from(finite(out.tau)?),
        power: Vector3::from(finite(out.power)?),
        omega10: Vector3::from(finite(out.omega10)?),
    })
}

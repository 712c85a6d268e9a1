//! Velocities and accelerations by the recursive relations (docs/model.md section 5).

use nalgebra::{Matrix3, Vector3};

use super::positions::{inverse_kinematics, LegPosition, Positions};
use crate::error::ModelError;
use crate::validity::{self, all_finite, Validity};
use crate::{PlatformMotion, RobotParams};

/// Rates and accelerations of one leg, and the angular motion of its bodies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegMotion {
    /// (omega10, omega21, omega32) \[rad/s\].
    pub omega: Vector3<f64>,
    /// (epsilon10, epsilon21, epsilon32) \[rad/s^2\].
    pub epsilon: Vector3<f64>,
    /// det Z = z1 . (z2 x z3), computed as the validity figure `-m sin(beta) S`
    /// (docs/model.md section 12).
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
    /// det K = det N / (det Z_A det Z_B det Z_C), N with rows (z2 x z3)_i.
    pub det_k: f64,
    /// The platform motion the state was computed for.
    pub platform: PlatformMotion,
}

/// Solves the inverse kinematic problem (angles, rates, accelerations of all nine joints).
///
/// Errors: those of [`validity::check_motion`] and [`inverse_kinematics`], then
/// [`validity::check`] on the figures (the same numbers and the same decision as the
/// generated code's wrapper): `LegSingular` when `|det Z| < LEG_SINGULARITY_TOLERANCE`,
/// `ParallelSingular` when `|det K det Z_A det Z_B det Z_C| < PARALLEL_SINGULARITY_TOLERANCE`;
/// and `Overflow` when a returned number is not finite.
///
/// ```
/// use agile_wrist::{reference, PlatformMotion, RobotParams};
/// let params = RobotParams::agile_wrist();
/// let motion = PlatformMotion::from_euler([0.1, -0.2, 0.05], [0.3, 0.2, -0.1], [1.0, 0.0, 2.0]);
/// let kin = reference::kinematics(&params, &motion)?;
/// // The actuator rates are K w (docs/model.md section 5).
/// let omega10 = kin.k_matrix * motion.w;
/// for i in 0..3 {
///     approx::assert_relative_eq!(kin.legs[i].omega.x, omega10[i], epsilon = 1e-14);
/// }
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn kinematics(params: &RobotParams, motion: &PlatformMotion) -> Result<Kinematics, ModelError> {
    validity::check_motion(motion)?;
    let positions = inverse_kinematics(params, &motion.r)?;
    let [pa, pb, pc] = &positions.legs;
    let legs = [
        leg_motion(pa, motion),
        leg_motion(pb, motion),
        leg_motion(pc, motion),
    ];
    // K_i = (z2 x z3)_i / det Z_i; det K = det N / (det Z_A det Z_B det Z_C), where N has
    // the bounded rows n_i = (z2 x z3)_i (docs/model.md section 12).
    let n = positions.legs.map(|p| {
        let [_, z2, z3] = p.axes();
        z2.cross(&z3)
    });
    let k_matrix = Matrix3::from_fn(|i, j| n[i][j] / legs[i].det_z);
    let det_n = n[0].dot(&n[1].cross(&n[2]));
    let det_k = det_n / (legs[0].det_z * legs[1].det_z * legs[2].det_z);
    validity::check(&Validity {
        reach: positions.legs.map(|p| p.figures.reach),
        rho_sq: positions.legs.map(|p| p.figures.rho_sq),
        det_z: positions.legs.map(|p| p.figures.det_z),
        det_k,
    })?;
    for m in &legs {
        for v in [&m.omega, &m.epsilon]
            .into_iter()
            .chain(&m.w_body)
            .chain(&m.e_body)
            .chain(&m.w_world)
            .chain(&m.e_world)
        {
            all_finite(v.as_slice())?;
        }
    }
    all_finite(k_matrix.as_slice())?;
    all_finite(&[det_k])?;
    Ok(Kinematics {
        positions,
        legs,
        k_matrix,
        det_k,
        platform: *motion,
    })
}

/// Rates and accelerations of one leg from the platform's w and e (docs/model.md section 5),
/// by Cramer's rule on `Z x = b` with the cofactor rows `n1 = z2 x z3`, `n2 = z3 x z1`,
/// `n3 = z1 x z2` of Z = [z1 z2 z3]: `x_k = n_k . b / det Z`.
///
/// det Z is the leg's validity figure `-m sin(beta) S` (docs/model.md section 12), the number
/// the errors are decided on; it equals `z1 . n1`, but is more accurate near the singularity
/// than that triple product of rounded axes.
fn leg_motion(pos: &LegPosition, motion: &PlatformMotion) -> LegMotion {
    let [z1, z2, z3] = pos.axes();
    let cofactors = [z2.cross(&z3), z3.cross(&z1), z1.cross(&z2)];
    let det_z = pos.figures.det_z;
    let solve = |b: &Vector3<f64>| Vector3::from_fn(|k, _| cofactors[k].dot(b) / det_z);
    // Z [omega10 omega21 omega32]^T = w.
    let omega = solve(&motion.w);
    let w_10 = z1 * omega.x;
    let w_20 = w_10 + z2 * omega.y;
    // Z [epsilon]^T = e - omega21 (w_10 x z2) - omega32 (w_20 x z3).
    let rhs = motion.e - w_10.cross(&z2) * omega.y - w_20.cross(&z3) * omega.z;
    let epsilon = solve(&rhs);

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
    LegMotion {
        omega,
        epsilon,
        det_z,
        w_body,
        e_body,
        w_world: [0, 1, 2].map(|k| frames[k].transpose() * w_body[k]),
        e_world: [0, 1, 2].map(|k| frames[k].transpose() * e_body[k]),
    }
}

impl Kinematics {
    /// Angles, rates and accelerations of the nine joints, in the engine-independent form.
    ///
    /// ```
    /// use agile_wrist::{reference, PlatformMotion, RobotParams};
    /// let motion = PlatformMotion::from_euler([0.1, -0.2, 0.05], [0.3, 0.2, -0.1], [0.0; 3]);
    /// let kin = reference::kinematics(&RobotParams::agile_wrist(), &motion)?;
    /// let joints = kin.joints();
    /// // omega[k][leg]: rate of joint k of each leg.
    /// assert_eq!(joints.omega[1], kin.legs.map(|l| l.omega.y));
    /// # Ok::<(), agile_wrist::ModelError>(())
    /// ```
    pub fn joints(&self) -> crate::engine::JointKinematics {
        crate::engine::JointKinematics {
            angles: self.positions.angles(),
            omega: [0, 1, 2].map(|k| self.legs.map(|l| l.omega[k])),
            epsilon: [0, 1, 2].map(|k| self.legs.map(|l| l.epsilon[k])),
        }
    }
}

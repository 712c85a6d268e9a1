//! The mass matrix and forward dynamics (docs/model.md section 11).
//!
//! Every body's angular velocity is linear in the platform's, `w_b = G_b w`, and its angular
//! acceleration is `e_b = G_b e + g_b(w)`, where g_b collects the velocity-product terms
//! (docs/model.md section 6 for G_b). Substituting into the required moments
//! `M_b = J e_b + w_b x (J w_b) - c x (m_b g)` and projecting with G_b^T, as in the
//! virtual-work equation, gives
//!
//! ```text
//! K^T tau = M e + h
//! M = sum_b G_b^T J G_b                                  (symmetric by construction)
//! h = sum_b G_b^T ( J g_b + w_b x (J w_b) - c x (m_b g) )
//! ```
//!
//! with, for leg i (z1 fixed, z2 carried by the proximal link, z3 by the platform):
//!
//! ```text
//! G_P = I,  g_P = 0
//! G_1 = z1 K_i^T,            K_i = (z2 x z3) / det Z,   w_1 = omega10 z1
//! G_2 = G_1 + z2 L_i^T,      L_i = (z3 x z1) / det Z,   w_2 = w_1 + omega21 z2
//! g_1 = (K_i' . w) z1
//! g_2 = (K_i' . w) z1 + (L_i' . w) z2 + omega21 (w_1 x z2)
//! ```
//!
//! where `K_i'` and `L_i'` are the time derivatives of the Cramer quotients at fixed w, with
//! `z2' = w_1 x z2`, `z3' = w x z3`. This route shares nothing with the acceleration system
//! of docs/model.md section 5 or with [`super::inverse_dynamics`]; the tests compare the two.
//!
//! **Definiteness.** Every term `G_b^T J G_b` is positive semidefinite, and the platform's is
//! J_P itself, so `M >= J_P > 0` for any physical platform (validated parameters): M is
//! positive definite wherever the legs are regular, *including* at a parallel singularity,
//! where K (and so the motors' authority `K^T tau`) loses rank but the motion under given
//! torques is still determined. M grows without bound only at a leg singularity, where
//! `det Z -> 0` and the links' rates blow up.

use nalgebra::{Matrix3, Vector3};

use super::positions::inverse_kinematics;
use crate::engine::MassMatrix;
use crate::error::{ModelError, LEG_SINGULARITY_TOLERANCE};
use crate::validity::{check_forward_inputs, check_state, finite};
use crate::{Body, DynamicModel, Leg, RobotParams};

/// One body's contribution: projection G_b, rotation a_b0, body data, velocity w_b and
/// velocity-product acceleration g_b (T0 components).
struct Term<'a> {
    g: Matrix3<f64>,
    rotation: Matrix3<f64>,
    body: &'a Body,
    w: Vector3<f64>,
    accel: Vector3<f64>,
}

/// M, h and K at platform orientation `r` = a_P0 and angular velocity `w` \[rad/s\] (T0
/// components), for the complete or the simplified model (docs/model.md section 11).
///
/// Errors: `NonFinite` (`"R"`, `"w"`) and `NotARotation` for bad inputs; `Unreachable` and
/// `LegSingular` of [`inverse_kinematics`]; `LegSingular` when `|det Z| <
/// LEG_SINGULARITY_TOLERANCE` (the rates of the leg, and M, blow up); `Overflow` when a result
/// is not finite. A parallel singularity is *not* an error here (see the module docs).
///
/// ```
/// use agile_wrist::reference::{inverse_dynamics, mass_matrix};
/// use agile_wrist::{DynamicModel, PlatformMotion, RobotParams};
/// use nalgebra::Vector3;
/// let params = RobotParams::agile_wrist();
/// let motion = PlatformMotion::from_euler([0.1, 0.2, -0.1], [0.5, -0.3, 0.2], [1.0, 2.0, -1.0]);
/// let mm = mass_matrix(&params, &motion.r, &motion.w, DynamicModel::Complete)?;
/// let tau = inverse_dynamics(&params, &motion, DynamicModel::Complete)?.tau;
/// let lhs = mm.k_matrix.transpose() * tau;
/// let rhs = mm.m * motion.e + mm.h;
/// assert!((lhs - rhs).amax() < 1e-12 * lhs.amax());
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn mass_matrix(
    params: &RobotParams,
    r: &Matrix3<f64>,
    w: &Vector3<f64>,
    model: DynamicModel,
) -> Result<MassMatrix, ModelError> {
    check_state(r, w)?;
    let positions = inverse_kinematics(params, r)?;
    let proximal = Leg::ALL.map(|leg| match model {
        DynamicModel::Complete => params.proximal_of(leg).clone(),
        DynamicModel::Simplified => params.simplified_proximal(leg),
    });
    let platform = match model {
        DynamicModel::Complete => params.platform.clone(),
        DynamicModel::Simplified => params.simplified_platform(),
    };
    let mut terms = Vec::with_capacity(7);
    // The actuators' own terms: each acts on omega10_i = K_i . w alone, so it adds
    // K_i I_a K_i^T to M and K_i (I_a epsilon10_i(e = 0) + f_v omega10_i + f_c s(omega10_i))
    // to h (docs/model.md section 6, "Actuator terms").
    let mut m_actuators = Matrix3::zeros();
    let mut h_actuators = Vector3::zeros();
    let mut k_matrix = Matrix3::zeros();
    for leg in Leg::ALL {
        let pos = &positions.legs[leg.index()];
        let [z1, z2, z3] = pos.axes();
        let n = z2.cross(&z3);
        let det_z = z1.dot(&n);
        if det_z.abs() < LEG_SINGULARITY_TOLERANCE {
            return Err(ModelError::LegSingular { leg });
        }
        let k_i = n / det_z;
        let l_i = z3.cross(&z1) / det_z;
        let omega10 = k_i.dot(w);
        let omega21 = l_i.dot(w);
        let w_1 = z1 * omega10;
        // Time derivatives at fixed w: z1' = 0, z2' = w_1 x z2, z3' = w x z3.
        let z2_dot = w_1.cross(&z2);
        let z3_dot = w.cross(&z3);
        let det_z_dot = z1.dot(&(z2_dot.cross(&z3) + z2.cross(&z3_dot)));
        let k_dot = (z2_dot.cross(&z3) + z2.cross(&z3_dot) - k_i * det_z_dot) / det_z;
        let l_dot = (z3_dot.cross(&z1) - l_i * det_z_dot) / det_z;
        let epsilon10 = k_dot.dot(w);
        let g_1 = z1 * k_i.transpose();
        k_matrix.set_row(leg.index(), &k_i.transpose());
        let actuator = &params.actuators[leg.index()];
        m_actuators += k_i * k_i.transpose() * actuator.inertia;
        h_actuators += k_i * actuator.torque(omega10, epsilon10);
        terms.push(Term {
            g: g_1,
            rotation: pos.a_10,
            body: &proximal[leg.index()],
            w: w_1,
            accel: z1 * epsilon10,
        });
        if model == DynamicModel::Complete {
            terms.push(Term {
                g: g_1 + z2 * l_i.transpose(),
                rotation: pos.a_20,
                body: params.distal_of(leg),
                w: w_1 + z2 * omega21,
                accel: z1 * epsilon10 + z2 * l_dot.dot(w) + w_1.cross(&z2) * omega21,
            });
        }
    }
    terms.push(Term {
        g: Matrix3::identity(),
        rotation: *r,
        body: &platform,
        w: *w,
        accel: Vector3::zeros(),
    });
    let gravity = Vector3::from(params.gravity);
    let mut m = Matrix3::zeros();
    let mut h = Vector3::zeros();
    for t in &terms {
        let j_b = Matrix3::from_fn(|i, k| t.body.inertia[i][k]);
        let j = t.rotation.transpose() * j_b * t.rotation;
        let c = t.rotation.transpose() * Vector3::from(t.body.com);
        m += t.g.transpose() * j * t.g;
        h += t.g.transpose()
            * (j * t.accel + t.w.cross(&(j * t.w)) - c.cross(&(gravity * t.body.mass)));
    }
    m += m_actuators;
    h += h_actuators;
    if !m.iter().all(|x| x.is_finite()) {
        return Err(ModelError::Overflow);
    }
    finite(h.into())?;
    Ok(MassMatrix { m, h, k_matrix })
}

/// The platform's angular acceleration e = M^-1 (K^T tau - h) \[rad/s^2\] (T0 components)
/// under the motor torques `tau` \[N m\] (legs A, B, C) at orientation `r` = a_P0 and angular
/// velocity `w` \[rad/s\].
///
/// Errors: `NonFinite` (`"R"`, `"w"`, then `"tau"`) and `NotARotation` for bad inputs,
/// then those of [`mass_matrix`], and
/// `ParallelSingular` if M is not positive definite, which cannot happen for validated
/// parameters (`M >= J_P > 0`, module docs) and means the acceleration is undetermined.
///
/// ```
/// use agile_wrist::reference::{forward_dynamics, inverse_dynamics};
/// use agile_wrist::{DynamicModel, PlatformMotion, RobotParams};
/// let params = RobotParams::non_orthogonal_wrist();
/// let motion = PlatformMotion::from_euler([0.1, 0.2, -0.1], [0.5, -0.3, 0.2], [1.0, 2.0, -1.0]);
/// let tau = inverse_dynamics(&params, &motion, DynamicModel::Simplified)?.tau;
/// let e = forward_dynamics(&params, &motion.r, &motion.w, &tau, DynamicModel::Simplified)?;
/// assert!((e - motion.e).amax() < 1e-11);
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn forward_dynamics(
    params: &RobotParams,
    r: &Matrix3<f64>,
    w: &Vector3<f64>,
    tau: &Vector3<f64>,
    model: DynamicModel,
) -> Result<Vector3<f64>, ModelError> {
    check_forward_inputs(r, w, tau)?;
    mass_matrix(params, r, w, model)?.acceleration(tau)
}

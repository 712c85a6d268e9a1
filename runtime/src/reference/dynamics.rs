//! Inverse dynamics by the principle of virtual work (docs/model.md section 6).

use nalgebra::{Matrix3, Vector3};

use super::kinematics::{kinematics, Kinematics};
use crate::engine::Dynamics;
use crate::error::ModelError;
use crate::validity::all_finite;
use crate::{Body, DynamicModel, Leg, PlatformMotion, RobotParams};

/// What a body is, for the virtual-work projection.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyKind {
    /// Proximal link T1 of a leg.
    Proximal(Leg),
    /// Distal link T2 of a leg.
    Distal(Leg),
    /// The moving platform.
    Platform,
}

/// One rigid body of a dynamic model in its current state.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyState {
    /// Which body this is.
    pub kind: BodyKind,
    /// Mass, centre of mass and inertia in the body frame.
    pub body: Body,
    /// a_b0: T0 -> body frame.
    pub rotation: Matrix3<f64>,
    /// Angular velocity w_b, T0 components \[rad/s\].
    pub w: Vector3<f64>,
    /// Angular acceleration e_b, T0 components \[rad/s^2\].
    pub e: Vector3<f64>,
}

impl BodyState {
    /// Inertia tensor about O in T0 components: J = a_b0^T J_b a_b0 \[kg m^2\].
    ///
    /// ```
    /// use agile_wrist::reference::{self, bodies};
    /// use agile_wrist::{DynamicModel, PlatformMotion, RobotParams};
    /// let params = RobotParams::agile_wrist();
    /// let motion = PlatformMotion::from_euler([0.1, -0.2, 0.05], [0.3, 0.2, -0.1], [1.0, 0.0, 2.0]);
    /// let kin = reference::kinematics(&params, &motion)?;
    /// let all = bodies(&params, &kin, DynamicModel::Complete);
    /// // Rotating the inertia tensor keeps it symmetric and keeps its trace.
    /// let (j, b) = (all[0].inertia_world(), &all[0].body);
    /// assert!((j - j.transpose()).amax() < 1e-15);
    /// assert!((j.trace() - (b.inertia[0][0] + b.inertia[1][1] + b.inertia[2][2])).abs() < 1e-15);
    /// # Ok::<(), agile_wrist::ModelError>(())
    /// ```
    pub fn inertia_world(&self) -> Matrix3<f64> {
        let j_b = Matrix3::from_fn(|i, k| self.body.inertia[i][k]);
        self.rotation.transpose() * j_b * self.rotation
    }

    /// Centre of mass in T0 components: c = a_b0^T c_b \[m\].
    ///
    /// ```
    /// use agile_wrist::reference::{self, bodies};
    /// use agile_wrist::{DynamicModel, PlatformMotion, RobotParams};
    /// let params = RobotParams::agile_wrist();
    /// let motion = PlatformMotion::from_euler([0.1, -0.2, 0.05], [0.3, 0.2, -0.1], [1.0, 0.0, 2.0]);
    /// let kin = reference::kinematics(&params, &motion)?;
    /// let all = bodies(&params, &kin, DynamicModel::Complete);
    /// let platform = all.last().expect("the platform comes last");
    /// // The platform's centre of mass is 0.03 m from O, in any frame.
    /// assert!((platform.com_world().norm() - 0.03).abs() < 1e-15);
    /// # Ok::<(), agile_wrist::ModelError>(())
    /// ```
    pub fn com_world(&self) -> Vector3<f64> {
        self.rotation.transpose() * Vector3::from(self.body.com)
    }

    /// M_b = J e_b + w_b x (J w_b) - c x (m_b g), T0 components \[N m\]: the moment about O
    /// the body needs (inertia minus gravity).
    ///
    /// ```
    /// use agile_wrist::reference::{self, bodies};
    /// use agile_wrist::{DynamicModel, PlatformMotion, RobotParams};
    /// use nalgebra::Vector3;
    /// let params = RobotParams::agile_wrist();
    /// // At rest, only gravity: M_b = -c x (m g).
    /// let kin = reference::kinematics(&params, &PlatformMotion::at_rest(nalgebra::Matrix3::identity()))?;
    /// let g = Vector3::from(params.gravity);
    /// for b in bodies(&params, &kin, DynamicModel::Complete) {
    ///     let expected = -b.com_world().cross(&(g * b.body.mass));
    ///     assert!((b.required_moment(&g) - expected).norm() < 1e-15);
    /// }
    /// # Ok::<(), agile_wrist::ModelError>(())
    /// ```
    pub fn required_moment(&self, gravity: &Vector3<f64>) -> Vector3<f64> {
        let j = self.inertia_world();
        let c = self.com_world();
        j * self.e + self.w.cross(&(j * self.w)) - c.cross(&(gravity * self.body.mass))
    }
}

/// The bodies of `model` in the state `kin`: 3 proximal, 3 distal and the platform for the
/// complete model; 3 augmented proximal links and the augmented platform for the simplified.
///
/// ```
/// use agile_wrist::reference::{self, bodies};
/// use agile_wrist::{DynamicModel, PlatformMotion, RobotParams};
/// let params = RobotParams::agile_wrist();
/// let motion = PlatformMotion::from_euler([0.1, -0.2, 0.05], [0.3, 0.2, -0.1], [1.0, 0.0, 2.0]);
/// let kin = reference::kinematics(&params, &motion)?;
/// let all = bodies(&params, &kin, DynamicModel::Complete);
/// // Seven rigid bodies in the complete model, four augmented ones in the simplified.
/// assert_eq!(all.len(), 7);
/// assert_eq!(bodies(&params, &kin, DynamicModel::Simplified).len(), 4);
/// // Both models carry the same total mass.
/// let mass = |m| bodies(&params, &kin, m).iter().map(|b| b.body.mass).sum::<f64>();
/// assert!((mass(DynamicModel::Complete) - mass(DynamicModel::Simplified)).abs() < 1e-12);
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn bodies(params: &RobotParams, kin: &Kinematics, model: DynamicModel) -> Vec<BodyState> {
    let platform = match model {
        DynamicModel::Complete => params.platform.clone(),
        DynamicModel::Simplified => params.simplified_platform(),
    };
    let mut out = Vec::with_capacity(7);
    for leg in Leg::ALL {
        let (pos, mot) = (&kin.positions.legs[leg.index()], &kin.legs[leg.index()]);
        out.push(BodyState {
            kind: BodyKind::Proximal(leg),
            body: match model {
                DynamicModel::Complete => params.proximal_of(leg).clone(),
                DynamicModel::Simplified => params.simplified_proximal(leg),
            },
            rotation: pos.a_10,
            w: mot.w_world[0],
            e: mot.e_world[0],
        });
        if model == DynamicModel::Complete {
            out.push(BodyState {
                kind: BodyKind::Distal(leg),
                body: params.distal_of(leg).clone(),
                rotation: pos.a_20,
                w: mot.w_world[1],
                e: mot.e_world[1],
            });
        }
    }
    out.push(BodyState {
        kind: BodyKind::Platform,
        body: platform,
        rotation: kin.platform.r,
        w: kin.platform.w,
        e: kin.platform.e,
    });
    out
}

/// Actuator torques and powers for the platform motion `motion`.
///
/// Virtual work (docs/model.md section 6): `K^T tau = M_P + sum_i (G1_i^T M_1i + G2_i^T M_2i)`
/// with `G1 = z1 K_i` and `G2 = G1 + z2 (z3 x z1)^T / det Z`, solved so that no rounding is
/// amplified by `1 / det Z` near a leg singularity:
///
/// - the outer products are applied as such, `G1^T M = K_i^T (z1 . M)`, and `(z3 x z1) / det Z`
///   is split along `n1 = z2 x z3` (`K_i = n1 / det Z`): since `n1 x (z3 x z1) = det Z z3`,
///   `(z3 x z1) / det Z = a K_i + (z3 x n1) / |n1|^2` with `a = n1 . (z3 x z1) / |n1|^2`.
///   The virtual-work equation becomes `K^T tau = K^T sigma + v` with
///   `sigma_i = z1 . (M_1 + M_2) + a (z2 . M_2)` and the bounded
///   `v = M_P + sum_i (z3 x n1) (z2 . M_2) / |n1|^2`, so `tau = sigma + K^-T v`;
/// - `K = diag(1 / det Z_i) N`, where N has the bounded rows `n1_i`, so `K^-T v` is
///   `det Z_i (c_i . v) / det N` by Cramer's rule with the cofactor rows `c_i` of N
///   (`c_A = n1_B x n1_C`, cyclic; `det N = n1_A . c_A`).
///
/// ```
/// use agile_wrist::{reference, DynamicModel, PlatformMotion, RobotParams};
/// let params = RobotParams::agile_wrist();
/// let motion = PlatformMotion::from_euler([0.1, -0.2, 0.05], [0.3, 0.2, -0.1], [1.0, 0.0, 2.0]);
/// let d = reference::inverse_dynamics(&params, &motion, DynamicModel::Complete)?;
/// // Power of each actuator: p_i = tau_i omega10_i.
/// for i in 0..3 {
///     assert_eq!(d.power[i], d.tau[i] * d.omega10[i]);
/// }
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn inverse_dynamics(
    params: &RobotParams,
    motion: &PlatformMotion,
    model: DynamicModel,
) -> Result<Dynamics, ModelError> {
    let kin = kinematics(params, motion)?;
    let tau = torques(params, &kin, model);
    let omega10 = Vector3::from_fn(|i, _| kin.legs[i].omega.x);
    let power = tau.component_mul(&omega10);
    all_finite(tau.as_slice())?;
    all_finite(power.as_slice())?;
    Ok(Dynamics {
        tau,
        power,
        omega10,
    })
}

/// The actuator torques of `model` in the state `kin` (the virtual-work solve of
/// [`inverse_dynamics`], which validated `kin`'s motion); not checked for finiteness.
pub(crate) fn torques(params: &RobotParams, kin: &Kinematics, model: DynamicModel) -> Vector3<f64> {
    let gravity = Vector3::from(params.gravity);
    let n1 = kin.positions.legs.map(|p| {
        let [_, z2, z3] = p.axes();
        z2.cross(&z3)
    });
    let mut sigma = Vector3::<f64>::zeros();
    let mut v = Vector3::<f64>::zeros();
    for b in bodies(params, kin, model) {
        let m = b.required_moment(&gravity);
        let leg = match b.kind {
            BodyKind::Platform => {
                v += m;
                continue;
            }
            BodyKind::Proximal(leg) | BodyKind::Distal(leg) => leg.index(),
        };
        let [z1, z2, z3] = kin.positions.legs[leg].axes();
        sigma[leg] += z1.dot(&m);
        if let BodyKind::Distal(_) = b.kind {
            let n = n1[leg];
            let t = z2.dot(&m);
            let n_sq = n.norm_squared();
            sigma[leg] += n.dot(&z3.cross(&z1)) / n_sq * t;
            v += z3.cross(&n) * (t / n_sq);
        }
    }
    let c = [
        n1[1].cross(&n1[2]),
        n1[2].cross(&n1[0]),
        n1[0].cross(&n1[1]),
    ];
    let det_n = n1[0].dot(&c[0]);
    // The actuators' own torques (docs/model.md section 6, "Actuator terms") act on
    // omega10_i alone, so they add to tau_i directly.
    let actuators = Vector3::from_fn(|i, _| {
        params.actuators[i].torque(kin.legs[i].omega.x, kin.legs[i].epsilon.x)
    });
    Vector3::from_fn(|i, _| sigma[i] + kin.legs[i].det_z * c[i].dot(&v) / det_n + actuators[i])
}

/// The torques tau \[N m\] (legs A, B, C) that hold the platform still at orientation `r` =
/// a_P0 against gravity (docs/model.md section 6, "At rest"): the complete model's
/// [`inverse_dynamics`] at w = e = 0, with its errors. The reference counterpart of the
/// generated `gravity_torques`.
///
/// ```
/// use agile_wrist::reference::{gravity_torques, inverse_dynamics};
/// use agile_wrist::{DynamicModel, PlatformMotion, RobotParams};
/// let params = RobotParams::agile_wrist();
/// let r = agile_wrist::platform::euler_to_rotation([0.2, -0.1, 0.3]);
/// let held = gravity_torques(&params, &r)?;
/// let full = inverse_dynamics(&params, &PlatformMotion::at_rest(r), DynamicModel::Complete)?;
/// assert_eq!(held, full.tau);
/// // Without gravity nothing needs holding.
/// let weightless = RobotParams { gravity: [0.0; 3], ..params };
/// assert_eq!(gravity_torques(&weightless, &r)?, Vector3::zeros());
/// # use nalgebra::Vector3;
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn gravity_torques(params: &RobotParams, r: &Matrix3<f64>) -> Result<Vector3<f64>, ModelError> {
    let motion = PlatformMotion::at_rest(*r);
    Ok(inverse_dynamics(params, &motion, DynamicModel::Complete)?.tau)
}

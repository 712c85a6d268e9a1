//! Inverse kinematics: the nine joint angles from the platform orientation (docs/model.md section 4).

use std::f64::consts::PI;

use nalgebra::{Matrix3, Vector3};

use agile_wrist_params::trig::{cos_exact, sin_exact};

use crate::error::ModelError;
use crate::platform::{ry_param, rz, rz_param, PlatformMotion};
use crate::validity::{self, all_finite};
use crate::{Leg, RobotParams};

/// Position of one leg: joint angles \[rad\], wrapped to (-pi, pi], and its rotation matrices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegPosition {
    /// Actuated angle phi10 \[rad\].
    pub phi10: f64,
    /// Elbow angle phi21 \[rad\].
    pub phi21: f64,
    /// Platform joint angle phi32 \[rad\].
    pub phi32: f64,
    /// a_10: T0 -> T1.
    pub a_10: Matrix3<f64>,
    /// a_21: T1 -> T2.
    pub a_21: Matrix3<f64>,
    /// a_32: T2 -> T3.
    pub a_32: Matrix3<f64>,
    /// a_20 = a_21 a_10: T0 -> T2.
    pub a_20: Matrix3<f64>,
    /// a_30 = a_32 a_20: T0 -> T3.
    pub a_30: Matrix3<f64>,
    /// a_3P: T_P -> T3 (constant, fixed in the platform).
    pub a_3p: Matrix3<f64>,
    /// Reach margin rho^2 - D^2 (negative when unreachable).
    pub reach: f64,
    /// The validity figures of the leg, as the generated code computes them.
    pub figures: ReachFigures,
}

impl LegPosition {
    /// Joint axes z1, z2, z3 in T0 components (rows 3 of a_10, a_20, a_30).
    ///
    /// ```
    /// use agile_wrist::{reference, RobotParams};
    /// let pos = reference::inverse_kinematics(&RobotParams::agile_wrist(), &nalgebra::Matrix3::identity())?;
    /// let [z1, z2, z3] = pos.legs[0].axes();
    /// // Unit axes; the proximal link spans beta = pi/2 from z1 to z2.
    /// assert!((z1.norm() - 1.0).abs() < 1e-15 && z1.dot(&z2).abs() < 1e-15);
    /// assert!((z2.norm() - 1.0).abs() < 1e-15 && (z3.norm() - 1.0).abs() < 1e-15);
    /// # Ok::<(), agile_wrist::ModelError>(())
    /// ```
    pub fn axes(&self) -> [Vector3<f64>; 3] {
        [
            self.a_10.row(2).transpose(),
            self.a_20.row(2).transpose(),
            self.a_30.row(2).transpose(),
        ]
    }
}

/// Inverse kinematics of the three legs, in the order A, B, C.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Positions {
    /// One entry per leg.
    pub legs: [LegPosition; 3],
}

/// Solves the inverse position problem for platform orientation `r` = a_P0.
///
/// Errors: `NonFinite` / `NotARotation` for a bad `r`; then the reach figures of the three
/// legs go through [`validity::check_reach`], the decision the generated code's wrapper uses
/// too: per leg, `LegSingular` when its platform axis lies on its actuator axis (rho and |D|
/// below `LEG_SINGULARITY_TOLERANCE`), then `Unreachable` when `rho^2 - D^2 < 0`. `Overflow`
/// if a number of the result is not finite (a robot whose constants overflow).
///
/// ```
/// use agile_wrist::{reference, RobotParams};
/// use std::f64::consts::PI;
/// // Check values at the home pose (docs/model.md section 4).
/// let pos = reference::inverse_kinematics(&RobotParams::agile_wrist(), &nalgebra::Matrix3::identity())?;
/// let angles = pos.angles();
/// for leg in 0..3 {
///     approx::assert_relative_eq!(angles.phi10[leg], -PI / 4.0, epsilon = 1e-14);
///     approx::assert_relative_eq!(angles.phi21[leg], -PI / 2.0, epsilon = 1e-14);
///     approx::assert_relative_eq!(angles.phi32[leg], 3.0 * PI / 4.0, epsilon = 1e-14);
/// }
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn inverse_kinematics(params: &RobotParams, r: &Matrix3<f64>) -> Result<Positions, ModelError> {
    PlatformMotion::at_rest(*r).validate()?;
    let figures = Leg::ALL.map(|leg| reach_figures(params, r, leg));
    validity::check_reach(&figures.map(|f| f.reach), &figures.map(|f| f.rho_sq))?;
    let legs = Leg::ALL.map(|leg| leg_position(params, r, leg, &figures[leg.index()]));
    for l in &legs {
        all_finite(&[l.phi10, l.phi21, l.phi32])?;
        for m in [&l.a_10, &l.a_21, &l.a_32, &l.a_20, &l.a_30, &l.a_3p] {
            all_finite(m.as_slice())?;
        }
    }
    Ok(Positions { legs })
}

/// Wraps an angle \[rad\] into (-pi, pi].
///
/// ```
/// use agile_wrist::reference::positions::wrap_angle;
/// use std::f64::consts::PI;
/// assert_eq!(wrap_angle(-PI), PI);
/// approx::assert_relative_eq!(wrap_angle(3.0 * PI / 2.0), -PI / 2.0, epsilon = 1e-15);
/// assert_eq!(wrap_angle(0.5), 0.5);
/// ```
pub fn wrap_angle(x: f64) -> f64 {
    let y = x.rem_euclid(2.0 * PI);
    let y = if y > PI { y - 2.0 * PI } else { y };
    half_open(y)
}

/// `atan2(y, x)` in (-pi, pi]: atan2 returns -pi for `y = -0.0` or a tiny negative `y` with
/// `x < 0`; the same angle is reported as +pi.
///
/// ```
/// use agile_wrist::reference::positions::angle_of;
/// use std::f64::consts::PI;
/// assert_eq!(angle_of(-0.0, -1.0), PI); // atan2 gives -pi here
/// assert_eq!(angle_of(1.0, 0.0), PI / 2.0);
/// ```
pub fn angle_of(y: f64, x: f64) -> f64 {
    half_open(y.atan2(x))
}

/// -pi as +pi; every other number unchanged.
fn half_open(a: f64) -> f64 {
    if a == -PI {
        PI
    } else {
        a
    }
}

/// a_3P = ry(theta_p) rz(alpha_i + delta_p): T_P -> T3 of leg `leg`.
///
/// ```
/// use agile_wrist::{reference::positions::a_3p, Leg, RobotParams};
/// let a = a_3p(&RobotParams::agile_wrist(), Leg::A);
/// // A rotation: orthonormal with determinant +1.
/// assert!((a * a.transpose() - nalgebra::Matrix3::identity()).amax() < 1e-15);
/// assert!((a.determinant() - 1.0).abs() < 1e-15);
/// ```
pub fn a_3p(params: &RobotParams, leg: Leg) -> Matrix3<f64> {
    ry_param(params.theta_p) * rz_param(params.leg_azimuths[leg.index()] + params.delta_p)
}

/// The constant part ry(theta_b) rz(alpha_i) of a_10 = rz(phi10) ry(theta_b) rz(alpha_i).
///
/// ```
/// use agile_wrist::{reference::positions::actuator_base, Leg, RobotParams};
/// let params = RobotParams::agile_wrist();
/// // Row 3 is the actuator axis z1 in T0; the three axes are mutually orthogonal.
/// let z1 = Leg::ALL.map(|leg| actuator_base(&params, leg).row(2).transpose());
/// assert!(z1[0].dot(&z1[1]).abs() < 1e-15 && z1[1].dot(&z1[2]).abs() < 1e-15);
/// ```
pub fn actuator_base(params: &RobotParams, leg: Leg) -> Matrix3<f64> {
    ry_param(params.theta_b) * rz_param(params.leg_azimuths[leg.index()])
}

/// `(a_0 b_0 + a_1 b_1) + a_2 b_2`, in this order.
fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The validity figures of one leg's position (docs/model.md section 12), computed by the
/// same formulas, in the same order and from the same constants as the generated code, so
/// that both engines decide on the same numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReachFigures {
    /// p = ry(theta_b) rz(alpha_i) z3: the platform axis in the actuator frame.
    pub p: Vector3<f64>,
    /// d = D / sin(beta) = cos(gamma) / sin(beta) - (cos(beta) / sin(beta)) p_z.
    pub d: f64,
    /// S = sqrt(p_x^2 + p_y^2 - d^2) (NaN when unreachable).
    pub s: f64,
    /// rho^2 - D^2 = sin(beta)^2 (p_x^2 + p_y^2 - d^2).
    pub reach: f64,
    /// rho^2 = sin(beta)^2 (p_x^2 + p_y^2).
    pub rho_sq: f64,
    /// det Z = -m sin(beta) S, the same number as z1 . (z2 x z3) once phi10 is solved.
    pub det_z: f64,
}

/// The reach figures of leg `leg` at orientation `r`: z3 = R^T n (n = row 3 of a_3P), then
/// p and the margins, every dot product summed left to right.
///
/// ```
/// use agile_wrist::{reference::positions::reach_figures, Leg, RobotParams};
/// let f = reach_figures(&RobotParams::agile_wrist(), &nalgebra::Matrix3::identity(), Leg::B);
/// // The home pose is reachable, and well away from the leg singularity.
/// assert!(f.reach > 0.1 && f.rho_sq >= f.reach && f.det_z.abs() > 0.5);
/// ```
pub fn reach_figures(params: &RobotParams, r: &Matrix3<f64>, leg: Leg) -> ReachFigures {
    let (sb, cb, cg) = (
        sin_exact(params.beta),
        cos_exact(params.beta),
        cos_exact(params.gamma),
    );
    let n: [f64; 3] = a_3p(params, leg).row(2).transpose().into();
    let z3 = [0, 1, 2].map(|j| dot3([r[(0, j)], r[(1, j)], r[(2, j)]], n));
    let base = actuator_base(params, leg);
    let p = [0, 1, 2].map(|k| dot3(base.row(k).transpose().into(), z3));
    let d = cg / sb - (cb / sb) * p[2];
    let big_p = p[0] * p[0] + p[1] * p[1];
    let scaled = big_p - d * d;
    let s = scaled.sqrt();
    let mode = f64::from(params.modes[leg.index()]);
    ReachFigures {
        p: Vector3::from(p),
        d,
        s,
        reach: (sb * sb) * scaled,
        rho_sq: (sb * sb) * big_p,
        det_z: (-mode * sb) * s,
    }
}

/// Inverse kinematics of one leg (docs/model.md section 4), once its figures passed the checks.
///
/// `phi10 = atan2(B, A) + m acos(D / rho)`, computed as `atan2(p_y, p_x) + m atan2(S, d)`:
/// the same angle (A, B, D are p_x, p_y, d times sin(beta) > 0, and
/// `acos(D / rho) = atan2(sqrt(rho^2 - D^2), D)`), without the loss of acos near +-1.
fn leg_position(params: &RobotParams, r: &Matrix3<f64>, leg: Leg, f: &ReachFigures) -> LegPosition {
    let (beta, gamma) = (params.beta, params.gamma);
    let a_3p = a_3p(params, leg);
    // The target: a_32 a_21 a_10 = a_3P R; z3 in T0 is its third row.
    let target = a_3p * r;
    let z3: Vector3<f64> = target.row(2).transpose();
    let base = actuator_base(params, leg);
    let mode = f64::from(params.modes[leg.index()]);
    let phi10 = wrap_angle(f.p.y.atan2(f.p.x) + mode * f.s.atan2(f.d));
    let a_10 = rz(phi10) * base;
    let ry_beta = ry_param(beta);
    let q = ry_beta * a_10 * z3;
    let phi21 = angle_of(q.y, q.x);
    let a_21 = rz(phi21) * ry_beta;
    let a_20 = a_21 * a_10;
    let ry_gamma = ry_param(gamma);
    let m = target * a_20.transpose() * ry_gamma.transpose();
    let phi32 = angle_of(m[(0, 1)], m[(0, 0)]);
    let a_32 = rz(phi32) * ry_gamma;
    let a_30 = a_32 * a_20;
    LegPosition {
        phi10,
        phi21,
        phi32,
        a_10,
        a_21,
        a_32,
        a_20,
        a_30,
        a_3p,
        reach: f.reach,
        figures: *f,
    }
}

impl Positions {
    /// The nine joint angles, in the engine-independent form.
    ///
    /// ```
    /// use agile_wrist::{reference, RobotParams};
    /// let pos = reference::inverse_kinematics(&RobotParams::agile_wrist(), &nalgebra::Matrix3::identity())?;
    /// assert_eq!(pos.angles().phi21, pos.legs.map(|l| l.phi21));
    /// # Ok::<(), agile_wrist::ModelError>(())
    /// ```
    pub fn angles(&self) -> crate::engine::JointAngles {
        crate::engine::JointAngles {
            phi10: self.legs.map(|l| l.phi10),
            phi21: self.legs.map(|l| l.phi21),
            phi32: self.legs.map(|l| l.phi32),
        }
    }
}

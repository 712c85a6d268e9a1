//! The model of docs/model.md as symbolic expressions: the three legs expanded into one graph.
//!
//! The formulas are those of docs/model.md sections 4-6, rearranged so that the generated code needs
//! no trigonometry and few operations. Every rearrangement is an identity of the unit vectors
//! of a leg, written next to the code; the reference implementation in the runtime crate does
//! not share them, so the tests that compare the two check them.
//!
//! Identities used throughout, for the axes z1, z2, z3 of a leg (T0 components), its frame-1
//! axes x1, y1, z1 and `p = ry(theta_b) rz(alpha_i) z3`:
//! - `z1 . z2 = cos(beta)`, `z2 . z3 = cos(gamma)`, `z1 . z3 = p_z`;
//! - `z2 = sin(beta) x1 + cos(beta) z1`, so `z1 x z2 = sin(beta) y1`;
//! - `x1 . z3 = cos(phi10) p_x + sin(phi10) p_y`, `y1 . z3 = cos(phi10) p_y - sin(phi10) p_x`;
//! - `det Z = z1 . (z2 x z3) = sin(beta) (y1 . z3)`;
//! - with the IK solution substituted (see [`leg_position`]): `x1 . z3 = D / sin(beta)` and
//!   `y1 . z3 = -m S`, so `det Z = -m sin(beta) S`, whose sign the working mode m fixes.

pub mod linear;
pub mod mass_matrix;
pub mod regressor;
pub mod series;
pub mod tracker;
pub mod velocity_map;

use crate::expr::exact::{cos_exact, matmul, ry, rz, sin_exact};
use crate::expr::graph::TypeConstant;
use crate::expr::sym::{Builder, Expr, Mat3, Vec3};
use crate::{Actuator, Body, DynamicModel, Leg, RobotParams};

/// Argument number of the platform orientation R (9 numbers, row-major) in the generated
/// functions.
pub const ARG_R: u16 = 0;
/// Argument number of the angular velocity w of the platform, T0 components.
pub const ARG_W: u16 = 1;
/// Argument number of the angular acceleration e of the platform, T0 components.
pub const ARG_E: u16 = 2;

/// The platform motion as symbolic inputs: R (row-major), w and e (T0 components).
#[derive(Clone, Copy)]
pub struct Inputs<'g> {
    /// R = a_P0, `R[i][j] = r[3 i + j]`.
    pub r: Mat3<'g>,
    /// Angular velocity w \[rad/s\], T0 components.
    pub w: Vec3<'g>,
    /// Angular acceleration e \[rad/s^2\], T0 components.
    pub e: Vec3<'g>,
}

impl<'g> Inputs<'g> {
    /// The inputs `r: &[f64; 9]`, `w: &[f64; 3]`, `e: &[f64; 3]`.
    pub fn new(b: &'g Builder) -> Self {
        let r = |i: u16, j: u16| b.input(ARG_R, 3 * i + j);
        let v = |arg: u16| Vec3::new(b.input(arg, 0), b.input(arg, 1), b.input(arg, 2));
        Self {
            r: Mat3::from_array([
                [r(0, 0), r(0, 1), r(0, 2)],
                [r(1, 0), r(1, 1), r(1, 2)],
                [r(2, 0), r(2, 1), r(2, 2)],
            ]),
            w: v(ARG_W),
            e: v(ARG_E),
        }
    }
}

/// Constant trigonometric values of the link angles, exact where the angle allows.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LinkTrig {
    sb: f64,
    cb: f64,
    sg: f64,
    cg: f64,
}

impl LinkTrig {
    pub(crate) fn new(params: &RobotParams) -> Self {
        Self {
            sb: sin_exact(params.beta),
            cb: cos_exact(params.beta),
            sg: sin_exact(params.gamma),
            cg: cos_exact(params.gamma),
        }
    }
}

/// The constant matrices of leg `leg`, with exact trigonometry: the actuator base
/// `ry(theta_b) rz(alpha_i)` (a_10 = rz(phi10) times it) and a_3P = ry(theta_p) rz(alpha_i + delta_p).
fn leg_constants(params: &RobotParams, leg: Leg) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
    let alpha = params.leg_azimuths[leg.index()];
    (
        matmul(&ry(params.theta_b), &rz(alpha)),
        matmul(&ry(params.theta_p), &rz(alpha + params.delta_p)),
    )
}

/// Positions of one leg: the IK quantities and the axes, with no trigonometric call.
#[derive(Clone, Copy)]
pub struct LegPosition<'g> {
    /// p = ry(theta_b) rz(alpha_i) z3: the platform axis in the actuator frame.
    pub p: Vec3<'g>,
    /// Reach margin rho^2 - D^2 (negative when unreachable).
    pub reach: Expr<'g>,
    /// rho^2 = A^2 + B^2.
    pub rho_sq: Expr<'g>,
    /// cos(phi10), sin(phi10).
    pub cs10: (Expr<'g>, Expr<'g>),
    /// cos(phi21), sin(phi21).
    pub cs21: (Expr<'g>, Expr<'g>),
    /// Frame-1 axes x1, y1 in T0 (z1 is constant).
    pub x1: Vec3<'g>,
    /// y1 in T0.
    pub y1: Vec3<'g>,
    /// Actuator axis z1 in T0 (constant).
    pub z1: Vec3<'g>,
    /// Elbow axis z2 in T0.
    pub z2: Vec3<'g>,
    /// Platform joint axis z3 in T0.
    pub z3: Vec3<'g>,
    /// x1 . z3.
    pub x1_z3: Expr<'g>,
    /// det Z = z1 . (z2 x z3) = -m sin(beta) S.
    pub det_z: Expr<'g>,
    /// sigma = sign of det Z = -m, a constant: the working mode fixes it.
    pub sigma: f64,
    /// |det Z| = sin(beta) S.
    pub abs_det_z: Expr<'g>,
    /// 1 / |det Z|.
    pub inv_abs_det_z: Expr<'g>,
}

/// The branch-free clamp of S = sqrt(P - d^2) away from 0 in the shared division of
/// [`leg_position`]: 2^-100, a power of two exact in `f32` and `f64`.
///
/// `S + 2^-100` is exactly S for every S >= 2^-46 in `f64` (2^-75 in `f32`): half an ulp of
/// S exceeds 2^-100. Below, |det Z| = sin(beta) S < 1.5e-14 is far under the leg-singularity
/// tolerance, so no accepted kinematics or dynamics result changes; the angles, which only
/// need the check of the reach figures, use `S_g / (P S_g) = 1 / P` to rounding for any
/// S_g > 0. At S = 0 exactly (reach margin 0.0, which `validity::check_reach` accepts) the
/// quotient is finite, where `S / (P S)` was NaN; the reference computes phi10 there as
/// `atan2(p_y, p_x) + m atan2(0, d)`, the same angle. 1 / S_g stays finite too (2^100 at
/// S = 0): only the rates, which the leg-singularity check refuses there, use it.
const S_GUARD: f64 = f64::from_bits(0x39b0_0000_0000_0000); // 2^-100

/// Inverse kinematics of leg `leg` (docs/model.md section 4), trigonometry-free.
///
/// With `d = D / sin(beta)`, `P = p_x^2 + p_y^2` and `S = sqrt(P - d^2)`, the solution
/// `phi10 = atan2(B, A) + m acos(D / rho)` has
/// `cos(phi10) = (p_x d - m p_y S) / P` and `sin(phi10) = (p_y d + m p_x S) / P` (1 / P from
/// one division shared with 1 / S, guarded by `S_GUARD` = 2^-100 at S = 0), hence
/// `x1 . z3 = d` and `y1 . z3 = -m S`;
/// `q = ry(beta) a_10 z3 = (cos(beta) x1.z3 - sin(beta) p_z, y1.z3, .)` gives
/// `cos(phi21) = q_x / sin(gamma)`, `sin(phi21) = q_y / sin(gamma)`, and
/// `det Z = sin(beta) y1.z3 = -m sin(beta) S`: one square root per leg serves them all.
pub fn leg_position<'g>(
    b: &'g Builder,
    params: &RobotParams,
    inputs: &Inputs<'g>,
    leg: Leg,
) -> LegPosition<'g> {
    let t = LinkTrig::new(params);
    let (base, a_3p) = leg_constants(params, leg);
    // z3 = row 3 of a_3P R = R^T (row 3 of a_3P).
    let z3 = inputs.r.transpose() * Vec3::from_const(b, a_3p[2]);
    let p = Mat3::from_const(b, base) * z3;
    let (px, py, pz) = (p.x(), p.y(), p.z());
    let d = (t.cg / t.sb) - (t.cb / t.sb) * pz;
    let big_p = px.square() + py.square();
    let reach_scaled = big_p - d.square();
    let s = reach_scaled.sqrt();
    let mode = f64::from(params.modes[leg.index()]);
    let (inv_s, c10, s10) = if d.const_value() == Some(0.0) {
        // D = 0 (cos(beta) = cos(gamma) = 0, as for the Agile Wrist): P = S^2.
        let inv_s = 1.0 / s;
        (inv_s, (-mode) * (py * inv_s), mode * (px * inv_s))
    } else {
        // One division for both 1/P and 1/S, through S + S_GUARD: at the reach boundary
        // (S = 0, a reachable leg) `S / (P S)` would be 0 * inf = NaN.
        let s_guarded = s + S_GUARD;
        let q = 1.0 / (big_p * s_guarded);
        let inv_p = s_guarded * q;
        (
            big_p * q,
            (px * d - mode * (py * s)) * inv_p,
            (py * d + mode * (px * s)) * inv_p,
        )
    };
    let row = |k: usize| Vec3::from_const(b, base[k]);
    let x1 = row(0) * c10 + row(1) * s10;
    let y1 = row(1) * c10 - row(0) * s10;
    let z1 = row(2);
    // Substituting cos(phi10), sin(phi10): x1 . z3 = c p_x + s p_y = d and
    // y1 . z3 = c p_y - s p_x = -m S.
    let x1_z3 = d;
    let y1_z3 = (-mode) * s;
    let inv_sg = 1.0 / t.sg;
    let c21 = (t.cb * x1_z3 - t.sb * pz) * inv_sg;
    let s21 = y1_z3 * inv_sg;
    let det_z = t.sb * y1_z3;
    LegPosition {
        p,
        reach: (t.sb * t.sb) * reach_scaled,
        rho_sq: (t.sb * t.sb) * big_p,
        cs10: (c10, s10),
        cs21: (c21, s21),
        x1,
        y1,
        z1,
        z2: x1 * t.sb + z1 * t.cb,
        z3,
        x1_z3,
        det_z,
        sigma: -mode,
        abs_det_z: t.sb * s,
        inv_abs_det_z: (1.0 / t.sb) * inv_s,
    }
}

impl<'g> LegPosition<'g> {
    /// x-axis of the frame ry(beta) a_10: `cos(beta) x1 - sin(beta) z1` (rotating it by
    /// phi21 about z2 gives x2, y2).
    fn x_elbow(&self, t: &LinkTrig) -> Vec3<'g> {
        self.x1 * t.cb - self.z1 * t.sb
    }

    /// x2 in T0: row 1 of a_20 = rz(phi21) ry(beta) a_10.
    fn x2(&self, t: &LinkTrig) -> Vec3<'g> {
        let (c, s) = self.cs21;
        self.x_elbow(t) * c + self.y1 * s
    }

    /// y2 in T0: row 2 of a_20.
    fn y2(&self, t: &LinkTrig) -> Vec3<'g> {
        let (c, s) = self.cs21;
        self.y1 * c - self.x_elbow(t) * s
    }

    /// cos(phi32), sin(phi32) from `rz(phi32) = a_30 a_20^T ry(gamma)^T`. The rows of
    /// `ry(gamma) a_20` are `(y2 x z3, y2, z3)`, so with x3, y3 the rows 1 and 2 of a_30:
    /// `cos = x3 . (y2 x z3) = y3 . y2` and `sin = x3 . y2`. x3 and y3 are constant in the
    /// platform frame (rows of a_3P), so y2 is taken there: `y2_P = R y2`.
    fn cs32(&self, params: &RobotParams, inputs: &Inputs<'g>, leg: Leg) -> (Expr<'g>, Expr<'g>) {
        let t = LinkTrig::new(params);
        let (_, a_3p) = leg_constants(params, leg);
        let y2_p = inputs.r * self.y2(&t);
        (y2_p.dot_const(a_3p[1]), y2_p.dot_const(a_3p[0]))
    }
}

/// `atan2(y, x)` in (-pi, pi], branch-free: atan2 returns -pi (the f64 nearest to -pi) for
/// `y = -0.0` or a tiny negative `y` with `x < 0`, and that angle is reported as +pi.
///
/// With `a = atan2(y, x)`, `a + pi` is exactly 0 for `a = -pi` and at least 4.4e-16 (one ulp
/// of pi, exactly, by Sterbenz's lemma) otherwise, so `X = 2^1023 (a + pi)` is 0, at least
/// 4e292, or infinite (for `a + pi >= 2`). Then `2 pi / (1 + X)` is exactly `2 pi` for
/// `a = -pi`, giving `-pi + 2 pi = pi` exactly, and at most 1.6e-292 otherwise, which leaves
/// any `a` with `|a| > 1` unchanged when added (and is exactly 0 when X is infinite). NaN
/// stays NaN. Cost: three additions, one multiplication and one division. In `f32` code the
/// factor is 2^127 (`TypeConstant::Saturation`, named in the graph) and the same holds with f32's
/// ulp of pi, 2.4e-7.
fn angle<'g>(y: Expr<'g>, x: Expr<'g>) -> Expr<'g> {
    use core::f64::consts::PI;
    let a = y.atan2(x);
    let shifted = a + PI;
    a + (2.0 * PI) / (1.0 + a.type_constant(TypeConstant::Saturation) * shifted)
}

/// Joint angles \[rad\] in (-pi, pi] of one leg, by atan2 of the algebraic sines and
/// cosines (the private `angle`, which wraps to (-pi, pi] without a branch).
pub fn leg_angles<'g>(
    params: &RobotParams,
    inputs: &Inputs<'g>,
    leg: Leg,
    pos: &LegPosition<'g>,
) -> [Expr<'g>; 3] {
    let (c10, s10) = pos.cs10;
    let (c21, s21) = pos.cs21;
    let (c32, s32) = pos.cs32(params, inputs, leg);
    [angle(s10, c10), angle(s21, c21), angle(s32, c32)]
}

/// Rates and accelerations of one leg (docs/model.md section 5), by Cramer's rule on
/// `Z omega = w` with the cofactor rows `n1 = z2 x z3`, `n2 = z3 x z1`,
/// `n3 = z1 x z2 = sin(beta) y1`: `omega_k = n_k . w / det Z`.
///
/// The sign sigma of det Z is known when generating (it is -m), so the rows are kept as
/// `sigma n_k` and divided by |det Z|: the same numbers with no negation left in the code.
#[derive(Clone, Copy)]
pub struct LegRates<'g> {
    /// sigma n1 = sigma z2 x z3 = |det Z| K_i.
    pub n1: Vec3<'g>,
    /// sigma n2 = sigma z3 x z1.
    pub n2: Vec3<'g>,
    /// (omega10, omega21, omega32).
    pub omega: [Expr<'g>; 3],
    /// (epsilon10, epsilon21, epsilon32).
    pub epsilon: [Expr<'g>; 3],
}

/// `sigma (a x b)` for a constant sign sigma, as a cross product in the order that gives it.
fn signed_cross<'g>(sigma: f64, a: Vec3<'g>, b: Vec3<'g>) -> Vec3<'g> {
    if sigma > 0.0 {
        a.cross(b)
    } else {
        b.cross(a)
    }
}

/// Rates and accelerations of leg `pos` for platform motion `inputs`.
///
/// The accelerations are the time derivatives of `omega_k = n_k . w / det Z`:
/// `epsilon_k = (n_k . e + dn_k/dt . w - omega_k d(det Z)/dt) / det Z`, where z1 is fixed,
/// z2 is fixed in the proximal link (`dz2/dt = omega10 z1 x z2`) and z3 is fixed in the
/// platform (`dz3/dt = w x z3`). With the double cross product `(a x b) x c = b (a.c) - a (b.c)`:
/// - `dn1/dt = omega10 (p_z z2 - cos(gamma) z1) + cos(gamma) w - (z2 . w) z3`,
/// - `dn2/dt = (z1 . w) z3 - p_z w`,
/// - `dn3/dt = omega10 (cos(beta) z1 - z2)`,
/// - `d(det Z)/dt = z1 . dn1/dt = omega10 (cos(beta) p_z - cos(gamma)) + cos(gamma) z1.w - p_z z2.w`.
///
/// This is an independent route to the model document's `Z epsilon = e - omega21 (w_10 x z2) - omega32
/// (w_20 x z3)`; epsilon10 needs no elbow rate, which keeps the simplified model small.
pub fn leg_rates<'g>(
    params: &RobotParams,
    inputs: &Inputs<'g>,
    pos: &LegPosition<'g>,
) -> LegRates<'g> {
    let t = LinkTrig::new(params);
    let (w, e) = (inputs.w, inputs.e);
    let pz = pos.p.z();
    let (sigma, inv) = (pos.sigma, pos.inv_abs_det_z);
    let n1 = signed_cross(sigma, pos.z2, pos.z3);
    let n2 = signed_cross(sigma, pos.z3, pos.z1);
    let n3 = pos.y1 * (sigma * t.sb);
    let z1_w = pos.z1.dot(w);
    let z2_w = pos.z2.dot(w);
    let z3_w = pos.z3.dot(w);
    let w_w = w.dot(w);
    let w10 = n1.dot(w) * inv;
    let w21 = n2.dot(w) * inv;
    let w32 = n3.dot(w) * inv;
    // The derivatives, times sigma (a constant sign).
    let pz_z2_w = pz * z2_w;
    let det_z_dot = sigma * (w10 * (t.cb * pz - t.cg) + t.cg * z1_w - pz_z2_w);
    let n1_dot_w = sigma * (w10 * (pz_z2_w - t.cg * z1_w) + t.cg * w_w - z2_w * z3_w);
    let n2_dot_w = sigma * (z1_w * z3_w - pz * w_w);
    let n3_dot_w = sigma * (w10 * (t.cb * z1_w - z2_w));
    let e10 = (n1.dot(e) + n1_dot_w - w10 * det_z_dot) * inv;
    let e21 = (n2.dot(e) + n2_dot_w - w21 * det_z_dot) * inv;
    let e32 = (n3.dot(e) + n3_dot_w - w32 * det_z_dot) * inv;
    LegRates {
        n1,
        n2,
        omega: [w10, w21, w32],
        epsilon: [e10, e21, e32],
    }
}

/// The motion of a leg's distal link in its own frame T2, where its inertia is constant.
pub(crate) struct DistalFrame<'g> {
    /// z1 in frame 2 (`zeta = a_21 u3`).
    pub zeta: Vec3<'g>,
    /// Angular velocity, frame 2.
    pub w2: Vec3<'g>,
    /// Angular acceleration, frame 2.
    pub e2: Vec3<'g>,
    /// Gravity, frame 2.
    pub g2: Vec3<'g>,
}

impl<'g> DistalFrame<'g> {
    /// `w_2 = omega10 zeta + omega21 u3`, `e_2 = epsilon10 zeta + omega10 omega21 (zeta x u3)
    /// + epsilon21 u3`, gravity by the rows x2, y2, z2.
    pub(crate) fn new(
        b: &'g Builder,
        params: &RobotParams,
        t: &LinkTrig,
        pos: &LegPosition<'g>,
        rates: &LegRates<'g>,
    ) -> Self {
        let [w10, w21, _] = rates.omega;
        let [e10, e21, _] = rates.epsilon;
        let (c21, s21) = pos.cs21;
        let zeta = Vec3::new((-t.sb) * c21, t.sb * s21, b.constant(t.cb));
        let w2 = zeta * w10 + Vec3::new(b.constant(0.0), b.constant(0.0), w21);
        let w10_w21 = w10 * w21;
        let e2 = zeta * e10 + Vec3::new(zeta.y() * w10_w21, -(zeta.x() * w10_w21), e21);
        let g2 = gravity_in(b, params, [pos.x2(t), pos.y2(t), pos.z2]);
        DistalFrame { zeta, w2, e2, g2 }
    }
}

/// `M_b = J_b e + w x (J_b w) - m_b c_b x g` in the body frame, for a body whose angular
/// velocity, acceleration and gravity are given in its own frame.
pub(crate) fn body_moment<'g>(
    b: &'g Builder,
    body: &Body,
    w: Vec3<'g>,
    e: Vec3<'g>,
    g: Vec3<'g>,
) -> Vec3<'g> {
    let j = Mat3::from_const(b, body.inertia);
    let c = Vec3::from_const(b, body.com.map(|x| x * body.mass));
    j * e + w.cross(j * w) - c.cross(g)
}

/// z1 . M_1 for a proximal link: in frame 1, w_1 = omega10 u3 and e_1 = epsilon10 u3, so the
/// gyroscopic term has no z component and `M_1z = J_zz epsilon10 - m (c_x g_y - c_y g_x)`.
pub(crate) fn proximal_axial_moment<'g>(
    body: &Body,
    epsilon10: Expr<'g>,
    g1: Vec3<'g>,
) -> Expr<'g> {
    let (mcx, mcy) = (body.mass * body.com[0], body.mass * body.com[1]);
    body.inertia[2][2] * epsilon10 - (mcx * g1.y() - mcy * g1.x())
}

/// `I_a epsilon10 + f_v omega10 + f_c s(omega10)` with `s(x) = x / sqrt(x^2 + v_s^2)`
/// (docs/model.md section 6, "Actuator terms"); `None` for an ideal actuator, so that a robot
/// without actuator terms gets the same code as before they existed.
fn actuator_torque<'g>(a: &Actuator, omega10: Expr<'g>, epsilon10: Expr<'g>) -> Option<Expr<'g>> {
    if a.is_ideal() {
        return None;
    }
    let v_s_sq = a.sign_rate * a.sign_rate;
    let sign = omega10 / (omega10.square() + v_s_sq).sqrt();
    Some(a.inertia * epsilon10 + a.viscous * omega10 + a.coulomb * sign)
}

/// The bodies and actuators a dynamic model is built from: per leg its proximal link (the
/// augmented one in the simplified model) and its distal link (none in the simplified model),
/// the platform (augmented in the simplified model), and the actuators.
///
/// Kept apart from [`RobotParams`] so that the regressor can build the model from bodies
/// that carry one unit inertial parameter each (`agile_wrist_params::standard::unit_body`).
#[derive(Clone, Debug)]
pub struct ModelBodies {
    /// Proximal links, legs A, B, C.
    pub proximal: [Body; 3],
    /// Distal links, legs A, B, C (`None` in the simplified model).
    pub distal: [Option<Body>; 3],
    /// The platform.
    pub platform: Body,
    /// Actuators A, B, C.
    pub actuators: [Actuator; 3],
}

impl ModelBodies {
    /// The bodies of `model` for the robot `params`.
    pub fn of(params: &RobotParams, model: DynamicModel) -> Self {
        match model {
            DynamicModel::Complete => ModelBodies {
                proximal: Leg::ALL.map(|leg| params.proximal_of(leg).clone()),
                distal: Leg::ALL.map(|leg| Some(params.distal_of(leg).clone())),
                platform: params.platform.clone(),
                actuators: params.actuators,
            },
            DynamicModel::Simplified => ModelBodies {
                proximal: Leg::ALL.map(|leg| params.simplified_proximal(leg)),
                distal: [None, None, None],
                platform: params.simplified_platform(),
                actuators: params.actuators,
            },
        }
    }
}

/// Gravity in the frame whose axes (T0 components) are the rows given.
pub(crate) fn gravity_in<'g>(
    b: &'g Builder,
    params: &RobotParams,
    axes: [Vec3<'g>; 3],
) -> Vec3<'g> {
    let g = Vec3::from_const(b, params.gravity);
    Vec3::new(axes[0].dot(g), axes[1].dot(g), axes[2].dot(g))
}

/// Torques, powers and actuator rates, and the validity figures.
pub struct DynamicsExprs<'g> {
    /// tau_i \[N m\].
    pub tau: [Expr<'g>; 3],
    /// p_i = tau_i omega10_i \[W\].
    pub power: [Expr<'g>; 3],
    /// omega10_i \[rad/s\].
    pub omega10: [Expr<'g>; 3],
    /// det K.
    pub det_k: Expr<'g>,
}

/// The whole mechanism: positions and rates of the three legs.
pub struct Mechanism<'g> {
    /// Positions, legs A, B, C.
    pub pos: [LegPosition<'g>; 3],
    /// Rates, legs A, B, C.
    pub rates: [LegRates<'g>; 3],
}

impl<'g> Mechanism<'g> {
    /// Builds the positions and rates of the three legs.
    pub fn new(b: &'g Builder, params: &RobotParams, inputs: &Inputs<'g>) -> Self {
        let pos = Leg::ALL.map(|leg| leg_position(b, params, inputs, leg));
        let rates = pos.map(|p| leg_rates(params, inputs, &p));
        Self { pos, rates }
    }

    /// det N with rows sigma_i n1_i, the cofactor rows c_i of N (`c_A = n1_B x n1_C`,
    /// cyclic), and det K = det N / (|det Z_A| |det Z_B| |det Z_C|).
    pub fn k_solve(&self) -> (Expr<'g>, [Vec3<'g>; 3], Expr<'g>) {
        let n = self.rates.map(|r| r.n1);
        let c = [n[1].cross(n[2]), n[2].cross(n[0]), n[0].cross(n[1])];
        let det_n = n[0].dot(c[0]);
        let inv = self.pos.map(|p| p.inv_abs_det_z);
        let det_k = det_n * inv[0] * inv[1] * inv[2];
        (det_n, c, det_k)
    }
}

/// The two parts of the virtual-work equation that every dynamic entry point needs, per leg
/// `s_i = z1 . (M_1 + M_2)` and the vector `u = M_P + sum_i n2_i t_i / det Z_i` (T0
/// components, `t_i = z2 . M_2`), with the mechanism they were built on (see
/// [`inverse_dynamics`]).
pub struct VirtualWork<'g> {
    /// Positions and rates of the three legs.
    pub mech: Mechanism<'g>,
    /// s_i \[N m\], legs A, B, C.
    pub s: [Expr<'g>; 3],
    /// u \[N m\], T0 components.
    pub u: Vec3<'g>,
}

/// [`VirtualWork`] of `model` for the platform motion `inputs`.
pub fn virtual_work<'g>(
    b: &'g Builder,
    params: &RobotParams,
    inputs: &Inputs<'g>,
    model: DynamicModel,
) -> VirtualWork<'g> {
    virtual_work_of(b, params, inputs, &ModelBodies::of(params, model))
}

/// [`VirtualWork`] of the mechanism `params` carrying `bodies` (the geometry and gravity from
/// `params`, every inertial parameter from `bodies`).
pub fn virtual_work_of<'g>(
    b: &'g Builder,
    params: &RobotParams,
    inputs: &Inputs<'g>,
    bodies: &ModelBodies,
) -> VirtualWork<'g> {
    let t = LinkTrig::new(params);
    let mech = Mechanism::new(b, params, inputs);

    let mut s = [b.constant(0.0); 3];
    let mut t_over_det = [b.constant(0.0); 3];
    for leg in Leg::ALL {
        let i = leg.index();
        let (pos, rates) = (&mech.pos[i], &mech.rates[i]);
        let [w10, _, _] = rates.omega;
        let [e10, _, _] = rates.epsilon;
        let g1 = gravity_in(b, params, [pos.x1, pos.y1, pos.z1]);
        s[i] = proximal_axial_moment(&bodies.proximal[i], e10, g1);
        if let Some(distal) = &bodies.distal[i] {
            let f = DistalFrame::new(b, params, &t, pos, rates);
            let m2 = body_moment(b, distal, f.w2, f.e2, f.g2);
            s[i] += f.zeta.dot(m2);
            t_over_det[i] = m2.z() * pos.inv_abs_det_z;
        }
        // The actuator's own torque adds to tau_i directly: it acts on omega10_i alone.
        if let Some(extra) = actuator_torque(&bodies.actuators[i], w10, e10) {
            s[i] += extra;
        }
    }

    // Platform moment in T_P, then in T0.
    let w_p = inputs.r * inputs.w;
    let e_p = inputs.r * inputs.e;
    let g_p = inputs.r * Vec3::from_const(b, params.gravity);
    let m_p = inputs.r.transpose() * body_moment(b, &bodies.platform, w_p, e_p, g_p);

    let u = (0..3)
        .filter(|&i| bodies.distal[i].is_some())
        .fold(m_p, |u, i| u + mech.rates[i].n2 * t_over_det[i]);
    VirtualWork { mech, s, u }
}

/// Inverse dynamics by virtual work (docs/model.md section 6), rearranged.
///
/// With `s_i = z1 . (M_1 + M_2)` and `t_i = z2 . M_2`, the virtual-work equation
/// `K^T tau = M_P + sum_i (K_i^T s_i + (z3 x z1) t_i / det Z_i)` and `K_i = n1_i / det Z_i`
/// give `tau_i = s_i + det Z_i (u . c_i) / det N`, where `u = M_P + sum_i n2_i t_i / det Z_i`,
/// N has rows n1_i and c_i are its cofactor rows. With the signs folded in (rows sigma_i n1_i,
/// [`LegRates`]) the same reads `tau_i = s_i + |det Z_i| (u . c_i) / det N`. The link moments
/// are computed in their own frames, where the inertia tensors are constant; the platform's
/// in T_P.
pub fn inverse_dynamics<'g>(
    b: &'g Builder,
    params: &RobotParams,
    inputs: &Inputs<'g>,
    model: DynamicModel,
) -> DynamicsExprs<'g> {
    let VirtualWork { mech, s, u } = virtual_work(b, params, inputs, model);
    let (det_n, c, det_k) = mech.k_solve();
    let inv_det_n = 1.0 / det_n;
    let tau = Leg::ALL.map(|leg| {
        let i = leg.index();
        s[i] + mech.pos[i].abs_det_z * u.dot(c[i]) * inv_det_n
    });
    let omega10 = mech.rates.map(|r| r.omega[0]);
    DynamicsExprs {
        tau,
        power: [
            tau[0] * omega10[0],
            tau[1] * omega10[1],
            tau[2] * omega10[2],
        ],
        omega10,
        det_k,
    }
}

//! The formulas of the reference implementation (docs/model.md sections 4-6) written once over
//! a scalar type, so that they can be evaluated in `f64` and in double-double arithmetic
//! (`twofloat`, about 106 significant bits).
//!
//! No trigonometric function is needed beyond the robot's constants: every angle the reference
//! computes is only ever used through its cosine and sine, and those follow from the
//! arguments of `atan2` and `acos` by exact identities (`cos(atan2(y, x)) = x / hypot(x, y)`,
//! `sin(acos(x)) = sqrt(1 - x^2)`). The constants (sines and cosines of the robot's angles,
//! body data) are the `f64` numbers both engines use, taken as exact.

use std::ops::{Add, Div, Mul, Neg, Sub};

use agile_wrist::params::trig::{cos_exact, sin_exact};
use agile_wrist::{Body, DynamicModel, Leg, RobotParams};
use twofloat::TwoFloat;

/// The arithmetic the formulas need.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The exact value of an `f64`.
    fn of(x: f64) -> Self;
    /// The square root, correct to the type's precision.
    fn sqrt(self) -> Self;
    /// The nearest `f64`.
    fn to_f64(self) -> f64;
}

impl Real for f64 {
    fn of(x: f64) -> Self {
        x
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn to_f64(self) -> f64 {
        self
    }
}

impl Real for TwoFloat {
    fn of(x: f64) -> Self {
        TwoFloat::from(x)
    }
    fn sqrt(self) -> Self {
        // Karp & Markstein's step (twofloat's sqrt), then one Newton step in double-double.
        let y = TwoFloat::sqrt(self);
        if y.hi() == 0.0 {
            return y;
        }
        y + (self - y * y) / (TwoFloat::from(2.0) * y)
    }
    fn to_f64(self) -> f64 {
        self.hi() + self.lo()
    }
}

pub type V3<T> = [T; 3];
pub type M3<T> = [[T; 3]; 3];

fn v_of<T: Real>(v: [f64; 3]) -> V3<T> {
    v.map(T::of)
}

fn m_of<T: Real>(m: [[f64; 3]; 3]) -> M3<T> {
    m.map(v_of)
}

pub fn dot<T: Real>(a: V3<T>, b: V3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn cross<T: Real>(a: V3<T>, b: V3<T>) -> V3<T> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn add<T: Real>(a: V3<T>, b: V3<T>) -> V3<T> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn sub<T: Real>(a: V3<T>, b: V3<T>) -> V3<T> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn scale<T: Real>(a: V3<T>, k: T) -> V3<T> {
    a.map(|x| x * k)
}

fn mat_vec<T: Real>(m: &M3<T>, v: V3<T>) -> V3<T> {
    m.map(|row| dot(row, v))
}

fn transpose<T: Real>(m: &M3<T>) -> M3<T> {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[j][i]))
}

fn matmul<T: Real>(a: &M3<T>, b: &M3<T>) -> M3<T> {
    let bt = transpose(b);
    a.map(|row| bt.map(|col| dot(row, col)))
}

fn rz_cs<T: Real>(c: T, s: T) -> M3<T> {
    let (z, o) = (T::of(0.0), T::of(1.0));
    [[c, s, z], [-s, c, z], [z, z, o]]
}

fn ry_cs<T: Real>(c: T, s: T) -> M3<T> {
    let (z, o) = (T::of(0.0), T::of(1.0));
    [[c, z, -s], [z, o, z], [s, z, c]]
}

/// A passive rotation about z by a constant angle of the robot (exact trigonometry).
fn rz_const<T: Real>(t: f64) -> M3<T> {
    rz_cs(T::of(cos_exact(t)), T::of(sin_exact(t)))
}

fn ry_const<T: Real>(t: f64) -> M3<T> {
    ry_cs(T::of(cos_exact(t)), T::of(sin_exact(t)))
}

/// `(x / h, y / h)` with `h = hypot(x, y)`: the cosine and sine of `atan2(y, x)`.
fn unit<T: Real>(x: T, y: T) -> (T, T) {
    let h = (x * x + y * y).sqrt();
    (x / h, y / h)
}

/// The rotations and axes of one leg.
#[derive(Clone, Copy)]
pub struct LegState<T> {
    pub a_10: M3<T>,
    pub a_20: M3<T>,
    pub z: [V3<T>; 3],
    pub det_z: T,
    pub omega: V3<T>,
    /// Angular velocities of bodies 1 and 2, T0 components.
    pub w_body: [V3<T>; 2],
    /// Angular accelerations of bodies 1 and 2, T0 components.
    pub e_body: [V3<T>; 2],
}

/// Inverse kinematics of one leg by the reference's formulas, trigonometry replaced by the
/// identities of the module docs; returns a_10, a_20 and the axes.
fn leg_position<T: Real>(params: &RobotParams, r: &M3<T>, i: usize) -> (M3<T>, M3<T>, [V3<T>; 3]) {
    let (sb, cb) = (T::of(sin_exact(params.beta)), T::of(cos_exact(params.beta)));
    let cg = T::of(cos_exact(params.gamma));
    let alpha = params.leg_azimuths[i];
    let a_3p = matmul(
        &ry_const::<T>(params.theta_p),
        &rz_const(alpha + params.delta_p),
    );
    let base = matmul(&ry_const::<T>(params.theta_b), &rz_const(alpha));
    let target = matmul(&a_3p, r);
    let z3 = target[2];
    let p = mat_vec(&base, z3);
    let (a, b, d) = (sb * p[0], sb * p[1], cg - cb * p[2]);
    // phi10 = atan2(B, A) + m acos(D / rho).
    let (ca, sa) = unit(a, b);
    let rho = (a * a + b * b).sqrt();
    let x = d / rho;
    let m = T::of(f64::from(params.modes[i]));
    let sq = (T::of(1.0) - x * x).sqrt() * m;
    let (c10, s10) = (ca * x - sa * sq, sa * x + ca * sq);
    let a_10 = matmul(&rz_cs(c10, s10), &base);
    let ry_b = ry_cs(cb, sb);
    let q = mat_vec(&matmul(&ry_b, &a_10), z3);
    let (c21, s21) = unit(q[0], q[1]);
    let a_21 = matmul(&rz_cs(c21, s21), &ry_b);
    let a_20 = matmul(&a_21, &a_10);
    let ry_g = ry_const::<T>(params.gamma);
    let mm = matmul(&matmul(&target, &transpose(&a_20)), &transpose(&ry_g));
    let (c32, s32) = unit(mm[0][0], mm[0][1]);
    let a_30 = matmul(&matmul(&rz_cs(c32, s32), &ry_g), &a_20);
    (a_10, a_20, [a_10[2], a_20[2], a_30[2]])
}

/// `m^-1` by the adjugate: columns of the inverse transpose are cross products of rows.
fn inverse<T: Real>(m: &M3<T>) -> M3<T> {
    let c = [cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1])];
    let det = dot(m[0], c[0]);
    transpose(&c).map(|row| row.map(|x| x / det))
}

/// Angular motion of one leg (docs/model.md section 5), as the reference computes it.
fn leg_state<T: Real>(
    params: &RobotParams,
    r: &M3<T>,
    w: V3<T>,
    e: V3<T>,
    i: usize,
) -> LegState<T> {
    let (a_10, a_20, z) = leg_position(params, r, i);
    let [z1, z2, z3] = z;
    let det_z = dot(z1, cross(z2, z3));
    let z_inv = inverse(&transpose(&[z1, z2, z3]));
    let omega = mat_vec(&z_inv, w);
    let w_10 = scale(z1, omega[0]);
    let w_20 = add(w_10, scale(z2, omega[1]));
    let rhs = sub(
        sub(e, scale(cross(w_10, z2), omega[1])),
        scale(cross(w_20, z3), omega[2]),
    );
    let eps = mat_vec(&z_inv, rhs);
    // The recursion of section 5 in T0 components: e_1 = eps10 z1,
    // e_2 = e_1 + eps21 z2 + omega21 (w_1 x z2).
    let e_10 = scale(z1, eps[0]);
    let e_20 = add(
        add(e_10, scale(z2, eps[1])),
        scale(cross(w_10, z2), omega[1]),
    );
    LegState {
        a_10,
        a_20,
        z,
        det_z,
        omega,
        w_body: [w_10, w_20],
        e_body: [e_10, e_20],
    }
}

/// `M_b = J e + w x (J w) - c x (m g)` in T0 for a body with rotation `a` (T0 -> body).
fn required_moment<T: Real>(body: &Body, a: &M3<T>, w: V3<T>, e: V3<T>, gravity: V3<T>) -> V3<T> {
    let j = matmul(&matmul(&transpose(a), &m_of(body.inertia)), a);
    let c = mat_vec(&transpose(a), v_of(body.com));
    let jw = mat_vec(&j, w);
    sub(
        add(mat_vec(&j, e), cross(w, jw)),
        cross(c, scale(gravity, T::of(body.mass))),
    )
}

/// Torques, powers and the det Z of the legs.
pub struct Dynamics<T> {
    pub tau: V3<T>,
    pub power: V3<T>,
    pub det_z: V3<T>,
}

/// Inverse dynamics by virtual work (docs/model.md section 6): `K^T tau = M_P + sum_i
/// (G1^T M_1 + G2^T M_2)`, solved with the inverse of K^T.
pub fn inverse_dynamics<T: Real>(
    params: &RobotParams,
    r: [[f64; 3]; 3],
    w: [f64; 3],
    e: [f64; 3],
    model: DynamicModel,
) -> Dynamics<T> {
    inverse_dynamics_of(params, m_of::<T>(r), v_of::<T>(w), v_of::<T>(e), model)
}

/// [`inverse_dynamics`] at a state given in the scalar type itself (dual numbers carry the
/// direction of a derivative in the state).
pub fn inverse_dynamics_of<T: Real>(
    params: &RobotParams,
    r: M3<T>,
    w: V3<T>,
    e: V3<T>,
    model: DynamicModel,
) -> Dynamics<T> {
    let legs = [0, 1, 2].map(|i| leg_state(params, &r, w, e, i));
    let k = legs.map(|l| scale(cross(l.z[1], l.z[2]), T::of(1.0) / l.det_z));
    let gravity = v_of(params.gravity);
    let platform = match model {
        DynamicModel::Complete => params.platform.clone(),
        DynamicModel::Simplified => params.simplified_platform(),
    };
    let mut rhs = required_moment(&platform, &r, w, e, gravity);
    for (i, l) in legs.iter().enumerate() {
        let leg = Leg::ALL[i];
        let proximal = match model {
            DynamicModel::Complete => params.proximal_of(leg).clone(),
            DynamicModel::Simplified => params.simplified_proximal(leg),
        };
        let [z1, z2, z3] = l.z;
        // G1^T M = K_i^T (z1 . M); G2^T M = G1^T M + (z3 x z1) (z2 . M) / det Z.
        let m1 = required_moment(&proximal, &l.a_10, l.w_body[0], l.e_body[0], gravity);
        rhs = add(rhs, scale(k[i], dot(z1, m1)));
        // The actuator's torque I_a eps10 + f_v omega10 + f_c s(omega10) acts on omega10
        // alone: K^T picks it up through K_i, like the proximal link's axial moment.
        let a = &params.actuators[i];
        let (omega10, eps10) = (l.omega[0], dot(z1, l.e_body[0]));
        let sign = omega10 / (omega10 * omega10 + T::of(a.sign_rate * a.sign_rate)).sqrt();
        let actuator =
            T::of(a.inertia) * eps10 + T::of(a.viscous) * omega10 + T::of(a.coulomb) * sign;
        rhs = add(rhs, scale(k[i], actuator));
        if model == DynamicModel::Complete {
            let m2 = required_moment(
                params.distal_of(leg),
                &l.a_20,
                l.w_body[1],
                l.e_body[1],
                gravity,
            );
            rhs = add(rhs, scale(k[i], dot(z1, m2)));
            rhs = add(rhs, scale(cross(z3, z1), dot(z2, m2) / l.det_z));
        }
    }
    let tau = mat_vec(&inverse(&transpose(&k)), rhs);
    let omega10 = legs.map(|l| l.omega[0]);
    Dynamics {
        tau,
        power: [0, 1, 2].map(|i| tau[i] * omega10[i]),
        det_z: legs.map(|l| l.det_z),
    }
}

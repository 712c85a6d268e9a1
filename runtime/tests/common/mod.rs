//! Shared helpers of the independent verification tests of the reference implementation
//! (docs/model.md section 9): the seeded random generator ([`random`], with the rounding
//! [`ties`] shared from `agile-wrist-conformance`), the two robots, the chain of model
//! section 3 rebuilt from joint angles, angular velocities from finite differences of rotation
//! matrices, body energies, finite-difference stencils and error bookkeeping.
//!
//! Nothing here calls the kinematics or dynamics of the implementation: rotations are rebuilt
//! from the joint angles of `reference::inverse_kinematics` with `platform::{ry, rz}` only.

// Every test binary compiles this module and uses a subset of it.
#![allow(dead_code)]

use std::fmt::Display;
use std::ops::{Add, Mul, Sub};

use agile_wrist::platform::{ry, rz};
use agile_wrist::reference::{inverse_kinematics, DynamicModel, Positions};
use agile_wrist::{Body, Leg, ModelError, RobotParams};
use nalgebra::{Matrix3, Vector3};

#[allow(unused_imports)]
pub use agile_wrist_conformance::{random, ties};
#[allow(unused_imports)]
pub use random::Rng;

/// Both robots of the project, with a name for failure messages.
pub fn robots() -> [(&'static str, RobotParams); 2] {
    [
        ("agile_wrist", RobotParams::agile_wrist()),
        ("non_orthogonal_wrist", RobotParams::non_orthogonal_wrist()),
    ]
}

/// The non-orthogonal wrist with legs that differ (a heavier proximal link on leg B, a distal
/// link with an extra mass on leg C) and actuators with rotor inertia, viscous and Coulomb
/// friction that differ per actuator: the model beyond the paper's (docs/model.md section 6).
pub fn varied_wrist() -> RobotParams {
    let mut p = RobotParams::non_orthogonal_wrist();
    p.name = "Varied wrist".to_owned();
    p.legs[1].proximal = Some(Body::thin_arc(0.95, p.r, p.beta));
    p.legs[2].distal =
        Some(Body::thin_arc(0.55, p.r, p.gamma).with_point_mass(0.05, [0.0, 0.01, 0.1]));
    p.actuators = [0.0, 1.0, 2.0].map(|k| agile_wrist::params::Actuator {
        inertia: 2e-3 + 1e-3 * k,
        viscous: 0.03 + 0.01 * k,
        coulomb: 0.08 - 0.02 * k,
        sign_rate: 0.05,
    });
    p.validate().expect("the varied wrist is valid");
    p
}

/// [`robots`] and the [`varied_wrist`]: for the checks that hold with actuator terms too.
pub fn dynamic_robots() -> [(&'static str, RobotParams); 3] {
    let [a, b] = robots();
    [a, b, ("varied_wrist", varied_wrist())]
}

/// `a_10 = rz(phi10) ry(theta_b) rz(alpha_i)` (docs/model.md section 3).
pub fn a_10(params: &RobotParams, leg: usize, phi10: f64) -> Matrix3<f64> {
    rz(phi10) * ry(params.theta_b) * rz(params.leg_azimuths[leg])
}

/// `a_21 = rz(phi21) ry(beta)`.
pub fn a_21(params: &RobotParams, phi21: f64) -> Matrix3<f64> {
    rz(phi21) * ry(params.beta)
}

/// `a_32 = rz(phi32) ry(gamma)`.
pub fn a_32(params: &RobotParams, phi32: f64) -> Matrix3<f64> {
    rz(phi32) * ry(params.gamma)
}

/// `a_3P = ry(theta_p) rz(alpha_i + delta_p)`, constant, T_P -> T3.
pub fn a_3p(params: &RobotParams, leg: usize) -> Matrix3<f64> {
    ry(params.theta_p) * rz(params.leg_azimuths[leg] + params.delta_p)
}

/// Rotations a_10, a_20, a_30 of one leg rebuilt from its joint angles (phi10, phi21, phi32).
pub fn leg_chain(params: &RobotParams, leg: usize, phi: [f64; 3]) -> [Matrix3<f64>; 3] {
    let a10 = a_10(params, leg, phi[0]);
    let a20 = a_21(params, phi[1]) * a10;
    let a30 = a_32(params, phi[2]) * a20;
    [a10, a20, a30]
}

/// The joint angles (phi10, phi21, phi32) of every leg of `positions`.
pub fn angles(positions: &Positions) -> [[f64; 3]; 3] {
    positions.legs.map(|l| [l.phi10, l.phi21, l.phi32])
}

/// The quantities A, B, D, rho of docs/model.md section 4 for one leg, computed here from scratch.
#[derive(Clone, Copy, Debug)]
pub struct Reach {
    pub a: f64,
    pub b: f64,
    pub d: f64,
    pub rho: f64,
}

impl Reach {
    /// `|D| - rho`: positive when the leg cannot reach.
    pub fn excess(&self) -> f64 {
        self.d.abs() - self.rho
    }
}

/// A, B, D, rho of leg `leg` for the platform orientation `r` = a_P0 (docs/model.md section 4).
pub fn reach(params: &RobotParams, leg: usize, r: &Matrix3<f64>) -> Reach {
    let z3 = (a_3p(params, leg) * r).row(2).transpose();
    let p = ry(params.theta_b) * rz(params.leg_azimuths[leg]) * z3;
    let a = params.beta.sin() * p.x;
    let b = params.beta.sin() * p.y;
    let d = params.gamma.cos() - params.beta.cos() * p.z;
    Reach {
        a,
        b,
        d,
        rho: a.hypot(b),
    }
}

/// Wraps an angle to (-pi, pi].
pub fn wrap(x: f64) -> f64 {
    let pi = std::f64::consts::PI;
    let y = x - std::f64::consts::TAU * (x / std::f64::consts::TAU).round();
    if y <= -pi {
        y + std::f64::consts::TAU
    } else if y > pi {
        y - std::f64::consts::TAU
    } else {
        y
    }
}

/// The vector of the skew-symmetric part of `m`: `vee((m - m^T) / 2)`.
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    let s = (m - m.transpose()) * 0.5;
    Vector3::new(s[(2, 1)], s[(0, 2)], s[(1, 0)])
}

/// Angular velocity w (T0 components) of a frame with passive matrix `a` = a_b0 whose time
/// derivative is `a_dot`.
///
/// The body axes in T0 are the columns of a^T, so `d/dt a^T = ~w a^T`, hence
/// `~w = a_dot^T a = -a^T a_dot`; the skew part absorbs the finite-difference error in the
/// symmetric part.
pub fn angular_velocity(a: &Matrix3<f64>, a_dot: &Matrix3<f64>) -> Vector3<f64> {
    vee(&(a_dot.transpose() * a))
}

/// First derivative by the 4th-order central stencil
/// `(f(x-2h) - 8 f(x-h) + 8 f(x+h) - f(x+2h)) / (12 h)`;
/// truncation error `h^4 f^(5) / 30`, rounding error about `1.5 eps |f| / h`.
pub fn d1<T>(f: impl Fn(f64) -> T, x: f64, h: f64) -> T
where
    T: Add<Output = T> + Sub<Output = T> + Mul<f64, Output = T>,
{
    (f(x - 2.0 * h) - f(x + 2.0 * h) + (f(x + h) - f(x - h)) * 8.0) * (1.0 / (12.0 * h))
}

/// [`d1`] from samples `[f(x-2h), f(x-h), f(x), f(x+h), f(x+2h)]` (the middle one unused).
pub fn d1_samples<T>(f: [T; 5], h: f64) -> T
where
    T: Add<Output = T> + Sub<Output = T> + Mul<f64, Output = T>,
{
    let [m2, m1, _, p1, p2] = f;
    (m2 - p2 + (p1 - m1) * 8.0) * (1.0 / (12.0 * h))
}

/// Inertia tensor of a body as a matrix (body frame, about O).
pub fn inertia(b: &Body) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| b.inertia[i][j])
}

/// Centre of mass of a body (body frame).
pub fn com(b: &Body) -> Vector3<f64> {
    Vector3::from(b.com)
}

/// Kinetic energy `1/2 w.J w` with `J = a^T J_b a` of a body with passive rotation
/// `a` = a_b0 and angular velocity `w` (T0 components).
pub fn kinetic_energy(b: &Body, a: &Matrix3<f64>, w: &Vector3<f64>) -> f64 {
    let j = a.transpose() * inertia(b) * a;
    0.5 * w.dot(&(j * w))
}

/// Potential energy `-m g.c` with `c = a^T c_b`.
pub fn potential_energy(b: &Body, a: &Matrix3<f64>, gravity: &Vector3<f64>) -> f64 {
    -b.mass * gravity.dot(&(a.transpose() * com(b)))
}

/// Bodies of a dynamic model, in the order of [`model_rotations`]: complete = proximal A, B,
/// C, distal A, B, C, platform; simplified = augmented proximal A, B, C, augmented platform.
pub fn model_bodies(params: &RobotParams, model: DynamicModel) -> Vec<Body> {
    match model {
        DynamicModel::Complete => {
            let mut v: Vec<Body> = Leg::ALL
                .iter()
                .map(|&l| params.proximal_of(l).clone())
                .collect();
            v.extend(Leg::ALL.iter().map(|&l| params.distal_of(l).clone()));
            v.push(params.platform.clone());
            v
        }
        DynamicModel::Simplified => {
            let mut v: Vec<Body> = Leg::ALL
                .iter()
                .map(|&l| params.simplified_proximal(l))
                .collect();
            v.push(params.simplified_platform());
            v
        }
    }
}

/// Body rotations a_b0 of `model` at platform orientation `r`, rebuilt from the joint angles
/// that `reference::inverse_kinematics` returns (not from its matrices).
pub fn model_rotations(
    params: &RobotParams,
    model: DynamicModel,
    r: &Matrix3<f64>,
) -> Result<Vec<Matrix3<f64>>, ModelError> {
    let positions = inverse_kinematics(params, r)?;
    let chains: Vec<[Matrix3<f64>; 3]> = (0..3)
        .map(|i| leg_chain(params, i, angles(&positions)[i]))
        .collect();
    let mut v: Vec<Matrix3<f64>> = chains.iter().map(|c| c[0]).collect();
    if model == DynamicModel::Complete {
        v.extend(chains.iter().map(|c| c[1]));
    }
    v.push(*r);
    Ok(v)
}

/// Largest entry-wise |a - b|.
pub fn max_abs_diff(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    (a - b).amax()
}

/// The largest error seen by a test, with the state where it occurred, for the report.
pub struct Worst {
    what: String,
    err: f64,
    state: String,
}

impl Worst {
    /// An empty record for the quantity `what`.
    pub fn new(what: impl Into<String>) -> Self {
        Self {
            what: what.into(),
            err: 0.0,
            state: String::from("-"),
        }
    }

    /// Records `err` if it is the largest so far.
    pub fn record(&mut self, err: f64, state: impl Display) {
        if err > self.err || err.is_nan() {
            self.err = err;
            self.state = state.to_string();
        }
    }

    /// The largest error recorded.
    pub fn err(&self) -> f64 {
        self.err
    }

    /// Prints the record (visible with `cargo test -- --nocapture`).
    pub fn report(&self) {
        println!(
            "{}: worst error {:.3e} at {}",
            self.what, self.err, self.state
        );
    }
}

/// Asserts `|got - want| <= tol`, printing the state, both values and the error otherwise;
/// returns the error.
pub fn check(what: &str, state: impl Display, got: f64, want: f64, tol: f64) -> f64 {
    let err = (got - want).abs();
    assert!(
        err <= tol,
        "{what} at {state}: got {got:.15e}, want {want:.15e}, error {err:.3e} > tolerance {tol:.3e}"
    );
    err
}

/// The Euler-angle motion `xi(t) = xi0 + v t + a t^2 / 2` with its exact derivatives, used for
/// random states (the state at t = 0 is (xi0, v, a)).
pub fn quadratic_motion(
    xi0: [f64; 3],
    v: [f64; 3],
    a: [f64; 3],
) -> impl Fn(f64) -> agile_wrist::trajectory::EulerState {
    move |t| agile_wrist::trajectory::EulerState {
        alpha: [0, 1, 2].map(|k| xi0[k] + v[k] * t + 0.5 * a[k] * t * t),
        alpha_dot: [0, 1, 2].map(|k| v[k] + a[k] * t),
        alpha_ddot: a,
    }
}

/// The platform motion of an Euler state.
pub fn platform_motion(s: &agile_wrist::trajectory::EulerState) -> agile_wrist::PlatformMotion {
    agile_wrist::PlatformMotion::from_euler(s.alpha, s.alpha_dot, s.alpha_ddot)
}

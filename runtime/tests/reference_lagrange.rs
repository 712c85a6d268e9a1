//! Lagrange check (docs/model.md section 9): with the Euler angles xi as generalized coordinates and
//! q = (phi10_A, phi10_B, phi10_C) the actuated angles,
//! `(dq/dxi)^T tau = d/dt (dL/dxi') - dL/dxi`, `L = T - V`.
//!
//! Everything on the right-hand side comes from rotation matrices rebuilt from the joint
//! angles of `reference::inverse_kinematics` (docs/model.md section 3) and finite differences; neither
//! the kinematics nor the dynamics of the implementation is used, so this checks the whole
//! virtual-work projection of docs/model.md section 6 independently.
//!
//! Construction and step sizes (all derivatives by the 4th-order central stencil of
//! `common::d1`, truncation `h^4 |f^(5)| / 30`, rounding `1.5 eps |f| / h`):
//! - body angular velocities: `w_b = sum_j W_bj xi'_j`, `~W_bj = (da_b0/dxi_j)^T a_b0`, with
//!   the rotation derivatives by differences of step `H_ROT` = 1e-3 rad (truncation 3e-14,
//!   rounding 3e-13). This is the finite difference of a_b0(xi + s xi') in s, made exactly
//!   linear in xi', so T is exactly quadratic in xi';
//! - `dL/dxi'`: central difference of step `K_RATE` = 0.1 rad/s, exact for a quadratic up to
//!   rounding (about eps |L| / K_RATE);
//! - `dL/dxi`: step `K_XI` = 1e-3 rad; the rounding of W (3e-13) enters T as about
//!   |J| |w|^2 3e-13 < 1e-13 J and is amplified by 1/K_XI; V (< 10 J) contributes
//!   1.5 eps 10 / K_XI = 3e-12 N m;
//! - `d/dt`: step `H_T` = 1e-3 s along the motion;
//! - `dq/dxi`: step 1e-3 rad on the wrapped phi10.
//!
//! The expected total error is of order 1e-11 N m against torques of order 1 N m (measured:
//! at most 6e-11 of the torque scale); the tolerance is 1e-7 of the torque scale
//! `max(|tau|, |(dq/dxi)^T tau|)`, far below the effect of any missing term.

mod common;

use agile_wrist::platform::euler_to_rotation;
use agile_wrist::reference::{inverse_dynamics, inverse_kinematics, DynamicModel};
use agile_wrist::trajectory::{EulerMotion, EulerState};
use agile_wrist::{Body, RobotParams};
use common::{
    angular_velocity, d1, d1_samples, kinetic_energy, model_bodies, model_rotations,
    platform_motion, potential_energy, quadratic_motion, robots, wrap, Rng, Worst,
};
use nalgebra::{Matrix3, Vector3};

const H_ROT: f64 = 1e-3;
const K_RATE: f64 = 0.1;
const K_XI: f64 = 1e-3;
const H_T: f64 = 1e-3;
const H_Q: f64 = 1e-3;
const TOL: f64 = 1e-7;

/// The model with its bodies.
struct System<'a> {
    params: &'a RobotParams,
    model: DynamicModel,
    bodies: Vec<Body>,
    gravity: Vector3<f64>,
}

/// Body rotations at xi and the angular-velocity columns W_bj (T0 components).
struct Frame {
    rot: Vec<Matrix3<f64>>,
    cols: Vec<[Vector3<f64>; 3]>,
}

fn unit(j: usize) -> [f64; 3] {
    let mut e = [0.0; 3];
    e[j] = 1.0;
    e
}

fn shifted(xi: [f64; 3], dir: [f64; 3], s: f64) -> [f64; 3] {
    [0, 1, 2].map(|k| xi[k] + s * dir[k])
}

impl System<'_> {
    fn rotations(&self, xi: [f64; 3]) -> Vec<Matrix3<f64>> {
        model_rotations(self.params, self.model, &euler_to_rotation(xi))
            .unwrap_or_else(|e| panic!("inverse kinematics failed at Euler angles {xi:?}: {e}"))
    }

    fn frame(&self, xi: [f64; 3]) -> Frame {
        let rot = self.rotations(xi);
        let samples: Vec<[Vec<Matrix3<f64>>; 5]> = (0..3)
            .map(|j| {
                [-2.0, -1.0, 0.0, 1.0, 2.0].map(|k| {
                    if k == 0.0 {
                        rot.clone()
                    } else {
                        self.rotations(shifted(xi, unit(j), k * H_ROT))
                    }
                })
            })
            .collect();
        let cols = (0..rot.len())
            .map(|b| {
                [0, 1, 2].map(|j| {
                    let a = [0, 1, 2, 3, 4].map(|n| samples[j][n][b]);
                    angular_velocity(&rot[b], &d1_samples(a, H_ROT))
                })
            })
            .collect();
        Frame { rot, cols }
    }

    fn lagrangian(&self, f: &Frame, xi_dot: [f64; 3]) -> f64 {
        (0..self.bodies.len())
            .map(|b| {
                let w: Vector3<f64> = (0..3).map(|j| f.cols[b][j] * xi_dot[j]).sum();
                kinetic_energy(&self.bodies[b], &f.rot[b], &w)
                    - potential_energy(&self.bodies[b], &f.rot[b], &self.gravity)
            })
            .sum()
    }

    /// dL/dxi' at (xi, xi').
    fn dl_dxi_dot(&self, xi: [f64; 3], xi_dot: [f64; 3]) -> Vector3<f64> {
        let f = self.frame(xi);
        Vector3::from_fn(|j, _| {
            let plus = self.lagrangian(&f, shifted(xi_dot, unit(j), K_RATE));
            let minus = self.lagrangian(&f, shifted(xi_dot, unit(j), -K_RATE));
            (plus - minus) / (2.0 * K_RATE)
        })
    }

    /// dL/dxi at (xi, xi').
    fn dl_dxi(&self, xi: [f64; 3], xi_dot: [f64; 3]) -> Vector3<f64> {
        Vector3::from_fn(|j, _| {
            d1(
                |s| self.lagrangian(&self.frame(shifted(xi, unit(j), s)), xi_dot),
                0.0,
                K_XI,
            )
        })
    }

    /// dq/dxi: row i = leg i, column j = Euler angle j.
    fn dq_dxi(&self, xi: [f64; 3]) -> Matrix3<f64> {
        let phi10 = |x: [f64; 3]| -> Vector3<f64> {
            let p = inverse_kinematics(self.params, &euler_to_rotation(x))
                .unwrap_or_else(|e| panic!("inverse kinematics failed at Euler angles {x:?}: {e}"));
            Vector3::from_fn(|i, _| p.legs[i].phi10)
        };
        let centre = phi10(xi);
        let mut m = Matrix3::zeros();
        for j in 0..3 {
            let col = d1(
                |s| (phi10(shifted(xi, unit(j), s)) - centre).map(wrap),
                0.0,
                H_Q,
            );
            m.set_column(j, &col);
        }
        m
    }

    /// Checks the Lagrange equations at time t of `motion`; returns the relative error.
    fn check(&self, motion: &dyn Fn(f64) -> EulerState, t: f64, state: &str) -> f64 {
        let s = motion(t);
        let tau = inverse_dynamics(self.params, &platform_motion(&s), self.model)
            .unwrap_or_else(|e| panic!("inverse dynamics failed at {state}: {e}"))
            .tau;
        let generalized_force = self.dq_dxi(s.alpha).transpose() * tau;
        let momentum_rate = d1(
            |u| {
                let m = motion(u);
                self.dl_dxi_dot(m.alpha, m.alpha_dot)
            },
            t,
            H_T,
        );
        let lagrange = momentum_rate - self.dl_dxi(s.alpha, s.alpha_dot);
        let scale = tau.amax().max(generalized_force.amax());
        let err = (generalized_force - lagrange).amax() / scale;
        assert!(
            err <= TOL,
            "Lagrange equations fail at {state}: (dq/dxi)^T tau = {generalized_force:?}, \
             d/dt dL/dxi' - dL/dxi = {lagrange:?}, tau = {tau:?}, relative error {err:.3e} > {TOL:.0e}"
        );
        err
    }
}

fn assert_lagrange(model: DynamicModel, random: bool) {
    for (name, params) in robots() {
        let system = System {
            params: &params,
            model,
            bodies: model_bodies(&params, model),
            gravity: Vector3::from(params.gravity),
        };
        let mut worst = Worst::new(format!(
            "{name}, {model:?}, {}: relative Lagrange residual",
            if random {
                "random states"
            } else {
                "example motion"
            }
        ));
        if random {
            let mut rng = Rng::new(0x001a_9a4e);
            for n in 0..8 {
                let (xi0, v, a) = (rng.triple(0.4), rng.triple(1.5), rng.triple(3.0));
                let motion = quadratic_motion(xi0, v, a);
                let state = format!(
                    "{name}, {model:?}, random state {n}: xi = {xi0:?}, xi' = {v:?}, xi'' = {a:?}"
                );
                let err = system.check(&motion, 0.0, &state);
                worst.record(err, state);
            }
        } else {
            let example = EulerMotion::example();
            let motion = |u: f64| example.euler(u);
            for j in 0..10 {
                let t = 0.05 + 0.1 * j as f64;
                let state = format!("{name}, {model:?}, example motion t = {t}");
                let err = system.check(&motion, t, &state);
                worst.record(err, state);
            }
        }
        worst.report();
    }
}

#[test]
fn lagrange_equations_hold_along_example_motion_complete_model() {
    assert_lagrange(DynamicModel::Complete, false);
}

#[test]
fn lagrange_equations_hold_along_example_motion_simplified_model() {
    assert_lagrange(DynamicModel::Simplified, false);
}

#[test]
fn lagrange_equations_hold_at_random_states_complete_model() {
    assert_lagrange(DynamicModel::Complete, true);
}

#[test]
fn lagrange_equations_hold_at_random_states_simplified_model() {
    assert_lagrange(DynamicModel::Simplified, true);
}

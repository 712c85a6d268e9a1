//! Finite differences (docs/model.md section 9): along smooth motions the rates are the time
//! derivatives of the angles, the accelerations those of the rates, and the angular
//! velocities (accelerations) of the bodies those of their rotation matrices (velocities).
//!
//! Motions: the example motion at t = 0.05, 0.06, ..., 0.95 and 20 random quadratic Euler
//! motions `xi0 + v t + a t^2/2` (|xi0| <= 0.4, |v| <= 1 rad/s, |a| <= 2 rad/s^2) at t = 0,
//! for both robots.
//!
//! Step and tolerance: the 4th-order central stencil with h = 1e-3 s has truncation error
//! `h^4 |f^(5)| / 30`, about 3e-14 |f^(5)|, and rounding error about
//! `1.5 eps |f| / h` = 1e-12 for |f| <= pi. For these motions |f^(5)| is at most a few hundred,
//! so the expected error is of order 1e-11 (measured: at most 6e-11); the tolerance
//! 1e-8 max(1, |value|) leaves a margin of over 100 while any formula error (of the order of
//! the value) still fails.

mod common;

use agile_wrist::platform::euler_to_rotation;
use agile_wrist::reference::{kinematics, Kinematics};
use agile_wrist::trajectory::{EulerMotion, EulerState};
use agile_wrist::{Leg, RobotParams};
use common::{
    angular_velocity, d1_samples, leg_chain, platform_motion, quadratic_motion, robots, wrap, Rng,
    Worst,
};
use nalgebra::{Matrix3, Vector3};

const H: f64 = 1e-3;
const TOL: f64 = 1e-8;

type Motion = Box<dyn Fn(f64) -> EulerState>;

/// One instant of one motion: a description, the motion and the time.
struct Case {
    label: String,
    motion: Motion,
    t: f64,
}

fn cases() -> Vec<Case> {
    let mut v = Vec::new();
    for j in 5..=95 {
        let t = j as f64 / 100.0;
        v.push(Case {
            label: format!("example motion, t = {t}"),
            motion: Box::new(move |s| EulerMotion::example().euler(s)),
            t,
        });
    }
    let mut rng = Rng::new(0xd1ff);
    for n in 0..20 {
        let (xi0, vel, acc) = (rng.triple(0.4), rng.triple(1.0), rng.triple(2.0));
        v.push(Case {
            label: format!(
                "random motion {n}: xi0 = {xi0:?}, xi' = {vel:?}, xi'' = {acc:?}, t = 0"
            ),
            motion: Box::new(quadratic_motion(xi0, vel, acc)),
            t: 0.0,
        });
    }
    v
}

/// The kinematics at t - 2h, t - h, t, t + h, t + 2h.
fn stencil_kinematics(name: &str, params: &RobotParams, case: &Case) -> [Kinematics; 5] {
    [-2.0, -1.0, 0.0, 1.0, 2.0].map(|k| {
        let s = case.t + k * H;
        kinematics(params, &platform_motion(&(case.motion)(s)))
            .unwrap_or_else(|e| panic!("{name}, {}: kinematics failed at t = {s}: {e}", case.label))
    })
}

/// Calls `f` for every robot and case with the stencil kinematics.
fn for_cases(mut f: impl FnMut(&str, &RobotParams, &Case, &[Kinematics; 5])) {
    for (name, params) in robots() {
        for case in cases() {
            let kin = stencil_kinematics(name, &params, &case);
            f(name, &params, &case, &kin);
        }
    }
}

/// Asserts |got - want| <= TOL max(1, |want|) componentwise; records the relative error.
fn check_rel(worst: &mut Worst, what: &str, state: &str, got: Vector3<f64>, want: Vector3<f64>) {
    for k in 0..3 {
        let scale = want[k].abs().max(1.0);
        let err = (got[k] - want[k]).abs() / scale;
        assert!(
            err <= TOL,
            "{what}[{k}] at {state}: implementation {}, finite difference {}, relative error {err:.3e} > {TOL:.0e}",
            got[k],
            want[k]
        );
        worst.record(err, format!("{what}[{k}], {state}"));
    }
}

#[test]
fn joint_rates_are_time_derivatives_of_angles() {
    let mut worst = Worst::new("omega vs d/dt phi");
    for_cases(|name, _, case, kin| {
        for leg in Leg::ALL {
            let i = leg.index();
            let phi = |k: &Kinematics| {
                let l = &k.positions.legs[i];
                Vector3::new(l.phi10, l.phi21, l.phi32)
            };
            let centre = phi(&kin[2]);
            // Angles relative to the centre sample, wrapped, so that a jump across pi is harmless.
            let samples = kin.each_ref().map(|k| (phi(k) - centre).map(wrap));
            let fd = d1_samples(samples, H);
            let state = format!("{name}, {}, leg {leg}", case.label);
            check_rel(
                &mut worst,
                "(omega10, omega21, omega32)",
                &state,
                kin[2].legs[i].omega,
                fd,
            );
        }
    });
    worst.report();
}

#[test]
fn joint_accelerations_are_time_derivatives_of_rates() {
    let mut worst = Worst::new("epsilon vs d/dt omega");
    for_cases(|name, _, case, kin| {
        for leg in Leg::ALL {
            let i = leg.index();
            let fd = d1_samples(kin.each_ref().map(|k| k.legs[i].omega), H);
            let state = format!("{name}, {}, leg {leg}", case.label);
            check_rel(
                &mut worst,
                "(epsilon10, epsilon21, epsilon32)",
                &state,
                kin[2].legs[i].epsilon,
                fd,
            );
        }
    });
    worst.report();
}

#[test]
fn platform_angular_velocity_and_acceleration_are_rotation_derivatives() {
    // R = a_P0 is passive: d/dt R = -R ~w, so ~w = (dR/dt)^T R (common::angular_velocity);
    // e is the time derivative of the T0 components of w.
    let mut worst = Worst::new("platform w, e vs finite differences");
    for (name, _) in robots() {
        for case in cases() {
            let states = [-2.0, -1.0, 0.0, 1.0, 2.0].map(|k| (case.motion)(case.t + k * H));
            let r = states.map(|s| euler_to_rotation(s.alpha));
            let m = states.map(|s| platform_motion(&s));
            let state = format!("{name}, {}", case.label);
            let w_fd = angular_velocity(&r[2], &d1_samples(r, H));
            check_rel(&mut worst, "platform w", &state, m[2].w, w_fd);
            let e_fd = d1_samples(m.map(|x| x.w), H);
            check_rel(&mut worst, "platform e", &state, m[2].e, e_fd);
        }
    }
    worst.report();
}

#[test]
fn body_angular_velocities_are_rotation_derivatives() {
    let mut worst = Worst::new("body w, e vs finite differences of a_10, a_20, a_30");
    for_cases(|name, params, case, kin| {
        for leg in Leg::ALL {
            let i = leg.index();
            // Rotations rebuilt from the angles alone (docs/model.md section 3).
            let chains: [[Matrix3<f64>; 3]; 5] = kin.each_ref().map(|k| {
                let l = &k.positions.legs[i];
                leg_chain(params, i, [l.phi10, l.phi21, l.phi32])
            });
            let lm = &kin[2].legs[i];
            for body in 0..3 {
                let state = format!("{name}, {}, leg {leg}, body T{}", case.label, body + 1);
                let a = chains.map(|c| c[body]);
                let w_fd = angular_velocity(&a[2], &d1_samples(a, H));
                check_rel(&mut worst, "w_world", &state, lm.w_world[body], w_fd);
                let e_fd = d1_samples(kin.each_ref().map(|k| k.legs[i].w_world[body]), H);
                check_rel(&mut worst, "e_world", &state, lm.e_world[body], e_fd);
                // Body components: w_k0 = a_k0 w, e_k0 = a_k0 e (d/dt of a_k0 w is a_k0 e
                // because d/dt a_k0 = -a_k0 ~w).
                check_rel(
                    &mut worst,
                    "w_body",
                    &state,
                    lm.w_body[body],
                    a[2] * lm.w_world[body],
                );
                check_rel(
                    &mut worst,
                    "e_body",
                    &state,
                    lm.e_body[body],
                    a[2] * lm.e_world[body],
                );
            }
            // The last body of the leg is the platform.
            let state = format!("{name}, {}, leg {leg}", case.label);
            check_rel(
                &mut worst,
                "w_world of T3 vs platform w",
                &state,
                lm.w_world[2],
                kin[2].platform.w,
            );
            check_rel(
                &mut worst,
                "e_world of T3 vs platform e",
                &state,
                lm.e_world[2],
                kin[2].platform.e,
            );
        }
    });
    worst.report();
}

#[test]
fn actuator_rates_are_k_times_platform_velocity() {
    let mut worst = Worst::new("omega10 vs K w, det K");
    for_cases(|name, _, case, kin| {
        let k = &kin[2];
        let omega10 = Vector3::from_fn(|i, _| k.legs[i].omega.x);
        let state = format!("{name}, {}", case.label);
        check_rel(
            &mut worst,
            "K w",
            &state,
            k.k_matrix * k.platform.w,
            omega10,
        );
        let err = (k.det_k - k.k_matrix.determinant()).abs() / k.det_k.abs().max(1.0);
        assert!(
            err <= TOL,
            "det K at {state}: field {}, determinant {}",
            k.det_k,
            k.k_matrix.determinant()
        );
        worst.record(err, state);
    });
    worst.report();
}

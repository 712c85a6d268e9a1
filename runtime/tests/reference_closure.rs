//! Closure (docs/model.md section 9): the chain of docs/model.md section 3 rebuilt from the computed joint
//! angles alone equals a_3P R, at 1,000 random reachable poses of each robot.
//!
//! Tolerance 1e-12 on matrix entries: every entry is a sum of products of a few dozen
//! rounded sines and cosines of magnitude <= 1, so the rounding error is a few 1e-16.

mod common;

use std::f64::consts::PI;

use agile_wrist::platform::euler_to_rotation;
use agile_wrist::reference::{inverse_kinematics, Positions};
use agile_wrist::{Leg, RobotParams};
use common::{a_21, a_32, a_3p, angles, leg_chain, max_abs_diff, reach, robots, Rng, Worst};
use nalgebra::Matrix3;

const POSES: usize = 1000;

/// Calls `f` with the Euler angles, the orientation and the inverse kinematics of `POSES`
/// random poses (Euler angles uniform in [-0.5, 0.5]^3, fixed seed) of each robot.
fn for_random_poses(mut f: impl FnMut(&str, &RobotParams, [f64; 3], &Matrix3<f64>, &Positions)) {
    for (name, params) in robots() {
        let mut rng = Rng::new(0x5eed_c105);
        for _ in 0..POSES {
            let xi = rng.triple(0.5);
            let r = euler_to_rotation(xi);
            let positions = inverse_kinematics(&params, &r).unwrap_or_else(|e| {
                panic!("{name}: inverse kinematics failed at Euler angles {xi:?}: {e}")
            });
            f(name, &params, xi, &r, &positions);
        }
    }
}

#[test]
fn chain_rebuilt_from_angles_closes_at_random_poses() {
    let mut worst = Worst::new("max |a_32 a_21 a_10 - a_3P R|");
    for_random_poses(|name, params, xi, r, positions| {
        for leg in Leg::ALL {
            let i = leg.index();
            let [_, _, a30] = leg_chain(params, i, angles(positions)[i]);
            let want = a_3p(params, i) * r;
            let err = max_abs_diff(&a30, &want);
            let state = format!("{name}, Euler {xi:?}, leg {leg}");
            assert!(
                err < 1e-12,
                "closure fails at {state}: a_32 a_21 a_10 = {a30:?}, a_3P R = {want:?}, error {err:.3e}"
            );
            worst.record(err, &state);
        }
    });
    worst.report();
}

#[test]
fn joint_angles_are_wrapped_to_half_open_interval() {
    for_random_poses(|name, _, xi, _, positions| {
        for leg in Leg::ALL {
            for (label, phi) in ["phi10", "phi21", "phi32"]
                .into_iter()
                .zip(angles(positions)[leg.index()])
            {
                assert!(
                    phi > -PI && phi <= PI,
                    "{label} = {phi} outside (-pi, pi] at {name}, Euler {xi:?}, leg {leg}"
                );
            }
        }
    });
}

#[test]
fn returned_rotation_matrices_match_the_angles() {
    let mut worst = Worst::new("returned matrices vs rebuilt from angles");
    for_random_poses(|name, params, xi, _, positions| {
        for leg in Leg::ALL {
            let i = leg.index();
            let l = &positions.legs[i];
            let [a10, a20, a30] = leg_chain(params, i, angles(positions)[i]);
            let state = format!("{name}, Euler {xi:?}, leg {leg}");
            for (label, got, want) in [
                ("a_10", l.a_10, a10),
                ("a_21", l.a_21, a_21(params, l.phi21)),
                ("a_32", l.a_32, a_32(params, l.phi32)),
                ("a_20", l.a_20, a20),
                ("a_30", l.a_30, a30),
                ("a_3P", l.a_3p, a_3p(params, i)),
            ] {
                let err = max_abs_diff(&got, &want);
                assert!(
                    err < 1e-12,
                    "{label} at {state}: returned {got:?}, rebuilt {want:?}, error {err:.3e}"
                );
                worst.record(err, &state);
            }
            let axes = l.axes();
            for (k, want) in [a10, a20, a30].iter().enumerate() {
                let err = (axes[k] - want.row(2).transpose()).amax();
                assert!(err < 1e-12, "axis z{} at {state}: error {err:.3e}", k + 1);
            }
        }
    });
    worst.report();
}

#[test]
fn working_mode_and_reach_margin_follow_spec_formulas() {
    // phi10 - atan2(B, A) = mode * acos(D / rho) selects the elbow branch, which closure
    // alone does not check; reach = rho^2 - D^2.
    let mut worst = Worst::new("branch angle and reach margin");
    for_random_poses(|name, params, xi, r, positions| {
        for leg in Leg::ALL {
            let i = leg.index();
            let l = &positions.legs[i];
            let q = reach(params, i, r);
            let state = format!("{name}, Euler {xi:?}, leg {leg}, {q:?}");
            let branch = common::wrap(l.phi10 - q.b.atan2(q.a));
            let want = f64::from(params.modes[i]) * (q.d / q.rho).acos();
            let err = (branch - want).abs();
            assert!(
                err < 1e-9,
                "working mode at {state}: phi10 - atan2(B, A) = {branch}, want mode * acos(D/rho) = {want}"
            );
            worst.record(err, &state);
            let want_reach = q.rho * q.rho - q.d * q.d;
            let err = (l.reach - want_reach).abs();
            assert!(
                err < 1e-12,
                "reach margin at {state}: returned {}, want rho^2 - D^2 = {want_reach}",
                l.reach
            );
        }
    });
    worst.report();
}

//! Check values of docs/model.md sections 4 and 10 at the home pose R = identity.

mod common;

use std::f64::consts::PI;

use agile_wrist::reference::{inverse_kinematics, kinematics};
use agile_wrist::{Leg, PlatformMotion, RobotParams};
use common::{check, wrap, Worst};
use nalgebra::Matrix3;

/// Asserts the home angles of every leg of `params` to `tol` (angles compared modulo 2 pi).
fn assert_home_angles(name: &str, params: &RobotParams, want: [f64; 3], tol: f64) {
    let positions = inverse_kinematics(params, &Matrix3::identity())
        .unwrap_or_else(|e| panic!("{name}: inverse kinematics at R = I failed: {e}"));
    let mut worst = Worst::new(format!("{name} home angles"));
    for leg in Leg::ALL {
        let l = &positions.legs[leg.index()];
        for (label, got, want) in [
            ("phi10", l.phi10, want[0]),
            ("phi21", l.phi21, want[1]),
            ("phi32", l.phi32, want[2]),
        ] {
            let state = format!("{name}, R = I, leg {leg}, {label}");
            // Compare the wrapped difference so that pi and -pi would count as equal.
            let err = check(label, &state, want + wrap(got - want), want, tol);
            worst.record(err, state);
        }
    }
    worst.report();
}

#[test]
fn agile_wrist_home_angles_match_spec_check_values() {
    assert_home_angles(
        "agile_wrist",
        &RobotParams::agile_wrist(),
        [-PI / 4.0, -PI / 2.0, 3.0 * PI / 4.0],
        1e-12,
    );
}

#[test]
fn non_orthogonal_wrist_home_angles_match_spec_check_values() {
    // docs/model.md section 10 gives 9 significant digits (rounding error up to 5e-9).
    assert_home_angles(
        "non_orthogonal_wrist",
        &RobotParams::non_orthogonal_wrist(),
        [-1.10547639, -1.91318608, 2.03611627],
        5e-9,
    );
}

#[test]
fn agile_wrist_home_pose_is_isotropic() {
    let params = RobotParams::agile_wrist();
    let kin = kinematics(&params, &PlatformMotion::at_rest(Matrix3::identity()))
        .unwrap_or_else(|e| panic!("agile_wrist: kinematics at R = I failed: {e}"));
    let k = kin.k_matrix;
    let mut worst = Worst::new("agile_wrist home K K^T - I, K^T K - I");
    for (label, product) in [("K K^T", k * k.transpose()), ("K^T K", k.transpose() * k)] {
        for i in 0..3 {
            for j in 0..3 {
                let want = if i == j { 1.0 } else { 0.0 };
                let state = format!("agile_wrist, R = I, ({label})[{i}][{j}], K = {k:?}");
                let err = check(label, &state, product[(i, j)], want, 1e-12);
                worst.record(err, state);
            }
        }
    }
    let state = format!("agile_wrist, R = I, K = {k:?}");
    let err = check("|det K|", &state, kin.det_k.abs(), 1.0, 1e-12);
    worst.record(err, state);
    worst.report();
}

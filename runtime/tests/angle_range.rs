//! Every joint angle either engine returns lies in (-pi, pi] (docs/model.md section 4): the
//! f64 nearest to -pi, which atan2 returns for a zero or tiny negative sine with a negative
//! cosine, is reported as +pi.

use std::f64::consts::PI;

use agile_wrist::engine::JointAngles;
use agile_wrist::platform::ry;
use agile_wrist::reference::positions::angle_of;
use agile_wrist::{generated, reference, PlatformMotion, RobotParams};
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

fn assert_in_range(engine: &str, angles: &JointAngles, r: &Matrix3<f64>) {
    for (name, values) in [
        ("phi10", angles.phi10),
        ("phi21", angles.phi21),
        ("phi32", angles.phi32),
    ] {
        for (leg, &a) in values.iter().enumerate() {
            assert!(
                a > -PI && a <= PI,
                "{engine}: {name}[{leg}] = {a:e} outside (-pi, pi] at R = {r:?}"
            );
        }
    }
}

/// Checks the angles of every entry point of both engines at `r` that accepts it; returns
/// how many entry points accepted it.
fn check_both_engines(r: &Matrix3<f64>) -> usize {
    let params = RobotParams::agile_wrist();
    let m = PlatformMotion {
        r: *r,
        w: Vector3::new(0.3, -0.2, 0.1),
        e: Vector3::new(1.0, 2.0, -1.5),
    };
    let mut accepted = 0;
    if let Ok(p) = reference::inverse_kinematics(&params, r) {
        assert_in_range("reference inverse_kinematics", &p.angles(), r);
        accepted += 1;
    }
    if let Ok(k) = reference::kinematics(&params, &m) {
        assert_in_range("reference kinematics", &k.joints().angles, r);
        accepted += 1;
    }
    if let Ok(a) = generated::inverse_kinematics(r) {
        assert_in_range("generated inverse_kinematics", &a, r);
        accepted += 1;
    }
    if let Ok(k) = generated::kinematics(&m) {
        assert_in_range("generated kinematics", &k.angles, r);
        accepted += 1;
    }
    accepted
}

/// The 24 proper signed permutation matrices (det +1): the orientations with exact zeros,
/// where atan2 meets signed zeros.
fn proper_signed_permutations() -> Vec<Matrix3<f64>> {
    let perms = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    let mut out = Vec::new();
    for p in perms {
        for signs in 0..8 {
            let s = |k: usize| if signs >> k & 1 == 1 { -1.0 } else { 1.0 };
            let m = Matrix3::from_fn(|i, j| if p[i] == j { s(i) } else { 0.0 });
            if m.determinant() > 0.0 {
                out.push(m);
            }
        }
    }
    out
}

#[test]
fn signed_permutations_and_their_compositions_give_angles_in_the_half_open_range() {
    let perms = proper_signed_permutations();
    assert_eq!(perms.len(), 24);
    let mut accepted = 0;
    for a in &perms {
        accepted += check_both_engines(a);
        // Compositions with each other and with quarter turns given by sin/cos (inexact
        // zeros of either sign, 6e-17 or -1.8e-16).
        for b in &perms {
            accepted += check_both_engines(&(a * b));
        }
        for k in 1..8 {
            let t = f64::from(k) * PI / 2.0;
            for axis in [Vector3::x_axis(), Vector3::y_axis(), Vector3::z_axis()] {
                let q = *Rotation3::from_axis_angle(&axis, t).matrix();
                accepted += check_both_engines(&(a * q));
                accepted += check_both_engines(&(q * a));
            }
        }
    }
    assert!(accepted > 1000, "only {accepted} accepted");
}

/// The hostile tester's example: phi32 of leg B was -pi at R = ry(3 pi / 2).
#[test]
fn ry_three_half_pi_gives_pi_not_minus_pi() {
    let r = ry(3.0 * PI / 2.0);
    assert_eq!(check_both_engines(&r), 4);
    let params = RobotParams::agile_wrist();
    let reference = reference::inverse_kinematics(&params, &r).expect("reachable");
    let generated = generated::inverse_kinematics(&r).expect("reachable");
    assert_eq!(reference.legs[1].phi32, PI);
    assert_eq!(generated.phi32[1], PI);
}

#[test]
fn angle_of_maps_minus_pi_to_pi() {
    assert_eq!(angle_of(-0.0, -1.0), PI);
    assert_eq!(angle_of(-1e-300, -1.0), PI);
    assert_eq!(angle_of(-0.0, -0.0), PI);
    assert_eq!(angle_of(0.0, -1.0), PI);
    assert_eq!(angle_of(-1.0, -1.0), -0.75 * PI);
    assert!(angle_of(f64::NAN, 1.0).is_nan());
}

/// Seeded random orientations, uniform and near the orientations where an angle is pi.
#[test]
fn random_orientations_give_angles_in_the_half_open_range() {
    let mut rng = StdRng::seed_from_u64(0x5eed_a11e);
    let perms = proper_signed_permutations();
    for i in 0..20_000 {
        let axis = Unit::new_normalize(Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)));
        let angle = if i % 2 == 0 {
            rng.random_range(-PI..PI)
        } else {
            // Tiny turns away from a signed permutation.
            rng.random_range(-1e-15..1e-15)
        };
        let q = *Rotation3::from_axis_angle(&axis, angle).matrix();
        let r = if i % 2 == 0 {
            q
        } else {
            perms[i % perms.len()] * q
        };
        check_both_engines(&r);
    }
}

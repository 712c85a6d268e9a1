//! Bonev's tilt-and-torsion angles (docs/model.md section 11) against the passive matrices of
//! section 2: `R = a_P0 = rz(sigma - phi) ry(theta) rz(phi)` is the transpose of the active
//! `Rz(phi) Ry(theta) Rz(sigma - phi)`; round trips both ways; tilt 0 is a pure torsion.

mod common;

use std::f64::consts::PI;

use agile_wrist::platform::{attitude_to_tilt_torsion, ry, rz, tilt_torsion_to_attitude};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use common::Rng;

/// R = a_P0 of the angles, from the passive elementary rotations of docs/model.md section 2.
fn passive(phi: f64, theta: f64, sigma: f64) -> Matrix3<f64> {
    rz(sigma - phi) * ry(theta) * rz(phi)
}

fn wrapped_difference(a: f64, b: f64) -> f64 {
    (a - b + PI).rem_euclid(2.0 * PI) - PI
}

#[test]
fn the_attitude_is_the_transpose_of_the_passive_matrix_and_home_is_identity() {
    let mut rng = Rng::new(11);
    for _ in 0..1000 {
        let (phi, theta, sigma) = (
            rng.uniform(-PI, PI),
            rng.uniform(0.0, PI),
            rng.uniform(-PI, PI),
        );
        let q = tilt_torsion_to_attitude(phi, theta, sigma);
        let r = q.to_rotation_matrix().matrix().transpose();
        let err = (r - passive(phi, theta, sigma)).amax();
        assert!(err < 1e-15, "{phi} {theta} {sigma}: {err:e}");
    }
    assert_eq!(
        tilt_torsion_to_attitude(0.0, 0.0, 0.0),
        UnitQuaternion::identity()
    );
}

#[test]
fn angles_survive_the_round_trip_away_from_tilt_0_and_pi() {
    let mut rng = Rng::new(12);
    let mut worst = 0.0_f64;
    for _ in 0..10_000 {
        let (phi, theta, sigma) = (
            rng.uniform(-PI, PI),
            rng.uniform(1e-3, PI - 1e-3),
            rng.uniform(-PI, PI),
        );
        let back = attitude_to_tilt_torsion(&tilt_torsion_to_attitude(phi, theta, sigma));
        let errors = [
            wrapped_difference(back.azimuth, phi),
            back.tilt - theta,
            wrapped_difference(back.torsion, sigma),
        ];
        let err = errors.iter().fold(0.0_f64, |m, e| m.max(e.abs()));
        worst = worst.max(err);
        assert!(err < 1e-14, "{phi} {theta} {sigma}: {back:?}");
        assert!(back.azimuth > -PI && back.azimuth <= PI, "{back:?}");
        assert!(back.torsion > -PI && back.torsion <= PI, "{back:?}");
    }
    println!("largest angle error of the round trip: {worst:e} rad");
}

#[test]
fn every_attitude_survives_the_round_trip_including_both_signs_and_the_poles() {
    let mut rng = Rng::new(13);
    let mut attitudes: Vec<UnitQuaternion<f64>> = (0..10_000)
        .map(|_| UnitQuaternion::from_scaled_axis(rng.direction() * rng.uniform(0.0, PI)))
        .collect();
    // Tilt 0 (pure torsions) and tilt pi (half turns about horizontal axes), and -q.
    for k in 0..8 {
        let a = k as f64 * PI / 4.0;
        attitudes.push(UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a));
        let horizontal = nalgebra::Unit::new_normalize(Vector3::new(a.cos(), a.sin(), 0.0));
        attitudes.push(UnitQuaternion::from_axis_angle(&horizontal, PI));
    }
    for q in attitudes {
        for q in [q, UnitQuaternion::new_unchecked(-q.into_inner())] {
            let a = attitude_to_tilt_torsion(&q);
            let back = tilt_torsion_to_attitude(a.azimuth, a.tilt, a.torsion);
            assert!(back.angle_to(&q) < 1e-14, "{q:?}: {a:?}");
            assert!((0.0..=PI).contains(&a.tilt), "{a:?}");
        }
    }
}

#[test]
fn at_tilt_0_the_attitude_is_the_torsion_about_z_whatever_the_azimuth() {
    for sigma in [-3.0, -1.0, 0.0, 0.5, 2.0, PI] {
        let torsion = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), sigma);
        for phi in [-2.5, 0.0, 0.3, 1.7] {
            let q = tilt_torsion_to_attitude(phi, 0.0, sigma);
            assert!(q.angle_to(&torsion) < 1e-15, "{phi} {sigma}");
            // And R = a_P0 is the passive rz(sigma): the platform turned by +sigma.
            let r = q.to_rotation_matrix().matrix().transpose();
            assert!((r - rz(sigma)).amax() < 1e-15);
        }
        let a = attitude_to_tilt_torsion(&torsion);
        assert_eq!((a.azimuth, a.tilt), (0.0, 0.0));
        assert!(wrapped_difference(a.torsion, sigma).abs() < 1e-15, "{a:?}");
    }
}

//! The regressor Y of the complete inverse dynamics, `tau = Y theta` (docs/model.md section 6,
//! "Linear in the parameters"):
//!
//! - the generated `regressor` of the example robot against the reference's (which builds each
//!   column from the inverse dynamics of a one-parameter mechanism) at 1e-12;
//! - Y theta against the complete inverse dynamics for the robot's own theta and for random
//!   theta (the reference evaluating a robot built from them), generated and reference;
//! - for a robot with per-leg links and actuator terms, by the reference alone (the generated
//!   code of such a robot is checked in the custom-robot example).

mod common;

use agile_wrist::generated::row_major;
use agile_wrist::params::standard::{standard_parameters, STANDARD_PARAMETER_COUNT};
use agile_wrist::reference::{self, DynamicModel, Regressor};
use agile_wrist::validity::check;
use agile_wrist::{PlatformMotion, RobotParams};
use agile_wrist_generated as gen;
use common::Rng;
use nalgebra::{DVector, Vector3};

const TOL: f64 = 1e-12;

/// A regular state: Euler angles within 0.5 rad, rates within 2 rad/s, accelerations within
/// 10 rad/s^2.
fn random_motion(rng: &mut Rng) -> PlatformMotion {
    PlatformMotion::from_euler(rng.triple(0.5), rng.triple(2.0), rng.triple(10.0))
}

/// The generated Y as a matrix (row-major `y[72 i + k]`).
fn generated_y(motion: &PlatformMotion) -> (Regressor, gen::Validity) {
    let out = gen::regressor(&row_major(&motion.r), &motion.w.into(), &motion.e.into());
    (
        Regressor::from_fn(|i, k| out.y[STANDARD_PARAMETER_COUNT * i + k]),
        out.validity,
    )
}

/// A random theta near the robot's own (each entry scaled by a factor in [0.5, 1.5] and
/// shifted by up to 10 % of the largest entry of its body), not necessarily physical: the
/// identity `Y theta = tau` holds for every theta.
fn random_theta(rng: &mut Rng, own: &[f64]) -> Vec<f64> {
    let scale = own.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    own.iter()
        .map(|&x| x * (1.0 + rng.uniform(-0.5, 0.5)) + 0.1 * scale * rng.uniform(-1.0, 1.0))
        .collect()
}

/// |a - b| per actuator relative to the largest |b|, with the state that broke it.
fn assert_torques(what: &str, got: &Vector3<f64>, want: &Vector3<f64>, state: &str) {
    let scale = want.amax().max(1e-6);
    let err = (got - want).amax() / scale;
    assert!(
        err <= TOL,
        "{what}: got {got:?}, want {want:?}, relative error {err:.3e} at {state}"
    );
}

#[test]
fn generated_regressor_equals_the_reference_regressor() {
    let params = RobotParams::agile_wrist();
    let mut rng = Rng::new(0x4e61_0001);
    for n in 0..2000 {
        let motion = random_motion(&mut rng);
        let (y_gen, validity) = generated_y(&motion);
        check(&validity).expect("regular state");
        let y_ref = reference::regressor(&params, &motion).expect("regular state");
        // Per actuator, relative to the largest entry of its row: entries that are exact
        // zeros in one are so (within rounding) in the other.
        for i in 0..3 {
            let scale = y_ref.row(i).amax();
            for (k, p) in standard_parameters().iter().enumerate() {
                let (g, r) = (y_gen[(i, k)], y_ref[(i, k)]);
                assert!(
                    (g - r).abs() <= TOL * scale,
                    "Y[{i}][{k}] ({}): generated {g:e}, reference {r:e} (row scale {scale:e}) at \
                     state {n}: {motion:?}",
                    p.name()
                );
            }
        }
    }
}

#[test]
fn y_theta_is_the_inverse_dynamics_for_own_and_random_theta() {
    let params = RobotParams::agile_wrist();
    let own = params.standard_vector();
    let mut rng = Rng::new(0x4e61_0002);
    for n in 0..2000 {
        let motion = random_motion(&mut rng);
        let state = format!("state {n}: {motion:?}");
        let (y, _) = generated_y(&motion);
        let tau = reference::inverse_dynamics(&params, &motion, DynamicModel::Complete)
            .expect("regular")
            .tau;
        assert_torques(
            "generated Y theta_own",
            &(y * DVector::from_column_slice(&own)),
            &tau,
            &state,
        );
        let tau_gen = gen::inverse_dynamics_complete(
            &row_major(&motion.r),
            &motion.w.into(),
            &motion.e.into(),
        )
        .tau;
        assert_torques(
            "generated Y theta_own vs generated inverse dynamics",
            &(y * DVector::from_column_slice(&own)),
            &Vector3::from(tau_gen),
            &state,
        );
        let theta = random_theta(&mut rng, &own);
        let other = params.with_standard_vector(&theta);
        let tau = reference::inverse_dynamics(&other, &motion, DynamicModel::Complete)
            .expect("regular")
            .tau;
        assert_torques(
            "generated Y theta_random",
            &(y * DVector::from_vec(theta)),
            &tau,
            &format!("{state}, random theta"),
        );
    }
}

#[test]
fn reference_y_theta_holds_with_per_leg_links_and_actuator_terms() {
    let params = common::varied_wrist();
    let own = params.standard_vector();
    let mut rng = Rng::new(0x4e61_0003);
    for n in 0..300 {
        let motion = random_motion(&mut rng);
        let state = format!("varied wrist, state {n}: {motion:?}");
        let y = reference::regressor(&params, &motion).expect("regular");
        let tau = reference::inverse_dynamics(&params, &motion, DynamicModel::Complete)
            .expect("regular")
            .tau;
        assert_torques(
            "Y theta_own",
            &(y * DVector::from_column_slice(&own)),
            &tau,
            &state,
        );
        let theta = random_theta(&mut rng, &own);
        let tau = reference::inverse_dynamics(
            &params.with_standard_vector(&theta),
            &motion,
            DynamicModel::Complete,
        )
        .expect("regular")
        .tau;
        assert_torques(
            "Y theta_random",
            &(y * DVector::from_vec(theta)),
            &tau,
            &state,
        );
    }
}

#[test]
fn bad_input_is_a_typed_error_and_unreachable_orientations_are_refused() {
    let params = RobotParams::agile_wrist();
    let bad = PlatformMotion {
        w: Vector3::new(f64::NAN, 0.0, 0.0),
        ..PlatformMotion::from_euler([0.1, 0.0, 0.0], [0.0; 3], [0.0; 3])
    };
    assert!(matches!(
        reference::regressor(&params, &bad),
        Err(agile_wrist::ModelError::NonFinite { input: "w" })
    ));
    // Anywhere, also out of reach and near singularities, the regressor refuses exactly what
    // the inverse dynamics refuses, with the same error.
    let params = RobotParams::non_orthogonal_wrist();
    let mut rng = Rng::new(0x4e61_0004);
    let mut refused = 0;
    for n in 0..500 {
        let motion = PlatformMotion::from_euler(rng.triple(2.5), rng.triple(2.0), rng.triple(10.0));
        let y = reference::regressor(&params, &motion);
        let d = reference::inverse_dynamics(&params, &motion, DynamicModel::Complete);
        assert_eq!(y.as_ref().err(), d.as_ref().err(), "state {n}: {motion:?}");
        refused += usize::from(y.is_err());
    }
    assert!(refused > 50, "only {refused} of 500 wide states refused");
}

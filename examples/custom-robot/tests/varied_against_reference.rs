//! The code generated for `robot_varied.toml` (legs that differ, actuators with rotor
//! inertia, viscous and Coulomb friction) against the reference of the `agile-wrist` crate:
//! inverse dynamics of both models, the mass matrix and h, and the holding torques agree
//! within 1e-12 at regular states. The reference's actuator terms are checked by the power
//! balance with dissipation (`agile-wrist`'s tests/reference_power_balance.rs).

use agile_wrist::generated::row_major;
use agile_wrist::reference::{self, DynamicModel};
use agile_wrist::{PlatformMotion, RobotParams};
use custom_robot::{robot_varied as robot, ROBOT_VARIED_TOML};
use nalgebra::Vector3;
use proptest::prelude::*;
use proptest::test_runner::Config;

const TOL: f64 = 1e-12;

fn params() -> RobotParams {
    RobotParams::from_toml_str(ROBOT_VARIED_TOML).expect("robot_varied.toml is valid")
}

/// Regular states as in `against_reference.rs`; rates up to 2 rad/s so that the smooth sign
/// is exercised on both sides of its rate (0.05 rad/s) and in between.
fn regular_state() -> impl Strategy<Value = PlatformMotion> {
    (
        prop::array::uniform3(-0.5..0.5f64),
        prop::array::uniform3(-2.0..2.0f64),
        prop::array::uniform3(-20.0..20.0f64),
        0..4u8,
    )
        .prop_map(|(a, ad, add, slow)| {
            // Now and then a slow motion, where the Coulomb term is in its smooth band.
            let k = if slow == 0 { 0.01 } else { 1.0 };
            PlatformMotion::from_euler(a, ad.map(|x| x * k), add)
        })
}

/// Every entry of `gen` within TOL of `reference`, relative to the largest of `reference`.
fn assert_close(
    what: &str,
    gen: &[f64],
    reference: &[f64],
    m: &PlatformMotion,
) -> Result<(), TestCaseError> {
    let scale = reference.iter().fold(0.0_f64, |s, x| s.max(x.abs()));
    for (i, (g, r)) in gen.iter().zip(reference).enumerate() {
        let err = (g - r).abs() / r.abs().max(scale);
        prop_assert!(
            err <= TOL,
            "{what}[{i}]: generated {g:e}, reference {r:e}, relative error {err:e}\nstate: {m:?}"
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(Config { cases: 512, ..Config::default() })]

    #[test]
    fn inverse_dynamics_with_actuator_terms_agrees(m in regular_state()) {
        let p = params();
        let (r, w, e) = (row_major(&m.r), m.w.into(), m.e.into());
        for model in DynamicModel::ALL {
            let gen = match model {
                DynamicModel::Complete => robot::inverse_dynamics_complete(&r, &w, &e),
                DynamicModel::Simplified => robot::inverse_dynamics_simplified(&r, &w, &e),
            };
            let reference = reference::inverse_dynamics(&p, &m, model).expect("regular state");
            assert_close(&format!("tau ({model:?})"), &gen.tau, reference.tau.as_slice(), &m)?;
        }
    }

    #[test]
    fn mass_matrix_and_h_with_actuator_terms_agree(m in regular_state()) {
        let p = params();
        let (r, w) = (row_major(&m.r), m.w.into());
        for model in DynamicModel::ALL {
            let gen = match model {
                DynamicModel::Complete => robot::mass_matrix_complete(&r, &w),
                DynamicModel::Simplified => robot::mass_matrix_simplified(&r, &w),
            };
            let reference = reference::mass_matrix(&p, &m.r, &m.w, model).expect("regular state");
            let m_ref: Vec<f64> = (0..9).map(|k| reference.m[(k / 3, k % 3)]).collect();
            assert_close(&format!("M ({model:?})"), &gen.m, &m_ref, &m)?;
            assert_close(&format!("h ({model:?})"), &gen.h, reference.h.as_slice(), &m)?;
        }
    }

    #[test]
    fn holding_torques_agree(m in regular_state()) {
        let p = params();
        let gen = robot::gravity_torques(&row_major(&m.r));
        let at_rest = PlatformMotion { w: Vector3::zeros(), e: Vector3::zeros(), ..m };
        let reference = reference::inverse_dynamics(&p, &at_rest, DynamicModel::Complete)
            .expect("regular state");
        assert_close("gravity tau", &gen.tau, reference.tau.as_slice(), &m)?;
    }
}

#[test]
fn the_varied_robot_has_actuator_terms_and_legs_of_their_own() {
    // Else this file would test nothing beyond against_reference.rs.
    let p = params();
    assert!(!p.legs_alike());
    assert!(p.actuators.iter().all(|a| !a.is_ideal()));
}

//! Per-leg links and actuator terms in robot files: defaults, round trips, refusals.

use agile_wrist_params::{Actuator, Body, Leg, LegBodies, ParamsError, RobotParams};

/// The non-orthogonal wrist with a heavier proximal link on leg B, its own distal link on leg
/// C, and friction and rotor inertia on every actuator.
fn varied() -> RobotParams {
    let mut p = RobotParams::non_orthogonal_wrist();
    p.legs[1].proximal = Some(Body::thin_arc(0.95, p.r, p.beta));
    p.legs[2].distal =
        Some(Body::thin_arc(0.55, p.r, p.gamma).with_point_mass(0.05, [0.0, 0.01, 0.1]));
    p.actuators = [0.0, 1.0, 2.0].map(|k| Actuator {
        inertia: 2e-3 + 1e-4 * k,
        viscous: 0.03 + 0.01 * k,
        coulomb: 0.08 - 0.01 * k,
        sign_rate: 0.01,
    });
    p
}

#[test]
fn a_file_without_legs_or_actuators_has_shared_links_and_ideal_actuators() {
    let p = RobotParams::from_toml_str(&RobotParams::agile_wrist().to_toml_string())
        .expect("the example robot parses");
    assert_eq!(p.legs, [LegBodies::SHARED; 3]);
    assert_eq!(p.actuators, [Actuator::NONE; 3]);
    assert!(p.legs_alike());
    // The example file stays as it was: no new section for default values.
    let text = RobotParams::agile_wrist().to_toml_string();
    assert!(
        !text.contains("[[legs]]") && !text.contains("[[actuators]]"),
        "{text}"
    );
}

#[test]
fn per_leg_links_and_actuators_round_trip_bit_for_bit() {
    let p = varied();
    p.validate().expect("valid");
    let text = p.to_toml_string();
    let back = RobotParams::from_toml_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(back, p, "{text}");
    assert!(!back.legs_alike());
    assert_eq!(back.proximal_of(Leg::A), &back.proximal);
    assert_eq!(back.proximal_of(Leg::B).mass, 0.95);
    assert_eq!(back.distal_of(Leg::B), &back.distal);
    assert_ne!(back.distal_of(Leg::C), &back.distal);
}

#[test]
fn the_simplified_model_lumps_each_legs_own_distal_mass() {
    let p = varied();
    let distal_c = p.distal_of(Leg::C).mass;
    assert_eq!(
        p.simplified_proximal(Leg::C).mass,
        p.proximal_of(Leg::C).mass + 0.5 * distal_c
    );
    assert_eq!(
        p.simplified_proximal(Leg::B).mass,
        0.95 + 0.5 * p.distal.mass
    );
    let lumped: f64 = Leg::ALL.iter().map(|&l| 0.5 * p.distal_of(l).mass).sum();
    assert!((p.simplified_platform().mass - (p.platform.mass + lumped)).abs() < 1e-15);
}

#[test]
fn a_partial_legs_table_or_a_fourth_actuator_is_refused_with_its_place() {
    let text = varied().to_toml_string();
    // Only two [[legs]] tables: which leg the second is would be a guess.
    let first = text.find("[[legs]]").expect("legs");
    let two_legs = text.replacen("[[legs]]\n", "", 1);
    assert!(first > 0);
    match RobotParams::from_toml_str(&two_legs) {
        Err(ParamsError::Toml { message, .. }) => {
            assert!(message.contains("length 3"), "{message}")
        }
        other => panic!("{other:?}"),
    }
    let four = format!("{text}[[actuators]]\ninertia = 0.0\n");
    match RobotParams::from_toml_str(&four) {
        Err(ParamsError::Toml { message, .. }) => {
            assert!(message.contains("length 3"), "{message}")
        }
        other => panic!("{other:?}"),
    }
    let unknown = text.replacen("viscous =", "visocus =", 1);
    assert!(matches!(
        RobotParams::from_toml_str(&unknown),
        Err(ParamsError::Toml { .. })
    ));
}

#[test]
fn negative_friction_zero_sign_rate_and_bad_leg_links_are_refused_by_name() {
    let mut p = varied();
    p.actuators[1].viscous = -0.01;
    match p.validate() {
        Err(ParamsError::OutOfRange { field, .. }) => assert_eq!(field, "actuators[1].viscous"),
        other => panic!("{other:?}"),
    }
    let mut p = varied();
    p.actuators[2].coulomb = -1e-9;
    assert!(
        matches!(p.validate(), Err(ParamsError::OutOfRange { field, .. }) if field == "actuators[2].coulomb")
    );
    let mut p = varied();
    p.actuators[0].sign_rate = 0.0;
    assert!(
        matches!(p.validate(), Err(ParamsError::NonPositive { field, .. }) if field == "actuators[0].sign_rate")
    );
    let mut p = varied();
    p.actuators[0].inertia = f64::NAN;
    assert!(
        matches!(p.validate(), Err(ParamsError::NonFinite { field }) if field == "actuators[0].inertia")
    );
    let mut p = varied();
    if let Some(body) = p.legs[2].distal.as_mut() {
        body.mass = -0.5;
    }
    assert!(
        matches!(p.validate(), Err(ParamsError::NonPositiveMass { field, .. }) if field == "legs[2].distal.mass")
    );
    let mut p = varied();
    if let Some(body) = p.legs[1].proximal.as_mut() {
        body.inertia[0][1] = 1.0;
    }
    assert!(
        matches!(p.validate(), Err(ParamsError::InertiaNotSymmetric { field }) if field == "legs[1].proximal.inertia")
    );
}

#[test]
fn the_actuator_torque_is_rotor_inertia_plus_viscous_plus_smooth_coulomb() {
    let a = Actuator {
        inertia: 0.002,
        viscous: 0.03,
        coulomb: 0.08,
        sign_rate: 0.01,
    };
    // Computed by hand: 0.002 * 4 + 0.03 * 0.5 + 0.08 * 0.5 / sqrt(0.25 + 1e-4).
    let expected = 0.008 + 0.015 + 0.08 * 0.5 / (0.25f64 + 1e-4).sqrt();
    assert!((a.torque(0.5, 4.0) - expected).abs() < 1e-15);
    assert_eq!(a.torque(0.0, 0.0), 0.0);
    assert_eq!(Actuator::NONE.torque(3.0, -7.0), 0.0);
}

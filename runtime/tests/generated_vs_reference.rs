//! The generated code (through its safe wrappers) against the reference implementation at many
//! random reachable states, and on singular and unreachable inputs, where both must report the
//! same error.

use std::f64::consts::PI;

use agile_wrist::generated;
use agile_wrist::platform::{ry, rz};
use agile_wrist::reference::{self, DynamicModel};
use agile_wrist::{Leg, ModelError, PlatformMotion, RobotParams};
use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;
use proptest::test_runner::Config;

/// Relative tolerance of the model document's "generated vs reference" check.
const TOL: f64 = 1e-12;

/// Random states per entry point.
const CASES: u32 = 10_000;

/// `|a - b| <= TOL * max(|b|, scale)`: relative to the value, or to the size of its group
/// (the largest value of the same quantity for the three legs) when the value itself is near 0.
fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= TOL * b.abs().max(scale)
}

/// Difference of two angles, wrapped into (-pi, pi], so that pi and -pi are close.
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    if d > PI {
        d - 2.0 * PI
    } else {
        d
    }
}

fn check_group(
    what: &str,
    gen: [f64; 3],
    reference: [f64; 3],
    state: &PlatformMotion,
) -> Result<(), TestCaseError> {
    let scale = reference.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    for leg in 0..3 {
        prop_assert!(
            close(gen[leg], reference[leg], scale),
            "{what}[{leg}]: generated {:e}, reference {:e}, relative error {:e}\nstate: {state:?}",
            gen[leg],
            reference[leg],
            (gen[leg] - reference[leg]).abs() / reference[leg].abs().max(scale)
        );
    }
    Ok(())
}

fn check_angles(
    what: &str,
    gen: [f64; 3],
    reference: [f64; 3],
    state: &PlatformMotion,
) -> Result<(), TestCaseError> {
    for leg in 0..3 {
        let d = angle_diff(gen[leg], reference[leg]);
        prop_assert!(
            d.abs() <= TOL * reference[leg].abs().max(1.0),
            "{what}[{leg}]: generated {}, reference {}, difference {d:e}\nstate: {state:?}",
            gen[leg],
            reference[leg]
        );
    }
    Ok(())
}

/// A reachable, well-conditioned state of the example robot: Euler angles within 0.5 rad,
/// Euler rates within 2 rad/s and accelerations within 20 rad/s^2.
fn state() -> impl Strategy<Value = PlatformMotion> {
    (
        prop::array::uniform3(-0.5..0.5f64),
        prop::array::uniform3(-2.0..2.0f64),
        prop::array::uniform3(-20.0..20.0f64),
    )
        .prop_map(|(a, ad, add)| PlatformMotion::from_euler(a, ad, add))
}

fn config() -> Config {
    Config {
        cases: CASES,
        failure_persistence: None,
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn generated_inverse_kinematics_matches_reference(m in state()) {
        let params = RobotParams::agile_wrist();
        let reference = reference::inverse_kinematics(&params, &m.r).map(|p| p.angles());
        let gen = generated::inverse_kinematics(&m.r);
        match (gen, reference) {
            (Ok(g), Ok(r)) => {
                check_angles("phi10", g.phi10, r.phi10, &m)?;
                check_angles("phi21", g.phi21, r.phi21, &m)?;
                check_angles("phi32", g.phi32, r.phi32, &m)?;
            }
            (g, r) => prop_assert_eq!(g.err(), r.err(), "state: {:?}", m),
        }
    }

    #[test]
    fn generated_kinematics_matches_reference(m in state()) {
        let params = RobotParams::agile_wrist();
        let reference = reference::kinematics(&params, &m).map(|k| k.joints());
        match (generated::kinematics(&m), reference) {
            (Ok(g), Ok(r)) => {
                check_angles("phi10", g.angles.phi10, r.angles.phi10, &m)?;
                check_angles("phi21", g.angles.phi21, r.angles.phi21, &m)?;
                check_angles("phi32", g.angles.phi32, r.angles.phi32, &m)?;
                for k in 0..3 {
                    check_group(&format!("omega{}", ["10", "21", "32"][k]), g.omega[k], r.omega[k], &m)?;
                    check_group(&format!("epsilon{}", ["10", "21", "32"][k]), g.epsilon[k], r.epsilon[k], &m)?;
                }
            }
            (g, r) => prop_assert_eq!(g.err(), r.err(), "state: {:?}", m),
        }
    }

    #[test]
    fn generated_complete_dynamics_matches_reference(m in state()) {
        compare_dynamics(&m, DynamicModel::Complete)?;
    }

    #[test]
    fn generated_simplified_dynamics_matches_reference(m in state()) {
        compare_dynamics(&m, DynamicModel::Simplified)?;
    }
}

fn compare_dynamics(m: &PlatformMotion, model: DynamicModel) -> Result<(), TestCaseError> {
    let params = RobotParams::agile_wrist();
    match (
        generated::inverse_dynamics(m, model),
        reference::inverse_dynamics(&params, m, model),
    ) {
        (Ok(g), Ok(r)) => {
            check_group("tau", g.tau.into(), r.tau.into(), m)?;
            check_group("power", g.power.into(), r.power.into(), m)?;
            check_group("omega10", g.omega10.into(), r.omega10.into(), m)?;
        }
        (g, r) => prop_assert_eq!(g.err(), r.err(), "state: {:?}", m),
    }
    Ok(())
}

/// Equal errors, where the NaN figures of a `NotARotation` count as equal.
fn assert_same_error(
    g: Option<ModelError>,
    r: Option<ModelError>,
    context: impl std::fmt::Display,
) {
    assert_eq!(format!("{g:?}"), format!("{r:?}"), "{context}");
}

/// Every engine entry point's verdict on a motion, for the error comparisons below.
fn verdicts(m: &PlatformMotion) -> Vec<(&'static str, Option<ModelError>, Option<ModelError>)> {
    let params = RobotParams::agile_wrist();
    vec![
        (
            "inverse_kinematics",
            generated::inverse_kinematics(&m.r).err(),
            reference::inverse_kinematics(&params, &m.r).err(),
        ),
        (
            "kinematics",
            generated::kinematics(m).err(),
            reference::kinematics(&params, m).err(),
        ),
        (
            "inverse_dynamics_complete",
            generated::inverse_dynamics(m, DynamicModel::Complete).err(),
            reference::inverse_dynamics(&params, m, DynamicModel::Complete).err(),
        ),
        (
            "inverse_dynamics_simplified",
            generated::inverse_dynamics(m, DynamicModel::Simplified).err(),
            reference::inverse_dynamics(&params, m, DynamicModel::Simplified).err(),
        ),
    ]
}

/// The orientation R that puts the platform axis z3 of `leg` on its actuator axis z1
/// (rho = 0, docs/model.md section 4), the Agile Wrist's leg singularity.
fn axis_on_axis(params: &RobotParams, leg: Leg) -> Matrix3<f64> {
    let i = leg.index();
    // z1 = row 3 of ry(theta_b) rz(alpha_i); z3 in platform components n = row 3 of a_3P.
    let z1 = (ry(params.theta_b) * rz(params.leg_azimuths[i]))
        .row(2)
        .transpose();
    let n = (ry(params.theta_p) * rz(params.leg_azimuths[i] + params.delta_p))
        .row(2)
        .transpose();
    // R maps T0 components to T_P components, so z3 = R^T n = z1 needs R z1 = n.
    let q = Rotation3::rotation_between(&z1, &n).expect("axes are not opposite");
    *q.matrix()
}

/// Both engines report the same error (or none) at and around the leg singularities, where
/// the Agile Wrist's only invalid orientations lie.
#[test]
fn generated_and_reference_agree_on_errors_near_leg_singularities() {
    let params = RobotParams::agile_wrist();
    let mut errors = 0;
    let mut accepted = 0;
    for leg in Leg::ALL {
        let r0 = axis_on_axis(&params, leg);
        for axis in [Vector3::x_axis(), Vector3::y_axis(), Vector3::z_axis()] {
            // Away from the thresholds themselves (rho and det Z near 1e-7), where rounding decides.
            for delta in [0.0, 1e-12, 1e-9, 1e-8, 4e-8, 2.5e-7, 1e-6, 1e-4, 1e-2] {
                let r = r0 * *Rotation3::from_axis_angle(&axis, delta).matrix();
                let m = PlatformMotion {
                    r,
                    w: Vector3::new(0.3, -0.2, 0.1),
                    e: Vector3::new(1.0, 2.0, -1.5),
                };
                for (name, g, rf) in verdicts(&m) {
                    assert_same_error(g, rf, format_args!("{name} disagrees near the singularity of leg {leg}, delta {delta:e}: R = {r:?}"));
                    errors += usize::from(rf.is_some());
                    accepted += usize::from(rf.is_none());
                }
            }
        }
    }
    assert!(
        errors > 0 && accepted > 0,
        "{errors} errors, {accepted} accepted"
    );
}

/// Inputs that are not a state give the same typed error from both engines, never a panic.
#[test]
fn generated_and_reference_agree_on_bad_inputs() {
    let good = PlatformMotion::from_euler([0.1, 0.2, 0.3], [0.1, 0.0, 0.0], [0.0; 3]);
    let mut cases = Vec::new();
    let mut nan_r = good;
    nan_r.r[(1, 2)] = f64::NAN;
    cases.push(nan_r);
    let mut inf_w = good;
    inf_w.w.y = f64::INFINITY;
    cases.push(inf_w);
    let mut nan_e = good;
    nan_e.e.z = f64::NAN;
    cases.push(nan_e);
    cases.push(PlatformMotion {
        r: good.r * 1.5,
        ..good
    });
    cases.push(PlatformMotion { r: -good.r, ..good });
    cases.push(PlatformMotion {
        r: Matrix3::zeros(),
        ..good
    });
    cases.push(PlatformMotion {
        r: Matrix3::from_element(f64::MAX),
        ..good
    });
    for m in cases {
        for (name, g, r) in verdicts(&m) {
            // Inverse kinematics reads R only.
            let bad_for_entry = name != "inverse_kinematics" || m.r != good.r;
            assert!(
                r.is_some() || !bad_for_entry,
                "{name}: reference accepted a bad input {m:?}"
            );
            assert_same_error(g, r, format_args!("{name} disagrees on {m:?}"));
        }
    }
}

/// Garbage matrices and huge or tiny numbers: every result is an error or finite numbers.
#[test]
fn generated_wrappers_never_panic_or_return_non_finite_numbers() {
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        let unit = (seed >> 11) as f64 / (1u64 << 53) as f64;
        let scale = [1e-300, 1e-8, 1.0, 1e8, 1e300][(seed % 5) as usize];
        (2.0 * unit - 1.0) * scale
    };
    for _ in 0..2_000 {
        let r = Matrix3::from_fn(|_, _| next());
        let w = Vector3::from_fn(|_, _| next());
        let e = Vector3::from_fn(|_, _| next());
        // Half of the cases: a true rotation with garbage rates.
        let rotation = PlatformMotion::from_euler(
            [next().sin(), next().cos(), next().sin()],
            [0.0; 3],
            [0.0; 3],
        )
        .r;
        for m in [
            PlatformMotion { r, w, e },
            PlatformMotion { r: rotation, w, e },
        ] {
            if let Ok(d) = generated::inverse_dynamics(&m, DynamicModel::Complete) {
                assert!(
                    d.tau.iter().chain(d.power.iter()).all(|x| x.is_finite()),
                    "{m:?}"
                );
            }
            if let Ok(k) = generated::kinematics(&m) {
                assert!(k.omega.iter().flatten().all(|x| x.is_finite()), "{m:?}");
            }
        }
    }
}

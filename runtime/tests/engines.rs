//! The two engines behind the one interface (`agile_wrist::Engine`): every method of
//! `ReferenceEngine` and `GeneratedEngine` at the same random regular states gives `Ok` on
//! both and the same numbers within 1e-12 relative, and the same error for bad inputs. Through
//! `&dyn Engine`, so this also checks that each method of each implementation forwards the
//! right parts of the `PlatformMotion` (a mass matrix fed with e instead of w would fail).

mod common;

use agile_wrist::engine::Engine;
use agile_wrist::{DynamicModel, GeneratedEngine, ModelError, PlatformMotion, ReferenceEngine};
use agile_wrist::{Leg, RobotParams};
use common::Rng;
use nalgebra::{Matrix3, Vector3};

/// Relative tolerance of generated vs reference (docs/model.md section 9).
const TOL: f64 = 1e-12;

/// Random regular states (well inside the workspace, as in `generated_vs_reference.rs`).
const CASES: usize = 500;

/// `|a - b| <= TOL * max(|b|, scale)` for every pair, `scale` the size of the group.
fn assert_close(what: &str, a: &[f64], b: &[f64], motion: &PlatformMotion) {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(1e-3_f64, |m, x| m.max(x.abs()));
    for (x, y) in a.iter().zip(b) {
        assert!(
            (x - y).abs() <= TOL * y.abs().max(scale),
            "{what}: generated {a:?} vs reference {b:?} at {motion:?}"
        );
    }
}

/// Every method of `engine` at `motion` (with `tau` for the forward dynamics), flattened into
/// named number lists; angles are compared as they are (regular states stay away from +-pi
/// in this box, checked by the reference's own wrap tests).
fn evaluate(
    engine: &dyn Engine,
    motion: &PlatformMotion,
    tau: &Vector3<f64>,
) -> Vec<(&'static str, Vec<f64>)> {
    let ok = |what: &str, e: ModelError| -> ! {
        panic!(
            "{} {what} rejects the regular state {motion:?}: {e}",
            engine.name()
        )
    };
    let mut out = Vec::new();
    let ik = engine
        .inverse_kinematics(motion)
        .unwrap_or_else(|e| ok("inverse_kinematics", e));
    out.push(("phi", [ik.phi10, ik.phi21, ik.phi32].concat()));
    let kin = engine
        .kinematics(motion)
        .unwrap_or_else(|e| ok("kinematics", e));
    out.push(("omega", kin.omega.concat()));
    out.push(("epsilon", kin.epsilon.concat()));
    for model in [DynamicModel::Complete, DynamicModel::Simplified] {
        let d = engine
            .inverse_dynamics(motion, model)
            .unwrap_or_else(|e| ok("inverse_dynamics", e));
        out.push(("tau", d.tau.as_slice().to_vec()));
        out.push(("power", d.power.as_slice().to_vec()));
        let mm = engine
            .mass_matrix(motion, model)
            .unwrap_or_else(|e| ok("mass_matrix", e));
        out.push(("M", mm.m.as_slice().to_vec()));
        out.push(("h", mm.h.as_slice().to_vec()));
        let e = engine
            .forward_dynamics(motion, tau, model)
            .unwrap_or_else(|e| ok("forward_dynamics", e));
        out.push(("e", e.as_slice().to_vec()));
    }
    let held = engine
        .gravity_torques(motion)
        .unwrap_or_else(|e| ok("gravity_torques", e));
    out.push(("gravity tau", held.as_slice().to_vec()));
    let y = engine
        .regressor(motion)
        .unwrap_or_else(|e| ok("regressor", e));
    out.push(("Y", y.as_slice().to_vec()));
    let map = engine
        .jacobian(motion)
        .unwrap_or_else(|e| ok("jacobian", e));
    out.push(("K", map.k_matrix.as_slice().to_vec()));
    out.push(("K^-1", map.k_inverse.as_slice().to_vec()));
    out.push(("singular values", map.singular_values.as_slice().to_vec()));
    out
}

#[test]
fn both_engines_agree_on_every_method_at_regular_states() {
    let reference = ReferenceEngine::new(RobotParams::agile_wrist());
    let mut rng = Rng::new(0xE61E5);
    for _ in 0..CASES {
        let motion = PlatformMotion::from_euler(rng.triple(0.5), rng.triple(2.0), rng.triple(20.0));
        let tau = Vector3::from(rng.triple(2.0));
        let slow = evaluate(&reference, &motion, &tau);
        let fast = evaluate(&GeneratedEngine, &motion, &tau);
        for ((what, a), (_, b)) in fast.iter().zip(&slow) {
            assert_close(what, a, b, &motion);
        }
    }
}

#[test]
fn the_methods_read_only_the_parts_of_the_motion_they_document() {
    let mut rng = Rng::new(0x5EED);
    let engines: [&dyn Engine; 2] = [
        &ReferenceEngine::new(RobotParams::agile_wrist()),
        &GeneratedEngine,
    ];
    for engine in engines {
        let motion = PlatformMotion::from_euler(rng.triple(0.5), rng.triple(2.0), rng.triple(20.0));
        let rest = PlatformMotion::at_rest(motion.r);
        let no_e = PlatformMotion {
            e: Vector3::zeros(),
            ..motion
        };
        let name = engine.name();
        // Orientation only.
        assert_eq!(
            engine.inverse_kinematics(&motion),
            engine.inverse_kinematics(&rest),
            "{name}"
        );
        assert_eq!(engine.jacobian(&motion), engine.jacobian(&rest), "{name}");
        assert_eq!(
            engine.gravity_torques(&motion),
            engine.gravity_torques(&rest),
            "{name}"
        );
        // Orientation and rate, not the acceleration.
        let model = DynamicModel::Complete;
        let mm = engine.mass_matrix(&motion, model).expect("regular");
        assert_eq!(Ok(mm), engine.mass_matrix(&no_e, model), "{name}");
        assert_ne!(
            Ok(mm),
            engine.mass_matrix(&rest, model),
            "{name}: w is read"
        );
        // The forward problem inverts the inverse one.
        let tau = engine
            .inverse_dynamics(&motion, model)
            .expect("regular")
            .tau;
        let e = engine
            .forward_dynamics(&no_e, &tau, model)
            .expect("regular");
        assert!(
            (e - motion.e).amax() < 1e-10 * motion.e.amax(),
            "{name}: {e} vs {}",
            motion.e
        );
        // At rest, the gravity torques are the complete inverse dynamics.
        let at_rest = engine.inverse_dynamics(&rest, model).expect("regular").tau;
        let held = engine.gravity_torques(&rest).expect("regular");
        assert!((held - at_rest).amax() <= 1e-12 * at_rest.amax(), "{name}");
    }
}

#[test]
fn both_engines_give_the_same_errors_for_bad_inputs() {
    let engines: [&dyn Engine; 2] = [
        &ReferenceEngine::new(RobotParams::agile_wrist()),
        &GeneratedEngine,
    ];
    let home = PlatformMotion::at_rest(Matrix3::identity());
    let nan_r = PlatformMotion::at_rest(Matrix3::from_element(f64::NAN));
    let scaled = PlatformMotion::at_rest(Matrix3::identity() * 1.01);
    let nan_w = PlatformMotion {
        w: Vector3::new(0.0, f64::NAN, 0.0),
        ..home
    };
    let fast = PlatformMotion {
        w: Vector3::new(1e200, 0.0, 0.0),
        ..home
    };
    // The platform axis of leg A on its actuator axis: a leg singularity.
    let singular = leg_a_singular_pose();
    let non_finite = |input| Err(ModelError::NonFinite { input });
    for engine in engines {
        let name = engine.name();
        let model = DynamicModel::Simplified;
        assert_eq!(
            engine.kinematics(&nan_r).map(|_| ()),
            non_finite("R"),
            "{name}"
        );
        assert_eq!(
            engine.inverse_kinematics(&nan_r).map(|_| ()),
            non_finite("R"),
            "{name}"
        );
        assert_eq!(
            engine.gravity_torques(&nan_r).map(|_| ()),
            non_finite("R"),
            "{name}"
        );
        assert_eq!(
            engine.regressor(&nan_w).map(|_| ()),
            non_finite("w"),
            "{name}"
        );
        assert_eq!(
            engine.regressor(&fast).map(|_| ()),
            Err(ModelError::Overflow),
            "{name}"
        );
        assert_eq!(
            engine.mass_matrix(&nan_w, model).map(|_| ()),
            non_finite("w"),
            "{name}"
        );
        let nan_tau = Vector3::new(f64::NAN, 0.0, 0.0);
        assert_eq!(
            engine.forward_dynamics(&home, &nan_tau, model).map(|_| ()),
            non_finite("tau"),
            "{name}"
        );
        assert!(
            matches!(
                engine.jacobian(&scaled),
                Err(ModelError::NotARotation { .. })
            ),
            "{name}"
        );
        assert_eq!(
            engine.inverse_dynamics(&fast, model).map(|_| ()),
            Err(ModelError::Overflow),
            "{name}"
        );
        // A leg singularity: the same leg named by every method.
        let leg_a = Err(ModelError::LegSingular { leg: Leg::A });
        assert_eq!(
            engine.inverse_kinematics(&singular).map(|_| ()),
            leg_a,
            "{name}"
        );
        assert_eq!(engine.kinematics(&singular).map(|_| ()), leg_a, "{name}");
        assert_eq!(
            engine.gravity_torques(&singular).map(|_| ()),
            leg_a,
            "{name}"
        );
        assert_eq!(engine.jacobian(&singular).map(|_| ()), leg_a, "{name}");
        assert_eq!(engine.regressor(&singular).map(|_| ()), leg_a, "{name}");
        assert_eq!(
            engine.mass_matrix(&singular, model).map(|_| ()),
            leg_a,
            "{name}"
        );
        assert_eq!(
            engine
                .forward_dynamics(&singular, &Vector3::zeros(), model)
                .map(|_| ()),
            leg_a,
            "{name}"
        );
    }
}

/// An orientation whose platform axis z3 of leg A lies on the actuator axis z1 of leg A
/// (rho = 0 and D = 0 for the Agile Wrist, whose link angles are both pi/2): the platform
/// turned so that the platform joint axis of leg A is the actuator axis of leg A.
fn leg_a_singular_pose() -> PlatformMotion {
    let params = RobotParams::agile_wrist();
    // z1 of leg A in T0 (row 3 of a_10 at phi10 = 0) and v_A, the platform joint axis in
    // platform components (row 3 of a_3P); R maps T0 to platform components, so R z1 = v_A.
    let z1 = agile_wrist::reference::positions::actuator_base(&params, Leg::A)
        .row(2)
        .transpose();
    let v = agile_wrist::reference::positions::a_3p(&params, Leg::A)
        .row(2)
        .transpose();
    let rotation = nalgebra::Rotation3::rotation_between(&z1, &v).expect("not opposite");
    PlatformMotion::at_rest(*rotation.matrix())
}

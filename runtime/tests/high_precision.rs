//! Accuracy of both engines against a double-double (about 32 digits) evaluation of the
//! reference's formulas, at states near the leg singularities (|det Z| from 1e-3 down to just
//! above the 1e-7 threshold), where rounding errors are amplified most.
//!
//! The yardstick must be the more accurate engine. Measured (largest group-relative error of
//! torques and powers over 60 seeded states per row, Agile Wrist):
//!
//! | smallest det Z | complete: reference / generated | simplified: reference / generated |
//! |---|---|---|
//! | 1.6e-4 | 8.9e-12 / 3.0e-10 | 8.9e-12 / 8.6e-12 |
//! | 1.5e-5 | 7.0e-11 / 2.8e-9  | 7.0e-11 / 6.1e-11 |
//! | 2.4e-6 | 9.5e-10 / 8.3e-7  | 9.5e-10 / 9.3e-10 |
//! | 1.1e-7 | 3.6e-8 / 6.2e-4   | 3.6e-8 / 3.2e-8   |
//!
//! (Before the reference solved K^T tau = rhs by inverting K^T, it was off by 2.3e-2 at
//! 1.1e-7.) The test requires the reference's error to be at most twice the generated code's
//! (the two share the rounding of the platform axis p, which dominates the simplified model)
//! and to grow no faster than 1 / |det Z|.

#[path = "high_precision/model.rs"]
mod model;

use agile_wrist::platform::{ry, rz};
use agile_wrist::reference::{self, DynamicModel};
use agile_wrist::{generated, Leg, PlatformMotion, RobotParams};
use model::Real;
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use twofloat::TwoFloat;

fn array(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[(i, j)]))
}

/// The orientation that puts the platform axis z3 of `leg` on its actuator axis z1
/// (rho = 0: the Agile Wrist's leg singularity).
fn axis_on_axis(params: &RobotParams, leg: Leg) -> Matrix3<f64> {
    let i = leg.index();
    let z1 = (ry(params.theta_b) * rz(params.leg_azimuths[i]))
        .row(2)
        .transpose();
    let n = (ry(params.theta_p) * rz(params.leg_azimuths[i] + params.delta_p))
        .row(2)
        .transpose();
    *Rotation3::rotation_between(&z1, &n)
        .expect("axes are not opposite")
        .matrix()
}

/// `max_i |x_i - exact_i| / max_i |exact_i|`: the error relative to the size of the group.
fn group_error(x: [f64; 3], exact: [TwoFloat; 3]) -> f64 {
    let scale = exact.iter().fold(0.0_f64, |m, v| m.max(v.to_f64().abs()));
    (0..3)
        .map(|i| ((TwoFloat::from(x[i]) - exact[i]).to_f64()).abs() / scale)
        .fold(0.0, f64::max)
}

/// Seeded states whose smallest |det Z| is near `target`, with moderate rates.
fn near_singular_states(params: &RobotParams, target: f64, count: usize) -> Vec<PlatformMotion> {
    let mut rng = StdRng::seed_from_u64(target.to_bits());
    let mut out = Vec::new();
    while out.len() < count {
        let leg = Leg::ALL[out.len() % 3];
        let axis = Unit::new_normalize(Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)));
        let turn = Rotation3::from_axis_angle(&axis, target * rng.random_range(1.0..1.5));
        let r = axis_on_axis(params, leg) * turn.matrix();
        let v = |rng: &mut StdRng, s: f64| Vector3::from_fn(|_, _| rng.random_range(-s..s));
        let m = PlatformMotion {
            r,
            w: v(&mut rng, 2.0),
            e: v(&mut rng, 20.0),
        };
        let exact = model::inverse_dynamics::<TwoFloat>(
            params,
            array(&m.r),
            m.w.into(),
            m.e.into(),
            DynamicModel::Complete,
        );
        let min_det = exact
            .det_z
            .iter()
            .fold(f64::INFINITY, |a, d| a.min(d.to_f64().abs()));
        if min_det > 1.05e-7 {
            out.push(m);
        }
    }
    out
}

/// The f64 instance of the test model is the reference itself, up to rounding: this checks
/// the model's formulas (and so the yardstick) at regular states.
#[test]
fn f64_instance_of_the_test_model_reproduces_the_reference() {
    let mut rng = StdRng::seed_from_u64(7);
    for (name, params) in [
        ("agile_wrist", RobotParams::agile_wrist()),
        ("non_orthogonal", RobotParams::non_orthogonal_wrist()),
    ] {
        for _ in 0..500 {
            let mut v = |s: f64| [0; 3].map(|_| rng.random_range(-s..s));
            let m = PlatformMotion::from_euler(v(0.5), v(2.0), v(20.0));
            for model in DynamicModel::ALL {
                let r = reference::inverse_dynamics(&params, &m, model).expect("regular state");
                let t = model::inverse_dynamics::<f64>(
                    &params,
                    array(&m.r),
                    m.w.into(),
                    m.e.into(),
                    model,
                );
                let exact = model::inverse_dynamics::<TwoFloat>(
                    &params,
                    array(&m.r),
                    m.w.into(),
                    m.e.into(),
                    model,
                );
                for (what, a, b) in [
                    ("f64 model", t.tau, r.tau),
                    ("dd model", exact.tau.map(|x| x.to_f64()), r.tau),
                ] {
                    let scale = b.iter().fold(0.0_f64, |s, x| s.max(x.abs()));
                    for i in 0..3 {
                        assert!(
                            (a[i] - b[i]).abs() <= 1e-12 * scale,
                            "{name} {model:?} {what}: tau[{i}] {} vs reference {}\n{m:?}",
                            a[i],
                            b[i]
                        );
                    }
                }
            }
        }
    }
}

/// Largest group-relative errors of the reference and the generated torques and powers at
/// states whose smallest |det Z| is near `target`.
fn worst_errors(params: &RobotParams, target: f64, model: DynamicModel) -> (f64, f64, f64) {
    let states = near_singular_states(params, target, 60);
    let (mut reference_worst, mut generated_worst, mut det) = (0.0_f64, 0.0_f64, f64::INFINITY);
    for m in &states {
        let exact =
            model::inverse_dynamics::<TwoFloat>(params, array(&m.r), m.w.into(), m.e.into(), model);
        det = det.min(
            exact
                .det_z
                .iter()
                .fold(f64::INFINITY, |a, d| a.min(d.to_f64().abs())),
        );
        let r = reference::inverse_dynamics(params, m, model).expect("above the threshold");
        let g = generated::inverse_dynamics(m, model).expect("above the threshold");
        reference_worst = reference_worst
            .max(group_error(r.tau.into(), exact.tau))
            .max(group_error(r.power.into(), exact.power));
        generated_worst = generated_worst
            .max(group_error(g.tau.into(), exact.tau))
            .max(group_error(g.power.into(), exact.power));
    }
    (det, reference_worst, generated_worst)
}

#[test]
fn reference_is_at_least_as_accurate_as_generated_near_leg_singularities() {
    let params = RobotParams::agile_wrist();
    let mut report = String::new();
    let mut failures = Vec::new();
    for model in DynamicModel::ALL {
        for target in [1e-3, 1e-4, 1e-5, 1e-6, 3e-7, 1.2e-7] {
            let (det, re, ge) = worst_errors(&params, target, model);
            report += &format!(
                "{model:?} |det Z| >= {det:.2e}: reference {re:.2e}, generated {ge:.2e}\n"
            );
            // Both engines round the platform axis p the same way (the same bits, for the
            // validity figures), and that rounding dominates near the singularity: the
            // reference may not be worse than twice the generated code's error, and both
            // errors grow no faster than 1 / |det Z|.
            if re > 2.0 * ge || re > 2e-14 / det {
                failures.push(format!("{model:?} at |det Z| {det:e}: {re:e} vs {ge:e}"));
            }
        }
    }
    println!("{report}");
    assert!(
        failures.is_empty(),
        "reference less accurate: {failures:?}\n{report}"
    );
}

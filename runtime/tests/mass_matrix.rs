//! The generated mass matrix `K^T tau = M e + h` (docs/model.md section 11), both models:
//! against the reference's M and h (computed by projecting every body's inertia, with no
//! inverse dynamics), against the generated inverse dynamics, its symmetry, and forward
//! dynamics (the Cholesky solve) against the reference and the inverse problem.

mod common;

use agile_wrist::generated;
use agile_wrist::reference::{self, DynamicModel, MassMatrix};
use agile_wrist::{ModelError, PlatformMotion, RobotParams};
use common::Rng;
use nalgebra::{Matrix3, Vector3};

/// Relative tolerance of the model document's "generated vs reference" check.
const TOL: f64 = 1e-12;

/// Random regular states per model.
const CASES: usize = 10_000;

const MODELS: [DynamicModel; 2] = [DynamicModel::Complete, DynamicModel::Simplified];

/// A regular state: Euler angles within 0.5 rad, rates within 2 rad/s, accelerations within
/// 20 rad/s^2 (the box of `generated_vs_reference.rs`, well inside the workspace).
fn regular_state(rng: &mut Rng) -> PlatformMotion {
    PlatformMotion::from_euler(rng.triple(0.5), rng.triple(2.0), rng.triple(20.0))
}

fn generated_ok(m: &PlatformMotion, model: DynamicModel) -> MassMatrix {
    generated::mass_matrix(&m.r, &m.w, model)
        .unwrap_or_else(|e| panic!("{model:?}: generated rejected a regular state: {e}\n{m:?}"))
}

#[test]
fn generated_mass_matrix_matches_reference_at_regular_states() {
    let params = RobotParams::agile_wrist();
    let mut rng = Rng::new(0x3A55_0001);
    for model in MODELS {
        let (mut worst_m, mut worst_h) = (0.0_f64, 0.0_f64);
        for _ in 0..CASES {
            let s = regular_state(&mut rng);
            let g = generated_ok(&s, model);
            let f = reference::mass_matrix(&params, &s.r, &s.w, model)
                .unwrap_or_else(|e| panic!("reference rejected a regular state: {e}\n{s:?}"));
            let err_m = (g.m - f.m).amax() / f.m.amax();
            // h is relative to the larger of |h| and the gravity torque scale |M| g.
            let err_h = (g.h - f.h).amax() / f.h.amax().max(f.m.amax() * 9.81);
            let err_k = (g.k_matrix - f.k_matrix).amax() / f.k_matrix.amax();
            assert!(
                err_m <= TOL && err_h <= TOL && err_k <= TOL,
                "{model:?}: relative errors M {err_m:e}, h {err_h:e}, K {err_k:e}\nstate: {s:?}\n\
                 generated {g:?}\nreference {f:?}"
            );
            worst_m = worst_m.max(err_m);
            worst_h = worst_h.max(err_h);
        }
        println!("{model:?}: worst relative error of M {worst_m:.2e}, of h {worst_h:.2e}");
    }
}

#[test]
fn generated_mass_matrix_reproduces_generated_inverse_dynamics() {
    let mut rng = Rng::new(0x3A55_0002);
    for model in MODELS {
        let (mut worst, mut worst_sym) = (0.0_f64, 0.0_f64);
        for _ in 0..CASES {
            let s = regular_state(&mut rng);
            let g = generated_ok(&s, model);
            let tau = generated::inverse_dynamics(&s, model)
                .unwrap_or_else(|e| panic!("{e}\n{s:?}"))
                .tau;
            let lhs = g.k_matrix.transpose() * tau;
            let me = g.m * s.e;
            let scale = lhs.amax().max(me.amax()).max(g.h.amax());
            let err = (lhs - (me + g.h)).amax() / scale;
            let sym = (g.m - g.m.transpose()).amax() / g.m.amax();
            assert!(
                err <= TOL && sym <= TOL,
                "{model:?}: K^T tau - (M e + h) relative {err:e}, asymmetry {sym:e}\nstate: {s:?}\n{g:?}"
            );
            worst = worst.max(err);
            worst_sym = worst_sym.max(sym);
        }
        println!(
            "{model:?}: worst |K^T tau - (M e + h)| {worst:.2e}, worst asymmetry |M - M^T| {worst_sym:.2e} (relative)"
        );
    }
}

#[test]
fn generated_forward_dynamics_inverts_inverse_dynamics() {
    let params = RobotParams::agile_wrist();
    let mut rng = Rng::new(0x3A55_0003);
    for model in MODELS {
        let mut worst = 0.0_f64;
        for _ in 0..CASES {
            let s = regular_state(&mut rng);
            let tau = reference::inverse_dynamics(&params, &s, model)
                .unwrap_or_else(|e| panic!("{e}\n{s:?}"))
                .tau;
            let g = generated::forward_dynamics(&s.r, &s.w, &tau, model)
                .unwrap_or_else(|e| panic!("{e}\n{s:?}"));
            let f = reference::forward_dynamics(&params, &s.r, &s.w, &tau, model)
                .unwrap_or_else(|e| panic!("{e}\n{s:?}"));
            // Relative to the accelerations of the state (up to 20 rad/s^2 per Euler angle).
            let scale = s.e.amax().max(1.0);
            let err_ref = (g - f).amax() / scale;
            let err_e = (g - s.e).amax() / scale;
            assert!(
                err_ref <= TOL && err_e <= 1e-11,
                "{model:?}: generated e {g:?}, reference {f:?}, true {:?}\nstate: {s:?}",
                s.e
            );
            worst = worst.max(err_ref);
        }
        println!(
            "{model:?}: forward dynamics, worst relative difference to the reference {worst:.2e}"
        );
    }
}

#[test]
fn mass_matrix_errors_match_the_reference() {
    let params = RobotParams::agile_wrist();
    let mut rng = Rng::new(0x3A55_0004);
    // Over the whole rotation group, fast rates included: the same verdict.
    for _ in 0..5_000 {
        let r = rng.rotation();
        let w = Vector3::from(rng.triple(10.0));
        for model in MODELS {
            let g = generated::mass_matrix(&r, &w, model).map(|_| ());
            let f = reference::mass_matrix(&params, &r, &w, model).map(|_| ());
            assert_eq!(g, f, "{model:?} at R = {r}, w = {w}");
        }
    }
    // A leg singularity: the platform joint axis of leg A on its actuator axis (rho = 0).
    let v = common::a_3p(&params, 0).row(2).transpose();
    let z1 = common::a_10(&params, 0, 0.0).row(2).transpose();
    let r = nalgebra::Rotation3::rotation_between(&v, &z1)
        .expect("not opposite")
        .matrix()
        .transpose();
    for model in MODELS {
        let want = Err(ModelError::LegSingular {
            leg: agile_wrist::Leg::A,
        });
        assert_eq!(
            generated::mass_matrix(&r, &Vector3::zeros(), model).map(|_| ()),
            want
        );
        assert_eq!(
            reference::mass_matrix(&params, &r, &Vector3::zeros(), model).map(|_| ()),
            want
        );
    }
    // Bad inputs, in the reference's order.
    let id = Matrix3::identity();
    let nan = Vector3::new(0.0, f64::NAN, 0.0);
    assert_eq!(
        generated::mass_matrix(&id, &nan, DynamicModel::Complete).map(|_| ()),
        Err(ModelError::NonFinite { input: "w" })
    );
    assert_eq!(
        generated::forward_dynamics(&id, &Vector3::zeros(), &nan, DynamicModel::Complete),
        Err(ModelError::NonFinite { input: "tau" })
    );
    assert!(matches!(
        generated::mass_matrix(&(id * 2.0), &Vector3::zeros(), DynamicModel::Simplified),
        Err(ModelError::NotARotation { .. })
    ));
}

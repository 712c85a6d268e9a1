//! Power balance (docs/model.md section 9): the actuator powers add up to the rate of change of the
//! kinetic plus potential energy of all bodies of the model,
//! `sum_i tau_i omega10_i = d/dt (T + V)`.
//!
//! The energy is computed independently of the kinematics and dynamics of the
//! implementation: body rotations are rebuilt from the joint angles of the inverse kinematics
//! (docs/model.md section 3), body angular velocities come from finite differences of those rotation
//! matrices, body data from `RobotParams` (complete model: proximal, distal, platform;
//! simplified model: `simplified_proximal` in T1 of every leg and `simplified_platform` in
//! T_P). The virtual-work projection is exact for either set of bodies, so both models must
//! balance to rounding.
//!
//! Steps and tolerance: rotations are sampled at t + m h, m = -4..=4, h = 1e-3 s; the angular
//! velocity at t + k h (k = +-1, +-2) uses the 4th-order stencil over m = k-2..=k+2, and
//! dE/dt the same stencil over the energies at t + k h. Truncation errors are
//! `h^4 |f^(5)| / 30` = 3e-14 |f^(5)| (|f^(5)| is at most a few hundred here), rounding
//! errors `1.5 eps |E| / h` with |E| < 10 J, about 3e-12 W; with powers of order 1 W the
//! expected error is of order 1e-11 of the power scale (measured: at most 1e-10) and the
//! tolerance is 1e-8 of it.

mod common;

use agile_wrist::platform::euler_to_rotation;
use agile_wrist::reference::{bodies, inverse_dynamics, kinematics, BodyKind, DynamicModel};
use agile_wrist::trajectory::{EulerMotion, EulerState};
use agile_wrist::{Leg, RobotParams};
use common::{
    angular_velocity, d1_samples, kinetic_energy, max_abs_diff, model_bodies, model_rotations,
    platform_motion, potential_energy, quadratic_motion, robots, Rng, Worst,
};
use nalgebra::{Matrix3, Vector3};

const H: f64 = 1e-3;
const TOL: f64 = 1e-8;
const MODELS: [DynamicModel; 2] = [DynamicModel::Complete, DynamicModel::Simplified];

/// Body rotations of `model` at the platform orientation of `state`.
fn rotations_at(
    params: &RobotParams,
    model: DynamicModel,
    state: &EulerState,
) -> Vec<Matrix3<f64>> {
    model_rotations(params, model, &euler_to_rotation(state.alpha)).unwrap_or_else(|e| {
        panic!(
            "inverse kinematics failed at Euler angles {:?}: {e}",
            state.alpha
        )
    })
}

/// d/dt (T + V) at `t` for the Euler motion `motion`, by finite differences only.
fn energy_rate(
    params: &RobotParams,
    model: DynamicModel,
    motion: &dyn Fn(f64) -> EulerState,
    t: f64,
) -> f64 {
    let list = model_bodies(params, model);
    let g = Vector3::from(params.gravity);
    // rot[m + 4][b] = a_b0 at t + m h.
    let rot: Vec<Vec<Matrix3<f64>>> = (-4..=4)
        .map(|m| rotations_at(params, model, &motion(t + f64::from(m) * H)))
        .collect();
    let energy = |k: usize| -> f64 {
        // Energy at t + (k - 4) h, k in 2..=6.
        (0..list.len())
            .map(|b| {
                let a: [Matrix3<f64>; 5] = [0, 1, 2, 3, 4].map(|n| rot[k - 2 + n][b]);
                let w = angular_velocity(&a[2], &d1_samples(a, H));
                kinetic_energy(&list[b], &a[2], &w) + potential_energy(&list[b], &a[2], &g)
            })
            .sum()
    };
    d1_samples([2, 3, 4, 5, 6].map(energy), H)
}

/// Sum of the actuator powers of the implementation.
fn total_power(
    params: &RobotParams,
    model: DynamicModel,
    state: &EulerState,
    what: &str,
) -> (f64, f64) {
    let d = inverse_dynamics(params, &platform_motion(state), model)
        .unwrap_or_else(|e| panic!("inverse dynamics failed at {what}: {e}"));
    (d.power.sum(), d.power.abs().sum())
}

fn assert_balance_along_example_motion(model: DynamicModel) {
    let motion = EulerMotion::example();
    let euler = |s: f64| motion.euler(s);
    for (name, params) in robots() {
        let mut worst = Worst::new(format!("{name}, {model:?}: |sum p - dE/dt| / power scale"));
        let times: Vec<f64> = motion.times(200)[1..200].to_vec();
        let rows: Vec<(f64, f64, f64, f64)> = times
            .iter()
            .map(|&t| {
                let what = format!("{name}, {model:?}, t = {t}");
                let (p, p_abs) = total_power(&params, model, &euler(t), &what);
                (t, p, p_abs, energy_rate(&params, model, &euler, t))
            })
            .collect();
        // Scale: the largest total absolute power along the motion.
        let scale = rows.iter().map(|r| r.2).fold(0.0, f64::max);
        assert!(
            scale > 1e-3,
            "{name}, {model:?}: powers vanish along the motion (scale {scale})"
        );
        for (t, p, _, de_dt) in rows {
            let err = (p - de_dt).abs() / scale;
            let state = format!("{name}, {model:?}, example motion t = {t}");
            assert!(
                err <= TOL,
                "power balance fails at {state}: sum p_i = {p:.12e} W, d/dt (T + V) = {de_dt:.12e} W, \
                 error {:.3e} W = {err:.3e} of the power scale {scale:.3e} W",
                (p - de_dt).abs()
            );
            worst.record(err, state);
        }
        worst.report();
    }
}

#[test]
fn power_balance_holds_along_example_motion_complete_model() {
    assert_balance_along_example_motion(DynamicModel::Complete);
}

#[test]
fn power_balance_holds_along_example_motion_simplified_model() {
    assert_balance_along_example_motion(DynamicModel::Simplified);
}

#[test]
fn power_balance_holds_at_random_states() {
    // Random states (xi0, xi', xi'') with |xi0| <= 0.4, |xi'| <= 1.5, |xi''| <= 3; the scale
    // is the total absolute power of the state.
    for (name, params) in robots() {
        for model in MODELS {
            let mut worst = Worst::new(format!("{name}, {model:?}, random states"));
            let mut rng = Rng::new(0xb0a1);
            for n in 0..30 {
                let (xi0, v, a) = (rng.triple(0.4), rng.triple(1.5), rng.triple(3.0));
                let motion = quadratic_motion(xi0, v, a);
                let state = format!(
                    "{name}, {model:?}, random state {n}: xi = {xi0:?}, xi' = {v:?}, xi'' = {a:?}"
                );
                let (p, p_abs) = total_power(&params, model, &motion(0.0), &state);
                let de_dt = energy_rate(&params, model, &motion, 0.0);
                let scale = p_abs.max(1e-2);
                let err = (p - de_dt).abs() / scale;
                assert!(
                    err <= TOL,
                    "power balance fails at {state}: sum p_i = {p:.12e} W, d/dt (T + V) = {de_dt:.12e} W, \
                     relative error {err:.3e} (scale {scale:.3e} W)"
                );
                worst.record(err, state);
            }
            worst.report();
        }
    }
}

/// The kind of body `b` in the order of `common::model_bodies`.
fn expected_kind(model: DynamicModel, b: usize) -> BodyKind {
    let legs = match model {
        DynamicModel::Complete => 6,
        DynamicModel::Simplified => 3,
    };
    match b {
        b if b < 3 => BodyKind::Proximal(Leg::ALL[b]),
        b if b < legs => BodyKind::Distal(Leg::ALL[b - 3]),
        _ => BodyKind::Platform,
    }
}

#[test]
fn bodies_are_the_model_bodies_in_their_rebuilt_rotations() {
    // `reference::bodies` must list exactly the bodies of the model (by kind) with the
    // body data of `RobotParams`, rotations a_b0 rebuilt from the angles and w, e from finite differences in time (same analysis as
    // above; tolerance 1e-8 max(1, |value|)).
    let motion = EulerMotion::example();
    let euler = |s: f64| motion.euler(s);
    let mut worst = Worst::new("bodies(): rotation, w, e");
    for (name, params) in robots() {
        for model in MODELS {
            let expected = model_bodies(&params, model);
            for j in 1..=19 {
                let t = j as f64 * 0.05;
                let state = format!("{name}, {model:?}, t = {t}");
                let got: Vec<_> = [-2.0, -1.0, 0.0, 1.0, 2.0]
                    .map(|k| {
                        let kin = kinematics(&params, &platform_motion(&euler(t + k * H)))
                            .unwrap_or_else(|e| panic!("kinematics failed at {state}: {e}"));
                        bodies(&params, &kin, model)
                    })
                    .to_vec();
                let rot: Vec<Vec<Matrix3<f64>>> = [-2.0, -1.0, 0.0, 1.0, 2.0]
                    .map(|k| rotations_at(&params, model, &euler(t + k * H)))
                    .to_vec();
                assert_eq!(
                    got[2].len(),
                    expected.len(),
                    "{state}: bodies() returned {} bodies, the model has {}",
                    got[2].len(),
                    expected.len()
                );
                for (b, body) in expected.iter().enumerate() {
                    let kind = expected_kind(model, b);
                    let n = got[2]
                        .iter()
                        .position(|s| s.kind == kind)
                        .unwrap_or_else(|| {
                            panic!(
                                "{state}: bodies() has no {kind:?}; returned {:?}",
                                got[2].iter().map(|s| s.kind).collect::<Vec<_>>()
                            )
                        });
                    let s = &got[2][n];
                    assert_eq!(&s.body, body, "{state}, {kind:?}: body data differ");
                    let err = max_abs_diff(&s.rotation, &rot[2][b]);
                    assert!(
                        err < 1e-12,
                        "{state}, {kind:?}: rotation {:?}, rebuilt from the angles {:?}",
                        s.rotation,
                        rot[2][b]
                    );
                    let a: [Matrix3<f64>; 5] = [0, 1, 2, 3, 4].map(|m| rot[m][b]);
                    let w_fd = angular_velocity(&a[2], &d1_samples(a, H));
                    let e_fd = d1_samples([0, 1, 2, 3, 4].map(|m| got[m][n].w), H);
                    for (what, value, fd) in [("w", s.w, w_fd), ("e", s.e, e_fd)] {
                        let err = ((value - fd)
                            .abs()
                            .component_div(&fd.abs().map(|x| x.max(1.0))))
                        .max();
                        assert!(
                            err <= TOL,
                            "{state}, {kind:?}: {what} = {value:?}, finite difference {fd:?}, relative error {err:.3e}"
                        );
                        worst.record(err, format!("{state}, {kind:?} {what}"));
                    }
                }
            }
        }
    }
    worst.report();
}

/// The actuators' share of the power balance at `t`, by finite differences of the actuated
/// angles of the inverse kinematics alone: `d/dt (I_a omega10^2 / 2)` (the rotors' kinetic
/// energy) plus the friction's dissipation `f_v omega10^2 + f_c s(omega10) omega10`.
fn actuator_power(params: &RobotParams, motion: &dyn Fn(f64) -> EulerState, t: f64) -> f64 {
    let phi10 = |s: f64| -> Vector3<f64> {
        let r = euler_to_rotation(motion(s).alpha);
        let positions = agile_wrist::reference::inverse_kinematics(params, &r)
            .unwrap_or_else(|e| panic!("inverse kinematics failed at t = {s}: {e}"));
        Vector3::from_fn(|i, _| positions.legs[i].phi10)
    };
    // omega10 at t + k h, k = -2..=2, from the 4th-order stencil over phi10 at t + m h.
    let samples: Vec<Vector3<f64>> = (-4..=4).map(|m| phi10(t + f64::from(m) * H)).collect();
    let omega = |k: usize| d1_samples([0, 1, 2, 3, 4].map(|n| samples[k - 2 + n]), H);
    let omegas = [2, 3, 4, 5, 6].map(omega);
    (0..3)
        .map(|i| {
            let a = &params.actuators[i];
            let rotor = d1_samples(omegas.map(|w| 0.5 * a.inertia * w[i] * w[i]), H);
            let w = omegas[2][i];
            rotor + a.viscous * w * w + a.coulomb * a.smooth_sign(w) * w
        })
        .sum()
}

#[test]
fn power_balance_holds_with_per_leg_links_rotor_inertia_and_friction() {
    // sum p_i = d/dt (T + V + rotors' energy) + friction losses: an energy account that shares
    // nothing with the virtual-work projection or with how the actuator terms enter it.
    let params = common::varied_wrist();
    for model in MODELS {
        let mut worst = Worst::new(format!("varied wrist, {model:?}, random states"));
        let mut rng = Rng::new(0xf1c7);
        let mut dissipated = 0.0_f64;
        for n in 0..30 {
            let (xi0, v, a) = (rng.triple(0.4), rng.triple(1.5), rng.triple(3.0));
            let motion = quadratic_motion(xi0, v, a);
            let state = format!(
                "varied wrist, {model:?}, random state {n}: xi = {xi0:?}, xi' = {v:?}, xi'' = {a:?}"
            );
            let (p, p_abs) = total_power(&params, model, &motion(0.0), &state);
            let bodies = energy_rate(&params, model, &motion, 0.0);
            let actuators = actuator_power(&params, &motion, 0.0);
            dissipated = dissipated.max(actuators.abs());
            let scale = p_abs.max(1e-2);
            let err = (p - bodies - actuators).abs() / scale;
            assert!(
                err <= TOL,
                "power balance fails at {state}: sum p_i = {p:.12e} W, d/dt (T + V) = \
                 {bodies:.12e} W, actuators {actuators:.12e} W, relative error {err:.3e} \
                 (scale {scale:.3e} W)"
            );
            worst.record(err, state);
        }
        // The actuator terms matter: without them the balance would be off by this much.
        assert!(
            dissipated > 1e-3,
            "actuator power {dissipated:e} W is negligible"
        );
        worst.report();
    }
}

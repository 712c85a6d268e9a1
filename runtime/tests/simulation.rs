//! The simulation closes the loop with the inverse dynamics: torques computed by inverse
//! dynamics of the example motion (docs/model.md section 8) drive the forward simulation back
//! along that motion; the motors' work equals the change of kinetic plus potential energy to
//! the integrator's order; the simulation stops, keeping its states, where the motion leaves
//! the workspace.

mod common;

use std::convert::Infallible;

use agile_wrist::reference::{bodies, inverse_dynamics, kinematics, mass_matrix};
use agile_wrist::simulation::{simulate, simulate_each, Sample, SimulationError, State};
use agile_wrist::trajectory::EulerMotion;
use agile_wrist::{
    DynamicModel, Engine, GeneratedEngine, ModelError, PlatformMotion, ReferenceEngine, RobotParams,
};
use nalgebra::Vector3;

/// The reference engine of `params`, which these tests simulate.
fn reference(params: &RobotParams) -> ReferenceEngine {
    ReferenceEngine::new(params.clone())
}

/// Largest angle between the simulated attitudes and the example motion's, and the largest
/// error of the angular velocity.
fn deviation(motion: &EulerMotion, samples: &[Sample]) -> (f64, f64) {
    samples.iter().fold((0.0_f64, 0.0_f64), |(a, w), s| {
        let expected = motion.at(s.state.t);
        (
            a.max(s.state.attitude.angle_to(&expected.attitude())),
            w.max((s.state.w - expected.w).amax()),
        )
    })
}

#[test]
fn inverse_dynamics_torques_at_every_stage_reproduce_the_example_motion() {
    let motion = EulerMotion::example();
    for (name, params) in common::robots() {
        for model in [DynamicModel::Complete, DynamicModel::Simplified] {
            let mut controller =
                |s: &State| inverse_dynamics(&params, &motion.at(s.t), model).map(|d| d.tau);
            let samples = simulate(
                &reference(&params),
                model,
                State::home(0.0),
                1.0,
                1e-3,
                &mut controller,
            )
            .unwrap_or_else(|e| panic!("{name} {model:?}: {e}"));
            assert_eq!(samples.len(), 1001);
            assert_eq!(samples[1000].state.t, 1.0);
            let (angle, rate) = deviation(&motion, &samples);
            println!(
                "{name} {model:?}: largest attitude error {angle:.2e} rad, rate error {rate:.2e} \
                 rad/s over the second at dt = 1 ms"
            );
            assert!(angle < 1e-8, "{name} {model:?}: {angle:e} rad");
            // The actuated angles follow too (the inverse kinematics of the example motion).
            let phi10_expected = kinematics(&params, &motion.at(1.0))
                .expect("end of the motion")
                .positions
                .angles()
                .phi10;
            for (got, expected) in samples[1000].phi10.iter().zip(phi10_expected) {
                assert!((got - expected).abs() < 1e-8, "{got} {expected}");
            }
        }
    }
}

/// Kinetic plus potential energy of the bodies of `model` at `state` \[J\]: `T = 1/2 w^T M w`
/// with the mass matrix of `model` (the sum of the bodies' `1/2 w_b . J_b w_b`, since
/// `w_b = G_b w` and `M = sum G_b^T J_b G_b`), and `V = -sum m_b g . c_b` from the bodies.
fn energy(params: &RobotParams, model: DynamicModel, state: &State) -> f64 {
    let r = state.r();
    let m = mass_matrix(params, &r, &state.w, model)
        .expect("regular state")
        .m;
    let kinetic = 0.5 * state.w.dot(&(m * state.w));
    let kin = kinematics(params, &PlatformMotion::at_rest(r)).expect("regular state");
    let gravity = Vector3::from(params.gravity);
    let potential: f64 = bodies(params, &kin, model)
        .iter()
        .map(|b| -b.body.mass * gravity.dot(&b.com_world()))
        .sum();
    kinetic + potential
}

#[test]
fn kinetic_energy_from_the_mass_matrix_is_the_sum_over_the_bodies() {
    let params = RobotParams::non_orthogonal_wrist();
    let motion = PlatformMotion::from_euler([0.2, -0.1, 0.3], [0.5, -1.0, 0.7], [0.0; 3]);
    for model in [DynamicModel::Complete, DynamicModel::Simplified] {
        let m = mass_matrix(&params, &motion.r, &motion.w, model)
            .expect("regular")
            .m;
        let from_m = 0.5 * motion.w.dot(&(m * motion.w));
        let kin = kinematics(&params, &motion).expect("regular");
        let from_bodies: f64 = bodies(&params, &kin, model)
            .iter()
            .map(|b| 0.5 * b.w.dot(&(b.inertia_world() * b.w)))
            .sum();
        assert!(
            (from_m - from_bodies).abs() < 1e-15 * from_m.max(1.0),
            "{from_m} {from_bodies}"
        );
    }
}

/// Smooth, nonzero torques of a feedback controller: the platform's centre of mass is above
/// O, so the home pose is unstable; a PD law on the actuated angles (gains 10 N m/rad and
/// 0.5 N m s/rad) plus the holding torques of the home pose keep it near home, and slow
/// oscillations on top make it move.
fn wobbling_torques(
    params: &RobotParams,
    model: DynamicModel,
) -> impl FnMut(&State) -> Result<Vector3<f64>, ModelError> + '_ {
    let home = PlatformMotion::at_rest(nalgebra::Matrix3::identity());
    let hold = inverse_dynamics(params, &home, model).expect("home").tau;
    let phi10_home = Vector3::from(
        kinematics(params, &home)
            .expect("home")
            .positions
            .angles()
            .phi10,
    );
    move |s: &State| {
        let kin = kinematics(
            params,
            &PlatformMotion {
                r: s.r(),
                w: s.w,
                e: Vector3::zeros(),
            },
        )?;
        let phi10 = Vector3::from(kin.positions.angles().phi10);
        let omega10 = Vector3::from_fn(|i, _| kin.legs[i].omega.x);
        let t = s.t;
        let wobble = Vector3::new(
            1.0 * (5.0 * t).sin(),
            -0.7 * (3.0 * t + 0.5).sin(),
            0.8 * (7.0 * t).cos(),
        );
        Ok(hold - (phi10 - phi10_home) * 10.0 - omega10 * 0.5 + wobble)
    }
}

/// `work - (E(end) - E(start))` along a simulation of `duration` at step `dt`.
fn energy_balance_error(params: &RobotParams, model: DynamicModel, duration: f64, dt: f64) -> f64 {
    let mut torques = wobbling_torques(params, model);
    let samples = simulate(
        &reference(params),
        model,
        State::home(0.0),
        duration,
        dt,
        &mut torques,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let (first, last) = (&samples[0], &samples[samples.len() - 1]);
    last.work - (energy(params, model, &last.state) - energy(params, model, &first.state))
}

#[test]
fn the_motors_work_is_the_change_of_energy_to_fourth_order() {
    for (name, params) in common::robots() {
        for model in [DynamicModel::Complete, DynamicModel::Simplified] {
            let steps = [0.02, 0.01, 0.005, 0.0025];
            let errors: Vec<f64> = steps
                .iter()
                .map(|&dt| energy_balance_error(&params, model, 1.0, dt))
                .collect();
            let orders: Vec<f64> = errors
                .windows(2)
                .map(|e| (e[0] / e[1]).abs().log2())
                .collect();
            let shown: Vec<String> = errors.iter().map(|e| format!("{e:.3e}")).collect();
            println!("{name} {model:?}: energy balance errors {shown:?} J at dt = {steps:?} s, orders {orders:.2?}");
            for order in &orders {
                assert!(
                    (3.5..4.6).contains(order),
                    "{name} {model:?}: {errors:?} {orders:?}"
                );
            }
        }
    }
}

#[test]
fn a_motion_leaving_the_workspace_stops_with_the_states_computed_so_far() {
    let params = RobotParams::non_orthogonal_wrist();
    // A constant torque on motor A drives the platform towards the edge of its workspace.
    let mut push = |_: &State| Ok::<_, Infallible>(Vector3::new(1.5, 0.0, 0.0));
    let stopped = simulate(
        &reference(&params),
        DynamicModel::Complete,
        State::home(0.0),
        5.0,
        1e-3,
        &mut push,
    )
    .expect_err("the motion must leave the workspace");
    let n = stopped.samples.len();
    println!("stopped after {n} states: {stopped}");
    assert!(n > 10, "{stopped}");
    // Near the edge of the workspace (a leg singularity: the leg is stretched or folded) the
    // links' inertia grows like 1 / det Z^2 and the fixed step diverges; the diverging step is
    // refused before the states (at most 0.1 rad per step) get absurd.
    assert!(
        matches!(
            stopped.error,
            SimulationError::Model {
                source: ModelError::Unreachable { .. }
                    | ModelError::LegSingular { .. }
                    | ModelError::ParallelSingular,
                ..
            } | SimulationError::StepTooLarge { .. }
        ),
        "{stopped}"
    );
    for pair in stopped.samples.windows(2) {
        let turn = pair[0].state.attitude.angle_to(&pair[1].state.attitude);
        assert!(turn <= agile_wrist::simulation::MAX_STEP_ROTATION, "{turn}");
    }
    // The states are those of the uninterrupted simulation up to there.
    let last = stopped.samples[n - 1].state.t;
    let again = simulate(
        &reference(&params),
        DynamicModel::Complete,
        State::home(0.0),
        last,
        1e-3,
        &mut push,
    )
    .expect("up to the last kept state");
    assert_eq!(again.len(), n);
    let difference = again[n - 1]
        .state
        .attitude
        .angle_to(&stopped.samples[n - 1].state.attitude);
    println!("the same simulation up to t = {last} s ends {difference:e} rad away");
    assert!(difference < 1e-9, "{difference:e}");
    let message = stopped.to_string();
    assert!(message.contains(&format!("{n} states kept")), "{message}");
}

#[test]
fn bad_steps_and_times_are_refused_before_anything_is_computed() {
    let params = RobotParams::agile_wrist();
    let mut none = |_: &State| Ok::<_, Infallible>(Vector3::zeros());
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let e = simulate(
            &reference(&params),
            DynamicModel::Complete,
            State::home(0.0),
            1.0,
            dt,
            &mut none,
        )
        .expect_err("bad dt");
        assert!(matches!(e.error, SimulationError::BadStep { .. }), "{e}");
        assert!(e.samples.is_empty());
    }
    for end in [0.0, -1.0, f64::NAN] {
        let e = simulate(
            &reference(&params),
            DynamicModel::Complete,
            State::home(0.0),
            end,
            1e-3,
            &mut none,
        )
        .expect_err("bad end");
        assert!(matches!(e.error, SimulationError::BadTimes { .. }), "{e}");
    }
    let e = simulate(
        &reference(&params),
        DynamicModel::Complete,
        State::home(0.0),
        1e6,
        1e-3,
        &mut none,
    )
    .expect_err("too many steps");
    assert!(
        matches!(e.error, SimulationError::TooManySteps { .. }),
        "{e}"
    );
    let mut nan = |_: &State| Ok::<_, Infallible>(Vector3::new(f64::NAN, 0.0, 0.0));
    let e = simulate(
        &reference(&params),
        DynamicModel::Complete,
        State::home(0.0),
        1.0,
        1e-3,
        &mut nan,
    )
    .expect_err("NaN torques");
    assert!(
        matches!(e.error, SimulationError::NonFiniteTorques { t, .. } if t == 0.0),
        "{e}"
    );
    assert_eq!(e.samples.len(), 1, "the initial state is kept");
}

#[test]
fn the_streamed_simulation_hands_over_the_states_of_simulate_and_stops_when_asked() {
    let params = RobotParams::non_orthogonal_wrist();
    let mut push = |_: &State| Ok::<_, Infallible>(Vector3::new(1.5, 0.0, 0.0));
    let stopped = simulate(
        &reference(&params),
        DynamicModel::Complete,
        State::home(0.0),
        5.0,
        1e-3,
        &mut push,
    )
    .expect_err("the motion must leave the workspace");
    let mut streamed = Vec::new();
    let outcome = simulate_each(
        &reference(&params),
        DynamicModel::Complete,
        State::home(0.0),
        5.0,
        1e-3,
        &mut push,
        |s| {
            streamed.push(*s);
            Ok::<(), Infallible>(())
        },
    );
    assert_eq!(outcome, Ok(Err(stopped.error.clone())));
    assert_eq!(streamed, stopped.samples);
    // The sink's error stops the simulation at once and is returned as it is.
    let mut count = 0;
    let outcome = simulate_each(
        &reference(&params),
        DynamicModel::Complete,
        State::home(0.0),
        5.0,
        1e-3,
        &mut push,
        |_| {
            count += 1;
            if count == 7 {
                Err("full disk")
            } else {
                Ok(())
            }
        },
    );
    assert_eq!(outcome, Err("full disk"));
    assert_eq!(count, 7);
}

#[test]
fn overflows_and_times_too_coarse_for_the_step_are_named_for_what_they_are() {
    let params = RobotParams::agile_wrist();
    let model = DynamicModel::Complete;
    let mut none = |_: &State| Ok::<_, Infallible>(Vector3::zeros());
    // Near 1e15 s consecutive f64 times are 0.125 s apart: 1 ms steps cannot be represented.
    let e = simulate(
        &reference(&params),
        model,
        State::home(1e15),
        1e15 + 1.0,
        1e-3,
        &mut none,
    )
    .expect_err("steps finer than the f64 spacing");
    assert!(
        matches!(
            e.error,
            SimulationError::UnrepresentableSteps { resolution, step, .. }
                if resolution == 0.125 && step == 1e-3
        ),
        "{e}"
    );
    assert!(e.samples.is_empty());
    // At 1e6 s the spacing is 1.2e-10 s: 1 ms steps are fine.
    let late = simulate(
        &reference(&params),
        model,
        State::home(1e6),
        1e6 + 0.01,
        1e-3,
        &mut none,
    )
    .expect("representable steps");
    assert_eq!(late.len(), 11);
    // A rate beyond MAX_RATE is an overflow of the kinematics, not a singularity.
    let fast = State {
        w: Vector3::new(0.0, 1e150, 0.0),
        ..State::home(0.0)
    };
    let e = simulate(&reference(&params), model, fast, 1.0, 1e-3, &mut none).expect_err("too fast");
    assert_eq!(
        e.error,
        SimulationError::Overflow {
            t: 0.0,
            rate: 1e150,
            tau: None
        }
    );
    assert!(e.to_string().contains("reached 1e150 rad/s"), "{e}");
    // Torques whose acceleration overflows are named.
    let tau = Vector3::new(1e308, 0.0, 0.0);
    let mut huge = |_: &State| Ok::<_, Infallible>(tau);
    let e = simulate(
        &reference(&params),
        model,
        State::home(0.0),
        1.0,
        1e-3,
        &mut huge,
    )
    .expect_err("overflowing torques");
    assert!(
        matches!(e.error, SimulationError::Overflow { tau: Some(t), .. } if t == tau),
        "{e}"
    );
    assert!(!e.to_string().contains("singularity"), "{e}");
}

/// Largest attitude angle \[rad\] and angular-velocity difference \[rad/s\] allowed between
/// the two engines' simulations of the example motion (1 s, 1000 steps), and for the
/// actuated angles \[rad\] and the work \[J\]: each evaluation agrees to 1e-12 relative;
/// measured along the whole second, 2.5e-15 rad and 1.2e-14 rad/s (complete model), so the
/// bound leaves a margin of about 100.
const ENGINE_STATE_TOLERANCE: f64 = 1e-12;

#[test]
fn both_engines_simulate_the_example_motion_alike() {
    let motion = EulerMotion::example();
    let engines: [&dyn Engine; 2] = [&reference(&RobotParams::agile_wrist()), &GeneratedEngine];
    for model in [DynamicModel::Complete, DynamicModel::Simplified] {
        let [slow, fast] = engines.map(|engine| {
            let mut controller = |s: &State| {
                engine
                    .inverse_dynamics(&motion.at(s.t), model)
                    .map(|d| d.tau)
            };
            simulate(engine, model, State::home(0.0), 1.0, 1e-3, &mut controller)
                .unwrap_or_else(|e| panic!("{} {model:?}: {e}", engine.name()))
        });
        assert_eq!(slow.len(), fast.len());
        let (mut angle, mut rate, mut phi, mut work) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
        for (a, b) in slow.iter().zip(&fast) {
            assert_eq!(a.state.t, b.state.t);
            angle = angle.max(a.state.attitude.angle_to(&b.state.attitude));
            rate = rate.max((a.state.w - b.state.w).amax());
            phi = phi.max((Vector3::from(a.phi10) - Vector3::from(b.phi10)).amax());
            work = work.max((a.work - b.work).abs());
        }
        println!(
            "{model:?}: generated vs reference simulation: attitude {angle:.2e} rad, rate \
             {rate:.2e} rad/s, phi10 {phi:.2e} rad, work {work:.2e} J"
        );
        for (what, value) in [
            ("attitude", angle),
            ("rate", rate),
            ("phi10", phi),
            ("work", work),
        ] {
            assert!(
                value <= ENGINE_STATE_TOLERANCE,
                "{model:?} {what}: {value:e}"
            );
        }
    }
}

//! Accuracy of the `f32` generated code (`agile_wrist_generated::f32`) against the `f64`
//! reference implementation: the figures of BENCHMARKS.md's "f32 accuracy" section (written to
//! a table by the `f32-accuracy` program, read by `cargo xtask report`) and of the test
//! `conformance/tests/f32_accuracy.rs`.
//!
//! Each state is evaluated by the reference in `f64`; the `f32` code gets the same state
//! rounded to `f32` (R, w, e each `as f32`), so the errors include the rounding of the inputs,
//! as on a target that holds its state in `f32`. Errors:
//!
//! - angles (the nine joint angles of `inverse_kinematics`): the largest absolute difference
//!   \[rad\], wrapped into (-pi, pi];
//! - rates and accelerations (`kinematics`): the largest difference relative to the largest
//!   magnitude of the same quantity over the three legs in that state;
//! - torques (`inverse_dynamics_complete`, `_simplified`): the largest difference relative to
//!   the torque scale of the state, max_i |tau_i| of the reference.

use std::f64::consts::PI;

use agile_wrist::generated::row_major;
use agile_wrist::reference;
use agile_wrist::trajectory::EulerMotion;
use agile_wrist::{DynamicModel, PlatformMotion, RobotParams};
use agile_wrist_generated::f32 as single;
pub use xtask::report::inputs::f32_accuracy::{F32Accuracy, F32Errors};

/// Instants of the example motion measured (`EulerMotion::example().sample(999)`).
pub const EXAMPLE_INSTANTS: usize = 1000;
/// Random regular states measured.
pub const RANDOM_STATES: usize = 10_000;
/// Seed of the random states.
pub const RANDOM_SEED: u64 = 0x00f3_2acc;
/// States of the tail measurement behind the bounds ([`tail`]).
pub const TAIL_STATES: usize = 10_000_000;
/// Its seed (another sequence than the report's [`RANDOM_SEED`]).
pub const TAIL_SEED: u64 = 0x7a11_f32e;

/// Measures the example motion and the random states, with the recorded tail ([`TAIL`]) and
/// the [`bounds`] beside them: the whole table of BENCHMARKS.md's section.
pub fn measure() -> F32Accuracy {
    let [angle_abs, rate_rel, tau_complete_rel, tau_simplified_rel] = TAIL;
    F32Accuracy {
        example: errors(&example_states()),
        random: errors(&random_states(RANDOM_STATES, RANDOM_SEED)),
        tail: F32Errors {
            states: TAIL_STATES,
            angle_abs,
            rate_rel,
            tau_complete_rel,
            tau_simplified_rel,
        },
        bounds: bounds(),
    }
}

/// The example motion at [`EXAMPLE_INSTANTS`] instants.
pub fn example_states() -> Vec<PlatformMotion> {
    EulerMotion::example()
        .sample(EXAMPLE_INSTANTS - 1)
        .into_iter()
        .map(|(_, m)| m)
        .collect()
}

/// `n` random states with Euler angles within +-0.5 rad, Euler rates within +-2 rad/s and
/// accelerations within +-20 rad/s^2 (the ranges of the generated-vs-reference tests), each
/// regular for the reference (a candidate with an error is drawn again), from the project's one
/// seeded generator (`rand`'s `StdRng`).
pub fn random_states(n: usize, seed: u64) -> Vec<PlatformMotion> {
    let mut states = Vec::with_capacity(n);
    let mut source = RandomStates::new(seed);
    while states.len() < n {
        states.push(source.next_state());
    }
    states
}

/// The random regular states of [`random_states`], drawn one at a time (the same sequence
/// for the same seed), so that millions can be measured without holding them.
pub struct RandomStates {
    rng: rand::rngs::StdRng,
    params: RobotParams,
}

impl RandomStates {
    /// The generator of seed `seed`.
    pub fn new(seed: u64) -> Self {
        use rand::SeedableRng;
        Self {
            rng: rand::rngs::StdRng::seed_from_u64(seed),
            params: RobotParams::agile_wrist(),
        }
    }

    /// The next regular state.
    pub fn next_state(&mut self) -> PlatformMotion {
        use rand::RngExt;
        loop {
            let mut triple = |half: f64| [(); 3].map(|()| self.rng.random_range(-half..half));
            let m = PlatformMotion::from_euler(triple(0.5), triple(2.0), triple(20.0));
            let params = &self.params;
            let regular = reference::kinematics(params, &m).is_ok()
                && reference::inverse_dynamics(params, &m, DynamicModel::Complete).is_ok()
                && reference::inverse_dynamics(params, &m, DynamicModel::Simplified).is_ok();
            if regular {
                return m;
            }
        }
    }
}

/// The largest errors over the first `n` states of [`RandomStates`] of `seed`, evaluated in
/// batches of 10^4 (memory independent of `n`), with the state where each figure of
/// `F32Errors::figures` is largest: the tail measurement behind the bounds below.
pub fn tail(n: usize, seed: u64) -> (F32Errors, [Option<PlatformMotion>; 4]) {
    let mut source = RandomStates::new(seed);
    let mut worst = F32Errors::default();
    let mut at: [Option<PlatformMotion>; 4] = [None; 4];
    let mut done = 0;
    while done < n {
        let batch: Vec<PlatformMotion> = (0..(n - done).min(10_000))
            .map(|_| source.next_state())
            .collect();
        for m in &batch {
            let e = errors(std::slice::from_ref(m));
            let mut figures = worst.figures();
            for (k, (figure, new)) in figures.iter_mut().zip(e.figures()).enumerate() {
                if new > *figure {
                    *figure = new;
                    at[k] = Some(*m);
                }
            }
            worst = F32Errors {
                states: 0,
                angle_abs: figures[0],
                rate_rel: figures[1],
                tau_complete_rel: figures[2],
                tau_simplified_rel: figures[3],
            };
        }
        done += batch.len();
    }
    worst.states = done;
    (worst, at)
}

/// The state as the `f32` code takes it: R row-major, w, e, each rounded to `f32`.
pub fn single_inputs(m: &PlatformMotion) -> ([f32; 9], [f32; 3], [f32; 3]) {
    let r = row_major(&m.r).map(|x| x as f32);
    let w: [f64; 3] = m.w.into();
    let e: [f64; 3] = m.e.into();
    (r, w.map(|x| x as f32), e.map(|x| x as f32))
}

/// Difference of two angles wrapped into (-pi, pi].
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    if d > PI {
        d - 2.0 * PI
    } else {
        d
    }
}

/// Largest `|single - reference| / max |reference|` over a group of three; the absolute
/// difference when the reference group is exactly zero (at rest), so that nothing is divided
/// by zero and dropped as NaN.
fn group_rel(single: [f32; 3], reference: [f64; 3]) -> f64 {
    let scale = reference.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let scale = if scale == 0.0 { 1.0 } else { scale };
    (0..3).fold(0.0_f64, |m, i| {
        m.max((f64::from(single[i]) - reference[i]).abs() / scale)
    })
}

/// The largest errors over `states`.
///
/// # Panics
/// If the reference fails at one of them (pass regular states).
pub fn errors(states: &[PlatformMotion]) -> F32Errors {
    let params = RobotParams::agile_wrist();
    let mut out = F32Errors {
        states: states.len(),
        ..F32Errors::default()
    };
    for m in states {
        let (r, w, e) = single_inputs(m);
        let angles = reference::inverse_kinematics(&params, &m.r)
            .expect("regular state")
            .angles();
        let ik = single::inverse_kinematics(&r);
        for (s, d) in [
            (ik.phi10, angles.phi10),
            (ik.phi21, angles.phi21),
            (ik.phi32, angles.phi32),
        ] {
            for leg in 0..3 {
                let diff = angle_diff(f64::from(s[leg]), d[leg]).abs();
                out.angle_abs = out.angle_abs.max(diff);
            }
        }
        let k = reference::kinematics(&params, m)
            .expect("regular state")
            .joints();
        let ks = single::kinematics(&r, &w, &e);
        for (s, d) in [
            (ks.omega10, k.omega[0]),
            (ks.omega21, k.omega[1]),
            (ks.omega32, k.omega[2]),
            (ks.epsilon10, k.epsilon[0]),
            (ks.epsilon21, k.epsilon[1]),
            (ks.epsilon32, k.epsilon[2]),
        ] {
            out.rate_rel = out.rate_rel.max(group_rel(s, d));
        }
        for (model, slot) in [
            (DynamicModel::Complete, &mut out.tau_complete_rel),
            (DynamicModel::Simplified, &mut out.tau_simplified_rel),
        ] {
            let d = reference::inverse_dynamics(&params, m, model).expect("regular state");
            let s = match model {
                DynamicModel::Complete => single::inverse_dynamics_complete(&r, &w, &e),
                DynamicModel::Simplified => single::inverse_dynamics_simplified(&r, &w, &e),
            };
            *slot = slot.max(group_rel(s.tau, d.tau.into()));
        }
    }
    out
}

/// The tail measurement behind the bounds, recorded: the largest errors over the
/// [`TAIL_STATES`] = 10^7 random regular states of [`TAIL_SEED`] (the order of
/// `F32Errors::figures`: angle, rates, complete torques, simplified torques), measured on
/// 2026-12-20 in a release build; `cargo test --release -p agile-wrist-conformance --test
/// f32_accuracy -- --ignored --nocapture` measures them again and checks them against the
/// bounds.
///
/// The relative torque errors have a long tail: 5.6e-6 (complete) over the first 10^5 of
/// these states, 2.9e-5 over 10^7; a seed of another tester found 1.17e-5 over 10^6. The
/// largest come from states where the three torques nearly cancel: at the worst complete
/// state max |tau| is 6.1e-3 N m against about 1 N m along a smooth motion, so the absolute
/// error there is 1.8e-7 N m. The angles (3.7e-7 rad, a few ulps of `f32` near pi) have no
/// such tail.
pub const TAIL: [f64; 4] = [3.66e-7, 4.89e-6, 2.93e-5, 1.99e-5];

/// Bound on the absolute error of an angle \[rad\]: about 4x the largest over 10^7 states
/// (3.7e-7, [`TAIL`]); 10^4 random states give 3.0e-7 and the example motion 2.4e-7.
pub const ANGLE_BOUND: f64 = 1.5e-6;
/// Bound on the relative error of a joint rate or acceleration: about 2x the largest over
/// 10^7 states (4.9e-6, [`TAIL`]); 10^4 random states give 5.7e-7 and the example motion
/// 1.2e-6.
pub const RATE_BOUND: f64 = 1e-5;
/// Bound on a torque's error relative to max |tau| of its state, both models: about 2x the
/// largest over 10^7 states (2.9e-5, complete model, [`TAIL`]); 10^4 random states give
/// 2.5e-6 and the example motion 5.5e-7.
pub const TORQUE_BOUND: f64 = 6e-5;

/// The bounds in the order of `F32Errors::figures`: angle, rates, torques (both models).
pub fn bounds() -> [f64; 4] {
    [ANGLE_BOUND, RATE_BOUND, TORQUE_BOUND, TORQUE_BOUND]
}

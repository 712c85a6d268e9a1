//! Accuracy of the `f32` generated code (`agile_wrist_generated::f32`) against the `f64`
//! reference implementation: the figures of BENCHMARKS.md's "f32 accuracy" section and of the
//! test `xtask/tests/f32_accuracy.rs`.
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

/// Instants of the example motion measured (`EulerMotion::example().sample(999)`).
pub const EXAMPLE_INSTANTS: usize = 1000;
/// Random regular states measured.
pub const RANDOM_STATES: usize = 10_000;
/// Seed of the random states.
pub const RANDOM_SEED: u64 = 0x00f3_2acc;

/// The largest errors over a set of states.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct F32Errors {
    /// States evaluated (every one regular for the reference).
    pub states: usize,
    /// Largest absolute error of a joint angle \[rad\].
    pub angle_abs: f64,
    /// Largest relative error of a joint rate or acceleration (relative to its group).
    pub rate_rel: f64,
    /// Largest error of a torque of the complete model relative to max |tau|.
    pub tau_complete_rel: f64,
    /// The same for the simplified model.
    pub tau_simplified_rel: f64,
}

/// The measurement of BENCHMARKS.md: the example motion and the random states.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct F32Accuracy {
    /// Over the example motion.
    pub example: F32Errors,
    /// Over [`RANDOM_STATES`] random regular states.
    pub random: F32Errors,
}

/// Measures both sets.
pub fn measure() -> F32Accuracy {
    F32Accuracy {
        example: errors(&example_states()),
        random: errors(&random_states(RANDOM_STATES, RANDOM_SEED)),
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
    use rand::{RngExt, SeedableRng};
    let params = RobotParams::agile_wrist();
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let mut triple = |half: f64| [(); 3].map(|()| rng.random_range(-half..half));
    let mut states = Vec::with_capacity(n);
    while states.len() < n {
        let m = PlatformMotion::from_euler(triple(0.5), triple(2.0), triple(20.0));
        let regular = reference::kinematics(&params, &m).is_ok()
            && reference::inverse_dynamics(&params, &m, DynamicModel::Complete).is_ok()
            && reference::inverse_dynamics(&params, &m, DynamicModel::Simplified).is_ok();
        if regular {
            states.push(m);
        }
    }
    states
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

/// Bound on the absolute error of an angle \[rad\]: measured 3.4e-7 (random states) and 3.1e-7
/// (example motion), about 3 units in the last place of an `f32` near pi; the bound leaves a
/// margin of 4.
pub const ANGLE_BOUND: f64 = 1.5e-6;
/// Bound on the relative error of a joint rate or acceleration: measured 1.2e-6 (example
/// motion) and 5.8e-7 (random states); margin 4.
pub const RATE_BOUND: f64 = 5e-6;
/// Bound on a torque's error relative to max |tau| of its state: measured 2.5e-6 (simplified,
/// random states), 1.7e-6 (complete, random states) and 5.5e-7 (example motion); margin 4.
pub const TORQUE_BOUND: f64 = 1e-5;

/// The bounds in the order of [`F32Errors`]' figures: angle, rates, torques (both models).
pub fn bounds() -> [f64; 4] {
    [ANGLE_BOUND, RATE_BOUND, TORQUE_BOUND, TORQUE_BOUND]
}

impl F32Errors {
    /// The figures in the order of [`bounds`].
    pub fn figures(&self) -> [f64; 4] {
        [
            self.angle_abs,
            self.rate_rel,
            self.tau_complete_rel,
            self.tau_simplified_rel,
        ]
    }
}

/// The BENCHMARKS.md section "f32 accuracy" for `a`.
pub fn render_section(a: &F32Accuracy) -> String {
    let mut md = String::from("## f32 accuracy\n\n");
    md.push_str(
        "Largest error of the `f32` generated code (`agile_wrist_generated::f32`, feature `f32`; \
         constants rounded once from `f64` at generation, `f32` arithmetic throughout) against \
         the `f64` reference, the state rounded to `f32` on input (computed when the report is \
         written, `xtask::f32_accuracy`):\n\n",
    );
    md.push_str(
        "| states | count | angles, absolute [rad] | joint rates and accelerations, relative | \
         torques, complete, relative to max abs(tau) | torques, simplified, relative to max abs(tau) |\n\
         |---|--:|--:|--:|--:|--:|\n",
    );
    let row = |md: &mut String, name: &str, e: &F32Errors| {
        let cells: Vec<String> = e.figures().iter().map(|x| format!("{x:.1e}")).collect();
        md.push_str(&format!(
            "| {name} | {} | {} |\n",
            e.states,
            cells.join(" | ")
        ));
    };
    row(&mut md, "example motion", &a.example);
    row(
        &mut md,
        "random regular states (Euler angles within +-0.5 rad, rates within +-2 rad/s, accelerations within +-20 rad/s^2)",
        &a.random,
    );
    let b: Vec<String> = bounds().iter().map(|x| format!("{x:.1e}")).collect();
    md.push_str(&format!(
        "| bound of the test `xtask/tests/f32_accuracy.rs` (about 4x the largest measured) | - | {} |\n\n",
        b.join(" | ")
    ));
    md.push_str(
        "Relative errors of rates and accelerations are taken against the largest magnitude of \
         the same quantity over the three legs, torque errors against the largest torque of the \
         state. The C backend in `f32` (`agile-wrist codegen --lang c --precision f32`) computes \
         the same operations in the same order and is tested against the same bounds.\n\n",
    );
    md
}

//! Time per call of every entry point: the raw generated function against the reference
//! implementation, on the same batch of 1,024 random reachable states, one criterion group per
//! entry point of the generated manifest (`for_each_entry_point!`), ids `generated` and
//! `reference`.
//!
//! The generated side is driven by the manifest, so a new entry point is timed without editing
//! this file (an argument with a new name needs a field in [`Inputs`]). The reference side is
//! one independent implementation per entry point ([`reference_call`]); an entry point without
//! one gets its `generated` time only (the report prints `-` for the reference).
//!
//! For `direct_kinematics_track` the actuated angles are those of each state and the guess is
//! the state's orientation turned by 1e-3 rad (a 1 kHz control loop at 1 rad/s); the
//! reference is the complete direct kinematics (`reference::direct_kinematics`, every
//! assembly, sorted by the distance to the guess), which is what a tracker replaces. For
//! `gravity_torques` the reference is the complete inverse dynamics at w = e = 0.
//!
//! Run with `cargo bench --bench entry_points`; times are per call (see `common`).

mod common;

use agile_wrist::generated::row_major;
use agile_wrist::platform::euler_to_rotation;
use agile_wrist::reference::{self, DynamicModel};
use agile_wrist::{PlatformMotion, RobotParams};
use agile_wrist_generated as gen;
use criterion::{criterion_group, criterion_main, BenchmarkGroup, Criterion};
use nalgebra::{UnitQuaternion, Vector3};

use common::{batch, group, per_call, State};

/// The inputs of every entry point at one state, one field per argument name of the manifest,
/// converted before timing, with what the reference takes.
struct Inputs {
    /// The state (its motion for the reference).
    state: State,
    r: [f64; 9],
    w: [f64; 3],
    e: [f64; 3],
    /// The actuated angles of the state (its inverse kinematics).
    phi10: [f64; 3],
    /// The state's orientation turned by 1e-3 rad, row-major.
    r_guess: [f64; 9],
    /// The same guess as the reference's `near` attitude.
    near: UnitQuaternion<f64>,
}

impl Inputs {
    fn new(state: &State) -> Self {
        let guess = euler_to_rotation([6e-4, -5e-4, 6e-4]) * state.motion.r;
        Self {
            state: *state,
            r: state.r,
            w: state.w,
            e: state.e,
            phi10: gen::inverse_kinematics(&state.r).phi10,
            r_guess: row_major(&guess),
            near: UnitQuaternion::from_matrix(&guess.transpose()),
        }
    }
}

type Group<'c> = BenchmarkGroup<'c, criterion::measurement::WallTime>;

/// Times the reference implementation of entry point `name` as id `reference` of `g`; false
/// when it has none.
fn reference_call(g: &mut Group<'_>, name: &str, params: &RobotParams, inputs: &[Inputs]) -> bool {
    match name {
        "inverse_kinematics" => per_call(g, "reference", inputs, |s| {
            reference::inverse_kinematics(params, &s.state.motion.r)
        }),
        "kinematics" => per_call(g, "reference", inputs, |s| {
            reference::kinematics(params, &s.state.motion)
        }),
        "inverse_dynamics_complete" => per_call(g, "reference", inputs, |s| {
            reference::inverse_dynamics(params, &s.state.motion, DynamicModel::Complete)
        }),
        "inverse_dynamics_simplified" => per_call(g, "reference", inputs, |s| {
            reference::inverse_dynamics(params, &s.state.motion, DynamicModel::Simplified)
        }),
        "jacobian" => per_call(g, "reference", inputs, |s| {
            reference::jacobian(params, &s.state.motion.r)
        }),
        "mass_matrix_complete" => per_call(g, "reference", inputs, |s| {
            let m = &s.state.motion;
            reference::mass_matrix(params, &m.r, &m.w, DynamicModel::Complete)
        }),
        "mass_matrix_simplified" => per_call(g, "reference", inputs, |s| {
            let m = &s.state.motion;
            reference::mass_matrix(params, &m.r, &m.w, DynamicModel::Simplified)
        }),
        "direct_kinematics_track" => per_call(g, "reference", inputs, |s| {
            reference::direct_kinematics(params, s.phi10, Some(&s.near))
        }),
        // Holding torques at rest: the complete inverse dynamics at w = e = 0.
        "gravity_torques" => {
            let at_rest: Vec<PlatformMotion> = inputs
                .iter()
                .map(|s| PlatformMotion {
                    w: Vector3::zeros(),
                    e: Vector3::zeros(),
                    ..s.state.motion
                })
                .collect();
            per_call(g, "reference", &at_rest, |m| {
                reference::inverse_dynamics(params, m, DynamicModel::Complete)
            });
        }
        // The reference builds each of the 72 columns from a one-parameter mechanism; for
        // the base regressor it picks the base columns.
        "regressor" => per_call(g, "reference", inputs, |s| {
            reference::regressor(params, &s.state.motion)
        }),
        "regressor_base" => {
            let all = agile_wrist::params::standard::standard_parameters();
            let base: Vec<usize> = gen::BASE_PARAMETER_NAMES
                .iter()
                .map(|n| {
                    all.iter()
                        .position(|p| p.name() == *n)
                        .expect("a standard name")
                })
                .collect();
            per_call(g, "reference", inputs, |s| {
                reference::regressor(params, &s.state.motion).map(|y| y.select_columns(&base))
            });
        }
        _ => return false,
    }
    true
}

/// The callback of the generated manifest: a group per entry point, the generated function
/// over the inputs, then its reference.
macro_rules! time_every_entry_point {
    (
        { $c:ident, $params:ident, $inputs:ident } $real:ident; [$($type:ident),+];
        $(($name:ident, $batch:ident, $out:ident, [$($arg:ident: $len:literal),+]))+
    ) => {$({
        let name = stringify!($name);
        let mut g = group($c, name);
        per_call(&mut g, "generated", &$inputs, |s| gen::$name($(&s.$arg),+));
        if !reference_call(&mut g, name, &$params, &$inputs) {
            eprintln!("{name}: no reference implementation, timed generated only");
        }
        g.finish();
    })+};
}

fn entry_points(c: &mut Criterion) {
    let params = RobotParams::agile_wrist();
    let inputs: Vec<Inputs> = batch().iter().map(Inputs::new).collect();
    gen::for_each_entry_point!(time_every_entry_point { c, params, inputs });
}

criterion_group! {
    name = benches;
    config = common::config();
    targets = entry_points
}
criterion_main!(benches);

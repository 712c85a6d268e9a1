//! Time per call of every entry point: the raw generated function against the reference
//! implementation, on the same batch of 1,024 random reachable states, one criterion group per
//! entry point (`inverse_kinematics`, `kinematics`, `inverse_dynamics_complete`,
//! `inverse_dynamics_simplified`, `jacobian`, `mass_matrix_complete`,
//! `mass_matrix_simplified`, `gravity_torques`, `regressor`, `regressor_base`,
//! `direct_kinematics_track`), ids `generated`
//! and `reference`.
//!
//! For `direct_kinematics_track` the actuated angles are those of each state and the guess is
//! the state's orientation turned by 1e-3 rad (a 1 kHz control loop at 1 rad/s); the
//! reference is the complete direct kinematics (`reference::direct_kinematics`, every
//! assembly, sorted by the distance to the guess), which is what a tracker replaces.
//!
//! Run with `cargo bench --bench entry_points`; times are per call (see `common`).

mod common;

use agile_wrist::generated::row_major;
use agile_wrist::platform::euler_to_rotation;
use agile_wrist::reference::{self, DynamicModel};
use agile_wrist::{PlatformMotion, RobotParams};
use agile_wrist_generated as gen;
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{UnitQuaternion, Vector3};

use common::{batch, group, per_call};

fn entry_points(c: &mut Criterion) {
    let params = RobotParams::agile_wrist();
    let states = batch();

    let mut g = group(c, "inverse_kinematics");
    per_call(&mut g, "generated", &states, |s| {
        gen::inverse_kinematics(&s.r)
    });
    per_call(&mut g, "reference", &states, |s| {
        reference::inverse_kinematics(&params, &s.motion.r)
    });
    g.finish();

    let mut g = group(c, "kinematics");
    per_call(&mut g, "generated", &states, |s| {
        gen::kinematics(&s.r, &s.w, &s.e)
    });
    per_call(&mut g, "reference", &states, |s| {
        reference::kinematics(&params, &s.motion)
    });
    g.finish();

    let mut g = group(c, "inverse_dynamics_complete");
    per_call(&mut g, "generated", &states, |s| {
        gen::inverse_dynamics_complete(&s.r, &s.w, &s.e)
    });
    per_call(&mut g, "reference", &states, |s| {
        reference::inverse_dynamics(&params, &s.motion, DynamicModel::Complete)
    });
    g.finish();

    let mut g = group(c, "inverse_dynamics_simplified");
    per_call(&mut g, "generated", &states, |s| {
        gen::inverse_dynamics_simplified(&s.r, &s.w, &s.e)
    });
    per_call(&mut g, "reference", &states, |s| {
        reference::inverse_dynamics(&params, &s.motion, DynamicModel::Simplified)
    });
    g.finish();

    let mut g = group(c, "jacobian");
    per_call(&mut g, "generated", &states, |s| gen::jacobian(&s.r));
    per_call(&mut g, "reference", &states, |s| {
        reference::jacobian(&params, &s.motion.r)
    });
    g.finish();

    for (name, model) in [
        ("mass_matrix_complete", DynamicModel::Complete),
        ("mass_matrix_simplified", DynamicModel::Simplified),
    ] {
        let mut g = group(c, name);
        per_call(&mut g, "generated", &states, |s| match model {
            DynamicModel::Complete => gen::mass_matrix_complete(&s.r, &s.w),
            DynamicModel::Simplified => gen::mass_matrix_simplified(&s.r, &s.w),
        });
        per_call(&mut g, "reference", &states, |s| {
            reference::mass_matrix(&params, &s.motion.r, &s.motion.w, model)
        });
        g.finish();
    }

    // Holding torques at rest: the reference is its complete inverse dynamics at w = e = 0.
    let at_rest: Vec<(PlatformMotion, [f64; 9])> = states
        .iter()
        .map(|s| {
            let m = PlatformMotion {
                w: Vector3::zeros(),
                e: Vector3::zeros(),
                ..s.motion
            };
            (m, s.r)
        })
        .collect();
    let mut g = group(c, "gravity_torques");
    per_call(&mut g, "generated", &at_rest, |(_, r)| {
        gen::gravity_torques(r)
    });
    per_call(&mut g, "reference", &at_rest, |(m, _)| {
        reference::inverse_dynamics(&params, m, DynamicModel::Complete)
    });
    g.finish();

    // The regressor: the reference builds each of its 72 columns from a one-parameter
    // mechanism; the base regressor's reference is the same with the base columns picked.
    let mut g = group(c, "regressor");
    per_call(&mut g, "generated", &states, |s| {
        gen::regressor(&s.r, &s.w, &s.e)
    });
    per_call(&mut g, "reference", &states, |s| {
        reference::regressor(&params, &s.motion)
    });
    g.finish();
    let all = agile_wrist::params::standard::standard_parameters();
    let base: Vec<usize> = gen::BASE_PARAMETER_NAMES
        .iter()
        .map(|name| {
            all.iter()
                .position(|p| p.name() == *name)
                .expect("a standard name")
        })
        .collect();
    let mut g = group(c, "regressor_base");
    per_call(&mut g, "generated", &states, |s| {
        gen::regressor_base(&s.r, &s.w, &s.e)
    });
    per_call(&mut g, "reference", &states, |s| {
        reference::regressor(&params, &s.motion).map(|y| y.select_columns(&base))
    });
    g.finish();

    // (phi10, guess row-major, guess as the reference's `near` attitude).
    let tracks: Vec<([f64; 3], [f64; 9], UnitQuaternion<f64>)> = states
        .iter()
        .map(|s| {
            let phi10 = gen::inverse_kinematics(&s.r).phi10;
            let guess = euler_to_rotation([6e-4, -5e-4, 6e-4]) * s.motion.r;
            let near = UnitQuaternion::from_matrix(&guess.transpose());
            (phi10, row_major(&guess), near)
        })
        .collect();
    let mut g = group(c, "direct_kinematics_track");
    per_call(&mut g, "generated", &tracks, |(phi10, guess, _)| {
        gen::direct_kinematics_track(phi10, guess)
    });
    per_call(&mut g, "reference", &tracks, |(phi10, _, near)| {
        reference::direct_kinematics(&params, *phi10, Some(near))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::config();
    targets = entry_points
}
criterion_main!(benches);

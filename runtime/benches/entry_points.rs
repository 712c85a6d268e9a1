//! Time per call of every entry point: the raw generated function against the reference
//! implementation, on the same batch of 1,024 random reachable states, one criterion group per
//! entry point (`inverse_kinematics`, `kinematics`, `inverse_dynamics_complete`,
//! `inverse_dynamics_simplified`), ids `generated` and `reference`.
//!
//! Run with `cargo bench --bench entry_points`; times are per call (see `common`).

mod common;

use agile_wrist::reference::{self, DynamicModel};
use agile_wrist::RobotParams;
use agile_wrist_generated as gen;
use criterion::{criterion_group, criterion_main, Criterion};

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
}

criterion_group! {
    name = benches;
    config = common::config();
    targets = entry_points
}
criterion_main!(benches);

//! Throughput over the whole example motion of docs/model.md section 8 (1,000 instants): complete
//! inverse dynamics, raw generated function against the reference, group `example_motion`.
//!
//! Run with `cargo bench --bench example_motion`; times are per call, i.e. per instant (see
//! `common`); multiply by 1,000 for the whole motion.

mod common;

use agile_wrist::reference::{self, DynamicModel};
use agile_wrist::RobotParams;
use agile_wrist_generated as gen;
use criterion::{criterion_group, criterion_main, Criterion};

use common::{example_motion, group, per_call};

fn whole_motion(c: &mut Criterion) {
    let params = RobotParams::agile_wrist();
    let states = example_motion();

    let mut g = group(c, "example_motion");
    per_call(&mut g, "generated", &states, |s| {
        gen::inverse_dynamics_complete(&s.r, &s.w, &s.e)
    });
    per_call(&mut g, "reference", &states, |s| {
        reference::inverse_dynamics(&params, &s.motion, DynamicModel::Complete)
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::config();
    targets = whole_motion
}
criterion_main!(benches);

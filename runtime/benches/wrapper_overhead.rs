//! Cost of the safe wrapper: `agile_wrist::generated::inverse_dynamics` (input validation,
//! conversion to arrays, validity checks and error mapping) against the raw generated
//! function it calls, complete model, on the batch of 1,024 random states; group
//! `wrapper_overhead`, ids `raw` and `wrapper`.
//!
//! Run with `cargo bench --bench wrapper_overhead`; times are per call (see `common`).

mod common;

use agile_wrist::generated as wrappers;
use agile_wrist::reference::DynamicModel;
use agile_wrist_generated as gen;
use criterion::{criterion_group, criterion_main, Criterion};

use common::{batch, group, per_call};

fn wrapper_overhead(c: &mut Criterion) {
    let states = batch();

    let mut g = group(c, "wrapper_overhead");
    per_call(&mut g, "raw", &states, |s| {
        gen::inverse_dynamics_complete(&s.r, &s.w, &s.e)
    });
    per_call(&mut g, "wrapper", &states, |s| {
        wrappers::inverse_dynamics(&s.motion, DynamicModel::Complete)
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::config();
    targets = wrapper_overhead
}
criterion_main!(benches);

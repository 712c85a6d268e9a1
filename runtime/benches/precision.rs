//! f32 against f64: the generated code of the example robot in both precisions
//! (`agile_wrist_generated` and `agile_wrist_generated::f32`) on the same 1,024 states (the
//! f32 inputs are the f64 ones rounded once), one criterion group per entry point with ids
//! `f64` and `f32`. Times are per call (see `common`).
//!
//! Run with `cargo bench -p agile-wrist --bench precision`.

mod common;

use agile_wrist_generated as gen;
use agile_wrist_generated::f32 as gen32;
use criterion::{criterion_group, criterion_main, Criterion};

use common::{batch, group, per_call};

/// A state's arrays rounded to f32.
struct Single {
    r: [f32; 9],
    w: [f32; 3],
    e: [f32; 3],
}

fn precision(c: &mut Criterion) {
    let states = batch();
    let single: Vec<Single> = states
        .iter()
        .map(|s| Single {
            r: s.r.map(|x| x as f32),
            w: s.w.map(|x| x as f32),
            e: s.e.map(|x| x as f32),
        })
        .collect();

    let mut g = group(c, "precision_inverse_kinematics");
    per_call(&mut g, "f64", &states, |s| gen::inverse_kinematics(&s.r));
    per_call(&mut g, "f32", &single, |s| gen32::inverse_kinematics(&s.r));
    g.finish();

    let mut g = group(c, "precision_kinematics");
    per_call(&mut g, "f64", &states, |s| {
        gen::kinematics(&s.r, &s.w, &s.e)
    });
    per_call(&mut g, "f32", &single, |s| {
        gen32::kinematics(&s.r, &s.w, &s.e)
    });
    g.finish();

    let mut g = group(c, "precision_inverse_dynamics_complete");
    per_call(&mut g, "f64", &states, |s| {
        gen::inverse_dynamics_complete(&s.r, &s.w, &s.e)
    });
    per_call(&mut g, "f32", &single, |s| {
        gen32::inverse_dynamics_complete(&s.r, &s.w, &s.e)
    });
    g.finish();

    let mut g = group(c, "precision_inverse_dynamics_simplified");
    per_call(&mut g, "f64", &states, |s| {
        gen::inverse_dynamics_simplified(&s.r, &s.w, &s.e)
    });
    per_call(&mut g, "f32", &single, |s| {
        gen32::inverse_dynamics_simplified(&s.r, &s.w, &s.e)
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::config();
    targets = precision
}
criterion_main!(benches);

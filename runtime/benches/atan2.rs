//! The generated branch-free `atan2` (docs/model.md section 13) against the platform's
//! (`f64::atan2`, `f32::atan2`: glibc's libm here) on the same 1,024 points of the square
//! [-1, 1]^2 (every quadrant, both sides of |y| = |x|), one criterion group per precision
//! with ids `branch_free` and `platform`. Times are per call (see `common`).
//!
//! Run with `cargo bench -p agile-wrist --bench atan2`.

mod common;

use agile_wrist_generated as gen;
use criterion::{criterion_group, criterion_main, Criterion};
use rand::{RngExt, SeedableRng};

use common::{group, per_call};

/// Points `(y, x)` of the square, from a fixed seed.
fn points() -> Vec<(f64, f64)> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(0xa7a2);
    (0..1024)
        .map(|_| (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)))
        .collect()
}

fn atan2(c: &mut Criterion) {
    let points = points();
    let single: Vec<(f32, f32)> = points.iter().map(|&(y, x)| (y as f32, x as f32)).collect();

    let mut g = group(c, "atan2_f64");
    per_call(&mut g, "branch_free", &points, |&(y, x)| gen::atan2(y, x));
    per_call(&mut g, "platform", &points, |&(y, x)| y.atan2(x));
    g.finish();

    let mut g = group(c, "atan2_f32");
    per_call(&mut g, "branch_free", &single, |&(y, x)| {
        gen::f32::atan2(y, x)
    });
    per_call(&mut g, "platform", &single, |&(y, x)| y.atan2(x));
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::config();
    targets = atan2
}
criterion_main!(benches);

//! Time per state of the batch forms (`agile_wrist::batch`) beside the scalar generated
//! function, on the same 4,096 random reachable states, one criterion group per entry point
//! and precision (`batch_inverse_dynamics_complete_f64`, `..._f32`, ...), ids
//! `scalar` (the generated function called once per state), `batch` (the safe batch wrapper:
//! AVX when the CPU has it), `batch_sse2` (the generated SSE2 form, 128-bit vectors, the
//! x86-64 baseline), `batch_portable` (the generated portable form over arrays, compiled for
//! the baseline target) and, with `--features rayon`, `par` (split across threads).
//!
//! Run with `cargo bench -p agile-wrist --bench batch [--features rayon]`; every time is per
//! state \[ns\], the time of a pass over the 4,096 states divided by 4,096.

mod common;

use std::hint::black_box;
use std::time::{Duration, Instant};

use agile_wrist::batch;
use agile_wrist_generated as gen;
use criterion::{criterion_group, criterion_main, BenchmarkGroup, Criterion};

use common::{batch_of, group};

/// States per pass.
const STATES: usize = 4096;

type Group<'c> = BenchmarkGroup<'c, criterion::measurement::WallTime>;

/// Times `pass` (one evaluation of all [`STATES`] states) and reports the time per state.
fn per_state(g: &mut Group<'_>, id: &str, mut pass: impl FnMut()) {
    g.bench_function(id, |b| {
        b.iter_custom(|iters| {
            let start = Instant::now();
            for _ in 0..iters {
                pass();
            }
            Duration::from_secs_f64(start.elapsed().as_secs_f64() / STATES as f64)
        })
    });
}

/// `x` rounded to `f32`, number by number.
fn single<const N: usize>(x: &[f64; N]) -> [f32; N] {
    x.map(|v| v as f32)
}

fn batches(c: &mut Criterion) {
    let states = batch_of(STATES);
    let r: Vec<[f64; 9]> = states.iter().map(|s| s.r).collect();
    let w: Vec<[f64; 3]> = states.iter().map(|s| s.w).collect();
    let e: Vec<[f64; 3]> = states.iter().map(|s| s.e).collect();
    let r32: Vec<[f32; 9]> = r.iter().map(single).collect();
    let w32: Vec<[f32; 3]> = w.iter().map(single).collect();
    let e32: Vec<[f32; 3]> = e.iter().map(single).collect();

    macro_rules! dynamics_group {
        ($name:literal, $scalar:path, $batch:path, $sse2:path, $portable:path, $par:path, $r:expr, $w:expr, $e:expr) => {{
            let (r, w, e) = (&$r, &$w, &$e);
            let mut out = vec![Default::default(); STATES];
            let mut g = group(c, $name);
            per_state(&mut g, "scalar", || {
                for k in 0..STATES {
                    out[k] = $scalar(black_box(&r[k]), black_box(&w[k]), black_box(&e[k]));
                }
                black_box(&mut out);
            });
            per_state(&mut g, "batch", || {
                $batch(black_box(r), black_box(w), black_box(e), &mut out).expect("equal lengths");
                black_box(&mut out);
            });
            per_state(&mut g, "batch_sse2", || {
                // SAFETY: SSE2 is part of the x86-64 baseline (this bench runs on x86-64).
                unsafe { $sse2(black_box(r), black_box(w), black_box(e), &mut out) };
                black_box(&mut out);
            });
            per_state(&mut g, "batch_portable", || {
                $portable(black_box(r), black_box(w), black_box(e), &mut out);
                black_box(&mut out);
            });
            #[cfg(feature = "rayon")]
            per_state(&mut g, "par", || {
                $par(black_box(r), black_box(w), black_box(e), &mut out).expect("equal lengths");
                black_box(&mut out);
            });
            g.finish();
        }};
    }

    dynamics_group!(
        "batch_inverse_dynamics_complete_f64",
        gen::inverse_dynamics_complete,
        batch::f64::inverse_dynamics_complete,
        gen::batch_sse2::inverse_dynamics_complete_batch,
        gen::batch::inverse_dynamics_complete_batch,
        batch::f64::par_inverse_dynamics_complete,
        r,
        w,
        e
    );
    dynamics_group!(
        "batch_inverse_dynamics_complete_f32",
        gen::f32::inverse_dynamics_complete,
        batch::f32::inverse_dynamics_complete,
        gen::f32::batch_sse2::inverse_dynamics_complete_batch,
        gen::f32::batch::inverse_dynamics_complete_batch,
        batch::f32::par_inverse_dynamics_complete,
        r32,
        w32,
        e32
    );
    dynamics_group!(
        "batch_kinematics_f64",
        gen::kinematics,
        batch::f64::kinematics,
        gen::batch_sse2::kinematics_batch,
        gen::batch::kinematics_batch,
        batch::f64::par_kinematics,
        r,
        w,
        e
    );
}

criterion_group! {
    name = benches;
    config = common::config();
    targets = batches
}
criterion_main!(benches);

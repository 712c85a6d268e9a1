//! What the benchmarks share: the batch of input states, the criterion settings and the
//! per-call timing loop.
//!
//! # Per-call times
//!
//! Every benchmark times whole passes over a batch of inputs (1,024 random states, or the
//! 1,000 instants of the example motion) and hands criterion the time of a pass divided by the
//! number of calls in it ([`per_call`]). So what criterion prints and saves
//! (`target/criterion/<group>/<id>/new/estimates.json`) is the time of ONE call \[ns\], and the
//! throughput it prints (`Throughput::Elements(1)`) is in calls per second.

// Each bench target uses a part of this module.
#![allow(dead_code)]

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BenchmarkGroup, Criterion, Throughput};

/// The batch of states (drawn by the tests' seeded generator), without criterion: shared from
/// `agile-wrist-conformance`, also with the probes' `casadi-peer` program, so that the CasADi
/// comparison runs on exactly these states.
// (the atan2 bench draws its own points)
#[allow(unused_imports)]
pub use agile_wrist_conformance::states::*;

/// Criterion settings of every bench target: 50 samples, 1 s warm-up, 4 s of measurement
/// per benchmark (about 1 min 10 s for the 12 benchmarks of `cargo bench`, build excluded).
pub fn config() -> Criterion {
    Criterion::default()
        .sample_size(50)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4))
}

/// A group whose throughput is in calls per second (see [`per_call`]).
pub fn group<'c>(
    c: &'c mut Criterion,
    name: &str,
) -> BenchmarkGroup<'c, criterion::measurement::WallTime> {
    let mut group = c.benchmark_group(name);
    group.throughput(Throughput::Elements(1));
    group
}

/// Benchmarks `f` over the whole of `batch` per iteration and reports the time of one call:
/// each sample is the time of `iters` passes over the batch divided by `batch.len()`.
///
/// Inputs and outputs go through [`black_box`], so nothing is constant-folded or dropped.
pub fn per_call<T, O>(
    group: &mut BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: &str,
    batch: &[T],
    mut f: impl FnMut(&T) -> O,
) {
    let calls = batch.len() as f64;
    group.bench_function(id, |b| {
        b.iter_custom(|iters| {
            let start = Instant::now();
            for _ in 0..iters {
                for state in batch {
                    black_box(f(black_box(state)));
                }
            }
            Duration::from_secs_f64(start.elapsed().as_secs_f64() / calls)
        })
    });
}

//! The f32 generated code stays within the documented bounds of the f64 reference
//! (BENCHMARKS.md, "f32 accuracy"): over the example motion and 10^4 random regular states.

use xtask::f32_accuracy::{self, bounds, F32Errors};

const NAMES: [&str; 4] = [
    "angle (absolute, rad)",
    "joint rates and accelerations (relative)",
    "torques, complete (relative to max |tau|)",
    "torques, simplified (relative to max |tau|)",
];

fn check(set: &str, e: &F32Errors) {
    println!("{set}: {e:?}");
    for ((name, figure), bound) in NAMES.iter().zip(e.figures()).zip(bounds()) {
        assert!(
            figure <= bound,
            "{set}: {name} error {figure:e} exceeds the bound {bound:e}"
        );
    }
}

#[test]
fn f32_code_stays_within_the_documented_bounds_along_the_example_motion() {
    let e = f32_accuracy::errors(&f32_accuracy::example_states());
    assert_eq!(e.states, f32_accuracy::EXAMPLE_INSTANTS);
    check("example motion", &e);
}

#[test]
fn f32_code_stays_within_the_documented_bounds_at_random_regular_states() {
    let states =
        f32_accuracy::random_states(f32_accuracy::RANDOM_STATES, f32_accuracy::RANDOM_SEED);
    let e = f32_accuracy::errors(&states);
    check("random states", &e);
    // The bounds are tight enough to mean something: f32 code is not f64 code.
    assert!(e.tau_complete_rel > 1e-8, "{e:?}");
}

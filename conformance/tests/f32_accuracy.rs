//! The f32 generated code stays within the documented bounds of the f64 reference
//! (BENCHMARKS.md, "f32 accuracy"): over the example motion and 10^4 random regular states,
//! fast enough for CI. The bounds come from the tail over 10^7 states
//! (`f32_accuracy::TAIL`), which the ignored test below measures again in a few minutes
//! (`cargo test --release -p agile-wrist-conformance --test f32_accuracy -- --ignored --nocapture`).

use agile_wrist_probes::f32_accuracy::{self, bounds, F32Errors};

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

/// The bounds come from the recorded tail over 10^7 states: above it, and within a few times
/// of it, so that they still mean something.
#[test]
fn the_bounds_are_set_from_the_recorded_tail_over_ten_million_states() {
    assert_eq!(f32_accuracy::TAIL_STATES, 10_000_000);
    for ((name, tail), bound) in NAMES.iter().zip(f32_accuracy::TAIL).zip(bounds()) {
        assert!(
            tail < bound && bound <= 4.5 * tail,
            "{name}: tail {tail:e}, bound {bound:e}"
        );
    }
}

/// The streaming generator of the tail measurement draws the states of `random_states`.
#[test]
fn the_tail_measurement_draws_the_states_of_random_states() {
    let (e, _) = f32_accuracy::tail(300, f32_accuracy::RANDOM_SEED);
    let states = f32_accuracy::random_states(300, f32_accuracy::RANDOM_SEED);
    assert_eq!(e, f32_accuracy::errors(&states));
}

/// The measurement behind the bounds (not run in CI, it takes minutes): the tail over 10^7
/// random regular states, in release mode:
/// `cargo test --release -p agile-wrist-conformance --test f32_accuracy -- --ignored --nocapture`
/// (`F32_TAIL_STATES` sets another count). Prints the largest errors and where they occur,
/// and checks them against the bounds.
#[test]
#[ignore = "minutes in release mode; the measurement behind the bounds"]
fn f32_error_tail_over_ten_million_random_states() {
    let n = std::env::var("F32_TAIL_STATES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(f32_accuracy::TAIL_STATES);
    let (e, at) = f32_accuracy::tail(n, f32_accuracy::TAIL_SEED);
    for (name, state) in NAMES.iter().zip(at) {
        println!("largest {name} at {state:?}");
    }
    check(&format!("{n} random states"), &e);
}

/// The f32 code reports angles in (-pi, pi] too: the saturating factor of the -pi mapping is
/// 2^127 there (`TypeConstant::Saturation`), and atan2f's -pi at the seam comes out as +pi.
#[test]
fn f32_angles_are_in_the_half_open_range_at_the_seam() {
    use agile_wrist_generated::f32 as gen32;
    use std::f32::consts::PI;
    // Every proper signed permutation matrix (24), where atan2 meets the -pi seam.
    let mut near_seam = 0;
    for p in [
        [0, 1, 2],
        [1, 2, 0],
        [2, 0, 1],
        [0, 2, 1],
        [2, 1, 0],
        [1, 0, 2],
    ] {
        for signs in 0..8u32 {
            let s = [0, 1, 2].map(|k| if signs >> k & 1 == 1 { -1.0f32 } else { 1.0 });
            let mut r = [0.0f32; 9];
            for i in 0..3 {
                r[3 * i + p[i]] = s[i];
            }
            // Keep the proper rotations (det +1).
            let det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6])
                + r[2] * (r[3] * r[7] - r[4] * r[6]);
            if det < 0.0 {
                continue;
            }
            let out = gen32::inverse_kinematics(&r);
            for a in out.phi10.iter().chain(&out.phi21).chain(&out.phi32) {
                assert!(
                    a.is_nan() || (*a > -PI && *a <= PI),
                    "angle {a} outside (-pi, pi] at R = {r:?}"
                );
                near_seam += usize::from(a.abs() > PI - 1e-6);
            }
        }
    }
    // The poses reach the seam (f32's atan2 lands one ulp inside it here; the exact -pi case
    // and its mapping are tested on the f64 code in runtime/tests/angle_range.rs).
    assert!(
        near_seam > 0,
        "no angle near the seam: the test does not probe it"
    );
}

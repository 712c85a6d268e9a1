//! The batch forms give the same bits as the scalar generated functions for every state:
//! 10^4 states mixing regular motions, random orientations over the whole sphere, arbitrary
//! matrices (negative reach margins), states bisected onto singularities, exact degenerate
//! inputs and non-finite numbers; every output number of every entry point is compared bit for
//! bit (NaN against NaN as "both NaN"), for the safe wrappers (`agile_wrist::batch`, AVX when
//! the CPU has it) and for each generated batch module (portable, SSE2, AVX), over slice
//! lengths and offsets that are not multiples of the lane counts.

mod common;

use agile_wrist::batch::{self, BatchError};
use agile_wrist::generated::row_major;
use agile_wrist::validity::check;
use agile_wrist::{ModelError, PlatformMotion};
use agile_wrist_generated as gen;
use common::random::Rng;

const STATES: usize = 10_000;

/// `(r, w, e)` of `STATES` states.
type States = (Vec<[f64; 9]>, Vec<[f64; 3]>, Vec<[f64; 3]>);

fn states() -> States {
    let mut rng = Rng::new(0xBA7C_41D3_u64);
    let (mut r, mut w, mut e) = (Vec::new(), Vec::new(), Vec::new());
    let identity = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    // Degenerate and non-finite inputs first (the raw functions take anything).
    let special: [([f64; 9], [f64; 3], [f64; 3]); 6] = [
        (identity, [0.0; 3], [0.0; 3]),
        (identity, [-0.0; 3], [-0.0; 3]),
        ([0.0; 9], [1.0; 3], [1.0; 3]),
        ([f64::NAN; 9], [1.0; 3], [1.0; 3]),
        (identity, [f64::INFINITY, 0.0, 0.0], [1.0; 3]),
        (identity, [1e300; 3], [-1e300; 3]),
    ];
    for (a, b, c) in special {
        r.push(a);
        w.push(b);
        e.push(c);
    }
    while r.len() < STATES {
        let motion = match r.len() % 16 {
            // Regular motions near home.
            0 => PlatformMotion::from_euler(rng.triple(0.5), rng.triple(2.0), rng.triple(20.0)),
            // Anywhere on the sphere.
            1 => PlatformMotion {
                r: rng.rotation(),
                w: rng.triple(5.0).into(),
                e: rng.triple(50.0).into(),
            },
            // Arbitrary matrices (not rotations). (The example wrist has D = 0 for every
            // leg, so its reach margin rho^2 - D^2 is never negative: no input is unreachable.)
            2..=5 => PlatformMotion {
                r: nalgebra::Matrix3::from_fn(|_, _| rng.uniform(-1.0, 1.0)),
                w: rng.triple(5.0).into(),
                e: rng.triple(50.0).into(),
            },
            // Tiny matrices: rho^2 below the tolerance on every leg (leg singular).
            6 if r.len() % 64 != 6 => PlatformMotion {
                r: nalgebra::Matrix3::from_fn(|_, _| 1e-8 * rng.uniform(-1.0, 1.0)),
                w: rng.triple(5.0).into(),
                e: rng.triple(50.0).into(),
            },
            // Rank-one matrices u v^T: the three platform axes coincide up to scale, det K
            // vanishes (parallel singular; rotations never are, |det K| >= 0.71).
            6 => {
                let (u, v) = (rng.triple(1.0), rng.triple(1.0));
                PlatformMotion {
                    r: nalgebra::Matrix3::from_fn(|i, j| u[i] * v[j]),
                    w: rng.triple(5.0).into(),
                    e: rng.triple(50.0).into(),
                }
            }
            // Numbers mixing NaN of both signs, infinities, huge values and zeros: NaN results
            // whose sign and payload the batch and scalar code may choose differently
            // (docs/model.md section 12, "NaN results"; 635 of 120,000 torques and powers of
            // 20,000 such states had different NaN bits when measured, no other difference).
            7 => {
                let mut any = || non_finite_mix(&mut rng);
                PlatformMotion {
                    r: nalgebra::Matrix3::from_fn(|_, _| any()),
                    w: nalgebra::Vector3::from_fn(|_, _| any()),
                    e: nalgebra::Vector3::from_fn(|_, _| any()),
                }
            }
            _ => PlatformMotion::from_euler(rng.triple(1.5), rng.triple(2.0), rng.triple(20.0)),
        };
        r.push(row_major(&motion.r));
        w.push(motion.w.into());
        e.push(motion.e.into());
    }
    (r, w, e)
}

/// +NaN, -NaN, +-inf, 1e308, 0 or a number in [-1, 1).
fn non_finite_mix(rng: &mut Rng) -> f64 {
    match rng.below(8) {
        0 => f64::NAN,
        1 => -f64::NAN,
        2 => f64::INFINITY,
        3 => f64::NEG_INFINITY,
        4 => 0.0,
        5 => 1e308,
        _ => rng.uniform(-1.0, 1.0),
    }
}

/// The numbers of an output in the order of its fields, read back from `Debug` (which prints
/// every number so that it parses back to the same value, `-0.0` with its sign, every NaN as
/// `NaN`), as bits with NaN as one value: the promise is the same bits for every number that is
/// not NaN and NaN where the scalar code gives NaN; the sign and payload of a NaN are not part
/// of it (docs/model.md section 12, "NaN results"). Any output struct of the generated code,
/// without a table of its fields.
fn bits<T: std::str::FromStr + Into<f64>>(output: &impl std::fmt::Debug) -> Vec<u64> {
    format!("{output:?}")
        .split(|c: char| "{}[]:,".contains(c) || c.is_whitespace())
        .filter_map(|word| word.parse::<T>().ok().map(Into::into))
        .map(|x: f64| if x.is_nan() { u64::MAX } else { x.to_bits() })
        .collect()
}

/// Same bits, or both NaN (numbers of type `T`).
fn assert_same<T: std::str::FromStr + Into<f64>, O: std::fmt::Debug>(
    what: &str,
    k: usize,
    batch: &O,
    scalar: &O,
) {
    let (a, b) = (bits::<T>(batch), bits::<T>(scalar));
    assert!(!b.is_empty(), "{what}: no numbers in {scalar:?}");
    if let Some(i) = (0..a.len().max(b.len())).find(|&i| a.get(i) != b.get(i)) {
        panic!(
            "{what}: state {k}, number {i}: batch {:#x?} != scalar {:#x?}\n\
             batch {batch:?}\nscalar {scalar:?}",
            a.get(i),
            b.get(i)
        );
    }
}

/// Lengths and offsets of the slices checked besides the whole batch: not multiples of 2, 4
/// or 8, and lengths below one chunk.
const PIECES: [(usize, usize); 8] = [
    (0, 0),
    (0, 1),
    (1, 2),
    (3, 3),
    (5, 5),
    (2, 7),
    (7, 9),
    (11, 13),
];

/// The inputs of the tracker: actuator angles of state `k` (from its inverse kinematics, so
/// that the tracker converges for reachable states) and the orientation of state `k + 1` as the
/// guess.
fn tracker_inputs(r: &[[f64; 9]]) -> (Vec<[f64; 3]>, Vec<[f64; 9]>) {
    let phi10 = r.iter().map(|r| gen::inverse_kinematics(r).phi10).collect();
    let guess = (0..r.len()).map(|k| r[(k + 1) % r.len()]).collect();
    (phi10, guess)
}

/// `x` rounded to `f32`, number by number.
fn single<const N: usize>(x: &[[f64; N]]) -> Vec<[f32; N]> {
    x.iter().map(|x| x.map(|v| v as f32)).collect()
}

/// Runs every batch form of entry point `$name` (module `$gen` of the generated crate,
/// wrapper module `$wrap`) over the arguments `$arg` and compares with the scalar function.
macro_rules! compare {
    ($gen:path, $wrap:path, $real:ident, $out:ident, $name:ident, $batch:ident, $start:expr, $($arg:ident),+) => {{
        use $gen as g;
        use $wrap as w;
        let len = out_len!($($arg),+);
        let fresh = || vec![g::$out::default(); len];
        let mut flavors: Vec<(&str, Vec<g::$out>)> = Vec::new();
        let mut out = fresh();
        w::$name($($arg,)+ &mut out).expect("equal lengths");
        flavors.push(("wrapper", out));
        let mut out = fresh();
        g::batch::$batch($($arg,)+ &mut out);
        flavors.push(("portable", out));
        let mut out = fresh();
        // SAFETY: SSE2 is part of the x86-64 baseline.
        unsafe { g::batch_sse2::$batch($($arg,)+ &mut out) };
        flavors.push(("sse2", out));
        if std::is_x86_feature_detected!("avx") {
            let mut out = fresh();
            // SAFETY: AVX was just detected.
            unsafe { g::batch_avx::$batch($($arg,)+ &mut out) };
            flavors.push(("avx", out));
        }
        for k in 0..len {
            let scalar = g::$name($(&$arg[k]),+);
            // Equal `Debug` text is the promise (see `bits`), checked fast; `assert_same` names
            // the number that differs.
            let want = format!("{scalar:?}");
            for (flavor, out) in &flavors {
                if format!("{:?}", out[k]) != want {
                    let what = concat!(stringify!($gen), "::", stringify!($name));
                    assert_same::<$real, _>(&format!("{what} ({flavor})"), $start + k, &out[k], &scalar);
                }
            }
        }
    }};
}

macro_rules! out_len {
    ($first:ident $(, $rest:ident)*) => {
        $first.len()
    };
}

/// The inputs of every entry point, one field per argument name of the generated manifest
/// (`for_each_entry_point!`).
struct Inputs<T> {
    r: Vec<[T; 9]>,
    w: Vec<[T; 3]>,
    e: Vec<[T; 3]>,
    phi10: Vec<[T; 3]>,
    r_guess: Vec<[T; 9]>,
}

impl Inputs<f64> {
    fn new() -> Self {
        let (r, w, e) = states();
        let (phi10, r_guess) = tracker_inputs(&r);
        Self {
            r,
            w,
            e,
            phi10,
            r_guess,
        }
    }

    /// Every input rounded to `f32`.
    fn single(&self) -> Inputs<f32> {
        Inputs {
            r: single(&self.r),
            w: single(&self.w),
            e: single(&self.e),
            phi10: single(&self.phi10),
            r_guess: single(&self.r_guess),
        }
    }
}

/// The callback of the manifest: [`compare!`] for every entry point over the pieces
/// `$range` (starting at state `$start`) of `$inputs`.
macro_rules! compare_every {
    (
        { $gen:path, $wrap:path, $inputs:ident, $start:ident, $range:ident } $real:ident;
        [$($type:ident),+];
        $(($name:ident, $batch:ident, $out:ident, [$($arg:ident: $len:literal),+]))+
    ) => {
        $({
            $(let $arg = &$inputs.$arg[$range.clone()];)+
            compare!($gen, $wrap, $real, $out, $name, $batch, $start, $($arg),+);
        })+
    };
}

/// Every entry point of one precision (from the manifest of module `$gen`) over the pieces of
/// the states.
macro_rules! every_entry_point {
    ($($gen:ident)::+, $wrap:path, $inputs:expr) => {{
        let inputs = &$inputs;
        let mut pieces: Vec<(usize, usize)> = PIECES.to_vec();
        pieces.push((0, STATES));
        for (start, len) in pieces {
            let range = start..start + len;
            $($gen)::+::for_each_entry_point!(compare_every {
                $($gen)::+, $wrap, inputs, start, range
            });
        }
    }};
}

#[test]
fn the_states_reach_the_error_decisions() {
    let (r, w, e) = states();
    let (mut ok, mut leg, mut parallel, mut other) = (0, 0, 0, 0);
    for k in 0..STATES {
        match check(&gen::kinematics(&r[k], &w[k], &e[k]).validity) {
            Ok(()) => ok += 1,
            Err(ModelError::LegSingular { .. }) => leg += 1,
            Err(ModelError::ParallelSingular) => parallel += 1,
            Err(_) => other += 1,
        }
    }
    let counts =
        format!("{ok} valid, {leg} leg singular, {parallel} parallel singular, {other} other");
    println!("{counts}");
    assert!(ok > 5000 && leg > 300 && parallel > 100, "{counts}");
}

#[test]
fn f64_batch_forms_give_the_scalar_bits_for_every_state_and_length() {
    every_entry_point!(agile_wrist_generated, batch::f64, Inputs::new());
}

#[test]
fn f32_batch_forms_give_the_scalar_bits_for_every_state_and_length() {
    every_entry_point!(
        agile_wrist_generated::f32,
        batch::f32,
        Inputs::new().single()
    );
}

#[cfg(feature = "rayon")]
#[test]
fn parallel_batches_give_the_same_bits_as_sequential_ones() {
    let (r, w, e) = states();
    for len in [0, 1, 1023, 1025, 3 * batch::PAR_CHUNK + 5, STATES] {
        let (r, w, e) = (&r[..len], &w[..len], &e[..len]);
        let mut seq = vec![gen::Dynamics::default(); len];
        let mut par = vec![gen::Dynamics::default(); len];
        batch::f64::inverse_dynamics_complete(r, w, e, &mut seq).unwrap();
        batch::f64::par_inverse_dynamics_complete(r, w, e, &mut par).unwrap();
        for k in 0..len {
            assert_same::<f64, _>("par", k, &par[k], &seq[k]);
        }
        let (r, w, e) = (single(r), single(w), single(e));
        let mut seq = vec![gen::f32::Kinematics::default(); len];
        let mut par = vec![gen::f32::Kinematics::default(); len];
        batch::f32::kinematics(&r, &w, &e, &mut seq).unwrap();
        batch::f32::par_kinematics(&r, &w, &e, &mut par).unwrap();
        for k in 0..len {
            assert_same::<f32, _>("f32 par", k, &par[k], &seq[k]);
        }
    }
}

#[test]
fn mismatched_lengths_are_typed_errors_and_write_nothing() {
    let r = [[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; 5];
    let (w, e) = ([[0.1; 3]; 5], [[0.2; 3]; 5]);
    let mut out = [gen::Dynamics::default(); 5];
    let mismatch = |input, len, expected| BatchError::LengthMismatch {
        input,
        len,
        expected,
    };
    assert_eq!(
        batch::f64::inverse_dynamics_complete(&r[..4], &w, &e, &mut out),
        Err(mismatch("r", 4, 5))
    );
    assert_eq!(
        batch::f64::inverse_dynamics_simplified(&r, &w, &e[..3], &mut out),
        Err(mismatch("e", 3, 5))
    );
    assert_eq!(
        batch::f64::kinematics(&r, &w, &e, &mut [gen::Kinematics::default(); 6]),
        Err(mismatch("r", 5, 6))
    );
    assert_eq!(
        batch::f64::direct_kinematics_track(&w[..2], &r[..2], &mut [gen::Tracking::default(); 3]),
        Err(mismatch("phi10", 2, 3))
    );
    assert!(out.iter().all(|o| *o == gen::Dynamics::default()));
    let r32 = [[0.0f32; 9]; 2];
    assert_eq!(
        batch::f32::inverse_kinematics(&r32, &mut [gen::f32::InverseKinematics::default(); 1]),
        Err(mismatch("r", 2, 1))
    );
    // Empty batches are fine.
    batch::f64::inverse_dynamics_complete(&[], &[], &[], &mut []).unwrap();
}

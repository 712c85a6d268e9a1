//! Fixed cost of the generated code: evaluates the generated entry points at one of several
//! very different states, chosen on the command line, so that each state runs in its own
//! process and an instruction counter (callgrind) can compare them.
//!
//! ```text
//! cargo build --release -p agile-wrist-probes --bin fixed-cost
//! target/release/fixed-cost --list            # the states, one a line
//! target/release/fixed-cost --entries         # the entry points, one a line
//! target/release/fixed-cost --fingerprint     # of the generated code built in
//! target/release/fixed-cost STATE [ENTRY]     # ENTRY: one entry point, or all
//! ```
//!
//! Every entry point of the generated manifest (`for_each_entry_point!`) is called through an
//! `#[inline(never)]` function `measured::<entry point>`, with inputs and outputs through
//! `black_box`, so that callgrind can count the instructions of that call alone
//! (`--toggle-collect=*measured::<entry point>*`).
//! `scripts/fixed-cost.sh` runs the whole measurement.

use std::f64::consts::PI;
use std::hint::black_box;
use std::process::ExitCode;

use agile_wrist::generated::row_major;
use agile_wrist::PlatformMotion;
use agile_wrist_generated as gen;

/// A named input state, given by Euler angles \[rad\] and their derivatives \[rad/s, rad/s^2\].
struct NamedState {
    name: &'static str,
    description: &'static str,
    alpha: [f64; 3],
    alpha_dot: [f64; 3],
    alpha_ddot: [f64; 3],
    /// The point `(y, x)` of the `atan2` probes in this state.
    atan2_at: (f64, f64),
}

const STATES: [NamedState; 6] = [
    NamedState {
        name: "home",
        description: "home pose (R = I), at rest",
        alpha: [0.0; 3],
        alpha_dot: [0.0; 3],
        alpha_ddot: [0.0; 3],
        atan2_at: (0.0, 1.0),
    },
    NamedState {
        name: "tilted",
        description: "tilted pose (0.3, -0.2, 0.1) rad, moderate rates and accelerations",
        alpha: [0.3, -0.2, 0.1],
        alpha_dot: [0.5, -0.4, 0.3],
        alpha_ddot: [2.0, -3.0, 1.0],
        atan2_at: (0.3, -0.7),
    },
    NamedState {
        name: "tilted-far",
        description: "far tilted pose (1.2, -0.9, 2.0) rad, rates and accelerations",
        alpha: [1.2, -0.9, 2.0],
        alpha_dot: [-1.0, 1.5, 0.8],
        alpha_ddot: [-10.0, 5.0, 15.0],
        atan2_at: (-2.5, 1e-3),
    },
    NamedState {
        name: "high-rates",
        description:
            "small tilt, rates (30, -25, 40) rad/s, accelerations (500, -400, 300) rad/s^2",
        alpha: [0.2, 0.1, -0.3],
        alpha_dot: [30.0, -25.0, 40.0],
        alpha_ddot: [500.0, -400.0, 300.0],
        atan2_at: (1e300, -1e-300),
    },
    NamedState {
        name: "near-singular",
        description: "pitch pi - 1e-3 rad: leg C nearly stretched, det Z_C about -7e-4",
        alpha: [0.0, PI - 1e-3, 0.0],
        alpha_dot: [0.3, -0.2, 0.1],
        alpha_ddot: [1.0, -1.0, 2.0],
        atan2_at: (-0.0, -1.0),
    },
    NamedState {
        name: "zero-motion",
        description: "tilted pose (0.4, -0.3, 0.2) rad with w = e = 0 exactly",
        alpha: [0.4, -0.3, 0.2],
        alpha_dot: [0.0; 3],
        alpha_ddot: [0.0; 3],
        atan2_at: (5e-324, -0.0),
    },
];

/// The inputs of the entry points at one state, one field per argument name of the generated
/// manifest (`for_each_entry_point!`): the tracker gets the state's actuated angles (from the
/// generated inverse kinematics) and R itself as its guess.
struct Inputs {
    r: [f64; 9],
    w: [f64; 3],
    e: [f64; 3],
    phi10: [f64; 3],
    r_guess: [f64; 9],
}

/// The callback of the manifest: the module [`measured`] (one `#[inline(never)]` function per
/// entry point, then the generated `atan2` and, for comparison, the platform's: `f64::atan2`,
/// libm), [`ENTRY_POINTS`] (their names) and [`evaluate_entry`].
macro_rules! probe {
    (
        {} $real:ident; [$($type:ident),+];
        $(($name:ident, $batch:ident, $out:ident, [$($arg:ident: $len:literal),+]))+
    ) => {
        /// The measured calls: callgrind collects inside `measured::<entry point>` only.
        mod measured {
            use super::gen;

            $(
                #[inline(never)]
                pub fn $name($($arg: &[$real; $len]),+) -> gen::$out {
                    gen::$name($($arg),+)
                }
            )+

            #[inline(never)]
            pub fn atan2(y: f64, x: f64) -> f64 {
                gen::atan2(y, x)
            }

            #[inline(never)]
            pub fn atan2_platform(y: f64, x: f64) -> f64 {
                y.atan2(x)
            }
        }

        /// The entry points, in the order of the generated file, then `atan2` and
        /// `atan2_platform`.
        const ENTRY_POINTS: &[&str] = &[$(stringify!($name),)+ "atan2", "atan2_platform"];

        /// Evaluates entry point `entry` once at `inputs` (inputs and output through
        /// `black_box`) and returns its output; `None` for an unknown name.
        fn evaluate_entry(entry: &str, inputs: &Inputs) -> Option<String> {
            $(
                if entry == stringify!($name) {
                    let out = black_box(measured::$name($(black_box(&inputs.$arg)),+));
                    return Some(format!("{out:?}"));
                }
            )+
            None
        }
    };
}

gen::for_each_entry_point!(probe);

/// Evaluates `entry` at `(r, w, e)` once and returns a line describing the result.
fn evaluate(
    entry: &str,
    r: &[f64; 9],
    w: &[f64; 3],
    e: &[f64; 3],
    (y, x): (f64, f64),
) -> Option<String> {
    let (y, x) = (black_box(y), black_box(x));
    match entry {
        "atan2" => Some(format!("atan2 {:e}", black_box(measured::atan2(y, x)))),
        "atan2_platform" => Some(format!(
            "atan2 {:e}",
            black_box(measured::atan2_platform(y, x))
        )),
        _ => {
            let inputs = Inputs {
                r: *r,
                w: *w,
                e: *e,
                phi10: gen::inverse_kinematics(r).phi10,
                r_guess: *r,
            };
            evaluate_entry(entry, &inputs)
        }
    }
}

fn usage() -> String {
    let states: Vec<&str> = STATES.iter().map(|s| s.name).collect();
    format!(
        "usage: fixed_cost --list | --entries | --fingerprint | STATE [ENTRY]\n  STATE: {}\n  ENTRY: {} or all (default)",
        states.join(", "),
        ENTRY_POINTS.join(", ")
    )
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (state, entry) = match args.as_slice() {
        ["--list"] => {
            for s in &STATES {
                let (y, x) = s.atan2_at;
                println!("{}\t{}; atan2 at ({y:e}, {x:e})", s.name, s.description);
            }
            return ExitCode::SUCCESS;
        }
        ["--entries"] => {
            for entry in ENTRY_POINTS {
                println!("{entry}");
            }
            return ExitCode::SUCCESS;
        }
        ["--fingerprint"] => {
            println!("{}", xtask::report::generated_fingerprint());
            return ExitCode::SUCCESS;
        }
        [state] => (*state, "all"),
        [state, entry] => (*state, *entry),
        _ => {
            eprintln!("{}", usage());
            return ExitCode::from(2);
        }
    };
    let Some(state) = STATES.iter().find(|s| s.name == state) else {
        eprintln!("unknown state `{state}`\n{}", usage());
        return ExitCode::from(2);
    };
    let entries: Vec<&str> = if entry == "all" {
        ENTRY_POINTS.to_vec()
    } else {
        vec![entry]
    };
    let motion = PlatformMotion::from_euler(state.alpha, state.alpha_dot, state.alpha_ddot);
    let (r, w, e) = (row_major(&motion.r), motion.w.into(), motion.e.into());
    println!("state {}: {}", state.name, state.description);
    for entry in entries {
        match evaluate(entry, &r, &w, &e, state.atan2_at) {
            Some(line) => println!("  {entry}: {line}"),
            None => {
                eprintln!("unknown entry point `{entry}`\n{}", usage());
                return ExitCode::from(2);
            }
        }
    }
    ExitCode::SUCCESS
}

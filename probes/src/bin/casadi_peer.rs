//! The Rust side of the CasADi comparison (`scripts/casadi-peer.sh`): writes the benchmarks'
//! batch of states with the reference torques, and times the generated inverse dynamics on
//! those states with the same loop as the C harness of the CasADi code.
//!
//! ```text
//! cargo build --release -p agile-wrist-probes --bin casadi-peer
//! target/release/casadi-peer states OUT.txt
//! target/release/casadi-peer time STATES.txt RUNS REPS
//! ```
//!
//! `states` writes one state a line, 21 numbers separated by spaces, each the shortest decimal
//! that reads back to the same `f64`: R = a_P0 row-major (9), w (3, T0 components \[rad/s\]),
//! e (3, T0 \[rad/s^2\]), then the reference torques tau \[N m\] of the complete model (3) and
//! of the simplified model (3). Lines starting with `#` are comments. The states are those of
//! the criterion benches (`agile_wrist_conformance::states`, shared with them), so the CasADi
//! code and the benches see the same 1,024 states.
//!
//! `time` reads that file and, for each model, runs RUNS timed loops of REPS passes over all
//! states (inputs and outputs through `black_box`); it prints one line per model,
//! `rust<TAB>MODEL<TAB>ns of run 1<TAB>...` \[ns per call\], then one line per model with the
//! generator's operation counts and the largest relative torque error against the reference
//! (`ops<TAB>MODEL<TAB>arithmetic<TAB>sqrt<TAB>atan2<TAB>max_rel_error`).

use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;

use agile_wrist::reference::{self, DynamicModel};
use agile_wrist::RobotParams;
use agile_wrist_generated as gen;

/// The benchmarks' batch of states.
use agile_wrist_conformance::states;

/// Numbers on one line of the states file.
const FIELDS: usize = 21;

/// One line of the states file.
struct Line {
    r: [f64; 9],
    w: [f64; 3],
    e: [f64; 3],
    tau_complete: [f64; 3],
    tau_simplified: [f64; 3],
}

fn write_states(out: &str) -> Result<(), String> {
    let params = RobotParams::agile_wrist();
    let batch = states::batch();
    let mut text = format!(
        "# {} states of agile_wrist_conformance::states (seed {:#x}): r[9] (a_P0 row-major) \
         w[3] e[3] tau_complete[3] tau_simplified[3] (reference)\n",
        batch.len(),
        states::SEED
    );
    for s in &batch {
        let tau = |model| {
            reference::inverse_dynamics(&params, &s.motion, model)
                .map(|d| d.tau)
                .map_err(|e| format!("reference failed on a bench state: {e}"))
        };
        let complete = tau(DynamicModel::Complete)?;
        let simplified = tau(DynamicModel::Simplified)?;
        let numbers: Vec<String> =
            s.r.iter()
                .chain(&s.w)
                .chain(&s.e)
                .chain(complete.iter())
                .chain(simplified.iter())
                .map(|x| format!("{x:e}"))
                .collect();
        text.push_str(&numbers.join(" "));
        text.push('\n');
    }
    std::fs::write(out, text).map_err(|e| format!("cannot write {out}: {e}"))
}

fn read_states(path: &str) -> Result<Vec<Line>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    let mut lines = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if line.starts_with('#') || line.trim().is_empty() {
            continue;
        }
        let x: Vec<f64> = line
            .split_whitespace()
            .map(str::parse)
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{path}, line {}: {e}", n + 1))?;
        if x.len() != FIELDS {
            return Err(format!(
                "{path}, line {}: expected {FIELDS} numbers, found {}",
                n + 1,
                x.len()
            ));
        }
        let part = |i: usize| [x[i], x[i + 1], x[i + 2]];
        let mut r = [0.0; 9];
        r.copy_from_slice(&x[..9]);
        lines.push(Line {
            r,
            w: part(9),
            e: part(12),
            tau_complete: part(15),
            tau_simplified: part(18),
        });
    }
    if lines.is_empty() {
        return Err(format!("{path}: no states"));
    }
    Ok(lines)
}

/// Largest over states of max_i |tau_i - ref_i| / max_i |ref_i|.
fn max_rel_error(got: &[[f64; 3]], want: impl Iterator<Item = [f64; 3]>) -> f64 {
    got.iter()
        .zip(want)
        .map(|(g, w)| {
            let scale = w.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            let diff = g
                .iter()
                .zip(&w)
                .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
            diff / scale
        })
        .fold(0.0, f64::max)
}

type Entry = fn(&[f64; 9], &[f64; 3], &[f64; 3]) -> gen::Dynamics;

/// The reference torques of one model in a line of the states file.
type Wanted = fn(&Line) -> [f64; 3];

/// ns per call of each of `runs` timed loops of `reps` passes over `lines`.
fn time_runs(lines: &[Line], f: Entry, runs: usize, reps: usize) -> Vec<f64> {
    (0..runs)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..reps {
                for l in lines {
                    black_box(f(black_box(&l.r), black_box(&l.w), black_box(&l.e)));
                }
            }
            start.elapsed().as_secs_f64() * 1e9 / (reps * lines.len()) as f64
        })
        .collect()
}

fn time(path: &str, runs: &str, reps: &str) -> Result<(), String> {
    let count = |s: &str, what: &str| match s.parse::<usize>() {
        Ok(n) if n > 0 => Ok(n),
        _ => Err(format!("{what} `{s}` is not a positive whole number")),
    };
    let (runs, reps) = (count(runs, "RUNS")?, count(reps, "REPS")?);
    let lines = read_states(path)?;
    let models: [(&str, Entry, Wanted); 2] = [
        ("complete", gen::inverse_dynamics_complete, |l| {
            l.tau_complete
        }),
        ("simplified", gen::inverse_dynamics_simplified, |l| {
            l.tau_simplified
        }),
    ];
    let ops = agile_wrist_codegen::entry_points(&RobotParams::agile_wrist())
        .map_err(|e| format!("the example robot: {e}"))?;
    let mut report = Vec::new();
    for (model, f, want) in models {
        let times = time_runs(&lines, f, runs, reps);
        let cells: Vec<String> = times.iter().map(|t| format!("{t:.3}")).collect();
        println!("rust\t{model}\t{}", cells.join("\t"));
        let got: Vec<[f64; 3]> = lines.iter().map(|l| f(&l.r, &l.w, &l.e).tau).collect();
        let error = max_rel_error(&got, lines.iter().map(want));
        let name = format!("inverse_dynamics_{model}");
        let o = ops
            .iter()
            .find(|e| e.name == name)
            .ok_or_else(|| format!("the generator has no entry point {name}"))?
            .ops;
        report.push(format!(
            "ops\t{model}\t{}\t{}\t{}\t{error:e}",
            o.arithmetic(),
            o.sqrt,
            o.atan2
        ));
    }
    for line in report {
        println!("{line}");
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let result = match args[..] {
        ["states", out] => write_states(out),
        ["time", path, runs, reps] => time(path, runs, reps),
        _ => {
            Err("usage: casadi-peer states OUT.txt | casadi-peer time STATES.txt RUNS REPS".into())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("casadi-peer: error: {message}");
            ExitCode::FAILURE
        }
    }
}

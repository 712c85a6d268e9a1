//! The C99 backend (`agile-wrist codegen --lang c`), compiled by the system C compiler with
//! `-std=c99 -Wall -Wextra -Werror -pedantic` (and `-Wdouble-promotion -Wconversion`) at `-O0`
//! and `-O2`, in both precisions, and run through a harness that reads states on stdin and
//! prints every output of every entry point:
//!
//! - every output equals, bit for bit, the expression graph evaluated in the same precision
//!   (the operations of the Rust code, in the same order), for every entry point the model has;
//! - the angles, rates, torques and powers agree with the `f64` reference within 1e-12
//!   (`f64`, relative to the group) or within the documented `f32` bounds
//!   (`agile_wrist_probes::f32_accuracy`).
//!
//! Without a C compiler (`$CC`, else `cc`), the test fails when `CI=true` and is skipped with a
//! message otherwise.

use std::collections::HashMap;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;
use std::process::{Command, Stdio};

use agile_wrist::generated::row_major;
use agile_wrist::{reference, DynamicModel, PlatformMotion, RobotParams};
use agile_wrist_codegen::expr::{Graph, Node, NodeId};
use agile_wrist_codegen::ir::{Function, Output, Real};
use agile_wrist_codegen::{generate_c, model_for, Atan2, COptions, Precision};
use agile_wrist_probes::f32_accuracy::{self, ANGLE_BOUND, RATE_BOUND, TORQUE_BOUND};
use rand::{RngExt, SeedableRng};

/// Relative tolerance of the f64 C code against the reference (docs/model.md section 9).
const F64_TOL: f64 = 1e-12;

/// Random regular states per precision (on top of the 1,000 instants of the example motion).
const RANDOM: usize = 2000;

const WARNINGS: [&str; 8] = [
    "-std=c99",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-pedantic",
    "-Wdouble-promotion",
    "-Wconversion",
    "-Wshadow",
];

/// The C compiler, or `None` (skip) outside CI; fails in CI.
fn compiler() -> Option<String> {
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_string());
    let found = Command::new(&cc)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if found {
        return Some(cc);
    }
    let in_ci = std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
    assert!(
        !in_ci,
        "no C compiler: `{cc} --version` failed. CI needs one to test the C backend \
         (.ci/run installs gcc when `cc` is missing)"
    );
    eprintln!("SKIPPED: no C compiler (`{cc} --version` failed); set CC or install gcc");
    None
}

/// Every number of an output with its C lvalue below `place`, in order.
fn leaves(output: &Output, place: &str, out: &mut Vec<(String, NodeId)>) {
    match output {
        Output::Scalar(id) => out.push((place.to_string(), *id)),
        Output::Array(ids) => {
            for (i, &id) in ids.iter().enumerate() {
                out.push((format!("{place}[{i}]"), id));
            }
        }
        Output::List(items) | Output::Tuple(items) => {
            for (i, item) in items.iter().enumerate() {
                leaves(item, &format!("{place}[{i}]"), out);
            }
        }
        Output::Struct { fields, .. } => {
            for (name, item) in fields {
                let sub = if place.is_empty() {
                    name.clone()
                } else {
                    format!("{place}.{name}")
                };
                leaves(item, &sub, out);
            }
        }
    }
}

/// The arguments of all functions by name, in order of first appearance, with their lengths.
fn all_args(functions: &[Function]) -> Vec<(String, usize)> {
    let mut args: Vec<(String, usize)> = Vec::new();
    for f in functions {
        for a in &f.args {
            if !args.iter().any(|(n, _)| *n == a.name) {
                args.push((a.name.clone(), a.len));
            }
        }
    }
    args
}

/// A harness that reads the arguments (all of [`all_args`]) of one state per line and prints
/// every leaf of every function on one line, `%.17g` (exact for double and float).
fn harness(functions: &[Function], prefix: &str, header: &str) -> String {
    let args = all_args(functions);
    let total: usize = args.iter().map(|(_, n)| n).sum();
    let mut c = format!(
        "#include <stdio.h>\n#include \"{header}\"\n\nint main(void)\n{{\n    double in[{total}];\n    \
         for (;;) {{\n        int i;\n        for (i = 0; i < {total}; i++) {{\n            if \
         (scanf(\"%lf\", &in[i]) != 1) {{\n                return 0;\n            }}\n        }}\n        {{\n"
    );
    let mut offset = 0;
    for (name, len) in &args {
        let _ = writeln!(
            c,
            "            {prefix}real {name}[{len}];\n            for (i = 0; i < {len}; i++) {{ {name}[i] = ({prefix}real)in[{offset} + i]; }}"
        );
        offset += len;
    }
    for f in functions {
        let names: Vec<&str> = f.args.iter().map(|a| a.name.as_str()).collect();
        let _ = writeln!(
            c,
            "            {{\n                {prefix}{ty} out;\n                {prefix}{name}({args}, &out);",
            ty = f.return_type,
            name = f.name,
            args = names.join(", ")
        );
        let mut l = Vec::new();
        leaves(&f.output, "", &mut l);
        for (place, _) in l {
            let _ = writeln!(
                c,
                "                printf(\" %.17g\", (double)out.{place});"
            );
        }
        c.push_str("            }\n");
    }
    c.push_str("            printf(\"\\n\");\n        }\n    }\n}\n");
    c
}

/// The graph evaluated in f32: constants as the printers write them (rounded once from f64,
/// the type constants by name), `f32` operations, `atan2`.
fn eval_f32(graph: &Graph, args: &[&[f32]], atan2: fn(f32, f32) -> f32) -> Vec<f32> {
    let mut v: Vec<f32> = Vec::with_capacity(graph.len());
    for (id, node) in graph.ids().zip(graph.nodes()) {
        let x = match *node {
            Node::Const(c) => match Precision::F32.constant(graph, id, c) {
                Some(Real::F32(v)) => v,
                other => panic!("constant {id} = {c:?} in f32: {other:?}"),
            },
            Node::Input { arg, index } => args[usize::from(arg)][usize::from(index)],
            Node::Add(a, b) => v[a.index()] + v[b.index()],
            Node::Sub(a, b) => v[a.index()] - v[b.index()],
            Node::Mul(a, b) => v[a.index()] * v[b.index()],
            Node::Div(a, b) => v[a.index()] / v[b.index()],
            Node::Neg(a) => -v[a.index()],
            Node::Sqrt(a) => v[a.index()].sqrt(),
            Node::Atan2(y, x) => atan2(v[y.index()], v[x.index()]),
        };
        v.push(x);
    }
    v
}

/// The inputs of a state by argument name (R row-major, w, e).
fn inputs(m: &PlatformMotion) -> HashMap<&'static str, Vec<f64>> {
    let w: [f64; 3] = m.w.into();
    let e: [f64; 3] = m.e.into();
    // The direct-kinematics tracker: the actuated angles of the pose (zeros where the
    // reference cannot evaluate it) and the pose itself turned by about 0.01 rad as the guess.
    let phi10 =
        agile_wrist::reference::inverse_kinematics(&agile_wrist::RobotParams::agile_wrist(), &m.r)
            .map_or([0.0; 3], |p| p.angles().phi10);
    let guess = agile_wrist::platform::euler_to_rotation([0.01, -0.005, 0.007]) * m.r;
    HashMap::from([
        ("r", row_major(&m.r).to_vec()),
        ("w", w.to_vec()),
        ("e", e.to_vec()),
        ("phi10", phi10.to_vec()),
        ("r_guess", row_major(&guess).to_vec()),
    ])
}

fn compile(cc: &str, dir: &Path, opt: &str, exe: &str, source: &str) {
    let status = Command::new(cc)
        .args(WARNINGS)
        .arg(opt)
        .args(["harness.c", source, "-lm", "-o", exe])
        .current_dir(dir)
        .output()
        .expect("run the C compiler");
    assert!(
        status.status.success(),
        "{cc} {} {opt} failed:\n{}",
        WARNINGS.join(" "),
        String::from_utf8_lossy(&status.stderr)
    );
}

/// Runs harness `exe` with `input` on stdin; its stdout.
fn run_text(dir: &Path, exe: &str, input: &str) -> String {
    let mut child = Command::new(dir.join(exe))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("run the harness");
    let mut stdin = child.stdin.take().expect("stdin");
    let input = input.to_string();
    let writer = std::thread::spawn(move || stdin.write_all(input.as_bytes()));
    let out = child.wait_with_output().expect("harness output");
    writer.join().expect("writer").expect("write the input");
    assert!(out.status.success(), "harness failed");
    String::from_utf8(out.stdout).expect("utf-8")
}

/// [`run_text`], each line split into numbers.
fn run(dir: &Path, exe: &str, input: &str) -> Vec<Vec<f64>> {
    run_text(dir, exe, input)
        .lines()
        .map(|line| {
            line.split_whitespace()
                .map(|x| x.parse::<f64>().unwrap_or_else(|_| panic!("number: {x}")))
                .collect()
        })
        .collect()
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    if d > PI {
        d - 2.0 * PI
    } else {
        d
    }
}

/// Tolerances against the reference: (angles absolute, rates relative, torques relative).
fn tolerances(precision: Precision) -> (f64, f64, f64) {
    match precision {
        Precision::F64 => (F64_TOL, F64_TOL, F64_TOL),
        Precision::F32 => (ANGLE_BOUND, RATE_BOUND, TORQUE_BOUND),
    }
}

/// Compares the named outputs of one function with the reference at state `m`.
fn check_reference(
    name: &str,
    values: &HashMap<String, f64>,
    m: &PlatformMotion,
    precision: Precision,
) {
    let params = RobotParams::agile_wrist();
    let (angle_tol, rate_tol, torque_tol) = tolerances(precision);
    let group = |field: &str| -> [f64; 3] { [0, 1, 2].map(|i| values[&format!("{field}[{i}]")]) };
    let check_group = |what: &str, got: [f64; 3], want: [f64; 3], tol: f64| {
        let scale = want.iter().fold(0.0_f64, |s, x| s.max(x.abs()));
        for leg in 0..3 {
            // Relative to the group; absolute when the whole group is exactly zero (at rest).
            let diff = (got[leg] - want[leg]).abs();
            let err = if scale == 0.0 { diff } else { diff / scale };
            assert!(
                err <= tol,
                "{precision:?} {name}.{what}[{leg}]: C {}, reference {}, relative error {err:e} > {tol:e}\nstate: {m:?}",
                got[leg],
                want[leg]
            );
        }
    };
    let check_angles = |what: &str, got: [f64; 3], want: [f64; 3]| {
        for leg in 0..3 {
            let d = angle_diff(got[leg], want[leg]).abs();
            let tol = angle_tol * want[leg].abs().max(1.0);
            assert!(
                d <= tol,
                "{precision:?} {name}.{what}[{leg}]: C {}, reference {}, difference {d:e} > {tol:e}\nstate: {m:?}",
                got[leg],
                want[leg]
            );
        }
    };
    match name {
        "inverse_kinematics" => {
            let a = reference::inverse_kinematics(&params, &m.r)
                .expect("regular")
                .angles();
            check_angles("phi10", group("phi10"), a.phi10);
            check_angles("phi21", group("phi21"), a.phi21);
            check_angles("phi32", group("phi32"), a.phi32);
        }
        "kinematics" => {
            let k = reference::kinematics(&params, m).expect("regular").joints();
            check_angles("phi10", group("phi10"), k.angles.phi10);
            check_angles("phi21", group("phi21"), k.angles.phi21);
            check_angles("phi32", group("phi32"), k.angles.phi32);
            for (j, joint) in ["10", "21", "32"].iter().enumerate() {
                check_group(
                    &format!("omega{joint}"),
                    group(&format!("omega{joint}")),
                    k.omega[j],
                    rate_tol,
                );
                check_group(
                    &format!("epsilon{joint}"),
                    group(&format!("epsilon{joint}")),
                    k.epsilon[j],
                    rate_tol,
                );
            }
        }
        "inverse_dynamics_complete" | "inverse_dynamics_simplified" => {
            let model = if name.ends_with("complete") {
                DynamicModel::Complete
            } else {
                DynamicModel::Simplified
            };
            let d = reference::inverse_dynamics(&params, m, model).expect("regular");
            check_group("tau", group("tau"), d.tau.into(), torque_tol);
            check_group("omega10", group("omega10"), d.omega10.into(), rate_tol);
            if precision == Precision::F64 {
                check_group("power", group("power"), d.power.into(), F64_TOL);
            }
        }
        // An entry point added later is still checked against the graph above.
        _ => {}
    }
}

/// An `atan2` over one precision.
type Atan2Of<T> = fn(T, T) -> T;

fn check_precision(precision: Precision, atan2: Atan2, random: usize) {
    let Some(cc) = compiler() else { return };
    let params = RobotParams::agile_wrist();
    let options = COptions {
        precision,
        atan2,
        ..COptions::default()
    };
    // The graph evaluated with the atan2 the C code calls.
    let (atan2_f64, atan2_f32): (Atan2Of<f64>, Atan2Of<f32>) = match atan2 {
        Atan2::BranchFree => (
            agile_wrist_generated::atan2,
            agile_wrist_generated::f32::atan2,
        ),
        Atan2::Platform => (f64::atan2, f32::atan2),
    };
    let (header, source) = generate_c(&params, &options).expect("valid robot");
    let m = model_for(&params).expect("valid robot");
    let dir = tempfile::tempdir().expect("temporary folder");
    std::fs::write(dir.path().join(options.header_name()), &header).expect("write header");
    std::fs::write(dir.path().join(options.source_name()), &source).expect("write source");
    let harness_text = harness(&m.functions, "awm_", &options.header_name());
    std::fs::write(dir.path().join("harness.c"), &harness_text).expect("write harness");
    let source_name = options.source_name();
    compile(&cc, dir.path(), "-O0", "harness-O0", &source_name);
    compile(&cc, dir.path(), "-O2", "harness-O2", &source_name);

    let mut states = f32_accuracy::example_states();
    states.extend(f32_accuracy::random_states(random, 0xc0de));
    let args = all_args(&m.functions);
    let mut input = String::new();
    for s in &states {
        let values = inputs(s);
        for (name, len) in &args {
            let v = &values[name.as_str()];
            assert_eq!(v.len(), *len, "argument {name}");
            for x in v {
                let _ = write!(input, "{x:?} ");
            }
        }
        input.push('\n');
    }
    let o0 = run(dir.path(), "harness-O0", &input);
    let o2 = run(dir.path(), "harness-O2", &input);
    assert_eq!(o0.len(), states.len(), "one line per state");
    assert!(o0 == o2, "{precision:?}: -O0 and -O2 builds differ");

    // One graph holds every entry point, and input nodes name arguments by position (the
    // tracker's argument 0 is phi10 where the others' is R), so the graph is evaluated once
    // per distinct argument list of the functions, with that list's values.
    for (s, line) in states.iter().zip(&o2) {
        let values = inputs(s);
        let mut evaluated: HashMap<Vec<String>, Vec<f64>> = HashMap::new();
        let mut expected_for = |names: Vec<String>| -> Vec<f64> {
            evaluated
                .entry(names.clone())
                .or_insert_with(|| {
                    // Every node is evaluated: arguments the function does not take are zeros.
                    let mut fargs: Vec<Vec<f64>> =
                        names.iter().map(|n| values[n.as_str()].clone()).collect();
                    fargs.resize(3, vec![0.0; 9]);
                    for a in &mut fargs {
                        a.resize(9, 0.0);
                    }
                    match precision {
                        Precision::F64 => {
                            let refs: Vec<&[f64]> = fargs.iter().map(Vec::as_slice).collect();
                            m.graph.eval_with_atan2(&refs, atan2_f64)
                        }
                        Precision::F32 => {
                            let single: Vec<Vec<f32>> = fargs
                                .iter()
                                .map(|a| a.iter().map(|&x| x as f32).collect())
                                .collect();
                            let refs: Vec<&[f32]> = single.iter().map(Vec::as_slice).collect();
                            eval_f32(&m.graph, &refs, atan2_f32)
                                .into_iter()
                                .map(f64::from)
                                .collect()
                        }
                    }
                })
                .clone()
        };
        let mut column = 0;
        for f in &m.functions {
            let expected = expected_for(f.args.iter().map(|a| a.name.clone()).collect());
            let mut l = Vec::new();
            leaves(&f.output, "", &mut l);
            let mut named = HashMap::new();
            for (place, id) in l {
                let got = line[column];
                let want = expected[id.index()];
                assert!(
                    got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                    "{precision:?} {atan2:?} {}.{place}: C {got:e}, graph {want:e}\nstate: {s:?}",
                    f.name
                );
                named.insert(place, got);
                column += 1;
            }
            check_reference(&f.name, &named, s, precision);
        }
        assert_eq!(column, line.len(), "every printed number is checked");
    }
}

#[test]
fn c_backend_f64_compiles_cleanly_and_matches_the_graph_and_the_reference() {
    check_precision(Precision::F64, Atan2::BranchFree, RANDOM);
}

#[test]
fn c_backend_f32_compiles_cleanly_and_matches_the_graph_and_the_f32_bounds() {
    check_precision(Precision::F32, Atan2::BranchFree, RANDOM);
}

#[test]
fn c_backend_with_the_platform_atan2_matches_the_graph_and_the_reference() {
    // The rest of the code is the same as with the branch-free atan2: fewer random states.
    check_precision(Precision::F64, Atan2::Platform, RANDOM / 10);
    check_precision(Precision::F32, Atan2::Platform, RANDOM / 10);
}

/// Points of the whole plane for the atan2 comparison: every pair of special values (signed
/// zeros, subnormals, 1, the largest number, infinities, NaN) and random points over every
/// binade and over the unit square.
fn plane_points() -> Vec<(f64, f64)> {
    let specials = [
        0.0,
        -0.0,
        5e-324,
        -5e-324,
        f64::MIN_POSITIVE,
        1.0,
        -1.0,
        0.75,
        f64::MAX,
        -f64::MAX,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ];
    let mut points: Vec<(f64, f64)> = specials
        .iter()
        .flat_map(|&y| specials.iter().map(move |&x| (y, x)))
        .collect();
    let mut rng = rand::rngs::StdRng::seed_from_u64(0xa7a2);
    for _ in 0..20_000 {
        let any = |rng: &mut rand::rngs::StdRng| {
            let e: i32 = rng.random_range(-1000..1000);
            rng.random_range(-2.0..2.0) * 2f64.powi(e)
        };
        points.push((any(&mut rng), any(&mut rng)));
        points.push((rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)));
    }
    points
}

/// `<prefix>atan2` of the C code is the Rust function bit for bit (a NaN as NaN), over the
/// plane, in both precisions and at -O0 and -O2.
#[test]
fn c_atan2_is_the_rust_atan2_bit_for_bit() {
    let Some(cc) = compiler() else { return };
    let points = plane_points();
    let mut input = String::new();
    for (y, x) in &points {
        let _ = writeln!(input, "{y:?} {x:?}");
    }
    for precision in [Precision::F64, Precision::F32] {
        let options = COptions {
            precision,
            ..COptions::default()
        };
        let (header, source) =
            generate_c(&RobotParams::agile_wrist(), &options).expect("valid robot");
        let dir = tempfile::tempdir().expect("temporary folder");
        std::fs::write(dir.path().join(options.header_name()), &header).expect("write header");
        std::fs::write(dir.path().join(options.source_name()), &source).expect("write source");
        let (uint, bits) = match precision {
            Precision::F64 => ("uint64_t", "u.f = awm_atan2(y, x);"),
            Precision::F32 => ("uint32_t", "u.f = awm_atan2((float)y, (float)x);"),
        };
        let harness = format!(
            "#include <stdint.h>\n#include <stdio.h>\n#include \"{}\"\n\nint main(void)\n{{\n    double y, x;\n    \
             union {{ awm_real f; {uint} u; }} u;\n    while (scanf(\"%lf %lf\", &y, &x) == 2) {{\n        \
             {bits}\n        printf(\"%llu\\n\", (unsigned long long)u.u);\n    }}\n    \
             return 0;\n}}\n",
            options.header_name()
        );
        std::fs::write(dir.path().join("harness.c"), harness).expect("write harness");
        for opt in ["-O0", "-O2"] {
            compile(&cc, dir.path(), opt, "atan2", &options.source_name());
            let lines: Vec<u64> = run_text(dir.path(), "atan2", &input)
                .lines()
                .map(|l| l.parse().expect("bits"))
                .collect();
            assert_eq!(lines.len(), points.len(), "one line per point");
            for (&(y, x), &c) in points.iter().zip(&lines) {
                let rust = match precision {
                    Precision::F64 => agile_wrist_generated::atan2(y, x).to_bits(),
                    Precision::F32 => {
                        u64::from(agile_wrist_generated::f32::atan2(y as f32, x as f32).to_bits())
                    }
                };
                // The same bits, or NaN on both sides: a NaN's sign and payload are not
                // promised (docs/model.md section 12, "NaN results").
                let is_nan = |bits: u64| match precision {
                    Precision::F64 => f64::from_bits(bits).is_nan(),
                    Precision::F32 => u32::try_from(bits).is_ok_and(|b| f32::from_bits(b).is_nan()),
                };
                assert!(
                    c == rust || (is_nan(c) && is_nan(rust)),
                    "{precision:?} {opt}: C {c:#x} and Rust {rust:#x}: atan2({y:e}, {x:e})"
                );
            }
        }
    }
}

/// Pieces of hostile robot names: what ends, opens or splices a C comment (also through a
/// trigraph), controls, bidirectional overrides and isolates, other non-ASCII text, and code.
const HOSTILE_PIECES: [&str; 24] = [
    "*/",
    "/*",
    "*",
    "/",
    "\\",
    "\\\n",
    "??/",
    "??/\n",
    "?",
    "\n",
    "\r\n",
    "\t",
    "\u{0}",
    "\u{7f}",
    "\u{202e}",
    "\u{2066}",
    "\u{feff}",
    "é",
    "😀",
    "//",
    "int injected = 42;",
    "#define awm_real int",
    "\"",
    " ",
];

/// The tester's names, then `random` seeded names of 1 to 8 hostile pieces.
fn hostile_names(random: usize) -> Vec<String> {
    let mut names: Vec<String> = [
        "*\\\n/ int injected = 42; /*",
        "x /* y",
        "a\u{202e}b",
        "tail\\",
        "ends with a splice ??/",
        "*",
        "/",
    ]
    .map(String::from)
    .to_vec();
    let mut rng = rand::rngs::StdRng::seed_from_u64(0x7a11_c0de);
    for _ in 0..random {
        let n = rng.random_range(1..=8);
        names.push(
            (0..n)
                .map(|_| HOSTILE_PIECES[rng.random_range(0..HOSTILE_PIECES.len())])
                .collect(),
        );
    }
    names
}

/// `cc -std=c99 -E -P` of the source in `dir` (with its header): the code without comments,
/// after line splicing and trigraphs, as the compiler sees it.
fn preprocessed(cc: &str, dir: &Path, source: &str) -> String {
    let out = Command::new(cc)
        .args(["-std=c99", "-E", "-P", source])
        .current_dir(dir)
        .output()
        .expect("run the C preprocessor");
    assert!(
        out.status.success(),
        "{cc} -E failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Seeded property test: for every name the loader accepts (hostile pieces: comment ends and
/// starts, backslash-newline and trigraph splices, controls, bidirectional characters, code),
/// the C output is ASCII, compiles under the strict flags (`-Wcomment` in `-Wall`, gcc's
/// default `-Wbidi-chars`, `-Werror`), and preprocesses to exactly the code of a plain name:
/// nothing of the name leaves its comments. The Rust output of the same names parses and
/// differs from the plain name's only in its ASCII header comment.
#[test]
fn hostile_robot_names_stay_inside_comments_seeded() {
    let Some(cc) = compiler() else { return };
    let options = COptions::default();
    let with_name = |name: &str| RobotParams {
        name: name.to_owned(),
        ..RobotParams::agile_wrist()
    };
    let dir = tempfile::tempdir().expect("temporary folder");
    let write = |params: &RobotParams| {
        let (header, source) = generate_c(params, &options).expect("valid robot");
        std::fs::write(dir.path().join(options.header_name()), &header).expect("write header");
        std::fs::write(dir.path().join(options.source_name()), &source).expect("write source");
        (header, source)
    };
    write(&with_name("plain"));
    let plain_code = preprocessed(&cc, dir.path(), &options.source_name());
    let rust = |params: &RobotParams| {
        agile_wrist_codegen::generate(params, &agile_wrist_codegen::Options::default())
            .expect("valid robot")
    };
    let plain_rust = rust(&with_name("plain"));
    let body = |code: &str| -> String {
        code.lines()
            .skip_while(|l| l.starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    let mut accepted = 0;
    for (case, name) in hostile_names(40).iter().enumerate() {
        // Only names the loader accepts (a TOML round trip of the example robot).
        let Ok(params) = RobotParams::from_toml_str(&with_name(name).to_toml_string()) else {
            continue;
        };
        assert_eq!(&params.name, name, "the loader keeps the name");
        accepted += 1;
        let (header, source) = write(&params);
        assert!(
            header.is_ascii() && source.is_ascii(),
            "case {case} {name:?}: non-ASCII output"
        );
        let status = Command::new(&cc)
            .args(WARNINGS)
            .args(["-fsyntax-only", &options.source_name()])
            .current_dir(dir.path())
            .output()
            .expect("run the C compiler");
        assert!(
            status.status.success(),
            "case {case} {name:?}: {cc} {} failed:\n{}\nbanner:\n{}",
            WARNINGS.join(" "),
            String::from_utf8_lossy(&status.stderr),
            &header[..header.len().min(600)]
        );
        assert!(
            preprocessed(&cc, dir.path(), &options.source_name()) == plain_code,
            "case {case} {name:?}: the name changed the code\n{}",
            &header[..header.len().min(600)]
        );
        if case < 12 {
            let code = rust(&params);
            let head: String = code.lines().take_while(|l| l.starts_with("//")).collect();
            assert!(head.is_ascii(), "case {case} {name:?}: {head}");
            assert!(body(&code) == body(&plain_rust), "case {case} {name:?}");
            syn::parse_file(&code).unwrap_or_else(|e| panic!("case {case} {name:?}: {e}"));
        }
    }
    assert!(
        accepted >= 40,
        "only {accepted} names were accepted by the loader"
    );
}

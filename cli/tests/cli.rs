//! The command-line program `agile-wrist`, run as a user would: files written, report printed,
//! errors reported with exit code 1 and a message, never a panic.

use std::f64::consts::PI;
use std::fs;
use std::path::Path;

use agile_wrist::RobotParams;
use agile_wrist_cli::plot::{COMPLETE_LABEL, SIMPLIFIED_LABEL};
use agile_wrist_cli::recorder::CSV_HEADER;

mod support;

use support::{agile_wrist, text};

/// A fresh temporary folder, removed when dropped.
fn temp_dir(_what: &str) -> tempfile::TempDir {
    tempfile::tempdir().expect("create a temporary folder")
}

/// Runs `example` and expects success; returns stdout.
fn run_example(out: &Path, extra: &[&str]) -> String {
    let out = out.to_str().expect("utf-8 path");
    let mut args = vec!["example", "--out", out];
    args.extend_from_slice(extra);
    let output = agile_wrist(&args);
    assert!(
        output.status.success(),
        "agile-wrist {args:?} failed with {}\nstdout:\n{}\nstderr:\n{}",
        output.status,
        text(&output.stdout),
        text(&output.stderr)
    );
    text(&output.stdout)
}

/// Runs `agile-wrist args` and expects failure without a panic; returns stderr.
fn run_failing(args: &[&str], expected_code: i32) -> String {
    let output = agile_wrist(args);
    let stderr = text(&output.stderr);
    assert_eq!(
        output.status.code(),
        Some(expected_code),
        "agile-wrist {args:?}\nstdout:\n{}\nstderr:\n{stderr}",
        text(&output.stdout)
    );
    assert!(!stderr.contains("panicked"), "panic in {args:?}:\n{stderr}");
    assert!(!stderr.trim().is_empty(), "no message for {args:?}");
    stderr
}

/// The data rows of example.csv as numbers; checks the header on the way.
fn read_csv(path: &Path) -> Vec<Vec<f64>> {
    let content = fs::read_to_string(path).expect("read example.csv");
    let mut lines = content.lines();
    assert_eq!(lines.next(), Some(CSV_HEADER));
    lines
        .enumerate()
        .map(|(n, line)| {
            line.split(',')
                .map(|field| {
                    field
                        .parse::<f64>()
                        .unwrap_or_else(|e| panic!("row {n}: `{field}` is not a number: {e}"))
                })
                .collect()
        })
        .collect()
}

#[test]
fn example_writes_csv_plots_and_summary() {
    let tmp = temp_dir("example");
    // A folder that does not exist yet: the program creates it.
    let out = tmp.path().join("results").join("nested");
    let stdout = run_example(&out, &["--steps", "20"]);

    let csv = fs::read_to_string(out.join("example.csv")).expect("example.csv");
    assert_eq!(csv.lines().next(), Some(CSV_HEADER));
    let rows = read_csv(&out.join("example.csv"));
    assert_eq!(rows.len(), 21, "20 steps give 21 instants");
    for (n, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), 28, "row {n}");
        assert!(row.iter().all(|x| x.is_finite()), "row {n}: {row:?}");
    }
    // Full double precision: every field in `{:.16e}` form (17 significant digits).
    let first_data_line = csv.lines().nth(1).expect("a data line");
    for field in first_data_line.split(',') {
        let mantissa = field
            .trim_start_matches('-')
            .split('e')
            .next()
            .unwrap_or("");
        assert_eq!(
            mantissa.len(),
            18,
            "`{field}` is not written with 17 digits"
        );
    }

    for (file, quantity) in [("torques.svg", "[N m]"), ("powers.svg", "[W]")] {
        let svg = fs::read_to_string(out.join(file)).expect(file);
        assert!(svg.contains("<svg"), "{file} is not an SVG");
        for label in [COMPLETE_LABEL, SIMPLIFIED_LABEL, "time t [s]", quantity] {
            assert!(svg.contains(label), "{file} lacks {label:?}");
        }
    }

    for expected in [
        "peak |tau| [N m]",
        "peak |p| [W]",
        "net work [J]",
        "int |p| dt [J]",
        "21 instants",
        "example.csv",
    ] {
        assert!(
            stdout.contains(expected),
            "summary lacks {expected:?}:\n{stdout}"
        );
    }
    for leg in ["A", "B", "C"] {
        for model in ["complete", "simplified"] {
            let line = stdout.lines().find(|line| {
                let mut words = line.split_whitespace();
                words.next() == Some(leg) && words.next() == Some(model)
            });
            let line = line.unwrap_or_else(|| panic!("no line for {leg} {model}:\n{stdout}"));
            let numbers: Vec<f64> = line
                .split_whitespace()
                .skip(2)
                .map(|s| s.parse().expect("a number"))
                .collect();
            assert_eq!(numbers.len(), 4, "{line}");
            assert!(numbers.iter().all(|x| x.is_finite()), "{line}");
            // Peaks are magnitudes; |net work| <= integral of |p|.
            assert!(numbers[0] > 0.0 && numbers[1] >= 0.0, "{line}");
            assert!(numbers[2].abs() <= numbers[3] + 1e-12, "{line}");
        }
    }
}

#[test]
fn time_runs_from_zero_to_one_and_starts_at_the_home_pose() {
    let tmp = temp_dir("home");
    run_example(tmp.path(), &["--steps", "20", "--engine", "reference"]);
    let rows = read_csv(&tmp.path().join("example.csv"));
    for (j, row) in rows.iter().enumerate() {
        let expected = j as f64 / 20.0;
        assert!(
            (row[0] - expected).abs() < 1e-15,
            "t of row {j} is {}",
            row[0]
        );
    }
    assert_eq!(rows[0][0], 0.0);
    assert_eq!(rows[20][0], 1.0);
    // docs/model.md section 4: at R = identity phi10 = -pi/4 for every leg; the motion starts at rest.
    for (leg, phi10) in ["A", "B", "C"].iter().zip(&rows[0][1..4]) {
        assert!(
            (phi10 + PI / 4.0).abs() < 1e-12,
            "phi10_{leg} at t = 0 is {phi10}, expected -pi/4"
        );
    }
    for omega10 in &rows[0][10..13] {
        assert!(omega10.abs() < 1e-12, "omega10 at t = 0 is {omega10}");
    }
}

#[test]
fn a_single_step_gives_both_ends_of_the_motion() {
    let tmp = temp_dir("one-step");
    run_example(tmp.path(), &["--steps", "1"]);
    let rows = read_csv(&tmp.path().join("example.csv"));
    let t: Vec<f64> = rows.iter().map(|row| row[0]).collect();
    assert_eq!(t, [0.0, 1.0]);
}

#[test]
fn a_robot_file_gives_the_same_results_as_the_built_in_robot() {
    let tmp = temp_dir("robot-file");
    let robot = tmp.path().join("agile_wrist.toml");
    fs::write(&robot, RobotParams::agile_wrist().to_toml_string()).expect("write robot");
    let built_in = tmp.path().join("built-in");
    let from_file = tmp.path().join("from-file");
    run_example(&built_in, &["--steps", "5"]);
    let stdout = run_example(
        &from_file,
        &["--steps", "5", "--robot", robot.to_str().expect("utf-8")],
    );
    assert!(stdout.contains("agile_wrist.toml"), "{stdout}");
    let a = fs::read_to_string(built_in.join("example.csv")).expect("csv");
    let b = fs::read_to_string(from_file.join("example.csv")).expect("csv");
    assert_eq!(a, b);
}

#[test]
fn a_missing_robot_file_is_reported() {
    let tmp = temp_dir("missing-robot");
    let robot = tmp.path().join("no_such_robot.toml");
    let out = tmp.path().join("out");
    let stderr = run_failing(
        &[
            "example",
            "--out",
            out.to_str().expect("utf-8"),
            "--robot",
            robot.to_str().expect("utf-8"),
        ],
        1,
    );
    assert!(stderr.contains("no_such_robot.toml"), "{stderr}");
    assert!(!out.exists(), "nothing is written on error");
}

#[test]
fn a_malformed_robot_file_is_reported_with_its_line() {
    let tmp = temp_dir("malformed-robot");
    let robot = tmp.path().join("broken.toml");
    fs::write(&robot, "name = \"broken\"\ntheta_b = [oops\n").expect("write robot");
    let stderr = run_failing(
        &[
            "example",
            "--out",
            tmp.path().to_str().expect("utf-8"),
            "--robot",
            robot.to_str().expect("utf-8"),
        ],
        1,
    );
    assert!(stderr.contains("broken.toml"), "{stderr}");
    assert!(stderr.contains("line"), "{stderr}");
}

#[test]
fn invalid_robot_parameters_are_reported_by_name() {
    let tmp = temp_dir("invalid-robot");
    let mut params = RobotParams::agile_wrist();
    params.proximal.mass = -1.0;
    let robot = tmp.path().join("negative_mass.toml");
    fs::write(&robot, params.to_toml_string()).expect("write robot");
    let stderr = run_failing(
        &[
            "example",
            "--out",
            tmp.path().to_str().expect("utf-8"),
            "--robot",
            robot.to_str().expect("utf-8"),
        ],
        1,
    );
    assert!(stderr.contains("proximal.mass"), "{stderr}");
}

#[test]
fn an_unreachable_motion_is_reported_with_its_instant() {
    // Links of 0.3 rad each cannot bridge the 90 degrees between actuator and platform axes.
    let tmp = temp_dir("unreachable");
    let mut params = RobotParams::agile_wrist();
    params.beta = 0.3;
    params.gamma = 0.3;
    let robot = tmp.path().join("short_links.toml");
    fs::write(&robot, params.to_toml_string()).expect("write robot");
    let out = tmp.path().join("out");
    let stderr = run_failing(
        &[
            "example",
            "--out",
            out.to_str().expect("utf-8"),
            "--robot",
            robot.to_str().expect("utf-8"),
        ],
        1,
    );
    assert!(stderr.contains("unreachable"), "{stderr}");
    assert!(stderr.contains("t = 0 s"), "{stderr}");
    assert!(!out.exists(), "nothing is written on error");
}

#[test]
fn an_output_path_that_is_a_file_is_reported() {
    let tmp = temp_dir("out-is-file");
    let file = tmp.path().join("not_a_folder");
    fs::write(&file, "x").expect("write file");
    let stderr = run_failing(
        &[
            "example",
            "--out",
            file.to_str().expect("utf-8"),
            "--steps",
            "2",
        ],
        1,
    );
    assert!(stderr.contains("not_a_folder"), "{stderr}");
}

#[test]
fn zero_or_invalid_steps_are_rejected_as_usage_errors() {
    let tmp = temp_dir("zero-steps");
    let out = tmp.path().join("out");
    let out = out.to_str().expect("utf-8");
    // clap reports usage errors with exit code 2.
    let stderr = run_failing(&["example", "--out", out, "--steps", "0"], 2);
    assert!(stderr.contains("at least 1"), "{stderr}");
    let stderr = run_failing(&["example", "--out", out, "--steps", "-5"], 2);
    assert!(stderr.contains("at least 1, got -5"), "{stderr}");
    let stderr = run_failing(&["example", "--out", out, "--steps", "2.5"], 2);
    assert!(stderr.contains("not a whole number"), "{stderr}");
    let stderr = run_failing(&["example", "--out", out, "--engine", "magic"], 2);
    assert!(
        stderr.contains("reference"),
        "lists the possible engines: {stderr}"
    );
    let stderr = run_failing(&["example"], 2);
    assert!(stderr.contains("--out"), "{stderr}");
    assert!(!Path::new(out).exists());
}

#[test]
fn generated_engine_gives_the_reference_csv_within_1e_12() {
    let reference = temp_dir("engine-reference");
    let generated = temp_dir("engine-generated");
    run_example(reference.path(), &["--steps", "50"]);
    let stdout = run_example(
        generated.path(),
        &["--steps", "50", "--engine", "generated"],
    );
    assert!(stdout.contains("generated engine"), "{stdout}");
    let a = read_csv(&reference.path().join("example.csv"));
    let b = read_csv(&generated.path().join("example.csv"));
    assert_eq!(a.len(), b.len());
    // Relative to each column's largest magnitude, so values crossing zero compare fairly.
    for col in 0..a[0].len() {
        let scale = a.iter().fold(0.0_f64, |m, row| m.max(row[col].abs()));
        for (row_a, row_b) in a.iter().zip(&b) {
            let err = (row_a[col] - row_b[col]).abs();
            assert!(
                err <= 1e-12 * row_a[col].abs().max(scale),
                "column {col} at t = {}: reference {:e}, generated {:e}",
                row_a[0],
                row_a[col],
                row_b[col]
            );
        }
    }
    assert!(generated.path().join("torques.svg").exists());
}

#[test]
fn generated_engine_refuses_a_robot_it_was_not_generated_for() {
    let out = temp_dir("engine-mismatch");
    let robot = support::workspace_root().join("robots/non-orthogonal.toml");
    let stderr = run_failing(
        &[
            "example",
            "--out",
            out.path().to_str().expect("utf-8 path"),
            "--engine",
            "generated",
            "--robot",
            robot.to_str().expect("utf-8 path"),
        ],
        1,
    );
    assert!(stderr.contains("agile-wrist codegen"), "{stderr}");
    assert!(!out.path().join("example.csv").exists());
}

#[test]
fn codegen_writes_the_checked_in_code_for_the_example_robot() {
    let dir = temp_dir("codegen");
    let out = dir.path().join("robot.rs");
    let robot = support::workspace_root().join("robots/agile-wrist.toml");
    let args = [
        "codegen",
        "--robot",
        robot.to_str().expect("utf-8 path"),
        "--out",
        out.to_str().expect("utf-8 path"),
        "--math",
        "std-feature",
        "--batch",
    ];
    let first = agile_wrist(&args);
    assert!(first.status.success(), "{}", text(&first.stderr));
    assert!(
        text(&first.stdout).starts_with("wrote "),
        "{}",
        text(&first.stdout)
    );
    let checked_in =
        fs::read_to_string(support::workspace_root().join("generated/src/agile_wrist.rs"))
            .expect("checked-in generated code");
    assert_eq!(fs::read_to_string(&out).expect("written file"), checked_in);
    // A second run finds nothing to change and leaves the file alone.
    let second = agile_wrist(&args);
    assert!(
        text(&second.stdout).starts_with("unchanged "),
        "{}",
        text(&second.stdout)
    );
}

#[test]
fn codegen_reports_an_invalid_robot_and_writes_nothing() {
    let dir = temp_dir("codegen-invalid");
    let robot = dir.path().join("bad.toml");
    let params = RobotParams::agile_wrist();
    let bad = params
        .to_toml_string()
        .replace("modes = [1, 1, 1]", "modes = [1, 0, 1]");
    fs::write(&robot, bad).expect("write robot file");
    let out = dir.path().join("robot.rs");
    let stderr = run_failing(
        &[
            "codegen",
            "--robot",
            robot.to_str().expect("utf-8 path"),
            "--out",
            out.to_str().expect("utf-8 path"),
        ],
        1,
    );
    assert!(stderr.contains("modes[1]"), "{stderr}");
    assert!(!out.exists());
}

/// `ops` prints one line per entry point with the generator's counts (which
/// `codegen/tests/op_counts.rs` checks against the emitted source), in the column order of
/// the header.
#[test]
fn ops_prints_the_counts_of_every_entry_point() {
    let output = agile_wrist(&["ops"]);
    assert!(output.status.success());
    let stdout = text(&output.stdout);
    let header = stdout
        .lines()
        .find(|l| l.starts_with("entry point"))
        .unwrap_or_else(|| panic!("no header in\n{stdout}"));
    let columns: Vec<&str> = header.split_whitespace().skip(2).collect();
    assert_eq!(columns, agile_wrist_codegen::OpCounts::COLUMN_NAMES);
    let entry_points =
        agile_wrist_codegen::entry_points(&RobotParams::agile_wrist()).expect("valid robot");
    let rows = stdout.lines().skip_while(|l| !l.starts_with("---")).skip(1);
    assert_eq!(
        rows.count(),
        entry_points.len(),
        "one line per entry point:\n{stdout}"
    );
    for e in entry_points {
        let line = stdout
            .lines()
            .find(|l| l.starts_with(&format!("{} ", e.name)))
            .unwrap_or_else(|| panic!("no line for {} in\n{stdout}", e.name));
        let numbers: Vec<usize> = line
            .split_whitespace()
            .skip(1)
            .map(|n| n.parse().expect("counts are numbers"))
            .collect();
        assert_eq!(numbers, e.ops.columns(), "{line}");
    }
}

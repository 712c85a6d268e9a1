//! Regressions found by a hostile tester: output to stdout, the output folder checked before
//! any computing, no partial results, bounded plots, messages that name the real problem.

use std::fs;
use std::path::Path;
use std::process::Command;

use agile_wrist::RobotParams;
use agile_wrist_codegen::{generate, MathBackend, Options};

mod support;

use support::{agile_wrist, text};

/// Runs `agile-wrist args` and expects exit code 1 without a panic; returns stderr.
fn run_failing(args: &[&str]) -> String {
    let output = agile_wrist(args);
    let stderr = text(&output.stderr);
    assert_eq!(
        output.status.code(),
        Some(1),
        "agile-wrist {args:?}\nstdout:\n{}\nstderr:\n{stderr}",
        text(&output.stdout)
    );
    assert!(!stderr.contains("panicked"), "panic in {args:?}:\n{stderr}");
    stderr
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .expect("list folder")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn utf8(path: &Path) -> &str {
    path.to_str().expect("utf-8 path")
}

/// `--out` a descriptor link with stdout redirected to a file: the file gets exactly the code,
/// the status line goes to stderr, and the link stays a link. The link is a private copy of
/// `/dev/stdout` (`-> /proc/self/fd/1`), so that a regression cannot replace the system's own
/// (which `codegen --out /dev/stdout` did as root).
#[cfg(unix)]
#[test]
fn codegen_out_a_descriptor_link_writes_the_code_in_place_and_keeps_the_link() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let link = dir.path().join("stdout");
    std::os::unix::fs::symlink("/proc/self/fd/1", &link).expect("link");
    let robot_rs = dir.path().join("robot.rs");
    let output = Command::new(env!("CARGO_BIN_EXE_agile-wrist"))
        .args(["codegen", "--out", utf8(&link), "--math", "libm"])
        .stdout(fs::File::create(&robot_rs).expect("create robot.rs"))
        .output()
        .expect("run agile-wrist");
    let stderr = text(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    let expected = generate(
        &RobotParams::agile_wrist(),
        &Options {
            math: MathBackend::Libm,
            ..Options::default()
        },
    )
    .expect("valid robot");
    let written = fs::read_to_string(&robot_rs).expect("read robot.rs");
    assert!(
        written == expected,
        "robot.rs is not the generated code; it starts with:\n{}",
        &written[..written.len().min(300)]
    );
    assert!(stderr.contains("wrote"), "{stderr}");
    let meta = fs::symlink_metadata(&link).expect("link metadata");
    assert!(meta.file_type().is_symlink(), "the link was replaced");
    assert_eq!(names(dir.path()), ["robot.rs", "stdout"]);
}

#[test]
fn codegen_out_dash_prints_exactly_the_code_on_stdout_and_the_status_on_stderr() {
    let cwd = tempfile::tempdir().expect("temporary folder");
    let output = Command::new(env!("CARGO_BIN_EXE_agile-wrist"))
        .args(["codegen", "--out", "-", "--math", "libm"])
        .current_dir(cwd.path())
        .output()
        .expect("run agile-wrist");
    assert!(output.status.success(), "{}", text(&output.stderr));
    let expected = generate(
        &RobotParams::agile_wrist(),
        &Options {
            math: MathBackend::Libm,
            ..Options::default()
        },
    )
    .expect("valid robot");
    assert!(
        output.stdout == expected.as_bytes(),
        "stdout is not the generated code; it starts with:\n{}",
        text(&output.stdout[..output.stdout.len().min(300)])
    );
    let stderr = text(&output.stderr);
    assert!(stderr.contains("wrote"), "{stderr}");
    assert!(stderr.contains("stdout"), "{stderr}");
    assert!(names(cwd.path()).is_empty(), "no file named `-` is created");
}

#[test]
fn example_checks_the_output_folder_before_computing() {
    // The robot cannot reach the very first pose: if the motion were computed first, the
    // model error would be reported instead of the folder problem.
    let tmp = tempfile::tempdir().expect("temporary folder");
    let mut params = RobotParams::agile_wrist();
    params.beta = 0.3;
    params.gamma = 0.3;
    let robot = tmp.path().join("short_links.toml");
    fs::write(&robot, params.to_toml_string()).expect("write robot");
    let file = tmp.path().join("not_a_folder");
    fs::write(&file, "keep me").expect("write file");
    let stderr = run_failing(&["example", "--out", utf8(&file), "--robot", utf8(&robot)]);
    assert!(stderr.contains("not_a_folder"), "{stderr}");
    assert!(stderr.contains("not a folder"), "{stderr}");
    assert!(!stderr.contains("unreachable"), "computed first: {stderr}");
    assert_eq!(fs::read_to_string(&file).expect("read"), "keep me");
}

#[test]
fn a_file_that_cannot_be_replaced_leaves_the_previous_results_intact() {
    let tmp = tempfile::tempdir().expect("temporary folder");
    let out = tmp.path().join("results");
    let first = agile_wrist(&["example", "--out", utf8(&out), "--steps", "5"]);
    assert!(first.status.success(), "{}", text(&first.stderr));
    let csv_before = fs::read(out.join("example.csv")).expect("example.csv");
    let powers_before = fs::read(out.join("powers.svg")).expect("powers.svg");
    fs::remove_file(out.join("torques.svg")).expect("remove torques.svg");
    fs::create_dir(out.join("torques.svg")).expect("torques.svg as a folder");

    let stderr = run_failing(&["example", "--out", utf8(&out), "--steps", "7"]);
    assert!(stderr.contains("torques.svg"), "{stderr}");
    assert!(
        fs::read(out.join("example.csv")).expect("example.csv") == csv_before,
        "example.csv was overwritten"
    );
    assert!(
        fs::read(out.join("powers.svg")).expect("powers.svg") == powers_before,
        "powers.svg was overwritten"
    );
    assert_eq!(
        names(&out),
        ["example.csv", "powers.svg", "torques.svg"],
        "temporary files left behind"
    );
}

#[test]
fn a_successful_run_leaves_no_temporary_files() {
    let tmp = tempfile::tempdir().expect("temporary folder");
    for steps in ["3", "4"] {
        let output = agile_wrist(&["example", "--out", utf8(tmp.path()), "--steps", steps]);
        assert!(output.status.success(), "{}", text(&output.stderr));
    }
    assert_eq!(
        names(tmp.path()),
        ["example.csv", "powers.svg", "torques.svg"]
    );
    let csv = fs::read_to_string(tmp.path().join("example.csv")).expect("csv");
    assert_eq!(
        csv.lines().count(),
        1 + 5,
        "the second run replaced the first"
    );
}

/// The number of points of every polyline drawn in the complete model's colour (solid
/// curves; the first one is the legend sample).
fn complete_curve_points(svg: &str) -> Vec<usize> {
    svg.split("<polyline")
        .skip(1)
        .filter(|element| element.contains("stroke=\"#1F57A0\""))
        .map(|element| {
            let points = element
                .split("points=\"")
                .nth(1)
                .and_then(|rest| rest.split('"').next())
                .unwrap_or("");
            points.split_whitespace().count()
        })
        .collect()
}

#[test]
fn long_motions_are_plotted_with_a_bounded_number_of_points() {
    // 20,001 instants of a smooth motion: the plot keeps every bucket's extremes, a few
    // points per pixel column, not every sample (which made 275 MB plots for 1e7 steps).
    let tmp = tempfile::tempdir().expect("temporary folder");
    let output = agile_wrist(&[
        "example",
        "--out",
        utf8(tmp.path()),
        "--steps",
        "20000",
        "--engine",
        "generated",
    ]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    for file in ["torques.svg", "powers.svg"] {
        let svg = fs::read_to_string(tmp.path().join(file)).expect(file);
        let curves = complete_curve_points(&svg);
        // The legend sample and one curve per actuator.
        assert_eq!(curves.len(), 4, "{file}: {curves:?}");
        for &points in &curves[1..] {
            assert!(
                (100..=3000).contains(&points),
                "{file}: {points} points in a curve of 20,001 instants"
            );
        }
    }
    let csv = fs::read_to_string(tmp.path().join("example.csv")).expect("csv");
    assert_eq!(
        csv.lines().count(),
        1 + 20_001,
        "the CSV keeps every instant"
    );
}

#[test]
fn generated_engine_names_the_first_parameter_that_differs() {
    let tmp = tempfile::tempdir().expect("temporary folder");
    let mut params = RobotParams::agile_wrist();
    params.gravity = [0.0, 0.0, -9.8];
    let robot = tmp.path().join("weak_gravity.toml");
    fs::write(&robot, params.to_toml_string()).expect("write robot");
    let out = tmp.path().join("out");
    let stderr = run_failing(&[
        "example",
        "--out",
        utf8(&out),
        "--engine",
        "generated",
        "--robot",
        utf8(&robot),
    ]);
    assert!(
        stderr.contains("gravity differs: [0, 0, -9.81] expected, [0, 0, -9.8] given"),
        "{stderr}"
    );
    assert!(
        !out.exists() || names(&out).is_empty(),
        "nothing is written"
    );

    // A field of a body (a lighter platform keeps its inertia possible).
    let mut params = RobotParams::agile_wrist();
    params.platform.mass = 1.4;
    fs::write(&robot, params.to_toml_string()).expect("write robot");
    let stderr = run_failing(&[
        "example",
        "--out",
        utf8(&out),
        "--engine",
        "generated",
        "--robot",
        utf8(&robot),
    ]);
    assert!(
        stderr.contains("platform.mass differs: 1.5 expected, 1.4 given"),
        "{stderr}"
    );
}

#[test]
fn generated_engine_accepts_the_example_robot_under_another_name() {
    // The name is a label: the generated code is right for any robot with the same numbers.
    let tmp = tempfile::tempdir().expect("temporary folder");
    let mut params = RobotParams::agile_wrist();
    params.name = "My wrist".into();
    let robot = tmp.path().join("renamed.toml");
    fs::write(&robot, params.to_toml_string()).expect("write robot");
    let out = tmp.path().join("out");
    let output = agile_wrist(&[
        "example",
        "--out",
        utf8(&out),
        "--steps",
        "4",
        "--engine",
        "generated",
        "--robot",
        utf8(&robot),
    ]);
    assert!(output.status.success(), "{}", text(&output.stderr));
}

/// Motion and torque files are read up to 1 GiB: an endless file (`/dev/zero`) or a huge
/// sparse one is refused with the limit named (the motion file, read line by line, at its
/// first line of 64 KiB), without exhausting memory and without output.
#[test]
fn endless_or_huge_motion_and_torque_files_are_refused_at_the_limit() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let out = dir.path().join("out");
    let stderr = run_failing(&["torques", "--motion", "/dev/zero", "--out", utf8(&out)]);
    assert!(
        stderr.contains("/dev/zero: line 1: the line is longer than 65536 bytes"),
        "{stderr}"
    );
    let huge = dir.path().join("huge.csv");
    fs::File::create(&huge)
        .and_then(|f| f.set_len(3 << 30))
        .expect("sparse 3 GiB file");
    let stderr = run_failing(&["simulate", "--torques", utf8(&huge), "--out", utf8(&out)]);
    assert!(
        stderr.contains("huge.csv") && stderr.contains("larger than 1073741824 bytes"),
        "{stderr}"
    );
    assert!(!out.exists(), "no output folder after a refused input");
}

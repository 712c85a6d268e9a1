//! `agile-wrist torques`, run as a user would: the example motion written as a motion file
//! gives the example's numbers; bad files are refused with their line and column, leaving the
//! output folder as it was.

use std::fs;
use std::path::Path;

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use agile_wrist::platform::{ry, rz};
use agile_wrist::trajectory::EulerMotion;
use agile_wrist::{PlatformMotion, ReferenceEngine, RobotParams};
use agile_wrist_cli::recorder::{self, CSV_HEADER};

mod support;

use support::{agile_wrist, text};

fn utf8(path: &Path) -> &str {
    path.to_str().expect("utf-8 path")
}

/// The example motion at `steps + 1` instants as a motion file, with or without w and e.
fn example_motion_file(steps: usize, with_rates: bool) -> String {
    let mut text = String::from(if with_rates {
        "t,qw,qx,qy,qz,wx,wy,wz,ex,ey,ez\n"
    } else {
        "t,qw,qx,qy,qz\n"
    });
    for (t, motion) in EulerMotion::example().sample(steps) {
        let q = motion.attitude();
        let mut values = vec![t, q.w, q.i, q.j, q.k];
        if with_rates {
            values.extend(motion.w.iter().chain(motion.e.iter()));
        }
        let fields: Vec<String> = values.iter().map(|v| format!("{v:.16e}")).collect();
        text.push_str(&fields.join(","));
        text.push('\n');
    }
    text
}

/// Runs `torques` on `motion` (written to a file) and expects success; returns stdout.
fn run_torques(dir: &Path, motion: &str, extra: &[&str]) -> String {
    let file = dir.join("motion.csv");
    fs::write(&file, motion).expect("write motion");
    let out = dir.join("out");
    let mut args = vec!["torques", "--motion", utf8(&file), "--out", utf8(&out)];
    args.extend_from_slice(extra);
    let output = agile_wrist(&args);
    assert!(
        output.status.success(),
        "agile-wrist {args:?} failed\nstdout:\n{}\nstderr:\n{}",
        text(&output.stdout),
        text(&output.stderr)
    );
    text(&output.stdout)
}

/// The rows of a results table as numbers; checks the header.
fn read_table(path: &Path) -> Vec<Vec<f64>> {
    let content = fs::read_to_string(path).expect("read table");
    let mut lines = content.lines();
    assert_eq!(lines.next(), Some(CSV_HEADER));
    lines
        .map(|line| {
            line.split(',')
                .map(|f| f.parse().expect("a number"))
                .collect()
        })
        .collect()
}

/// The motion file's samples as motions, parsed and renormalised as `torques` documents.
fn motions_of(file: &str) -> Vec<(f64, PlatformMotion)> {
    file.lines()
        .skip(1)
        .map(|line| {
            let v: Vec<f64> = line
                .split(',')
                .map(|f| f.parse().expect("number"))
                .collect();
            let q = UnitQuaternion::new_normalize(Quaternion::new(v[1], v[2], v[3], v[4]));
            let w = Vector3::new(v[5], v[6], v[7]);
            let e = Vector3::new(v[8], v[9], v[10]);
            (v[0], PlatformMotion::from_attitude(&q, w, e))
        })
        .collect()
}

#[test]
fn the_example_motion_with_its_rates_gives_the_example_numbers_exactly() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let file = example_motion_file(40, true);
    let stdout = run_torques(dir.path(), &file, &[]);
    let table = read_table(&dir.path().join("out/torques.csv"));
    let params = RobotParams::agile_wrist();
    let expected = motions_of(&file);
    assert_eq!(table.len(), 41);
    for (row, (t, motion)) in table.iter().zip(&expected) {
        let values = recorder::evaluate(&ReferenceEngine::new(params.clone()), *t, motion)
            .expect("example motion")
            .values();
        assert_eq!(row.as_slice(), values.as_slice(), "t = {t}");
    }
    assert!(stdout.contains("read from the file"), "{stdout}");
    assert!(!stdout.contains("derived"), "{stdout}");
    for file in ["torques.csv", "torques.svg", "powers.svg"] {
        assert!(stdout.contains(file), "{stdout}");
    }
    assert!(stdout.contains("peak |tau| [N m]"), "{stdout}");

    // And the example command's own table, up to the rounding of R through the quaternion.
    let example_dir = dir.path().join("example");
    let output = agile_wrist(&["example", "--out", utf8(&example_dir), "--steps", "40"]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let example_table = read_table(&example_dir.join("example.csv"));
    for col in 0..example_table[0].len() {
        let scale = example_table
            .iter()
            .fold(0.0_f64, |m, r| m.max(r[col].abs()));
        for (a, b) in table.iter().zip(&example_table) {
            assert!(
                (a[col] - b[col]).abs() <= 1e-12 * scale.max(1e-300),
                "column {col} at t = {}: {} vs {}",
                a[0],
                a[col],
                b[col]
            );
        }
    }
}

#[test]
fn columns_may_come_in_any_order() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let file = example_motion_file(6, true);
    // Move t to the end of every line.
    let reordered: String = file
        .lines()
        .map(|line| {
            let (t, rest) = line.split_once(',').expect("fields");
            format!("{rest},{t}\n")
        })
        .collect();
    run_torques(dir.path(), &file, &[]);
    let a = fs::read(dir.path().join("out/torques.csv")).expect("a");
    let other = tempfile::tempdir().expect("temporary folder");
    run_torques(other.path(), &reordered, &[]);
    let b = fs::read(other.path().join("out/torques.csv")).expect("b");
    assert!(a == b, "the column order changed the results");
}

/// Largest error of the torque columns (complete and simplified) of `table` against the
/// example's exact rows, relative to the largest torque.
fn torque_error(table: &[Vec<f64>], steps: usize) -> f64 {
    let params = RobotParams::agile_wrist();
    let exact: Vec<[f64; 28]> = motions_of(&example_motion_file(steps, true))
        .iter()
        .map(|(t, m)| {
            recorder::evaluate(&ReferenceEngine::new(params.clone()), *t, m)
                .expect("example motion")
                .values()
        })
        .collect();
    let torques = [16, 17, 18, 22, 23, 24];
    let scale = exact
        .iter()
        .flat_map(|row| torques.map(|c| row[c].abs()))
        .fold(0.0, f64::max);
    let error = table
        .iter()
        .zip(&exact)
        .flat_map(|(row, exact)| torques.map(|c| (row[c] - exact[c]).abs()))
        .fold(0.0, f64::max);
    error / scale
}

#[test]
fn derived_rates_give_the_example_torques_within_the_second_order_error() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let stdout = run_torques(dir.path(), &example_motion_file(100, false), &[]);
    assert!(
        stdout.contains("angular velocity w and acceleration e derived"),
        "{stdout}"
    );
    let coarse = torque_error(&read_table(&dir.path().join("out/torques.csv")), 100);
    run_torques(dir.path(), &example_motion_file(200, false), &[]);
    let fine = torque_error(&read_table(&dir.path().join("out/torques.csv")), 200);
    eprintln!("largest torque error / largest torque: h = 10 ms {coarse:.3e}, 5 ms {fine:.3e}");
    // Measured 1.2e-4 and 3.0e-5. The largest error is that of e at the ends of the motion,
    // where the one-sided four-point formula errs by about (11/12) h^2 |d4 theta/dt4| with
    // |d4 theta/dt4| ~ |alpha*| (pi/T)^4 ~ 23 rad/s^4, i.e. 2e-3 rad/s^2 for h = 10 ms; times
    // the inertia about O (~0.05 kg m^2) that is ~1e-4 N m against peak torques of 1.2 N m.
    // The bounds leave a factor of 1.5 over the measurement.
    assert!(coarse < 1.8e-4, "h = 10 ms: {coarse:e}");
    assert!(fine < 4.5e-5, "h = 5 ms: {fine:e}");
    let order = (coarse / fine).log2();
    assert!((1.8..2.3).contains(&order), "order {order:.2}");
}

/// A previous result in a fresh output folder; runs `torques` on `motion`, expects exit code
/// 1 and returns stderr after checking that the folder holds only the previous result.
fn refused(motion: &str, extra: &[&str]) -> String {
    let dir = tempfile::tempdir().expect("temporary folder");
    let file = dir.path().join("motion.csv");
    fs::write(&file, motion).expect("write motion");
    let out = dir.path().join("out");
    fs::create_dir(&out).expect("out");
    fs::write(out.join("torques.csv"), "previous result\n").expect("previous");
    let mut args = vec!["torques", "--motion", utf8(&file), "--out", utf8(&out)];
    args.extend_from_slice(extra);
    let output = agile_wrist(&args);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{args:?}\n{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.contains("motion.csv"), "names the file: {stderr}");
    let names: Vec<String> = fs::read_dir(&out)
        .expect("list")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["torques.csv"], "{stderr}");
    assert_eq!(
        fs::read_to_string(out.join("torques.csv")).expect("previous"),
        "previous result\n"
    );
    stderr
}

const HEADER: &str = "t,qw,qx,qy,qz\n";

#[test]
fn a_field_that_is_not_a_number_is_located() {
    let stderr = refused(&format!("{HEADER}0,1,0,0,0\n0.1,1,0,O.5,0\n"), &[]);
    assert!(
        stderr.contains("line 3, column 9: `O.5` in column qy is not a number"),
        "{stderr}"
    );
}

#[test]
fn a_missing_column_is_named() {
    let stderr = refused("t,qw,qx,qz\n0,1,0,0\n", &[]);
    assert!(
        stderr.contains("line 1: the header lacks the column `qy`"),
        "{stderr}"
    );
    let stderr = refused("t,qw,qx,qy,qz,wx,wy\n0,1,0,0,0,0,0\n", &[]);
    assert!(stderr.contains("wz missing"), "{stderr}");
    let stderr = refused("t,qw,qx,qy,qz,omega\n0,1,0,0,0,0\n", &[]);
    assert!(
        stderr.contains("line 1, column 15: unknown column `omega`"),
        "{stderr}"
    );
}

#[test]
fn a_row_with_the_wrong_number_of_fields_is_located() {
    let stderr = refused(&format!("{HEADER}0,1,0,0,0\n0.1,1,0,0\n"), &[]);
    assert!(
        stderr.contains("line 3, column 10: 4 fields, but the header names 5"),
        "{stderr}"
    );
    let stderr = refused(&format!("{HEADER}0,1,0,0,0,3\n"), &[]);
    assert!(stderr.contains("line 2, column 11: 6 fields"), "{stderr}");
}

#[test]
fn time_that_does_not_increase_is_located() {
    let stderr = refused(
        &format!("{HEADER}0,1,0,0,0\n0.2,1,0,0,0\n0.2,1,0,0,0\n"),
        &[],
    );
    assert!(
        stderr.contains("line 4, column 1: t = 0.2 s does not increase (line 3 has t = 0.2 s)"),
        "{stderr}"
    );
}

#[test]
fn non_finite_numbers_are_located() {
    for bad in ["inf", "NaN", "-infinity", "1e999"] {
        let stderr = refused(&format!("{HEADER}0,1,0,0,0\n1,1,{bad},0,0\n"), &[]);
        assert!(
            stderr.contains(&format!(
                "line 3, column 5: `{bad}` in column qx is not a finite number"
            )),
            "{stderr}"
        );
    }
}

#[test]
fn a_quaternion_far_from_unit_norm_is_refused() {
    let stderr = refused(&format!("{HEADER}0,1,0,0,0\n1,0.9,0,0,0\n"), &[]);
    assert!(
        stderr.contains("line 3, column 3: the quaternion (qw, qx, qy, qz) has norm 0.9"),
        "{stderr}"
    );
}

#[test]
fn too_few_samples_to_derive_the_rates_say_how_many_are_needed() {
    let stderr = refused(&format!("{HEADER}0,1,0,0,0\n1,1,0,0,0\n2,1,0,0,0\n"), &[]);
    assert!(
        stderr.contains("3 samples are too few to derive the angular acceleration: at least 4"),
        "{stderr}"
    );
    let stderr = refused(&format!("{HEADER}0,1,0,0,0\n1,1,0,0,0\n"), &[]);
    assert!(
        stderr.contains("2 samples are too few to derive the angular velocity: at least 3"),
        "{stderr}"
    );
    let stderr = refused(
        "t,qw,qx,qy,qz,wx,wy,wz,ex,ey,ez\n0,1,0,0,0,0,0,0,0,0,0\n",
        &[],
    );
    assert!(stderr.contains("at least 2"), "{stderr}");
}

#[test]
fn an_undersampled_motion_is_refused_with_its_lines() {
    // Half a turn per sample about z: the neighbours are ambiguous.
    let stderr = refused(
        &format!("{HEADER}0,1,0,0,0\n1,0,0,0,1\n2,-1,0,0,0\n3,0,0,0,-1\n"),
        &[],
    );
    assert!(stderr.contains("between line"), "{stderr}");
    assert!(stderr.contains("more densely"), "{stderr}");
}

#[test]
fn an_unreachable_pose_names_the_instant_the_line_and_the_leg() {
    // Links of 0.3 rad cannot bridge the 90 degrees between actuator and platform axes.
    let dir = tempfile::tempdir().expect("temporary folder");
    let mut params = RobotParams::agile_wrist();
    params.beta = 0.3;
    params.gamma = 0.3;
    let robot = dir.path().join("short_links.toml");
    fs::write(&robot, params.to_toml_string()).expect("write robot");
    let stderr = refused(&example_motion_file(5, true), &["--robot", utf8(&robot)]);
    assert!(
        stderr.contains("failed at t = 0 s (") && stderr.contains("motion.csv, line 2)"),
        "{stderr}"
    );
    assert!(stderr.contains("unreachable by leg A"), "{stderr}");
}

#[test]
fn a_singular_pose_names_the_instant_the_line_and_the_leg() {
    // docs/model.md section 4: leg A is singular when its platform joint axis z3 lies on its
    // actuator axis z1. z1 = row 3 of ry(theta_b) rz(alpha_A) in T0; z3 = row 3 of a_3P in
    // platform components; the attitude q turns the one onto the other (v_0 = q v_P).
    let p = RobotParams::agile_wrist();
    let a = p.leg_azimuths[0];
    let z1: Vector3<f64> = (ry(p.theta_b) * rz(a)).row(2).transpose();
    let z3_platform: Vector3<f64> = (ry(p.theta_p) * rz(a + p.delta_p)).row(2).transpose();
    let q = UnitQuaternion::rotation_between(&z3_platform, &z1).expect("not opposite");
    let motion = format!(
        "t,qw,qx,qy,qz,wx,wy,wz,ex,ey,ez\n0,1,0,0,0,0,0,0,0,0,0\n1,1,0,0,0,0,0,0,0,0,0\n\
         2,{:.17e},{:.17e},{:.17e},{:.17e},0,0,0,0,0,0\n",
        q.w, q.i, q.j, q.k
    );
    let stderr = refused(&motion, &[]);
    assert!(
        stderr.contains("failed at t = 2 s (") && stderr.contains("motion.csv, line 4)"),
        "{stderr}"
    );
    assert!(stderr.contains("leg A is singular"), "{stderr}");
}

#[test]
fn an_output_path_that_is_a_file_is_refused_before_computing() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let file = dir.path().join("motion.csv");
    fs::write(&file, example_motion_file(4, true)).expect("write motion");
    let output = agile_wrist(&["torques", "--motion", utf8(&file), "--out", utf8(&file)]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("is not a folder"), "{stderr}");
    assert_eq!(
        fs::read_to_string(&file).expect("motion"),
        example_motion_file(4, true)
    );
}

#[test]
fn a_missing_motion_file_is_named() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let file = dir.path().join("no_such_motion.csv");
    let out = dir.path().join("out");
    let output = agile_wrist(&["torques", "--motion", utf8(&file), "--out", utf8(&out)]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("no_such_motion.csv"), "{stderr}");
    assert!(!out.exists());
}

#[test]
fn help_explains_the_file_and_how_rates_are_derived() {
    let output = agile_wrist(&["torques", "--help"]);
    assert!(output.status.success());
    let help = text(&output.stdout);
    for expected in [
        "qw,qx,qy,qz",
        "wx,wy,wz",
        "log-mapped",
        "O(h^2)",
        "exact for a uniform rotation about a fixed axis",
        "at least 3 samples (4 for e)",
    ] {
        assert!(
            help.contains(expected),
            "--help lacks {expected:?}:\n{help}"
        );
    }
}

/// Samples 1e-300 s apart: the rates derived from them overflow. The message names the time
/// step and the line, not the model's input e or w (which the file does not give).
#[test]
fn samples_too_close_in_time_are_named_with_their_time_step() {
    for q1 in ["1,0,0,0", "0.99,0.141067359796659,0,0"] {
        let motion = format!("{HEADER}0,1,0,0,0\n1e-300,{q1}\n2e-300,1,0,0,0\n3e-300,1,0,0,0\n");
        let stderr = refused(&motion, &[]);
        assert!(
            stderr.contains("line 2: the angular velocity derived there from the samples is"),
            "{stderr}"
        );
        assert!(stderr.contains("only 1e-300 s apart"), "{stderr}");
        assert!(!stderr.contains("input"), "{stderr}");
    }
    // With the rates given, the accelerations derived from them are named.
    let motion =
        "t,qw,qx,qy,qz,wx,wy,wz\n0,1,0,0,0,0,0,0\n1e-300,1,0,0,0,1,0,0\n2e-300,1,0,0,0,0,0,0\n";
    let stderr = refused(motion, &[]);
    assert!(
        stderr.contains("line 2: the angular acceleration derived there"),
        "{stderr}"
    );
    assert!(stderr.contains("give the columns ex,ey,ez"), "{stderr}");
}

//! `agile-wrist simulate`, run as a user would: the example's torques sampled at 1 kHz drive
//! the wrist along the example motion; a motion that leaves the workspace is written up to
//! there and reported; bad files and options are refused, leaving the folder as it was.

use std::fs;
use std::path::Path;

use nalgebra::{Quaternion, UnitQuaternion};

use agile_wrist::reference::inverse_dynamics;
use agile_wrist::trajectory::EulerMotion;
use agile_wrist::{DynamicModel, RobotParams};
use agile_wrist_cli::simulate::CSV_HEADER;

mod support;

use support::{agile_wrist, text, workspace_root};

fn utf8(path: &Path) -> &str {
    path.to_str().expect("utf-8 path")
}

/// The example motion's torques of `model` at `steps + 1` instants, as a torque file.
fn example_torques(params: &RobotParams, model: DynamicModel, steps: usize) -> String {
    let mut text = String::from("t,tau_A,tau_B,tau_C\n");
    for (t, motion) in EulerMotion::example().sample(steps) {
        let tau = inverse_dynamics(params, &motion, model)
            .expect("example motion")
            .tau;
        text.push_str(&format!(
            "{t:.17e},{:.17e},{:.17e},{:.17e}\n",
            tau.x, tau.y, tau.z
        ));
    }
    text
}

/// The rows of motion.csv as numbers; checks the header.
fn read_motion(path: &Path) -> Vec<Vec<f64>> {
    let content = fs::read_to_string(path).expect("read motion.csv");
    let mut lines = content.lines();
    assert_eq!(lines.next(), Some(CSV_HEADER));
    lines
        .map(|l| l.split(',').map(|f| f.parse().expect("number")).collect())
        .collect()
}

/// Largest angle between the attitudes of the rows and the example motion's.
fn attitude_error(rows: &[Vec<f64>]) -> f64 {
    let motion = EulerMotion::example();
    rows.iter()
        .map(|r| {
            let q = UnitQuaternion::new_normalize(Quaternion::new(r[1], r[2], r[3], r[4]));
            q.angle_to(&motion.at(r[0]).attitude())
        })
        .fold(0.0, f64::max)
}

/// Runs `agile-wrist simulate --torques FILE --out DIR extra` with `torques` written to FILE.
fn run(dir: &Path, torques: &str, extra: &[&str]) -> std::process::Output {
    let file = dir.join("torques.csv");
    fs::write(&file, torques).expect("write torques");
    let out = dir.join("out");
    let mut args = vec!["simulate", "--torques", utf8(&file), "--out", utf8(&out)];
    args.extend_from_slice(extra);
    agile_wrist(&args)
}

/// The Agile Wrist only: the non-orthogonal wrist's heavier, higher platform (2 kg, centre of
/// mass 4 cm above O) makes the open-loop motion unstable, and its error grows to 1.4e-4 rad
/// over the second from the same interpolation error (measured; the feed-forward test at
/// every stage in runtime/tests/simulation.rs shows the integrator itself is at 6e-10 rad).
#[test]
fn the_example_torques_sampled_at_1_khz_reproduce_the_example_motion() {
    let robots = [(RobotParams::agile_wrist(), "agile-wrist.toml")];
    for (params, file) in robots {
        let robot = workspace_root().join("robots").join(file);
        for (model, name) in [
            (DynamicModel::Complete, "complete"),
            (DynamicModel::Simplified, "simplified"),
        ] {
            let dir = tempfile::tempdir().expect("temporary folder");
            let torques = example_torques(&params, model, 1000);
            let output = run(
                dir.path(),
                &torques,
                &["--robot", utf8(&robot), "--model", name],
            );
            let stdout = text(&output.stdout);
            assert!(
                output.status.success(),
                "{stdout}\n{}",
                text(&output.stderr)
            );
            assert!(
                stdout.contains("1001 states from t = 0 s to t = 1 s"),
                "{stdout}"
            );
            assert!(
                stdout.contains("motion.csv") && stdout.contains("motion.svg"),
                "{stdout}"
            );
            let rows = read_motion(&dir.path().join("out/motion.csv"));
            assert_eq!(rows.len(), 1001);
            assert_eq!((rows[0][0], rows[1000][0]), (0.0, 1.0));
            let error = attitude_error(&rows);
            println!("{file} {name}: torques sampled at 1 kHz, dt = 1 ms: {error:.2e} rad");
            assert!(error < 1e-5, "{file} {name}: {error:e} rad");
            assert!(rows.iter().all(|r| r[1] >= 0.0), "qw >= 0");
        }
    }
}

#[test]
fn the_interpolation_error_shrinks_with_the_square_of_the_sample_spacing() {
    // At 250 Hz and 500 Hz, with the same integrator step: the error comes from the linear
    // interpolation of the torques, O(h^2) in the sample spacing h.
    let params = RobotParams::agile_wrist();
    let errors: Vec<f64> = [250, 500]
        .iter()
        .map(|&steps| {
            let dir = tempfile::tempdir().expect("temporary folder");
            let torques = example_torques(&params, DynamicModel::Complete, steps);
            let output = run(dir.path(), &torques, &["--dt", "0.001"]);
            assert!(output.status.success(), "{}", text(&output.stderr));
            attitude_error(&read_motion(&dir.path().join("out/motion.csv")))
        })
        .collect();
    let order = (errors[0] / errors[1]).log2();
    println!("interpolation errors {errors:?} rad, order {order:.2}");
    assert!((1.8..2.2).contains(&order), "{errors:?}");
}

#[test]
fn a_motion_leaving_the_workspace_is_written_up_to_there_and_reported() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let torques = "t,tau_A,tau_B,tau_C\n0,30,0,0\n5,30,0,0\n";
    let robot = workspace_root().join("robots/non-orthogonal.toml");
    let output = run(dir.path(), torques, &["--robot", utf8(&robot)]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        stderr.contains("left the workspace") || stderr.contains("singular"),
        "{stderr}"
    );
    assert!(stderr.contains("the simulation stopped there"), "{stderr}");
    let rows = read_motion(&dir.path().join("out/motion.csv"));
    assert!(rows.len() > 10 && rows.len() < 5001, "{} rows", rows.len());
    assert!(
        stderr.contains(&format!("{} states", rows.len())),
        "{stderr}"
    );
    let last = rows[rows.len() - 1][0];
    assert!(stderr.contains(&format!("to t = {last} s")), "{stderr}");
    assert!(dir.path().join("out/motion.svg").is_file());
}

/// Runs with a previous result in the folder, expects exit `code`, checks the folder is
/// unchanged, returns stderr.
fn refused(torques: &str, extra: &[&str], code: i32) -> String {
    let dir = tempfile::tempdir().expect("temporary folder");
    let out = dir.path().join("out");
    fs::create_dir(&out).expect("out");
    fs::write(out.join("motion.csv"), "previous\n").expect("previous");
    let output = run(dir.path(), torques, extra);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(code), "{extra:?}\n{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let names: Vec<String> = fs::read_dir(&out)
        .expect("list")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["motion.csv"], "{stderr}");
    assert_eq!(
        fs::read_to_string(out.join("motion.csv")).expect("read"),
        "previous\n"
    );
    stderr
}

const GOOD: &str = "t,tau_A,tau_B,tau_C\n0,0,0,0\n0.01,0,0,0\n";

#[test]
fn a_bad_torque_file_is_located_and_nothing_is_written() {
    let stderr = refused("t,tau_A,tau_B,tau_C\n0,0,0,0\n0.1,0,O,0\n", &[], 1);
    assert!(stderr.contains("torques.csv: line 3, column 7"), "{stderr}");
    let stderr = refused("t,tau_A,tau_B\n0,0,0\n", &[], 1);
    assert!(stderr.contains("lacks the column `tau_C`"), "{stderr}");
    let stderr = refused("t,tau_A,tau_B,tau_C\n0,0,0,0\n", &[], 1);
    assert!(stderr.contains("at least 2"), "{stderr}");
    let stderr = refused("t,tau_A,tau_B,tau_C\n0,0,0,0\n0,0,0,0\n", &[], 1);
    assert!(stderr.contains("does not increase"), "{stderr}");
}

#[test]
fn bad_options_are_usage_errors() {
    for dt in ["0", "-1e-3", "fast", "nan"] {
        let stderr = refused(GOOD, &["--dt", dt], 2);
        assert!(stderr.contains("--dt"), "{stderr}");
    }
    let stderr = refused(GOOD, &["--initial", "1,0,0,0.1,0,0,0"], 2);
    assert!(stderr.contains("norm"), "{stderr}");
    refused(GOOD, &["--initial", "1,0,0,0"], 2);
    refused(GOOD, &["--model", "rigid"], 2);
}

#[test]
fn an_initial_state_outside_the_workspace_writes_nothing() {
    // Tilted by 120 degrees about x0: out of the non-orthogonal wrist's reach.
    let robot = workspace_root().join("robots/non-orthogonal.toml");
    let initial = "0.5,0.8660254037844386,0,0,0,0,0";
    let stderr = refused(GOOD, &["--initial", initial, "--robot", utf8(&robot)], 1);
    assert!(stderr.contains("unreachable by leg A"), "{stderr}");
    assert!(stderr.contains("nothing was written"), "{stderr}");
}

#[test]
fn an_initial_state_is_taken_from_the_option() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let q = UnitQuaternion::from_euler_angles(0.05, -0.02, 0.1);
    let initial = format!("{},{},{},{},0.1,0,0", q.w, q.i, q.j, q.k);
    let output = run(dir.path(), GOOD, &["--initial", &initial, "--dt", "0.005"]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let rows = read_motion(&dir.path().join("out/motion.csv"));
    assert_eq!(rows.len(), 3, "two steps of 5 ms");
    let first = UnitQuaternion::new_normalize(Quaternion::new(
        rows[0][1], rows[0][2], rows[0][3], rows[0][4],
    ));
    assert!(first.angle_to(&q) < 1e-15);
    assert_eq!(rows[0][5..8], [0.1, 0.0, 0.0]);
}

/// What overflowed is named, not a singularity: torques far beyond the robot's, an initial
/// rate beyond the model's limit; times whose f64 spacing is coarser than the step are refused
/// before anything is computed, without advising a smaller step.
#[test]
fn overflows_and_unrepresentable_times_are_named_for_what_they_are() {
    // Exit code 1, no panic, no singularity blamed; stderr.
    let fails = |torques: &str, extra: &[&str]| {
        let dir = tempfile::tempdir().expect("temporary folder");
        let output = run(dir.path(), torques, extra);
        let stderr = text(&output.stderr);
        assert_eq!(output.status.code(), Some(1), "{stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(!stderr.contains("singularity"), "{stderr}");
        stderr
    };
    let stderr = fails("t,tau_A,tau_B,tau_C\n0,1e300,0,0\n1,1e300,0,0\n", &[]);
    assert!(
        stderr.contains("the angular velocity of the platform reached 7.6"),
        "{stderr}"
    );
    assert!(stderr.contains("beyond the 1e50 rad/s"), "{stderr}");
    let stderr = fails("t,tau_A,tau_B,tau_C\n0,1e308,0,0\n1,1e308,0,0\n", &[]);
    assert!(
        stderr.contains(
            "the angular acceleration overflows at t = 0 s under the torques (1e308, 0, 0) N m"
        ),
        "{stderr}"
    );
    for initial in ["1,0,0,0,1e50,0,0", "1,0,0,0,1e150,0,0"] {
        let stderr = fails(GOOD, &["--initial", initial]);
        assert!(
            stderr.contains("the angular velocity of the platform reached"),
            "{stderr}"
        );
    }
    let stderr = refused(
        "t,tau_A,tau_B,tau_C\n1e15,0,0,0\n1.000000000000001e15,0,0,0\n",
        &[],
        1,
    );
    assert!(
        stderr.contains("are 1.25e-1 s apart as f64 numbers, too coarse for steps of 1e-3 s"),
        "{stderr}"
    );
    assert!(
        stderr.contains("a smaller time step cannot help"),
        "{stderr}"
    );
    assert!(stderr.contains("nothing was written"), "{stderr}");
}

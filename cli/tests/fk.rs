//! `agile-wrist fk`, run as a user would: the assemblies printed for the actuated angles of a
//! pose contain that pose (inverse then direct kinematics), nearest first with `--near`; bad
//! input is refused with a message and no assembly is an error with exit code 1.

use nalgebra::{Quaternion, UnitQuaternion};

use agile_wrist::platform::euler_to_rotation;
use agile_wrist::reference::inverse_kinematics;
use agile_wrist::RobotParams;

mod support;

use support::{agile_wrist, text, workspace_root};

/// Runs `fk` and returns the printed lines as numbers (five per line).
fn fk(args: &[&str]) -> Vec<[f64; 5]> {
    let mut all = vec!["fk"];
    all.extend_from_slice(args);
    let output = agile_wrist(&all);
    assert!(
        output.status.success(),
        "agile-wrist {all:?} failed\nstdout:\n{}\nstderr:\n{}",
        text(&output.stdout),
        text(&output.stderr)
    );
    text(&output.stdout)
        .lines()
        .map(|line| {
            let v: Vec<f64> = line
                .split(',')
                .map(|f| f.parse().expect("a number"))
                .collect();
            v.try_into().expect("five numbers per line")
        })
        .collect()
}

/// Runs `fk` expecting failure with `code` and no panic; returns stderr.
fn fk_fails(args: &[&str], code: i32) -> String {
    let mut all = vec!["fk"];
    all.extend_from_slice(args);
    let output = agile_wrist(&all);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(code), "{all:?}\n{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(text(&output.stdout).is_empty(), "nothing on stdout");
    stderr
}

fn quaternion(line: &[f64; 5]) -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(Quaternion::new(line[0], line[1], line[2], line[3]))
}

fn list(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format!("{v:e}"))
        .collect::<Vec<_>>()
        .join(",")
}

/// Poses (Euler angles) well inside both robots' workspaces.
const POSES: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [0.2, -0.1, 0.3],
    [-0.35, 0.25, -0.1],
    [0.1, 0.4, 0.45],
];

fn robots() -> [(RobotParams, String); 2] {
    let dir = workspace_root().join("robots");
    [
        (RobotParams::agile_wrist(), "agile-wrist.toml"),
        (RobotParams::non_orthogonal_wrist(), "non-orthogonal.toml"),
    ]
    .map(|(p, f)| (p, dir.join(f).to_str().expect("utf-8").to_string()))
}

#[test]
fn the_assemblies_of_a_poses_actuated_angles_contain_the_pose() {
    for (params, file) in robots() {
        for alpha in POSES {
            let r = euler_to_rotation(alpha);
            let phi10 = inverse_kinematics(&params, &r)
                .expect("reachable")
                .angles()
                .phi10;
            let pose = UnitQuaternion::from_matrix(&r.transpose());
            let phi10 = list(&phi10);
            let lines = fk(&["--phi10", &phi10, "--robot", &file]);
            assert!(lines.len() >= 2, "{file} {alpha:?}: {lines:?}");
            let nearest = lines
                .iter()
                .map(|l| quaternion(l).angle_to(&pose))
                .fold(f64::INFINITY, f64::min);
            assert!(nearest < 1e-9, "{file} {alpha:?}: {nearest:e} rad");
            for line in &lines {
                assert!(line[0] >= 0.0, "qw >= 0: {line:?}");
                let norm = Quaternion::new(line[0], line[1], line[2], line[3]).norm();
                assert!((norm - 1.0).abs() < 1e-15, "{line:?}");
                assert!((0.0..1e-10).contains(&line[4]), "residual {line:?}");
            }

            // With the pose as --near, it comes first, and the distances increase.
            let q = pose.into_inner();
            let near = list(&[q.w, q.i, q.j, q.k]);
            let sorted = fk(&["--phi10", &phi10, "--robot", &file, "--near", &near]);
            assert_eq!(sorted.len(), lines.len());
            assert!(quaternion(&sorted[0]).angle_to(&pose) < 1e-9, "{sorted:?}");
            let distances: Vec<f64> = sorted
                .iter()
                .map(|l| quaternion(l).angle_to(&pose))
                .collect();
            assert!(
                distances.windows(2).all(|d| d[0] <= d[1] + 1e-12),
                "{distances:?}"
            );
        }
    }
}

#[test]
fn without_near_the_home_pose_comes_first_for_its_own_angles() {
    let phi10 = [-std::f64::consts::FRAC_PI_4; 3];
    let lines = fk(&["--phi10", &list(&phi10)]);
    assert_eq!(lines.len(), 8, "the Agile Wrist's 8 assemblies: {lines:?}");
    assert!(quaternion(&lines[0]).angle() < 1e-12, "{lines:?}");
}

#[test]
fn malformed_numbers_are_usage_errors() {
    let stderr = fk_fails(&["--phi10", "0.1,zero,0.3"], 2);
    assert!(stderr.contains("`zero`"), "{stderr}");
    let stderr = fk_fails(&["--phi10", "0.1,0.2"], 2);
    assert!(stderr.contains("takes 3"), "{stderr}");
    let stderr = fk_fails(&["--phi10", "0.1,inf,0.3"], 2);
    assert!(stderr.contains("not a finite number"), "{stderr}");
    fk_fails(&[], 2);
}

#[test]
fn a_near_attitude_far_from_unit_norm_is_refused_and_a_nearly_unit_one_renormalised() {
    let stderr = fk_fails(&["--phi10", "0,0,0", "--near", "1,0,0,0.01"], 2);
    assert!(stderr.contains("norm 1.00004"), "{stderr}");
    fk_fails(&["--phi10", "0,0,0", "--near", "1,0,0"], 2);
    let a = fk(&["--phi10", "-0.7,-0.8,-0.75", "--near", "1.0000009,0,0,0"]);
    let b = fk(&["--phi10", "-0.7,-0.8,-0.75", "--near", "1,0,0,0"]);
    assert_eq!(a, b);
}

#[test]
fn no_assembly_is_an_error_with_exit_code_1() {
    // Distal links too short to close for equal actuated angles (the shipped robots always
    // have an assembly: with beta = gamma the legs close when z3 = z1).
    let params = RobotParams {
        gamma: 0.4,
        ..RobotParams::non_orthogonal_wrist()
    };
    let dir = tempfile::tempdir().expect("temporary folder");
    let file = dir.path().join("short.toml");
    std::fs::write(&file, params.to_toml_string()).expect("write robot");
    let file = file.to_str().expect("utf-8");
    let stderr = fk_fails(&["--phi10", "0,0,0", "--robot", file], 1);
    assert!(stderr.contains("no assembly"), "{stderr}");
    assert!(stderr.contains("no real solution"), "{stderr}");
    // The same robot does close for other angles.
    assert!(!fk(&["--phi10", "0,3,0", "--robot", file]).is_empty());
}

#[test]
fn a_missing_robot_file_is_named() {
    let stderr = fk_fails(&["--phi10", "0,0,0", "--robot", "no/such/robot.toml"], 1);
    assert!(stderr.contains("no/such/robot.toml"), "{stderr}");
}

/// A self-motion of the Agile Wrist (3,000 Newton starts found 1,804 distinct solutions; the
/// command said "no assembly mode"): exit code 1, nothing on stdout, and the message names
/// the continuum with a member that closes the legs and the axis of the motion; the same
/// 1e-9 rad away.
#[test]
fn a_self_motion_is_reported_as_a_continuum_with_a_member() {
    let params = RobotParams::agile_wrist();
    for phi10 in [
        [-2.356194490192345, 2.356194490192345, 0.2617993877991496],
        [
            -2.356194490192345 + 1e-9,
            2.356194490192345,
            0.2617993877991496 - 1e-9,
        ],
    ] {
        let arg = format!("--phi10={}", list(&phi10));
        let stderr = fk_fails(&[&arg], 1);
        assert!(
            stderr.contains("continuum") && stderr.contains("self-motion"),
            "{stderr}"
        );
        let q: Vec<f64> = stderr
            .split("q = (")
            .nth(1)
            .and_then(|rest| rest.split(')').next())
            .expect("a member in the message")
            .split(", ")
            .map(|x| x.parse().expect("a number"))
            .collect();
        let q = UnitQuaternion::new_normalize(Quaternion::new(q[0], q[1], q[2], q[3]));
        let r = q.to_rotation_matrix().matrix().transpose();
        let residual = agile_wrist::reference::closure_residuals(&params, phi10, &r).amax();
        // Printed to 12 digits: the member closes the legs to that precision.
        assert!(residual < 1e-10, "member residual {residual:e}: {stderr}");
        assert!(stderr.contains("axis ("), "{stderr}");
    }
}

/// Four attitudes, each a multiple root whose polished copies scatter by up to 5.7e-7 rad,
/// were printed as 11 lines.
#[test]
fn a_multiple_root_is_printed_once() {
    let lines = fk(&["--phi10=-2.3649211364523164,2.3649211364523164,0"]);
    assert_eq!(lines.len(), 4, "{lines:?}");
    for (i, a) in lines.iter().enumerate() {
        for b in &lines[..i] {
            let angle = quaternion(a).angle_to(&quaternion(b));
            assert!(angle > 1e-2, "{lines:?}");
        }
    }
}

//! Memory does not grow with the length of a run: `simulate`, `torques` and `workspace` stream
//! their rows into the output files. Checked by running the commands under an address-space
//! limit (`ulimit -v`) far below what holding the rows would need, but far above what the
//! program needs to start (the peak memories measured in release builds are in README.md).

#![cfg(unix)]

use std::fs;
use std::path::Path;
use std::process::{Command, Output};

mod support;

use support::{text, workspace_root};

/// The address space allowed to the program `[KiB]`: 300 MB.
const LIMIT_KIB: u32 = 300_000;

/// Runs `agile-wrist args` with its address space limited to [`LIMIT_KIB`].
fn limited(args: &[&str]) -> Output {
    let mut command = format!("ulimit -v {LIMIT_KIB} && exec \"$0\"");
    for k in 1..=args.len() {
        command.push_str(&format!(" \"${k}\""));
    }
    Command::new("sh")
        .arg("-c")
        .arg(command)
        .arg(env!("CARGO_BIN_EXE_agile-wrist"))
        .args(args)
        .output()
        .expect("run agile-wrist under sh")
}

fn utf8(path: &Path) -> &str {
    path.to_str().expect("utf-8 path")
}

/// 10^7 steps (the most allowed) kept in memory would take 1.2 GB; the torques drive the
/// platform out of the workspace after about 1,800 of them, so the run is short.
#[test]
fn a_simulation_of_ten_million_steps_does_not_reserve_memory_for_them() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let torques = dir.path().join("torques.csv");
    fs::write(&torques, "t,tau_A,tau_B,tau_C\n0,1e5,0,0\n5,1e5,0,0\n").expect("write");
    let robot = workspace_root().join("robots/non-orthogonal.toml");
    let out = dir.path().join("out");
    let output = limited(&[
        "simulate",
        "--torques",
        utf8(&torques),
        "--dt",
        "5e-7",
        "--robot",
        utf8(&robot),
        "--out",
        utf8(&out),
    ]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("left the workspace"), "{stderr}");
    let rows = fs::read_to_string(out.join("motion.csv"))
        .expect("motion.csv")
        .lines()
        .count()
        - 1;
    assert!(
        stderr.contains(&format!("hold the {rows} states")),
        "{rows} rows: {stderr}"
    );
    assert!(rows > 1000, "{rows} rows");
}

/// An endless motion file is refused at its first line, not read into memory.
#[test]
fn an_endless_motion_file_is_refused_at_its_first_line() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let out = dir.path().join("out");
    let output = limited(&["torques", "--motion", "/dev/zero", "--out", utf8(&out)]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("/dev/zero: line 1: the line is longer than 65536 bytes"),
        "{stderr}"
    );
    assert!(!out.exists(), "nothing is left behind");
}

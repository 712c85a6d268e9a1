//! An interrupted run leaves nothing behind: SIGINT (Ctrl-C) or SIGTERM sent to a running
//! `agile-wrist` removes its staged temporary files (and the folders it created) and ends it
//! with exit code 128 + signal, the previous results untouched.

#![cfg(unix)]

use std::fs;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Every name in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .map(|entries| {
            entries
                .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

/// Starts `example` with far more steps than it finishes before the signal, waits until its
/// temporary table has grown (it is writing), sends `signal` and returns the exit code and
/// what the folder holds then.
fn interrupt(signal: &str, out: &Path) -> (Option<i32>, Vec<String>) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_agile-wrist"))
        .args(["example", "--steps", "3000000", "--out"])
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("start agile-wrist");
    let start = Instant::now();
    let folder = out.parent().expect("parent").to_path_buf();
    // Writing has started when the hidden table in the output folder holds a few rows.
    loop {
        let growing = names(out).iter().any(|n| {
            n.starts_with(".example.csv.")
                && fs::metadata(out.join(n)).is_ok_and(|m| m.len() > 100_000)
        });
        if growing {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no temporary table appeared in {}: {:?}",
            out.display(),
            names(&folder)
        );
        assert!(
            child.try_wait().expect("poll").is_none(),
            "agile-wrist ended before the signal"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let status = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .expect("run kill");
    assert!(status.success());
    let code = child.wait().expect("wait").code();
    (code, names(out))
}

#[test]
fn sigint_and_sigterm_remove_the_temporary_files_and_keep_the_previous_results() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let out = dir.path().join("results");
    fs::create_dir(&out).expect("folder");
    fs::write(out.join("example.csv"), "previous results\n").expect("write");
    for (signal, code) in [("-INT", 130), ("-TERM", 143)] {
        let (exit, left) = interrupt(signal, &out);
        assert_eq!(exit, Some(code), "{signal}: exit code");
        assert_eq!(left, ["example.csv"], "{signal}: what the folder holds");
        assert_eq!(
            fs::read_to_string(out.join("example.csv")).expect("read"),
            "previous results\n"
        );
    }
}

#[test]
fn a_folder_created_by_an_interrupted_run_is_removed() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let out = dir.path().join("new").join("results");
    let (exit, _) = interrupt("-INT", &out);
    assert_eq!(exit, Some(130));
    assert_eq!(names(dir.path()), Vec::<String>::new());
}

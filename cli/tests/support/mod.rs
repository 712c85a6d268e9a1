//! Helpers of the tests that run the `agile-wrist` binary as a user would.

// Every test binary compiles this module and uses a subset of it.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the built `agile-wrist` binary with `args`.
pub fn agile_wrist(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_agile-wrist"))
        .args(args)
        .output()
        .expect("run agile-wrist")
}

/// Bytes of stdout or stderr as text.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The workspace root, where `robots/` and `generated/` live.
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

//! Helpers of the tests that run the `agile-wrist` binary as a user would: a temporary folder
//! and running the program.

// Every test binary compiles this module and uses a subset of it.
#![allow(dead_code)]

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh folder under the system temporary folder, removed when dropped.
pub struct TempDir(PathBuf);

impl TempDir {
    /// `<temp>/agile-wrist-<suite>-<pid>-<name>`, emptied first.
    pub fn new(suite: &str, name: &str) -> Self {
        let path =
            std::env::temp_dir().join(format!("agile-wrist-{suite}-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&path);
        fs::create_dir_all(&path).expect("create temporary folder");
        TempDir(path)
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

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

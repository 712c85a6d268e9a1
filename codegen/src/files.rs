//! Files derived from the model (generated code, robot files, headers): written only when
//! their contents change, checked in tests, with one environment variable to rewrite them.
//!
//! After rust-analyzer's `ensure_file_contents`: generation is a pure function returning a
//! `String`; this module is the only place that compares it with the file on disk. Build
//! scripts and the command line write ([`Update::Write`]); the freshness tests check
//! ([`Update::from_env`]) and fail with the command that fixes a stale file, which is the same
//! test run with `UPDATE_EXPECT=1`.
//!
//! The old file is read only when it is a regular file of the same length as the new
//! contents, so a device or a pipe (`/dev/stdout`, `/dev/full`) is never read, and an unchanged
//! file is never touched (nothing downstream rebuilds needlessly). A regular file is replaced
//! through a temporary file in the same folder and a rename, so a failed write leaves the old
//! file intact.

use std::io::{self, Write as _};
use std::path::{Path, PathBuf};

/// The environment variable that makes the freshness tests rewrite stale files
/// (`UPDATE_EXPECT=1 cargo test --workspace`).
pub const UPDATE_ENV: &str = "UPDATE_EXPECT";

/// What [`ensure_file_contents`] does with a file whose contents differ.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Update {
    /// Rewrite it (build scripts, the command line, tests run with `UPDATE_EXPECT=1`).
    Write,
    /// Leave it and fail with [`FileError::Stale`], naming `fix`, the command that rewrites it.
    Check {
        /// The command that brings the file up to date.
        fix: String,
    },
}

impl Update {
    /// [`Update::Write`] when `UPDATE_EXPECT=1` is set, [`Update::Check`] otherwise: what a
    /// freshness test uses. `test_command` is the test that checks the file, for example
    /// `cargo test -p xtask --test freshness`; the fix is that command with `UPDATE_EXPECT=1`.
    pub fn from_env(test_command: &str) -> Self {
        if std::env::var(UPDATE_ENV).is_ok_and(|v| v == "1") {
            Update::Write
        } else {
            Update::Check {
                fix: format!("{UPDATE_ENV}=1 {test_command}"),
            }
        }
    }
}

/// What [`ensure_file_contents`] found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileStatus {
    /// The file already had these contents; it was not touched.
    Unchanged,
    /// The file was missing or different and has been written.
    Written,
}

/// Why a file could not be brought up to date.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// In check mode, the file is missing or its contents differ.
    #[error("{} is stale ({difference}); update it with\n\n    {fix}\n", path.display())]
    Stale {
        /// The file.
        path: PathBuf,
        /// Where it first differs (`missing`, `line N`, `length`).
        difference: String,
        /// The command that rewrites it.
        fix: String,
    },
    /// Reading or writing failed.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        source: io::Error,
    },
}

/// Makes `path` hold `contents`: unchanged files are left alone; a stale file is rewritten
/// ([`Update::Write`]) or reported ([`Update::Check`]).
///
/// ```
/// use agile_wrist_codegen::{ensure_file_contents, FileStatus, Update};
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("robot.rs");
/// assert_eq!(ensure_file_contents(&path, "fn f() {}\n", Update::Write).unwrap(), FileStatus::Written);
/// assert_eq!(ensure_file_contents(&path, "fn f() {}\n", Update::Write).unwrap(), FileStatus::Unchanged);
/// let check = Update::Check { fix: "regenerate".into() };
/// assert!(ensure_file_contents(&path, "fn g() {}\n", check).is_err());
/// ```
pub fn ensure_file_contents(
    path: &Path,
    contents: &str,
    update: Update,
) -> Result<FileStatus, FileError> {
    let old = read_if_comparable(path, contents.len());
    if old.as_deref() == Some(contents) {
        return Ok(FileStatus::Unchanged);
    }
    match update {
        Update::Write => {
            write_replacing(path, contents.as_bytes()).map_err(|source| FileError::Io {
                path: path.to_path_buf(),
                source,
            })?;
            Ok(FileStatus::Written)
        }
        Update::Check { fix } => Err(FileError::Stale {
            path: path.to_path_buf(),
            difference: difference(path, contents),
            fix,
        }),
    }
}

/// The file's text when it is a regular file of `len` bytes; `None` otherwise (missing, a
/// device or pipe, another length, unreadable): then it differs or cannot be compared.
fn read_if_comparable(path: &Path, len: usize) -> Option<String> {
    let meta = std::fs::metadata(path).ok()?;
    if !meta.is_file() || meta.len() != len as u64 {
        return None;
    }
    std::fs::read_to_string(path).ok()
}

/// Where a stale regular file first differs from `contents`, for the message.
fn difference(path: &Path, contents: &str) -> String {
    let Ok(meta) = std::fs::metadata(path) else {
        return "missing".to_string();
    };
    if !meta.is_file() {
        return "not a regular file".to_string();
    }
    let Ok(old) = std::fs::read_to_string(path) else {
        return "unreadable".to_string();
    };
    match old.lines().zip(contents.lines()).position(|(a, b)| a != b) {
        Some(n) => format!("first difference at line {}", n + 1),
        None => format!(
            "{} lines instead of {}",
            old.lines().count(),
            contents.lines().count()
        ),
    }
}

/// Writes `bytes` to `path`: a regular file (or a new one) through a temporary sibling and a
/// rename, anything else (a device, a pipe) directly.
fn write_replacing(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let is_special = std::fs::metadata(path).is_ok_and(|m| !m.is_file());
    if is_special {
        let mut file = std::fs::OpenOptions::new().write(true).open(path)?;
        file.write_all(bytes)?;
        return file.flush();
    }
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let temp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = std::fs::write(&temp, bytes).and_then(|()| std::fs::rename(&temp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_mode_names_the_fix_and_leaves_the_file() {
        let dir = tempfile::tempdir().expect("temporary folder");
        let path = dir.path().join("a.rs");
        std::fs::write(&path, "one\ntwo\n").expect("write");
        let err = ensure_file_contents(
            &path,
            "one\nthree\n",
            Update::Check {
                fix: "UPDATE_EXPECT=1 cargo test".into(),
            },
        )
        .expect_err("stale");
        let message = err.to_string();
        assert!(message.contains("UPDATE_EXPECT=1 cargo test"), "{message}");
        assert!(message.contains("line 2"), "{message}");
        assert_eq!(std::fs::read_to_string(&path).expect("read"), "one\ntwo\n");
    }

    #[test]
    fn missing_file_is_stale_in_check_mode_and_written_in_write_mode() {
        let dir = tempfile::tempdir().expect("temporary folder");
        let path = dir.path().join("b.rs");
        let check = Update::Check { fix: "fix".into() };
        let err = ensure_file_contents(&path, "x", check).expect_err("missing");
        assert!(err.to_string().contains("missing"), "{err}");
        assert_eq!(
            ensure_file_contents(&path, "x", Update::Write).expect("write"),
            FileStatus::Written
        );
        assert_eq!(std::fs::read_to_string(&path).expect("read"), "x");
        // No temporary file is left beside it.
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .expect("list")
            .map(|e| e.expect("entry").file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("b.rs")]);
    }

    #[test]
    fn unchanged_file_is_not_rewritten() {
        let dir = tempfile::tempdir().expect("temporary folder");
        let path = dir.path().join("c.rs");
        std::fs::write(&path, "same").expect("write");
        let before = std::fs::metadata(&path).expect("meta").modified().ok();
        std::thread::sleep(std::time::Duration::from_millis(20));
        assert_eq!(
            ensure_file_contents(&path, "same", Update::Write).expect("ok"),
            FileStatus::Unchanged
        );
        assert_eq!(
            std::fs::metadata(&path).expect("meta").modified().ok(),
            before
        );
    }

    #[test]
    fn write_into_a_missing_folder_fails_with_the_path() {
        let dir = tempfile::tempdir().expect("temporary folder");
        let path = dir.path().join("no/such/folder/d.rs");
        let err = ensure_file_contents(&path, "x", Update::Write).expect_err("no folder");
        assert!(err.to_string().contains("d.rs"), "{err}");
    }
}

//! Files derived from the model (generated code, robot files, headers): written only when
//! their contents change, checked in tests, with one environment variable to rewrite them.
//!
//! After rust-analyzer's `ensure_file_contents`: generation is a pure function returning a
//! `String`; this module is the only place that compares it with the file on disk. Build
//! scripts and the command line write ([`Update::Write`]); the freshness tests check
//! ([`Update::from_env`]) and fail with the command that fixes a stale file, which is the same
//! test run with `UPDATE_EXPECT=1`.
//!
//! The path is resolved first, link by link:
//! - a regular file, a new file, or a symbolic link whose target is a regular file is replaced
//!   through a temporary file beside the *resolved* file and a rename, so a failed write leaves
//!   the old file intact and a link stays a link;
//! - a device, a pipe, a socket, or anything reached through a `/proc` descriptor link
//!   (`/dev/stdout`, `/dev/fd/1`, `/proc/self/fd/3`, whatever they point to) is written in place
//!   and never renamed over: renaming over `/dev/stdout` would replace the system's link with a
//!   regular file (it did, as root);
//! - a link to something missing and a folder are refused, nothing written.
//!
//! The old file is read only when it is a regular file of the same length as the new
//! contents, so a device or a pipe (`/dev/stdout`, `/dev/full`) is never read, and an unchanged
//! file is never touched (nothing downstream rebuilds needlessly).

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
    /// The path is a stream (a device, a pipe, a socket, or a `/proc` descriptor link such as
    /// `/dev/stdout`): the contents were written to it in place. A caller that prints a status
    /// line sends it to stderr then, since the stream may be its own stdout.
    Streamed,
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
    let io_error = |source| FileError::Io {
        path: path.to_path_buf(),
        source,
    };
    let target = destination(path).map_err(io_error)?;
    if let Destination::Replace(file) = &target {
        if read_if_comparable(file, contents.len()).as_deref() == Some(contents) {
            return Ok(FileStatus::Unchanged);
        }
    }
    match update {
        Update::Write => match target {
            Destination::Replace(file) => {
                replace(&file, contents.as_bytes()).map_err(io_error)?;
                Ok(FileStatus::Written)
            }
            Destination::Stream(stream) => {
                write_in_place(&stream, contents.as_bytes()).map_err(io_error)?;
                Ok(FileStatus::Streamed)
            }
            Destination::Own(descriptor) => {
                write_own(descriptor, contents.as_bytes()).map_err(io_error)?;
                Ok(FileStatus::Streamed)
            }
        },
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

/// Where the bytes for a path go (see the module documentation).
#[derive(Clone, Debug, PartialEq, Eq)]
enum Destination {
    /// A regular file or a new one, at its resolved path (no link left in its last component):
    /// replaced through a temporary sibling and a rename.
    Replace(PathBuf),
    /// A device, pipe, socket or `/proc` descriptor link, at the path given: written in place.
    Stream(PathBuf),
    /// This process's own stdout (1) or stderr (2), named by a descriptor link (`/dev/stdout`,
    /// `/dev/fd/2`, `/proc/self/fd/1`): written through the process's handle, so that the
    /// descriptor's offset moves past the code. Reopening the link would write through a new
    /// open file description, and whatever the process (its status line on stderr with
    /// `2>&1`) or the shell (`{ ...; echo; } > f`) writes next through the old one would start
    /// again at the start of the code and overwrite it.
    Own(u8),
}

/// The most links followed before giving up (Linux's own limit for one lookup).
const MAX_LINKS: usize = 40;

/// Resolves `path` link by link. Each link's folder is canonicalised, so a link that lives
/// under `/proc` (a descriptor link, reached directly or through `/dev/fd`, `/dev/stdout`) is
/// recognised however it was named; such links are not followed by their text, which for a
/// pipe is not even a path.
fn destination(path: &Path) -> io::Result<Destination> {
    let mut current = path.to_path_buf();
    for hop in 0..=MAX_LINKS {
        let meta = match std::fs::symlink_metadata(&current) {
            Ok(meta) => meta,
            Err(e) if e.kind() == io::ErrorKind::NotFound && hop == 0 => {
                return Ok(Destination::Replace(current));
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                return Err(io::Error::new(
                    io::ErrorKind::NotFound,
                    format!(
                        "it is a symbolic link to {}, which does not exist \
                         (refusing to create a file through a dangling link)",
                        current.display()
                    ),
                ));
            }
            Err(e) => return Err(e),
        };
        let kind = meta.file_type();
        if kind.is_dir() {
            return Err(io::Error::new(
                io::ErrorKind::IsADirectory,
                "it is a folder",
            ));
        }
        if !kind.is_symlink() {
            return Ok(if kind.is_file() {
                Destination::Replace(current)
            } else {
                Destination::Stream(path.to_path_buf())
            });
        }
        let folder = match current.parent() {
            Some(p) if !p.as_os_str().is_empty() => std::fs::canonicalize(p)?,
            _ => std::env::current_dir()?,
        };
        if folder.starts_with("/proc") {
            return Ok(own_descriptor(&folder, &current)
                .map_or_else(|| Destination::Stream(path.to_path_buf()), Destination::Own));
        }
        let link = std::fs::read_link(&current)?;
        current = folder.join(link);
    }
    Err(io::Error::other(format!(
        "more than {MAX_LINKS} symbolic links to follow"
    )))
}

/// 1 or 2 when `link` (in the canonical folder `folder`) is this process's stdout or stderr
/// descriptor link, `/proc/<pid>/fd/1` or `/proc/<pid>/fd/2`.
fn own_descriptor(folder: &Path, link: &Path) -> Option<u8> {
    let own = Path::new("/proc")
        .join(std::process::id().to_string())
        .join("fd");
    if folder != own {
        return None;
    }
    match link.file_name()?.to_str()? {
        "1" => Some(1),
        "2" => Some(2),
        _ => None,
    }
}

/// Writes `bytes` to this process's stdout (1) or stderr (2) through its own handle.
fn write_own(descriptor: u8, bytes: &[u8]) -> io::Result<()> {
    if descriptor == 1 {
        let mut out = io::stdout().lock();
        out.write_all(bytes)?;
        out.flush()
    } else {
        let mut err = io::stderr().lock();
        err.write_all(bytes)?;
        err.flush()
    }
}

/// Writes `bytes` to a stream in place. A regular file reached through a descriptor link is
/// appended to, so that nothing the descriptor's owner wrote before is overwritten.
fn write_in_place(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut file = std::fs::OpenOptions::new().append(true).open(path)?;
    file.write_all(bytes)?;
    file.flush()
}

/// Replaces the regular (or new) file `path` through a temporary file in its folder and a
/// rename: the old file stays intact until the new one is complete.
fn replace(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    // A short name of tempfile's (`.tmpXXXXXX`), whatever the length of the final name.
    let mut builder = tempfile::Builder::new();
    // tempfile creates private (0600) files; generated code is an ordinary file, so ask for the
    // permissions `File::create` uses (0666 less the umask).
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut temp = builder.tempfile_in(dir)?;
    // An existing file keeps its permission bits, as `File::create` would keep them: a private
    // (0600) file must not become readable by everyone when it is regenerated.
    #[cfg(unix)]
    if let Ok(old) = std::fs::metadata(path) {
        use std::os::unix::fs::PermissionsExt;
        let mode = old.permissions().mode() & 0o777;
        temp.as_file()
            .set_permissions(std::fs::Permissions::from_mode(mode))?;
    }
    temp.write_all(bytes)?;
    temp.flush()?;
    temp.persist(path).map_err(|e| e.error)?;
    Ok(())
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

    /// Regenerating a file keeps its permission bits (0o604 and 0o750 differ from 0666 less
    /// every usual umask), as `File::create` would.
    #[cfg(unix)]
    #[test]
    fn a_replaced_file_keeps_its_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().expect("temporary folder");
        for mode in [0o604, 0o750] {
            let path = dir.path().join(format!("m{mode:o}.rs"));
            std::fs::write(&path, "old").expect("write");
            std::fs::set_permissions(&path, std::fs::Permissions::from_mode(mode)).expect("chmod");
            assert_eq!(
                ensure_file_contents(&path, "new", Update::Write).expect("write"),
                FileStatus::Written
            );
            assert_eq!(std::fs::read_to_string(&path).expect("read"), "new");
            let got = std::fs::metadata(&path).expect("meta").permissions().mode() & 0o777;
            assert_eq!(got, mode, "mode {mode:o} became {got:o}");
        }
    }

    /// The names in `dir`, sorted.
    fn names(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .expect("list")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[cfg(unix)]
    #[test]
    fn a_descriptor_link_is_written_in_place_and_stays_a_link() {
        // What `/dev/stdout` is: a link to `/proc/self/fd/1`; here a private copy of it, so a
        // regression cannot damage the system's link. Before the fix the target's metadata
        // (a regular file) sent the write through a temporary file renamed over the link.
        use std::os::fd::AsRawFd;
        let dir = tempfile::tempdir().expect("temporary folder");
        let behind = tempfile::NamedTempFile::new().expect("file behind the descriptor");
        let fd = behind.as_file().as_raw_fd();
        let link = dir.path().join("stdout");
        std::os::unix::fs::symlink(format!("/proc/self/fd/{fd}"), &link).expect("link");
        let fd_folder = dir.path().join("fd");
        std::os::unix::fs::symlink("/proc/self/fd", &fd_folder).expect("link");
        for (path, text) in [
            (link.clone(), "code\n"),
            (fd_folder.join(fd.to_string()), "more\n"),
        ] {
            let status = ensure_file_contents(&path, text, Update::Write).expect("write");
            assert_eq!(status, FileStatus::Streamed, "{}", path.display());
        }
        assert!(std::fs::symlink_metadata(&link)
            .expect("meta")
            .file_type()
            .is_symlink());
        assert!(std::fs::symlink_metadata(&fd_folder)
            .expect("meta")
            .file_type()
            .is_symlink());
        assert_eq!(
            names(dir.path()),
            ["fd", "stdout"],
            "no temporary file is left"
        );
        let written = std::fs::read_to_string(behind.path()).expect("read");
        assert_eq!(written, "code\nmore\n", "appended, nothing overwritten");
    }

    #[cfg(unix)]
    #[test]
    fn a_link_to_a_device_is_written_in_place_and_stays_a_link() {
        let dir = tempfile::tempdir().expect("temporary folder");
        let link = dir.path().join("null");
        std::os::unix::fs::symlink("/dev/null", &link).expect("link");
        let status = ensure_file_contents(&link, "x", Update::Write).expect("write");
        assert_eq!(status, FileStatus::Streamed);
        assert!(std::fs::symlink_metadata(&link)
            .expect("meta")
            .file_type()
            .is_symlink());
        assert_eq!(names(dir.path()), ["null"]);
    }

    #[cfg(unix)]
    #[test]
    fn a_link_to_a_regular_file_replaces_the_file_and_keeps_the_link() {
        let dir = tempfile::tempdir().expect("temporary folder");
        let sub = dir.path().join("real");
        std::fs::create_dir(&sub).expect("folder");
        std::fs::write(sub.join("robot.rs"), "old").expect("write");
        let link = dir.path().join("robot.rs");
        std::os::unix::fs::symlink("real/robot.rs", &link).expect("relative link");
        let chained = dir.path().join("chained.rs");
        std::os::unix::fs::symlink(&link, &chained).expect("link to a link");
        assert_eq!(
            ensure_file_contents(&chained, "new", Update::Write).expect("write"),
            FileStatus::Written
        );
        assert_eq!(
            ensure_file_contents(&link, "new", Update::Write).expect("compare"),
            FileStatus::Unchanged
        );
        assert!(std::fs::symlink_metadata(&link)
            .expect("meta")
            .file_type()
            .is_symlink());
        assert!(std::fs::symlink_metadata(&chained)
            .expect("meta")
            .file_type()
            .is_symlink());
        assert_eq!(
            std::fs::read_to_string(sub.join("robot.rs")).expect("read"),
            "new"
        );
        assert_eq!(names(&sub), ["robot.rs"], "no temporary file is left");
    }

    #[cfg(unix)]
    #[test]
    fn a_dangling_link_and_a_folder_are_refused_and_nothing_is_written() {
        let dir = tempfile::tempdir().expect("temporary folder");
        let link = dir.path().join("dangling.rs");
        std::os::unix::fs::symlink("missing/robot.rs", &link).expect("link");
        let err = ensure_file_contents(&link, "x", Update::Write).expect_err("dangling");
        assert!(err.to_string().contains("does not exist"), "{err}");
        let folder = dir.path().join("folder.rs");
        std::fs::create_dir(&folder).expect("folder");
        let err = ensure_file_contents(&folder, "x", Update::Write).expect_err("folder");
        assert!(err.to_string().contains("folder"), "{err}");
        assert_eq!(names(dir.path()), ["dangling.rs", "folder.rs"]);
        assert!(names(&folder).is_empty());
    }

    #[test]
    fn a_long_name_gets_a_short_temporary_name() {
        // 250 bytes: the final name fits a file system's 255, a `.{name}.{pid}.tmp` did not.
        let dir = tempfile::tempdir().expect("temporary folder");
        let path = dir.path().join(format!("{}.rs", "a".repeat(247)));
        assert_eq!(
            ensure_file_contents(&path, "x", Update::Write).expect("write"),
            FileStatus::Written
        );
        assert_eq!(std::fs::read_to_string(&path).expect("read"), "x");
    }

    #[test]
    fn write_into_a_missing_folder_fails_with_the_path() {
        let dir = tempfile::tempdir().expect("temporary folder");
        let path = dir.path().join("no/such/folder/d.rs");
        let err = ensure_file_contents(&path, "x", Update::Write).expect_err("no folder");
        assert!(err.to_string().contains("d.rs"), "{err}");
    }
}

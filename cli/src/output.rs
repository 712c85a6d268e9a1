//! The staged outputs of every command that writes a folder (`example`, `torques`,
//! `simulate`, `workspace`, `codegen --lang c`): the folder is checked before anything is
//! computed, written through temporary files and replaced all at once at the end; the report
//! then lists the files ([`wrote_lines`]).
//!
//! [`Staging::prepare`] creates the folder, refuses a path that is not a folder and an output
//! name that is taken by something other than a regular file, and creates one temporary file
//! per output in the folder itself (which proves the folder is writable, and lets the final
//! rename stay on one file system). The results are written into the temporary files, the
//! table row by row as it is computed. [`Staging::commit`] renames them over the final names;
//! when one rename fails, the files already replaced are put back from their backups, so the
//! folder holds either all the new results or all the old ones. Dropping a [`Staging`] without
//! committing (any error on the way) removes the temporary files, and the folders that
//! [`Staging::prepare`] created: a failed run leaves the file system as it found it.
//!
//! An interrupted run too: every temporary file and created folder is listed in a registry
//! while it exists, and [`remove_staged_on_signals`] (called once by the program) removes them
//! all on SIGINT, SIGTERM or SIGHUP before the process exits with `128 + signal`. A commit holds the
//! registry while it renames, so a signal waits until the folder holds either all new or all
//! old results.

use std::fs::File;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

use tempfile::{NamedTempFile, TempPath};

/// The lines `wrote <file>` that end a command's report, one per file written, in order.
pub fn wrote_lines(files: &[PathBuf]) -> String {
    files
        .iter()
        .map(|file| format!("wrote {}\n", file.display()))
        .collect()
}

/// Why the output folder cannot take the results.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The folder does not exist and cannot be created.
    #[error("cannot create the output folder {}: {source}", path.display())]
    CreateDir {
        /// The folder.
        path: PathBuf,
        /// What went wrong.
        source: io::Error,
    },
    /// The path exists but is not a folder.
    #[error("the output path {} is not a folder", path.display())]
    NotAFolder {
        /// The path given with `--out`.
        path: PathBuf,
    },
    /// An output name is taken by a folder, device or other non-regular file.
    #[error("cannot replace {}: it is not a regular file", path.display())]
    NotAFile {
        /// The final path of the output.
        path: PathBuf,
    },
    /// An output name is a symbolic link, which the results would replace.
    #[error(
        "cannot replace {}: it is a symbolic link (the results would replace the link, not its \
         target); remove it or choose another folder",
        path.display()
    )]
    Link {
        /// The final path of the output.
        path: PathBuf,
    },
    /// No file can be created in the folder (permissions, read-only file system, ...).
    #[error("cannot write into the output folder {}: {source}", path.display())]
    NotWritable {
        /// The folder.
        path: PathBuf,
        /// What went wrong.
        source: io::Error,
    },
    /// Writing an output (to its temporary file) failed.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The final path of the output.
        path: PathBuf,
        /// What went wrong.
        source: io::Error,
    },
    /// Moving a finished output into place failed; the previous results were restored.
    #[error("cannot replace {}: {source} (the previous results are unchanged)", path.display())]
    Replace {
        /// The final path of the output.
        path: PathBuf,
        /// What went wrong.
        source: io::Error,
    },
}

/// The temporary files and created folders of every live [`Staging`], removed on a signal.
#[derive(Debug, Default)]
struct Registry {
    files: Vec<PathBuf>,
    folders: Vec<PathBuf>,
}

static REGISTRY: Mutex<Registry> = Mutex::new(Registry {
    files: Vec::new(),
    folders: Vec::new(),
});

/// The registry, even after a thread panicked while holding it (its lists stay usable).
fn registry() -> MutexGuard<'static, Registry> {
    REGISTRY
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

impl Registry {
    fn forget(&mut self, path: &Path) {
        self.files.retain(|p| p != path);
    }

    /// Removes every listed file, then the listed folders (deepest first, if empty).
    fn remove_all(&mut self) {
        for file in self.files.drain(..) {
            let _ = std::fs::remove_file(file);
        }
        for folder in self.folders.drain(..) {
            let _ = std::fs::remove_dir(folder);
        }
    }
}

/// Starts a thread that, on SIGINT, SIGTERM or SIGHUP (a closed terminal), removes the
/// temporary files and the folders of every unfinished [`Staging`] and ends the process with
/// exit code `128 + signal` (130 for Ctrl-C), as the default action would, but leaving
/// nothing behind. Call it once, at the
/// start of the program.
#[cfg(unix)]
pub fn remove_staged_on_signals() -> io::Result<()> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])?;
    std::thread::Builder::new()
        .name("staged-cleanup".into())
        .spawn(move || {
            if let Some(signal) = signals.forever().next() {
                // Held until the exit: no staging starts or commits after the cleanup.
                let mut staged = registry();
                staged.remove_all();
                std::process::exit(128 + signal);
            }
        })?;
    Ok(())
}

/// Elsewhere nothing is installed (the temporary files are removed on every error, not on a
/// console interruption).
#[cfg(not(unix))]
pub fn remove_staged_on_signals() -> io::Result<()> {
    Ok(())
}

/// One output on its way: its final path and the temporary file holding its contents.
#[derive(Debug)]
struct Pending {
    path: PathBuf,
    temp: NamedTempFile,
}

/// The outputs of one run, written to temporary files in the output folder until
/// [`Staging::commit`].
#[derive(Debug)]
pub struct Staging {
    dir: PathBuf,
    files: Vec<Pending>,
    /// The folders `prepare` created, deepest first; removed again unless committed.
    created: Vec<PathBuf>,
}

impl Staging {
    /// Creates `dir` if needed, checks that it is a folder in which every output of `names`
    /// can be created or replaced, and creates their temporary files.
    pub fn prepare(dir: &Path, names: &[&str]) -> Result<Self, OutputError> {
        if dir.exists() && !dir.is_dir() {
            return Err(OutputError::NotAFolder {
                path: dir.to_path_buf(),
            });
        }
        let created: Vec<PathBuf> = dir
            .ancestors()
            .take_while(|d| !d.as_os_str().is_empty() && !d.exists())
            .map(Path::to_path_buf)
            .collect();
        let mut staging = Self {
            dir: dir.to_path_buf(),
            files: Vec::with_capacity(names.len()),
            created,
        };
        // Created and listed under the registry's lock, so that a signal finds them listed
        // (the guard is declared after `staging`, so it is released before an error drops it).
        let mut staged = registry();
        staged.folders.extend(staging.created.iter().cloned());
        std::fs::create_dir_all(dir).map_err(|source| OutputError::CreateDir {
            path: dir.to_path_buf(),
            source,
        })?;
        for name in names {
            let path = dir.join(name);
            check_replaceable(&path)?;
            let temp = temp_file(dir, name).map_err(|source| OutputError::NotWritable {
                path: dir.to_path_buf(),
                source,
            })?;
            staged.files.push(temp.path().to_path_buf());
            staging.files.push(Pending { path, temp });
        }
        Ok(staging)
    }

    /// The temporary file of output `index` (in the order of the names given to
    /// [`Staging::prepare`]) and the final path, for error messages.
    ///
    /// # Panics
    /// If `index` is not the index of a name given to [`Staging::prepare`] (a programming
    /// error, not an input error).
    pub fn file(&mut self, index: usize) -> (&mut File, &Path) {
        let pending = &mut self.files[index];
        (pending.temp.as_file_mut(), &pending.path)
    }

    /// A table streamed into output `index` line by line through a buffer, starting with the
    /// line `header` (see [`StagedTable`]).
    pub fn table(&mut self, index: usize, header: &str) -> Result<StagedTable, OutputError> {
        let (file, path) = self.file(index);
        let path = path.to_path_buf();
        let file = match file.try_clone() {
            Ok(file) => file,
            Err(source) => return Err(OutputError::Write { path, source }),
        };
        let mut table = StagedTable {
            csv: io::BufWriter::new(file),
            path,
        };
        table.write_line(&format!("{header}\n"))?;
        Ok(table)
    }

    /// Writes all of `contents` into output `index` (see [`Staging::file`]).
    pub fn write_all(&mut self, index: usize, contents: &[u8]) -> Result<(), OutputError> {
        let (file, path) = self.file(index);
        io::Write::write_all(file, contents).map_err(|source| OutputError::Write {
            path: path.to_path_buf(),
            source,
        })
    }

    /// Flushes every output to disk and moves it to its final name; returns the final paths.
    /// On error the previous results are restored and no temporary file is left.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, OutputError> {
        // Everything is on disk before the first old result is replaced.
        for pending in &self.files {
            pending
                .temp
                .as_file()
                .sync_all()
                .map_err(|source| OutputError::Write {
                    path: pending.path.clone(),
                    source,
                })?;
            check_replaceable(&pending.path)?;
        }
        // A signal waits until every output is replaced (or restored) and the backups removed.
        let mut staged = registry();
        let files = std::mem::take(&mut self.files);
        for pending in &files {
            staged.forget(pending.temp.path());
        }
        let mut replaced: Vec<(PathBuf, Option<TempPath>)> = Vec::with_capacity(files.len());
        for pending in files {
            match replace(&self.dir, pending) {
                Ok(done) => replaced.push(done),
                Err(error) => {
                    restore(replaced);
                    drop(staged);
                    return Err(error);
                }
            }
        }
        // The folders now hold the results; dropping the backups removes them.
        staged.folders.retain(|f| !self.created.contains(f));
        self.created.clear();
        let paths = replaced.into_iter().map(|(path, _)| path).collect();
        drop(staged);
        Ok(paths)
    }
}

/// A table of a [`Staging`] written as it is computed (a row at a time, through a buffer),
/// so that memory does not grow with its length; errors name the final path. Its lines are
/// on disk after [`StagedTable::finish`], before [`Staging::commit`] moves them into place.
#[derive(Debug)]
pub struct StagedTable {
    csv: io::BufWriter<File>,
    path: PathBuf,
}

impl StagedTable {
    /// Appends `line` (with its line break).
    pub fn write_line(&mut self, line: &str) -> Result<(), OutputError> {
        io::Write::write_all(&mut self.csv, line.as_bytes()).map_err(|source| OutputError::Write {
            path: self.path.clone(),
            source,
        })
    }

    /// Flushes the buffer into the staged file.
    pub fn finish(self) -> Result<(), OutputError> {
        let path = self.path;
        self.csv
            .into_inner()
            .map(drop)
            .map_err(|e| OutputError::Write {
                path,
                source: e.into_error(),
            })
    }
}

impl Drop for Staging {
    /// Removes the temporary files, then the folders `prepare` created (if still empty).
    fn drop(&mut self) {
        let mut staged = registry();
        for pending in self.files.drain(..) {
            staged.forget(pending.temp.path());
        }
        for dir in &self.created {
            let _ = std::fs::remove_dir(dir);
        }
        staged.folders.retain(|f| !self.created.contains(f));
    }
}

/// A new, uniquely named empty file in `dir` whose name shows what it is for; removed when
/// dropped.
fn temp_file(dir: &Path, name: &str) -> io::Result<NamedTempFile> {
    let prefix = format!(".{name}.");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    // tempfile creates private (0600) files; results are ordinary files, so ask for the
    // permissions `File::create` uses (0666 less the umask).
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    builder.tempfile_in(dir)
}

/// `path` may be created (missing) or replaced (a regular file).
///
/// A symbolic link is refused, whatever it points to: renaming the result over it would
/// replace the link itself (a link to `/proc/self/fd/1` or to a file elsewhere would become a
/// regular file here, and its target keep the old contents).
fn check_replaceable(path: &Path) -> Result<(), OutputError> {
    match std::fs::symlink_metadata(path) {
        Ok(meta) if meta.file_type().is_symlink() => Err(OutputError::Link {
            path: path.to_path_buf(),
        }),
        Ok(meta) if !meta.is_file() => Err(OutputError::NotAFile {
            path: path.to_path_buf(),
        }),
        _ => Ok(()),
    }
}

/// Moves the old file at the final path (if any) to a backup, then the new one into place;
/// returns the final path and the backup. On error nothing is changed.
fn replace(dir: &Path, pending: Pending) -> Result<(PathBuf, Option<TempPath>), OutputError> {
    let Pending { path, temp } = pending;
    let fail = |source| OutputError::Replace {
        path: path.clone(),
        source,
    };
    // An existing output keeps its permission bits, as `File::create` would keep them: a
    // private (0600) result must not become readable by everyone when it is rewritten.
    #[cfg(unix)]
    if let Ok(old) = std::fs::metadata(&path) {
        use std::os::unix::fs::PermissionsExt;
        let mode = old.permissions().mode() & 0o777;
        temp.as_file()
            .set_permissions(std::fs::Permissions::from_mode(mode))
            .map_err(fail)?;
    }
    let backup = if path.exists() {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let backup = temp_file(dir, &format!("{name}.old"))
            .map_err(fail)?
            .into_temp_path();
        std::fs::rename(&path, &backup).map_err(fail)?;
        Some(backup)
    } else {
        None
    };
    match temp.into_temp_path().persist(&path) {
        Ok(()) => Ok((path, backup)),
        Err(error) => {
            if let Some(backup) = backup {
                let _ = backup.persist(&path);
            }
            Err(fail(error.error))
        }
    }
}

/// Puts back the old files of outputs already replaced (best effort: this runs after an error).
fn restore(replaced: Vec<(PathBuf, Option<TempPath>)>) {
    for (path, backup) in replaced.into_iter().rev() {
        let _ = match backup {
            Some(backup) => backup.persist(&path).map_err(|e| e.error),
            None => std::fs::remove_file(&path),
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .expect("list")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn commit_replaces_every_output_and_leaves_no_temporary_file() {
        let dir = tempfile::tempdir().expect("temporary folder");
        std::fs::write(dir.path().join("a.txt"), "old a").expect("write");
        let mut staging = Staging::prepare(dir.path(), &["a.txt", "b.txt"]).expect("prepare");
        staging.write_all(0, b"new a").expect("write a");
        staging.write_all(1, b"new b").expect("write b");
        // Nothing is visible before the commit.
        assert_eq!(
            std::fs::read_to_string(dir.path().join("a.txt")).expect("a"),
            "old a"
        );
        let files = staging.commit().expect("commit");
        assert_eq!(files, [dir.path().join("a.txt"), dir.path().join("b.txt")]);
        assert_eq!(names(dir.path()), ["a.txt", "b.txt"]);
        assert_eq!(
            std::fs::read_to_string(dir.path().join("a.txt")).expect("a"),
            "new a"
        );
    }

    #[cfg(unix)]
    #[test]
    fn outputs_get_the_permissions_of_an_ordinary_new_file() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().expect("temporary folder");
        let ordinary = dir.path().join("ordinary");
        std::fs::write(&ordinary, "x").expect("write");
        let mut staging = Staging::prepare(dir.path(), &["a.txt"]).expect("prepare");
        staging.write_all(0, b"x").expect("write");
        staging.commit().expect("commit");
        let mode = |p: &Path| std::fs::metadata(p).expect("metadata").permissions().mode();
        assert_eq!(
            mode(&dir.path().join("a.txt")),
            mode(&ordinary),
            "{:o}",
            mode(&dir.path().join("a.txt"))
        );
    }

    /// A replaced output keeps its permission bits (0o604 and 0o750 differ from 0666 less
    /// every usual umask).
    #[cfg(unix)]
    #[test]
    fn a_replaced_output_keeps_its_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().expect("temporary folder");
        for mode in [0o604, 0o750] {
            let name = format!("m{mode:o}.txt");
            let path = dir.path().join(&name);
            std::fs::write(&path, "old").expect("write");
            std::fs::set_permissions(&path, std::fs::Permissions::from_mode(mode)).expect("chmod");
            let mut staging = Staging::prepare(dir.path(), &[name.as_str()]).expect("prepare");
            staging.write_all(0, b"new").expect("write");
            staging.commit().expect("commit");
            assert_eq!(std::fs::read_to_string(&path).expect("read"), "new");
            let got = std::fs::metadata(&path).expect("meta").permissions().mode() & 0o777;
            assert_eq!(got, mode, "mode {mode:o} became {got:o}");
        }
    }

    #[test]
    fn dropping_without_commit_removes_the_temporary_files() {
        let dir = tempfile::tempdir().expect("temporary folder");
        let mut staging = Staging::prepare(dir.path(), &["a.txt"]).expect("prepare");
        staging.write_all(0, b"partial").expect("write");
        assert_eq!(names(dir.path()).len(), 1, "the temporary file exists");
        drop(staging);
        assert!(names(dir.path()).is_empty());
    }

    #[test]
    fn folders_created_for_a_run_that_fails_are_removed_again() {
        let dir = tempfile::tempdir().expect("temporary folder");
        let nested = dir.path().join("new").join("nested");
        let mut staging = Staging::prepare(&nested, &["a.txt"]).expect("prepare");
        staging.write_all(0, b"partial").expect("write");
        assert!(nested.is_dir());
        drop(staging);
        assert!(names(dir.path()).is_empty(), "{:?}", names(dir.path()));
        // After a commit they stay.
        let mut staging = Staging::prepare(&nested, &["a.txt"]).expect("prepare");
        staging.write_all(0, b"done").expect("write");
        staging.commit().expect("commit");
        assert_eq!(names(&nested), ["a.txt"]);
    }

    #[test]
    fn a_file_as_folder_and_a_folder_as_output_are_refused_before_anything_is_written() {
        let dir = tempfile::tempdir().expect("temporary folder");
        let file = dir.path().join("plain");
        std::fs::write(&file, "x").expect("write");
        let err = Staging::prepare(&file, &["a.txt"]).expect_err("not a folder");
        assert!(matches!(err, OutputError::NotAFolder { .. }), "{err}");

        std::fs::create_dir(dir.path().join("b.txt")).expect("folder");
        let err = Staging::prepare(dir.path(), &["a.txt", "b.txt"]).expect_err("b is a folder");
        assert!(err.to_string().contains("b.txt"), "{err}");
        assert_eq!(names(dir.path()), ["b.txt", "plain"]);
    }

    #[test]
    fn commit_checks_every_output_before_replacing_any() {
        let dir = tempfile::tempdir().expect("temporary folder");
        std::fs::write(dir.path().join("a.txt"), "old a").expect("write");
        let mut staging = Staging::prepare(dir.path(), &["a.txt", "b.txt"]).expect("prepare");
        staging.write_all(0, b"new a").expect("write a");
        staging.write_all(1, b"new b").expect("write b");
        // b.txt becomes a folder after prepare: commit refuses before touching a.txt.
        std::fs::create_dir(dir.path().join("b.txt")).expect("folder");
        std::fs::write(dir.path().join("b.txt").join("inside"), "x").expect("write");
        let err = staging.commit().expect_err("b.txt cannot be replaced");
        assert!(err.to_string().contains("b.txt"), "{err}");
        assert_eq!(
            std::fs::read_to_string(dir.path().join("a.txt")).expect("a"),
            "old a"
        );
        assert_eq!(names(dir.path()), ["a.txt", "b.txt"]);
    }

    #[test]
    fn replace_failure_after_the_checks_is_rolled_back() {
        // The same as above, but the folder appears between the checks of commit and the
        // rename: replace() itself must undo the replacements made so far.
        let dir = tempfile::tempdir().expect("temporary folder");
        std::fs::write(dir.path().join("a.txt"), "old a").expect("write");
        let mut staging = Staging::prepare(dir.path(), &["a.txt", "b.txt"]).expect("prepare");
        let folder = staging.dir.clone();
        let mut files = std::mem::take(&mut staging.files).into_iter();
        let a = files.next().expect("a");
        let b = files.next().expect("b");
        let done = replace(&folder, a).expect("replace a");
        std::fs::create_dir(dir.path().join("b.txt")).expect("folder");
        std::fs::write(dir.path().join("b.txt").join("inside"), "x").expect("write");
        assert!(replace(&folder, b).is_err());
        restore(vec![done]);
        assert_eq!(
            std::fs::read_to_string(dir.path().join("a.txt")).expect("a"),
            "old a"
        );
        assert_eq!(names(dir.path()), ["a.txt", "b.txt"]);
    }
}

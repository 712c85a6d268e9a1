//! What every command shares: the robot of `--robot` ([`load_robot`]), the report on stdout
//! ([`write_stdout`]) and the error of a command ([`CliError`]).
//!
//! [`CliError`] knows no command: the problems several commands meet have their own variant,
//! and a command's own error type becomes [`CliError::Command`] through a `From` impl in the
//! command's module (its message shown as it is), so that a new command needs no change here.

use std::io;
use std::path::{Path, PathBuf};

use agile_wrist::RobotParams;
use agile_wrist_params::ParamsError;

/// Why a command failed; the message names the problem and, where there is one, the file.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The robot file could not be read, parsed or validated.
    #[error("{}", robot_message(path, source))]
    Robot {
        /// The robot file given with `--robot`.
        path: PathBuf,
        /// What was wrong with it.
        source: ParamsError,
    },
    /// The command itself failed (its module's error type, e.g. `ExampleError`, message
    /// unchanged).
    #[error(transparent)]
    Command(Box<dyn std::error::Error + Send + Sync>),
    /// The report could not be written to stdout.
    #[error("cannot write to stdout: {0}")]
    Stdout(#[source] io::Error),
    /// The status line could not be written to stderr.
    #[error("cannot write to stderr: {0}")]
    Stderr(#[source] io::Error),
    /// The generator refused the robot (parameters that did not come from the loader).
    #[error("cannot generate code: invalid robot parameters: {0}")]
    Generate(#[source] ParamsError),
    /// Options that do not go together.
    #[error("{0}")]
    Usage(String),
}

impl CliError {
    /// The error of a command, shown with its own message.
    pub fn command(error: impl std::error::Error + Send + Sync + 'static) -> Self {
        CliError::Command(Box::new(error))
    }
}

/// `From` impls turning command errors into [`CliError::Command`], for `?` in the commands.
macro_rules! command_errors {
    ($($error:ty),* $(,)?) => {
        $(impl From<$error> for CliError {
            fn from(error: $error) -> Self {
                CliError::command(error)
            }
        })*
    };
}

command_errors!(
    crate::output::OutputError,
    agile_wrist_codegen::FileError,
    agile_wrist_codegen::PrefixError,
);

fn robot_message(path: &Path, source: &ParamsError) -> String {
    match source {
        // The IO message already names the file.
        ParamsError::Io { .. } => format!("cannot read the robot file {source}"),
        _ => format!("invalid robot file {}: {source}", path.display()),
    }
}

/// The robot of `--robot`, or the built-in Agile Wrist, with a description for reports.
pub fn load_robot(path: Option<&Path>) -> Result<(RobotParams, String), CliError> {
    match path {
        Some(path) => {
            let params = RobotParams::load(path).map_err(|source| CliError::Robot {
                path: path.to_path_buf(),
                source,
            })?;
            Ok((params, path.display().to_string()))
        }
        None => Ok((RobotParams::agile_wrist(), "built-in".to_string())),
    }
}

/// Writes `text` to `stdout` and flushes it.
pub fn write_stdout(stdout: &mut impl io::Write, text: &str) -> Result<(), CliError> {
    stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
        .map_err(CliError::Stdout)
}

/// Writes the status line `text` to `stderr` (where stdout carries data) and flushes it.
pub fn write_stderr(stderr: &mut impl io::Write, text: &str) -> Result<(), CliError> {
    stderr
        .write_all(text.as_bytes())
        .and_then(|()| stderr.flush())
        .map_err(CliError::Stderr)
}

//! `agile-wrist example`: the example of the paper (docs/model.md section 8). The Agile Wrist
//! follows the example Euler-angle motion; every instant gives the actuated joint angles,
//! rates and accelerations and the torques and powers of the complete and the simplified
//! dynamic model, recorded into `example.csv`, `torques.svg` and `powers.svg` by
//! [`Recorder`] (shared with `torques`) and summarised ([`crate::summary`]).
//!
//! The command owns its arguments ([`ExampleArgs`]), its run ([`run`], then [`execute`] for
//! the command line) and its report ([`report`]).

use std::io;
use std::path::PathBuf;

use clap::Args;

use agile_wrist::trajectory::EulerMotion;
use agile_wrist::{ModelError, RobotParams};

use crate::common::{load_robot, write_stdout, CliError};
use crate::engine::{EngineArg, EngineMismatch};
use crate::output::{wrote_lines, OutputError};
use crate::recorder::{evaluate, RecordError, Recorded, Recorder};
use crate::summary::format_summary;

/// Arguments of `agile-wrist example`.
#[derive(Clone, Debug, Args)]
pub struct ExampleArgs {
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Number of time steps; the motion is sampled at STEPS + 1 instants from t = 0 to T
    /// (at most 10000000; memory stays at a few MB, the table takes about 625 bytes per
    /// instant on disk).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 200,
        value_parser = parse_steps,
        allow_negative_numbers = true
    )]
    pub steps: usize,
    /// Robot parameters (TOML); the built-in Agile Wrist when omitted.
    #[arg(long, value_name = "FILE.toml")]
    pub robot: Option<PathBuf>,
    /// Implementation of the model.
    #[arg(long, value_enum, default_value_t = EngineArg::Reference)]
    pub engine: EngineArg,
}

/// Largest accepted `--steps`. Rows are streamed to disk and the plots decimated, so memory
/// does not grow with the steps: peak RSS (`/usr/bin/time -v`, release build) 4.2 MB for
/// 1e5 steps and 4.1 MB for 1e6. The table does grow, about 625 bytes per instant (62 MB for
/// 1e5 steps, 625 MB for 1e6, so about 6.2 GB at this maximum); the plots stay near 55 kB.
/// Measured 1.8 s for 1e5 steps and 13 s for 1e6 (reference engine), so the maximum takes
/// about 2 minutes (estimated from that rate, not run).
pub const MAX_STEPS: usize = 10_000_000;

/// Parses `--steps`: a whole number from 1 to [`MAX_STEPS`].
fn parse_steps(text: &str) -> Result<usize, String> {
    let steps: i128 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a whole number of steps"))?;
    if steps < 1 {
        return Err(format!(
            "the number of steps must be at least 1, got {steps} (the motion is sampled at \
             steps + 1 instants)"
        ));
    }
    match usize::try_from(steps) {
        Ok(steps) if steps <= MAX_STEPS => Ok(steps),
        _ => Err(format!(
            "at most {MAX_STEPS} steps are supported, got {steps}"
        )),
    }
}

/// Why the example could not be run.
#[derive(Debug, thiserror::Error)]
pub enum ExampleError {
    /// The motion must be sampled with at least one step.
    #[error("the number of steps must be at least 1")]
    NoSteps,
    /// The generated engine holds code for one robot only.
    #[error(transparent)]
    Engine(#[from] EngineMismatch),
    /// The model failed at one instant of the motion.
    #[error("the {engine} model failed at t = {t} s: {source}")]
    Model {
        /// The engine that failed.
        engine: &'static str,
        /// Time of the failing instant `[s]`.
        t: f64,
        /// What went wrong.
        source: ModelError,
    },
    /// The results could not be written.
    #[error(transparent)]
    Record(#[from] RecordError),
}

impl From<OutputError> for ExampleError {
    fn from(error: OutputError) -> Self {
        ExampleError::Record(RecordError::Output(error))
    }
}

impl From<ExampleError> for CliError {
    fn from(error: ExampleError) -> Self {
        CliError::command(error)
    }
}

/// What [`run`] does.
#[derive(Clone, Debug, PartialEq)]
pub struct ExampleConfig {
    /// Folder of the results; created if missing.
    pub out_dir: PathBuf,
    /// Number of time steps: the motion is sampled at `steps + 1` instants (at least 1).
    pub steps: usize,
    /// The implementation of the model.
    pub engine: EngineArg,
}

/// File name of the table of results.
pub const CSV_FILE: &str = "example.csv";

/// Runs the example motion of docs/model.md section 8 for `params` and writes [`CSV_FILE`],
/// [`crate::recorder::TORQUE_FILE`] and [`crate::recorder::POWER_FILE`] into `config.out_dir`.
///
/// The robot and the output folder are checked before anything is computed; rows are written
/// as they are computed, and the files replace the previous results only once everything has
/// been computed and written (see [`Recorder`]), so an error leaves the previous results
/// intact.
pub fn run(params: &RobotParams, config: &ExampleConfig) -> Result<Recorded, ExampleError> {
    if config.steps == 0 {
        return Err(ExampleError::NoSteps);
    }
    let engine = config.engine.engine(params)?;
    let mut recorder = Recorder::new(&config.out_dir, CSV_FILE)?;
    let motion = EulerMotion::example();
    // The instants of EulerMotion::times, one at a time instead of all in memory.
    for j in 0..=config.steps {
        let t = motion.duration * j as f64 / config.steps as f64;
        let row = evaluate(&*engine, t, &motion.at(t)).map_err(|source| ExampleError::Model {
            engine: engine.name(),
            t,
            source,
        })?;
        recorder.push(&row)?;
    }
    Ok(recorder.finish("the example motion")?)
}

/// `agile-wrist example`: loads the robot, runs [`run`] and prints the [`report`].
pub fn execute(args: &ExampleArgs, stdout: &mut impl io::Write) -> Result<(), CliError> {
    let (params, robot) = load_robot(args.robot.as_deref())?;
    let config = ExampleConfig {
        out_dir: args.out.clone(),
        steps: args.steps,
        engine: args.engine,
    };
    let output = run(&params, &config)?;
    write_stdout(stdout, &report(&params, &robot, &config, &output))
}

/// The text printed after a successful example run: what was run, the summary table and the
/// files written.
pub fn report(
    params: &RobotParams,
    robot: &str,
    config: &ExampleConfig,
    output: &Recorded,
) -> String {
    let (t0, t1) = output.t_range;
    let mut text = format!(
        "Example motion (docs/model.md section 8): robot \"{}\" ({robot}), {} engine, \
         {} instants from t = {t0} s to t = {t1} s\n\n",
        params.name,
        config.engine.name(),
        output.instants,
    );
    text.push_str(&format_summary(&output.summary));
    text.push('\n');
    text.push_str(&wrote_lines(&output.files));
    text
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use clap::Parser;

    use super::*;
    use crate::cli::{Cli, Command};

    fn parse(args: &[&str]) -> Result<Cli, clap::Error> {
        Cli::try_parse_from(std::iter::once("agile-wrist").chain(args.iter().copied()))
    }

    #[test]
    fn example_arguments_have_documented_defaults() {
        let cli = parse(&["example", "--out", "results"]).expect("valid arguments");
        let Command::Example(args) = cli.command else {
            panic!("parsed as another subcommand");
        };
        assert_eq!(args.out, PathBuf::from("results"));
        assert_eq!(args.steps, 200);
        assert_eq!(args.robot, None);
        assert_eq!(args.engine, EngineArg::Reference);
    }

    #[test]
    fn example_arguments_are_parsed() {
        let cli = parse(&[
            "example",
            "--out",
            "o",
            "--steps",
            "20",
            "--robot",
            "r.toml",
            "--engine",
            "reference",
        ])
        .expect("valid arguments");
        let Command::Example(args) = cli.command else {
            panic!("parsed as another subcommand");
        };
        assert_eq!(args.steps, 20);
        assert_eq!(args.robot, Some(PathBuf::from("r.toml")));
    }

    #[test]
    fn zero_negative_and_unknown_values_are_rejected() {
        for bad in [
            &["example", "--out", "o", "--steps", "0"][..],
            &["example", "--out", "o", "--steps", "-3"],
            &["example", "--out", "o", "--steps", "many"],
            &["example", "--out", "o", "--engine", "magic"],
            &["example"],
        ] {
            assert!(parse(bad).is_err(), "{bad:?} accepted");
        }
        let message = parse(&["example", "--out", "o", "--steps", "0"])
            .expect_err("0 steps")
            .to_string();
        assert!(message.contains("at least 1"), "{message}");
    }

    #[test]
    fn steps_parser_bounds() {
        assert_eq!(parse_steps("1"), Ok(1));
        assert_eq!(parse_steps(" 200 "), Ok(200));
        assert!(parse_steps(&(MAX_STEPS + 1).to_string()).is_err());
    }
}

//! The command-line program `agile-wrist`: the top-level [`Cli`], the [`Command`] enum and
//! the dispatch [`run`]; each command lives in its own module, which owns its arguments (a
//! clap `Args` struct), its run (`execute`) and its report: [`crate::example`],
//! [`crate::torques`], [`crate::codegen`], [`crate::ops`], [`crate::fk`],
//! [`crate::simulate`], [`crate::workspace`], [`crate::excite`].
//!
//! `main` only parses the arguments, calls [`run`] and turns a [`CliError`] into a message on
//! stderr and exit code 1. Reports go to stdout, except where stdout carries data (`codegen
//! --out -`): the status line then goes to stderr.
//!
//! Adding a command is a new module (its `Args`, its `execute(args, stdout)` returning
//! `Result<(), CliError>`, its error type turned into [`CliError::Command`] by a `From` impl
//! in the module) plus one variant in [`Command`] and one arm in [`run`]; what commands share
//! is in [`crate::common`] (robot loading, stdout, the error), [`crate::engine`] (`--engine`),
//! [`crate::output`] (the staged output folder and the `wrote <file>` lines) and
//! [`crate::recorder`] (a recorded motion).

use std::io;

use clap::{Parser, Subcommand};

pub use crate::common::CliError;
use crate::fk::FK_HELP;
use crate::identify::IDENTIFY_HELP;
use crate::simulate::SIMULATE_HELP;
use crate::torques::TORQUES_HELP;
use crate::workspace::WORKSPACE_HELP;
use crate::{codegen, example, excite, fk, identify, ops, simulate, torques, workspace};

/// Kinematics and inverse dynamics of the 3-RRR Agile Wrist spherical parallel robot.
#[derive(Clone, Debug, Parser)]
#[command(name = "agile-wrist", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Clone, Debug, Subcommand)]
pub enum Command {
    /// Run the example motion of the paper: write example.csv, torques.svg and powers.svg into
    /// the output folder and print a summary (peaks and work of every actuator).
    Example(example::ExampleArgs),
    /// Torques and powers of the actuators along your own motion: reads a CSV file of sampled
    /// attitudes, writes torques.csv (the columns of example.csv), torques.svg and powers.svg
    /// into the output folder and prints the summary (the full story in [`TORQUES_HELP`]).
    #[command(long_about = TORQUES_HELP)]
    Torques(torques::TorquesArgs),
    /// Generate straight-line Rust (what `agile-wrist-codegen` does from build.rs) or C99
    /// (`--lang c`: `DIR/<prefix>model.h` and `DIR/<prefix>model.c`) for a robot.
    Codegen(codegen::CodegenArgs),
    /// Print the operation counts of every generated entry point for a robot.
    Ops(ops::OpsArgs),
    /// Direct kinematics: print every assembly mode of the platform for the actuated angles,
    /// one line `qw,qx,qy,qz,residual` each, nearest first (the full story in [`FK_HELP`]).
    #[command(long_about = FK_HELP)]
    Fk(fk::FkArgs),
    /// Simulate the wrist under motor torques given over time: reads a CSV file t,tau_A,
    /// tau_B,tau_C, writes motion.csv and motion.svg (the full story in [`SIMULATE_HELP`]).
    #[command(long_about = SIMULATE_HELP)]
    Simulate(simulate::SimulateArgs),
    /// Map the orientation workspace in tilt-and-torsion coordinates, coloured by the inverse
    /// condition number of K: workspace.csv and one polar SVG map per torsion (the full story
    /// in [`WORKSPACE_HELP`]).
    #[command(long_about = WORKSPACE_HELP)]
    Workspace(workspace::WorkspaceArgs),
    /// Identify the base parameters from a log of encoders and motor torques: parameters.csv,
    /// fit.svg and a summary (the full story in [`IDENTIFY_HELP`]).
    #[command(long_about = IDENTIFY_HELP)]
    Identify(identify::IdentifyArgs),
    /// Design a periodic excitation trajectory for identification: excitation.csv (the
    /// `torques --motion` format at 1 kHz, with the actuated angles), excitation.svg and the
    /// condition number reached.
    Excite(excite::ExciteArgs),
}

/// Runs the command `cli`, writing the report to `stdout` (or `stderr` when stdout carries
/// the data).
pub fn run(
    cli: &Cli,
    stdout: &mut impl io::Write,
    stderr: &mut impl io::Write,
) -> Result<(), CliError> {
    match &cli.command {
        Command::Example(args) => example::execute(args, stdout),
        Command::Torques(args) => torques::execute(args, stdout),
        Command::Codegen(args) => codegen::execute(args, stdout, stderr),
        Command::Ops(args) => ops::execute(args, stdout),
        Command::Fk(args) => fk::execute(args, stdout),
        Command::Simulate(args) => simulate::execute(args, stdout),
        Command::Workspace(args) => workspace::execute(args, stdout),
        Command::Identify(args) => Ok(identify::run(args, stdout)?),
        Command::Excite(args) => excite::execute(args, stdout),
    }
}

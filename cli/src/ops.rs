//! `agile-wrist ops`: the operation counts of every generated entry point for a robot, as an
//! aligned table ([`ops_table`]).

use std::io;
use std::path::PathBuf;

use clap::Args;

use agile_wrist::RobotParams;
use agile_wrist_codegen::{entry_points, OpCounts};
use agile_wrist_params::ParamsError;

use crate::common::{load_robot, write_stdout, CliError};

/// Arguments of `agile-wrist ops`.
#[derive(Clone, Debug, Args)]
pub struct OpsArgs {
    /// Robot parameters (TOML); the built-in Agile Wrist when omitted.
    #[arg(long, value_name = "FILE.toml")]
    pub robot: Option<PathBuf>,
}

/// The operation counts of every entry point as an aligned table.
///
/// # Errors
/// The generator's error when `params` is not valid (it names the field).
pub fn ops_table(params: &RobotParams) -> Result<String, ParamsError> {
    let mut text = format!(
        "Operation counts of the generated code for \"{}\"\n\n",
        params.name
    );
    // Width of each count column: its name, at least 5.
    let widths = OpCounts::COLUMN_NAMES.map(|n| n.len().max(5));
    let row = |first: &str, cells: [String; 7]| {
        let mut line = format!("{first:<28}");
        for (cell, width) in cells.iter().zip(widths) {
            line.push_str(&format!(" {cell:>width$}"));
        }
        line + "\n"
    };
    text.push_str(&row(
        "entry point",
        OpCounts::COLUMN_NAMES.map(String::from),
    ));
    text.push_str(&format!(
        "{}\n",
        "-".repeat(28 + widths.iter().map(|w| w + 1).sum::<usize>())
    ));
    for e in entry_points(params)? {
        text.push_str(&row(&e.name, e.ops.columns().map(|n| n.to_string())));
    }
    Ok(text)
}

/// `agile-wrist ops`: prints [`ops_table`].
pub fn execute(args: &OpsArgs, stdout: &mut impl io::Write) -> Result<(), CliError> {
    let (params, _) = load_robot(args.robot.as_deref())?;
    let table = ops_table(&params).map_err(CliError::Generate)?;
    write_stdout(stdout, &table)
}

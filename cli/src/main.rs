//! `agile-wrist`: the command line of the agile-wrist project (see `agile_wrist_cli::cli`).

use std::io;
use std::process::ExitCode;

use clap::Parser;

use agile_wrist_cli::cli::{self, Cli};

fn main() -> ExitCode {
    // Usage errors, --help and --version are handled by clap (exit codes 2, 0, 0).
    let cli = Cli::parse();
    // Ctrl-C or a kill removes the half-written temporary files of the results.
    if let Err(error) = agile_wrist_cli::output::remove_staged_on_signals() {
        eprintln!("agile-wrist: warning: cannot watch for SIGINT, SIGTERM and SIGHUP: {error}");
    }
    let result = cli::run(&cli, &mut io::stdout().lock(), &mut io::stderr().lock());
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("agile-wrist: error: {error}");
            ExitCode::FAILURE
        }
    }
}

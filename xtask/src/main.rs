//! `cargo xtask`: the development tools of the workspace (see the `xtask` library).

use std::io::{self, Write as _};
use std::path::PathBuf;
use std::process::ExitCode;

use agile_wrist_codegen::{ensure_file_contents, FileStatus, Update};
use clap::{Parser, Subcommand};

use xtask::checked_in;
use xtask::report::{self, ReportArgs};

/// Development tools of the agile-wrist workspace.
#[derive(Debug, Parser)]
#[command(name = "cargo xtask", about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Write the benchmark report (BENCHMARKS.md) from criterion's saved estimates
    /// (run `cargo bench -p agile-wrist` first).
    Report(ReportArgs),
    /// Rewrite the checked-in derived files (generated code, robot files) that are stale.
    Regenerate,
    /// Print only the report's section "Compared with other code generators", from the table
    /// of scripts/casadi-peer.sh (no criterion estimates needed; the reference's time is then
    /// left out).
    Peers {
        /// The table written by scripts/casadi-peer.sh.
        #[arg(long, value_name = "FILE.tsv", default_value = xtask::report::inputs::casadi_peer::DEFAULT_CASADI_PEER)]
        casadi_peer: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Report(args) => run_report(args),
        Command::Regenerate => regenerate(),
        Command::Peers { casadi_peer } => report::inputs::load_casadi_peer(casadi_peer)
            .map_err(|e| e.to_string())
            .map(|peer| print!("{}", report::render::peers::render_section(&peer, None))),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("xtask: error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run_report(args: &ReportArgs) -> Result<(), String> {
    let rendered = report::make(args).map_err(|e| e.to_string())?;
    match &args.out {
        None => io::stdout()
            .write_all(rendered.text.as_bytes())
            .map_err(|e| format!("cannot write to stdout: {e}")),
        Some(out) => {
            ensure_file_contents(out, &rendered.text, Update::Write).map_err(|e| e.to_string())?;
            println!("wrote {} ({})", out.display(), rendered.summary);
            Ok(())
        }
    }
}

fn regenerate() -> Result<(), String> {
    let root = checked_in::workspace_root();
    // One at a time: each file is made after the ones before it are written (the C headers
    // from the new generated code).
    for file in checked_in::derived() {
        let path: PathBuf = root.join(&file.path);
        let status = ensure_file_contents(&path, &(file.make)(), Update::Write)
            .map_err(|e| e.to_string())?;
        let verb = match status {
            FileStatus::Unchanged => "unchanged",
            FileStatus::Written | FileStatus::Streamed => "wrote",
        };
        println!("{verb} {}", file.path.display());
    }
    Ok(())
}

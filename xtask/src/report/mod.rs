//! `cargo xtask report`: the benchmark report (`BENCHMARKS.md`) from criterion's saved
//! estimates, the generator's operation counts and, when measured, the tables of the measuring
//! scripts and probes.
//!
//! - [`inputs`]: what is read (criterion's estimates, the tables, the machine), parsed by pure
//!   functions;
//! - [`mod@targets`]: the targets of the issue judged from the data;
//! - [`mod@render`]: the markdown, one module per section, every table a [`markdown::Table`];
//! - [`mod@fingerprint`], [`mod@utc`]: whether the measurements describe the code now, and the dates.
//!
//! Only [`make`] and the `load_*`/`read_*` helpers read files, and the command line writes the
//! result. Nothing here runs the generated code: what is measured on it comes from the tables
//! of `agile-wrist-probes` and the benches.

use std::fmt::Write as _;
use std::io;
use std::path::PathBuf;
use std::time::SystemTime;

use clap::Args;

use agile_wrist_codegen::{entry_points, EntryPoint, OpCounts, RobotParams};

pub mod fingerprint;
#[cfg(test)]
mod fixture;
pub mod inputs;
pub mod markdown;
pub mod render;
pub mod targets;
pub mod utc;

pub use fingerprint::generated_fingerprint;
use inputs::casadi_peer::CasadiPeer;
use inputs::cost_facts::CostFacts;
use inputs::estimates::{benchmarks, load_batch_par, load_timings, EstimateError, Timings};
use inputs::f32_accuracy::{F32Accuracy, F32_ACCURACY_COMMAND};
use inputs::fixed_cost::{FixedCost, FixedCostError};
use inputs::machine::{read_machine, read_rustc_version, Machine};
pub use render::render;
pub use targets::{targets, Target};

/// The commands that refresh `BENCHMARKS.md`, from the workspace root, in order.
pub const REFRESH_COMMANDS: [&str; 7] = [
    "cargo bench -p agile-wrist --features rayon",
    F32_ACCURACY_COMMAND,
    "scripts/fixed-cost.sh",
    "scripts/cost-facts.sh",
    "scripts/casadi-peer.sh",
    "cargo xtask report --out BENCHMARKS.md",
    "# (fixed-cost needs valgrind, cost-facts installs gcc-arm-none-eabi, casadi-peer PyPI's casadi)",
];
/// The complete and simplified inverse dynamics entry points of the generated code.
pub(crate) const COMPLETE: &str = "inverse_dynamics_complete";
pub(crate) const SIMPLIFIED: &str = "inverse_dynamics_simplified";
/// Arguments of `cargo xtask report`.
#[derive(Clone, Debug, Args)]
pub struct ReportArgs {
    /// The markdown file to write (stdout when omitted).
    #[arg(long, value_name = "FILE.md")]
    pub out: Option<PathBuf>,
    /// Where criterion saved its estimates (`cargo bench` writes target/criterion).
    #[arg(long, value_name = "DIR", default_value = inputs::estimates::DEFAULT_CRITERION_DIR)]
    pub criterion_dir: PathBuf,
    /// Instruction counts written by scripts/fixed-cost.sh; the report says how to make them
    /// when the file is missing.
    #[arg(long, value_name = "FILE.tsv", default_value = inputs::fixed_cost::DEFAULT_FIXED_COST)]
    pub fixed_cost: PathBuf,
    /// Code sizes and stack frames written by scripts/cost-facts.sh; the report says how to
    /// make them when the file is missing.
    #[arg(long, value_name = "FILE.tsv", default_value = inputs::cost_facts::DEFAULT_COST_FACTS)]
    pub cost_facts: PathBuf,
    /// CasADi against the generated Rust, measured by scripts/casadi-peer.sh; the report says
    /// how to make it when the file is missing.
    #[arg(long, value_name = "FILE.tsv", default_value = inputs::casadi_peer::DEFAULT_CASADI_PEER)]
    pub casadi_peer: PathBuf,
    /// Errors of the f32 generated code, measured by the `f32-accuracy` probe; the report says
    /// how to make them when the file is missing.
    #[arg(long, value_name = "FILE.tsv", default_value = inputs::f32_accuracy::DEFAULT_F32_ACCURACY)]
    pub f32_accuracy: PathBuf,
}
/// Everything the report shows.
#[derive(Clone, Debug, PartialEq)]
pub struct ReportData {
    /// Name of the robot of the generated code.
    pub robot: String,
    /// Entry points and their operation counts, in the order of the generated file.
    pub entry_points: Vec<EntryPoint>,
    /// Criterion's estimates [ns per call].
    pub timings: Timings,
    /// The machine.
    pub machine: Machine,
    /// Version of this crate (and of the generator: one workspace version).
    pub crate_version: String,
    /// `rustc --version`.
    pub rustc: String,
    /// When the estimates were saved (UTC), if known.
    pub measured: Option<String>,
    /// When the report was written (UTC).
    pub written: String,
    /// The callgrind measurement, or the file that was looked for.
    pub fixed_cost: Result<FixedCost, PathBuf>,
    /// Whether the checked-in generated code (the code the benches ran) is what the generator
    /// makes now, i.e. whether the operation counts describe the measured code.
    pub generated_up_to_date: bool,
    /// [`generated_fingerprint`] of this build.
    pub generated_fingerprint: String,
    /// Errors of the `f32` generated code against the reference, or the file that was looked
    /// for.
    pub f32_accuracy: Result<F32Accuracy, PathBuf>,
    /// Code sizes and stack frames, or the file that was looked for.
    pub cost_facts: Result<CostFacts, PathBuf>,
    /// CasADi and the generated Rust measured side by side, or the file that was looked for.
    pub casadi_peer: Result<CasadiPeer, PathBuf>,
}
impl ReportData {
    fn ops(&self, name: &str) -> Option<OpCounts> {
        self.entry_points
            .iter()
            .find(|e| e.name == name)
            .map(|e| e.ops)
    }

    fn speed_up(&self, group: &str) -> Option<f64> {
        Some(self.timings.mean(group, "reference")? / self.timings.mean(group, "generated")?)
    }
}
/// Why the report could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// The cost-facts table exists but cannot be read or parsed.
    #[error("{0}")]
    CostFacts(String),
    /// The CasADi peer table exists but cannot be read or is invalid.
    #[error("{0}")]
    CasadiPeer(String),
    /// The f32 accuracy table exists but cannot be read or is invalid.
    #[error("{0}")]
    F32Accuracy(String),
    /// Criterion has not saved (all) the estimates the report needs.
    #[error(
        "no saved criterion estimates for {} in {}: run {} first (or `cargo bench -p agile-wrist` for all \
         of them), then `cargo xtask report` again",
        missing.join(", "),
        dir.display(),
        commands.join(" and ")
    )]
    MissingEstimates {
        /// The criterion folder.
        dir: PathBuf,
        /// The benchmarks without estimates (`group/id`).
        missing: Vec<String>,
        /// The commands that make them (`cargo bench --bench <name>`, quoted).
        commands: Vec<String>,
    },
    /// An estimates file or the fixed-cost table could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        source: io::Error,
    },
    /// An estimates file is not what criterion writes.
    #[error("invalid criterion estimates of {benchmark} in {}: {source}", path.display())]
    Estimates {
        /// The benchmark (`group/id`).
        benchmark: String,
        /// The file.
        path: PathBuf,
        /// What was wrong.
        source: EstimateError,
    },
    /// The fixed-cost table is not what scripts/fixed-cost.sh writes.
    #[error("invalid fixed-cost table {}: {source}", path.display())]
    FixedCost {
        /// The file.
        path: PathBuf,
        /// What was wrong.
        source: FixedCostError,
    },
}
/// A rendered report and the verdict on the targets.
#[derive(Clone, Debug, PartialEq)]
pub struct Rendered {
    /// The markdown report.
    pub text: String,
    /// One line on the targets: `targets met: M of N`, then those not met.
    pub summary: String,
}
/// `cargo xtask report`: reads the estimates and the fixed-cost table and renders the report;
/// the caller writes it (to `--out` or stdout).
pub fn make(args: &ReportArgs) -> Result<Rendered, ReportError> {
    let params = RobotParams::agile_wrist();
    let entries =
        entry_points(&params).unwrap_or_else(|e| panic!("the example robot is valid: {e}"));
    let (mut timings, newest) = load_timings(&args.criterion_dir, &benchmarks(&entries))?;
    load_batch_par(&args.criterion_dir, &mut timings)?;
    let data = ReportData {
        robot: params.name.clone(),
        entry_points: entries,
        timings,
        machine: read_machine(),
        crate_version: env!("CARGO_PKG_VERSION").to_string(),
        rustc: read_rustc_version(),
        measured: newest.map(utc::utc),
        written: utc::utc(SystemTime::now()),
        fixed_cost: inputs::load_fixed_cost(&args.fixed_cost)?,
        generated_up_to_date: fingerprint::generated_up_to_date(),
        generated_fingerprint: generated_fingerprint(),
        f32_accuracy: inputs::load_f32_accuracy(&args.f32_accuracy)?,
        cost_facts: inputs::load_cost_facts(&args.cost_facts)?,
        casadi_peer: inputs::load_casadi_peer(&args.casadi_peer)?,
    };
    let list = targets(&data);
    let met = list.iter().filter(|t| t.met == Some(true)).count();
    let missed: Vec<&str> = list
        .iter()
        .filter(|t| t.met == Some(false))
        .map(|t| t.label)
        .collect();
    let mut summary = format!("targets met: {met} of {}", list.len());
    if !missed.is_empty() {
        let _ = write!(summary, "; not met: {}", missed.join("; "));
    }
    Ok(Rendered {
        text: render(&data),
        summary,
    })
}

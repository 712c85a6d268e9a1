//! `cargo xtask report`: the benchmark report (`BENCHMARKS.md`) from criterion's saved
//! estimates, the generator's operation counts and, when measured, callgrind's instruction
//! counts.
//!
//! Pure functions turn data into text ([`parse_estimates`], [`parse_fixed_cost`],
//! [`targets`], [`render`]); only [`make`] and the `load_*`/`read_*` helpers read files, and the
//! command line writes the result.
//!
//! Times: the benches in `benches/` hand criterion the time of ONE call (the time of a pass
//! over a batch of inputs divided by the number of calls in it), so the `mean` and `median`
//! saved in `<criterion dir>/<group>/<id>/new/estimates.json` are nanoseconds per call. The
//! report uses the mean (`mean.point_estimate`) for every figure and target, and lists the
//! median and the 95 % confidence interval of the mean beside it.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use clap::Args;
use serde_json::Value;

use agile_wrist_codegen::{entry_points, EntryPoint, OpCounts, RobotParams};

use crate::casadi_peer::{parse_casadi_peer, CasadiPeer};
use crate::checked_in;
use crate::cost_facts::{parse_cost_facts, CostFacts};
use crate::f32_accuracy::{parse_f32_accuracy, F32Accuracy, F32_ACCURACY_COMMAND};

/// Default `--criterion-dir`: where `cargo bench` saves criterion's results.
pub const DEFAULT_CRITERION_DIR: &str = "target/criterion";

/// Default `--fixed-cost`: the table written by `scripts/fixed-cost.sh`.
pub const DEFAULT_FIXED_COST: &str = "target/fixed-cost.tsv";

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

/// Target (a): complete inverse dynamics, generated code at least this many times faster than
/// the reference.
pub const MIN_SPEED_UP: f64 = 20.0;
/// Target (b): most arithmetic operations of the complete inverse dynamics.
pub const MAX_COMPLETE_ARITHMETIC: usize = 850;
/// Target (b): square roots of the complete inverse dynamics (one per leg).
pub const COMPLETE_SQRT: usize = 3;
/// Target (c): most arithmetic operations of the simplified model, as a fraction of the
/// complete model's.
pub const MAX_SIMPLIFIED_FRACTION: f64 = 0.60;
/// Target (d): complete inverse dynamics, generated code, less than this per call \[ns\].
pub const MAX_COMPLETE_NS: f64 = 150.0;

/// The complete and simplified inverse dynamics entry points of the generated code.
const COMPLETE: &str = "inverse_dynamics_complete";
const SIMPLIFIED: &str = "inverse_dynamics_simplified";

/// The bench target (`benches/<name>.rs`) of the per-entry-point benchmarks.
pub const ENTRY_POINTS_BENCH: &str = "entry_points";
/// Group (and bench target) of the whole example motion.
pub const EXAMPLE_MOTION: &str = "example_motion";
/// Instants of the example motion in its benchmark.
pub const EXAMPLE_INSTANTS: f64 = 1000.0;
/// Group (and bench target) of the safe wrapper against the raw function.
pub const WRAPPER_OVERHEAD: &str = "wrapper_overhead";

/// Arguments of `cargo xtask report`.
#[derive(Clone, Debug, Args)]
pub struct ReportArgs {
    /// The markdown file to write (stdout when omitted).
    #[arg(long, value_name = "FILE.md")]
    pub out: Option<PathBuf>,
    /// Where criterion saved its estimates (`cargo bench` writes target/criterion).
    #[arg(long, value_name = "DIR", default_value = DEFAULT_CRITERION_DIR)]
    pub criterion_dir: PathBuf,
    /// Instruction counts written by scripts/fixed-cost.sh; the report says how to make them
    /// when the file is missing.
    #[arg(long, value_name = "FILE.tsv", default_value = DEFAULT_FIXED_COST)]
    pub fixed_cost: PathBuf,
    /// Code sizes and stack frames written by scripts/cost-facts.sh; the report says how to
    /// make them when the file is missing.
    #[arg(long, value_name = "FILE.tsv", default_value = crate::cost_facts::DEFAULT_COST_FACTS)]
    pub cost_facts: PathBuf,
    /// CasADi against the generated Rust, measured by scripts/casadi-peer.sh; the report says
    /// how to make it when the file is missing.
    #[arg(long, value_name = "FILE.tsv", default_value = crate::casadi_peer::DEFAULT_CASADI_PEER)]
    pub casadi_peer: PathBuf,
    /// Errors of the f32 generated code, measured by the `f32-accuracy` probe; the report says
    /// how to make them when the file is missing.
    #[arg(long, value_name = "FILE.tsv", default_value = crate::f32_accuracy::DEFAULT_F32_ACCURACY)]
    pub f32_accuracy: PathBuf,
}

/// One criterion benchmark the report reads.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Benchmark {
    /// The bench target that runs it (`cargo bench --bench <bench>`).
    pub bench: &'static str,
    /// Criterion group.
    pub group: String,
    /// Criterion function id within the group.
    pub id: &'static str,
}

impl Benchmark {
    fn new(bench: &'static str, group: &str, id: &'static str) -> Self {
        Self {
            bench,
            group: group.to_string(),
            id,
        }
    }

    /// `group/id`, as criterion prints it.
    pub fn name(&self) -> String {
        format!("{}/{}", self.group, self.id)
    }

    /// Where criterion saves the latest estimates of this benchmark under `dir`.
    pub fn estimates_path(&self, dir: &Path) -> PathBuf {
        dir.join(&self.group)
            .join(self.id)
            .join("new")
            .join("estimates.json")
    }
}

/// Every benchmark the report needs: `generated` and `reference` for each entry point (group
/// named after it), the example motion and the wrapper overhead.
pub fn benchmarks(entries: &[EntryPoint]) -> Vec<Benchmark> {
    let mut list = Vec::new();
    for e in entries {
        list.push(Benchmark::new(ENTRY_POINTS_BENCH, &e.name, "generated"));
        list.push(Benchmark::new(ENTRY_POINTS_BENCH, &e.name, "reference"));
    }
    list.push(Benchmark::new(EXAMPLE_MOTION, EXAMPLE_MOTION, "generated"));
    list.push(Benchmark::new(EXAMPLE_MOTION, EXAMPLE_MOTION, "reference"));
    list.push(Benchmark::new(WRAPPER_OVERHEAD, WRAPPER_OVERHEAD, "raw"));
    list.push(Benchmark::new(
        WRAPPER_OVERHEAD,
        WRAPPER_OVERHEAD,
        "wrapper",
    ));
    for name in PRECISION_ENTRY_POINTS {
        for id in ["f64", "f32"] {
            list.push(Benchmark::new(PRECISION_BENCH, &precision_group(name), id));
        }
    }
    for group in ATAN2_GROUPS {
        for id in ["branch_free", "platform"] {
            list.push(Benchmark::new(ATAN2_BENCH, group, id));
        }
    }
    for (group, _) in BATCH_GROUPS {
        for id in BATCH_IDS {
            list.push(Benchmark::new(BATCH_BENCH, group, id));
        }
    }
    list
}

/// The bench target of the branch-free atan2 against the platform's (`benches/atan2.rs`).
pub const ATAN2_BENCH: &str = "atan2";

/// Its criterion groups, one per precision.
pub const ATAN2_GROUPS: [&str; 2] = ["atan2_f64", "atan2_f32"];

/// The generated `atan2` against the platform's: time per call and, from the fixed-cost
/// table, instructions per call.
fn render_atan2(md: &mut String, data: &ReportData) {
    md.push_str("## atan2: branch-free against the platform\n\n");
    md.push_str(
        "The generated `atan2` (docs/model.md section 13: at most 2 ulp from the platform's, \
         no branch) against the system libm's `atan2` (glibc, correctly rounded), on the same \
         1,024 points of [-1, 1]^2, `cargo bench -p agile-wrist --bench atan2`.\n\n\
         | precision | branch-free [ns/call] | platform [ns/call] | platform / branch-free |\n\
         |---|--:|--:|--:|\n",
    );
    for (group, precision) in ATAN2_GROUPS.iter().zip(["f64", "f32"]) {
        let (ours, platform) = (
            data.timings.mean(group, "branch_free"),
            data.timings.mean(group, "platform"),
        );
        let ratio = match (ours, platform) {
            (Some(a), Some(b)) => format!("{:.2}x", b / a),
            _ => "-".to_string(),
        };
        let _ = writeln!(
            md,
            "| {precision} | {} | {} | {ratio} |",
            ns(ours),
            ns(platform)
        );
    }
    if let Ok(table) = &data.fixed_cost {
        let summary = summarize_fixed_cost(&table.rows);
        let find = |entry: &str| summary.iter().find(|s| s.entry == entry);
        if let (Some(ours), Some(platform)) = (find("atan2"), find(PLATFORM_ATAN2_ROW)) {
            let _ = writeln!(
                md,
                "\nInstructions per call (callgrind, f64, at the {} plane points of the \
                 fixed-cost states): branch-free {}, platform {}.",
                ours.states,
                ir_range(ours.total),
                ir_range(platform.total)
            );
        }
    }
    md.push('\n');
}

/// The bench target of the batch forms (`benches/batch.rs`).
pub const BATCH_BENCH: &str = "batch";

/// Groups of the batch bench (entry point and precision) and the target per state \[ns\]
/// where the issue set one (complete inverse dynamics).
pub const BATCH_GROUPS: [(&str, Option<f64>); 3] = [
    ("batch_inverse_dynamics_complete_f64", Some(25.0)),
    ("batch_inverse_dynamics_complete_f32", Some(15.0)),
    ("batch_kinematics_f64", None),
];

/// Ids of every batch group: the scalar function per state, the safe batch wrapper (AVX when
/// the CPU has it), the generated SSE2 and portable forms.
pub const BATCH_IDS: [&str; 4] = ["scalar", "batch", "batch_sse2", "batch_portable"];

/// Id of the batch split across threads, measured only with `--features rayon` (optional).
pub const BATCH_PAR: &str = "par";

/// Reads the optional `par` estimates of the batch groups into `timings` (when saved).
fn load_batch_par(dir: &Path, timings: &mut Timings) -> Result<(), ReportError> {
    for (group, _) in BATCH_GROUPS {
        let b = Benchmark::new(BATCH_BENCH, group, BATCH_PAR);
        let path = b.estimates_path(dir);
        match std::fs::read_to_string(&path) {
            Ok(text) => {
                let estimate = parse_estimates(&text).map_err(|source| ReportError::Estimates {
                    benchmark: b.name(),
                    path: path.clone(),
                    source,
                })?;
                timings.insert(group, BATCH_PAR, estimate);
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(source) => return Err(ReportError::Read { path, source }),
        }
    }
    Ok(())
}

/// The batch table: per group, the time per state of every form and the speed-ups.
fn render_batch(md: &mut String, data: &ReportData) {
    md.push_str("## Batch evaluation\n\n");
    md.push_str(
        "The batch forms (`agile_wrist::batch`, bit-identical to the scalar functions) beside \
         the scalar generated function, in one criterion run on the same 4,096 random reachable \
         states, time per state [ns] (`cargo bench -p agile-wrist --bench batch --features \
         rayon`). `batch`: the safe wrapper, which runs the AVX module (256-bit vectors: 4 `f64` \
         or 8 `f32` states per instruction) when the CPU has AVX; `SSE2`: the 128-bit module (2 \
         or 4 states), the x86-64 baseline; `portable`: the array module, compiled for the \
         baseline target; `par`: the wrapper split across all cores by rayon (`-` when not \
         measured).\n\n\
         | group | scalar | batch | SSE2 | portable | par | scalar / batch | batch / par | target | met |\n\
         |---|--:|--:|--:|--:|--:|--:|--:|--:|---|\n",
    );
    for (group, target) in BATCH_GROUPS {
        let t = |id: &str| data.timings.mean(group, id);
        let ratio = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => format!("{:.2}x", a / b),
            _ => "-".to_string(),
        };
        let batch = t("batch");
        let met = match (target, batch) {
            (Some(target), Some(b)) => yes_no(Some(b <= target)),
            _ => "-",
        };
        let target = target.map_or_else(|| "-".to_string(), |x| format!("{x:.0}"));
        let _ = writeln!(
            md,
            "| `{group}` | {} | {} | {} | {} | {} | {} | {} | {target} | {met} |",
            ns(t("scalar")),
            ns(batch),
            ns(t("batch_sse2")),
            ns(t("batch_portable")),
            ns(t(BATCH_PAR)),
            ratio(t("scalar"), batch),
            ratio(batch, t(BATCH_PAR)),
        );
    }
    md.push('\n');
    // Beside the measured peer: CasADi's complete model, from its own run (peers section).
    let casadi = data
        .casadi_peer
        .as_ref()
        .ok()
        .and_then(|p| p.get("casadi", "complete"))
        .map(|row| row.ns);
    let complete = |group: &str, id: &str| data.timings.mean(group, id);
    if let (Some(casadi), Some(f64_batch), Some(f32_batch)) = (
        casadi,
        complete("batch_inverse_dynamics_complete_f64", "batch"),
        complete("batch_inverse_dynamics_complete_f32", "batch"),
    ) {
        let par = |group: &str| {
            complete(group, BATCH_PAR)
                .map_or_else(String::new, |p| format!(", {:.1}x with rayon", casadi / p))
        };
        let _ = writeln!(
            md,
            "Beside CasADi's generated C for the same complete inverse dynamics ({casadi:.1} ns \
             per call, measured in the peers section's own run on this machine): the f64 batch \
             is {:.1}x faster per state{}, the f32 batch {:.1}x{}.\n",
            casadi / f64_batch,
            par("batch_inverse_dynamics_complete_f64"),
            casadi / f32_batch,
            par("batch_inverse_dynamics_complete_f32"),
        );
    }
}

/// The bench target of f32 against f64 (`benches/precision.rs`).
pub const PRECISION_BENCH: &str = "precision";

/// The entry points timed in both precisions.
pub const PRECISION_ENTRY_POINTS: [&str; 4] =
    ["inverse_kinematics", "kinematics", COMPLETE, SIMPLIFIED];

/// Criterion group of an entry point in the precision bench: `precision_<entry point>`.
pub fn precision_group(entry: &str) -> String {
    format!("precision_{entry}")
}

/// The f32-against-f64 time table: per entry point, both times and their ratio.
fn render_precision(md: &mut String, data: &ReportData) {
    md.push_str(
        "## f32 against f64 (time)

",
    );
    md.push_str(
        "The generated code of the example robot in both precisions \
         (`agile_wrist_generated` and `agile_wrist_generated::f32`), on the same states (the \
         f32 inputs rounded once from the f64 ones), `cargo bench -p agile-wrist --bench \
         precision`.\n\n\
         | entry point | f64 [ns/call] | f32 [ns/call] | f64 / f32 |\n|---|--:|--:|--:|\n",
    );
    for name in PRECISION_ENTRY_POINTS {
        let group = precision_group(name);
        let (f64_ns, f32_ns) = (
            data.timings.mean(&group, "f64"),
            data.timings.mean(&group, "f32"),
        );
        let ratio = match (f64_ns, f32_ns) {
            (Some(a), Some(b)) => format!("{:.2}x", a / b),
            _ => "-".to_string(),
        };
        let _ = writeln!(
            md,
            "| `{name}` | {} | {} | {ratio} |",
            ns(f64_ns),
            ns(f32_ns)
        );
    }
    md.push('\n');
}

/// Criterion's estimates of one benchmark [ns per call].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Mean (`mean.point_estimate`).
    pub mean: f64,
    /// Lower bound of the 95 % confidence interval of the mean.
    pub mean_lower: f64,
    /// Upper bound of the 95 % confidence interval of the mean.
    pub mean_upper: f64,
    /// Median (`median.point_estimate`).
    pub median: f64,
}

/// What was wrong with an `estimates.json`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EstimateError {
    /// Not JSON at all.
    #[error("not valid JSON: {0}")]
    Json(String),
    /// A field is missing, not a number, negative or not finite.
    #[error("no non-negative number at `{field}`")]
    Field {
        /// JSON pointer of the field.
        field: &'static str,
    },
    /// The mean is zero: no time per call can be derived from it (a speed-up would be NaN
    /// or infinite).
    #[error("the mean `/mean/point_estimate` is {mean}, not a positive time")]
    NotPositive {
        /// The mean read.
        mean: f64,
    },
    /// The confidence interval of the mean is inverted or does not contain the mean.
    #[error("the confidence interval of the mean, {lower} to {upper}, does not contain the mean {mean} (or is inverted)")]
    Interval {
        /// Lower bound read.
        lower: f64,
        /// The mean read.
        mean: f64,
        /// Upper bound read.
        upper: f64,
    },
}

/// Reads the mean (with its confidence interval) and the median from the text of a criterion
/// `estimates.json`. Refuses a mean that is not positive and an interval that is inverted or
/// does not contain the mean.
pub fn parse_estimates(json: &str) -> Result<Estimate, EstimateError> {
    let value: Value =
        serde_json::from_str(json).map_err(|e| EstimateError::Json(e.to_string()))?;
    let number = |field: &'static str| {
        value
            .pointer(field)
            .and_then(Value::as_f64)
            .filter(|x| x.is_finite() && *x >= 0.0)
            .ok_or(EstimateError::Field { field })
    };
    let estimate = Estimate {
        mean: number("/mean/point_estimate")?,
        mean_lower: number("/mean/confidence_interval/lower_bound")?,
        mean_upper: number("/mean/confidence_interval/upper_bound")?,
        median: number("/median/point_estimate")?,
    };
    // Finite and non-negative already; the mean divides every speed-up.
    if estimate.mean <= 0.0 {
        return Err(EstimateError::NotPositive {
            mean: estimate.mean,
        });
    }
    if !(estimate.mean_lower <= estimate.mean && estimate.mean <= estimate.mean_upper) {
        return Err(EstimateError::Interval {
            lower: estimate.mean_lower,
            mean: estimate.mean,
            upper: estimate.mean_upper,
        });
    }
    Ok(estimate)
}

/// The estimates of the benchmarks, by (group, id).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Timings {
    /// Estimates by (criterion group, function id).
    pub estimates: BTreeMap<(String, String), Estimate>,
}

impl Timings {
    /// Records the estimate of `group/id`.
    pub fn insert(&mut self, group: &str, id: &str, estimate: Estimate) {
        self.estimates
            .insert((group.to_string(), id.to_string()), estimate);
    }

    /// The estimate of `group/id`, if measured.
    pub fn get(&self, group: &str, id: &str) -> Option<&Estimate> {
        self.estimates.get(&(group.to_string(), id.to_string()))
    }

    /// Mean time per call of `group/id` \[ns\].
    pub fn mean(&self, group: &str, id: &str) -> Option<f64> {
        self.get(group, id).map(|e| e.mean)
    }
}

/// The machine the report describes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Machine {
    /// CPU model (`model name` in /proc/cpuinfo).
    pub cpu: String,
    /// Logical CPUs (`processor` entries in /proc/cpuinfo).
    pub logical_cpus: usize,
    /// Operating system and architecture (`linux x86_64`).
    pub os: String,
}

/// The CPU model and the number of logical CPUs from the text of /proc/cpuinfo
/// (`None` for a field it does not have).
pub fn parse_cpuinfo(text: &str) -> (Option<String>, Option<usize>) {
    let field = |line: &str, key: &str| {
        let (k, v) = line.split_once(':')?;
        (k.trim() == key).then(|| v.trim().to_string())
    };
    let model = text.lines().find_map(|l| field(l, "model name"));
    let processors = text
        .lines()
        .filter(|l| field(l, "processor").is_some())
        .count();
    (model, (processors > 0).then_some(processors))
}

/// One row of `scripts/fixed-cost.sh`'s table: instructions of one entry point at one state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FixedCostRow {
    /// Entry point.
    pub entry: String,
    /// Name of the state.
    pub state: String,
    /// Instructions executed in the generated code (everything but libm).
    pub code_ir: u64,
    /// Instructions executed in libm (`atan2`; `sqrt` is an instruction, not a call).
    pub libm_ir: u64,
    /// All instructions of the call.
    pub total_ir: u64,
    /// What the state is.
    pub description: String,
}

/// The callgrind measurement: `# key: value` lines of the file and its rows.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct FixedCost {
    /// Metadata (`valgrind`, `rustc`, `cpu`, `date`, ...) in file order.
    pub meta: Vec<(String, String)>,
    /// The rows in file order.
    pub rows: Vec<FixedCostRow>,
}

/// What was wrong with the fixed-cost table.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("line {line}: {message}")]
pub struct FixedCostError {
    /// 1-based line number.
    pub line: usize,
    /// What was wrong.
    pub message: String,
}

/// Parses the table of `scripts/fixed-cost.sh`: `# key: value` lines, a header line starting
/// with `entry`, then tab-separated `entry state code_ir libm_ir total_ir description` rows.
pub fn parse_fixed_cost(text: &str) -> Result<FixedCost, FixedCostError> {
    let mut table = FixedCost::default();
    for (n, line) in text.lines().enumerate() {
        let line_no = n + 1;
        let err = |message: String| FixedCostError {
            line: line_no,
            message,
        };
        if let Some(comment) = line.strip_prefix('#') {
            if let Some((k, v)) = comment.split_once(':') {
                table
                    .meta
                    .push((k.trim().to_string(), v.trim().to_string()));
            }
            continue;
        }
        if line.trim().is_empty() || line.starts_with("entry\t") {
            continue;
        }
        let fields: Vec<&str> = line.split('\t').collect();
        let [entry, state, code, libm, total, description] = fields[..] else {
            return Err(err(format!(
                "expected 6 tab-separated fields, found {}",
                fields.len()
            )));
        };
        let count = |name: &str, text: &str| {
            text.trim()
                .parse::<u64>()
                .map_err(|_| err(format!("{name} `{text}` is not a whole number")))
        };
        let row = FixedCostRow {
            entry: entry.to_string(),
            state: state.to_string(),
            code_ir: count("code_ir", code)?,
            libm_ir: count("libm_ir", libm)?,
            total_ir: count("total_ir", total)?,
            description: description.to_string(),
        };
        // Checked: counts near u64::MAX must not wrap (release) or panic (debug).
        match row.code_ir.checked_add(row.libm_ir) {
            Some(sum) if sum == row.total_ir => {}
            Some(sum) => {
                return Err(err(format!(
                    "code_ir + libm_ir = {sum} is not total_ir = {}",
                    row.total_ir
                )))
            }
            None => {
                return Err(err(format!(
                    "code_ir + libm_ir = {} + {} overflows, so it is not total_ir = {}",
                    row.code_ir, row.libm_ir, row.total_ir
                )))
            }
        }
        table.rows.push(row);
    }
    if table.rows.is_empty() {
        return Err(FixedCostError {
            line: text.lines().count(),
            message: "no rows".into(),
        });
    }
    Ok(table)
}

/// The fixed-cost row of the platform's `atan2`, measured for comparison only.
pub const PLATFORM_ATAN2_ROW: &str = "atan2_platform";

/// Instruction counts of one entry point over all measured states.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FixedCostSummary {
    /// Entry point.
    pub entry: String,
    /// Number of states.
    pub states: usize,
    /// Fewest and most instructions in the generated code.
    pub code: (u64, u64),
    /// Fewest and most instructions in libm.
    pub libm: (u64, u64),
    /// Fewest and most instructions in all (per state, not the sum of the two ranges).
    pub total: (u64, u64),
}

/// `lo` or `lo to hi`: a range of instruction counts.
fn ir_range((lo, hi): (u64, u64)) -> String {
    if lo == hi {
        lo.to_string()
    } else {
        format!("{lo} to {hi}")
    }
}

impl FixedCostSummary {
    /// The generated code executes the same number of instructions in every state.
    pub fn fixed(&self) -> bool {
        self.code.0 == self.code.1
    }
}

/// Per entry point (in order of first appearance), the range of instruction counts.
pub fn summarize_fixed_cost(rows: &[FixedCostRow]) -> Vec<FixedCostSummary> {
    let mut out: Vec<FixedCostSummary> = Vec::new();
    for r in rows {
        match out.iter_mut().find(|s| s.entry == r.entry) {
            Some(s) => {
                s.states += 1;
                s.code = (s.code.0.min(r.code_ir), s.code.1.max(r.code_ir));
                s.libm = (s.libm.0.min(r.libm_ir), s.libm.1.max(r.libm_ir));
                s.total = (s.total.0.min(r.total_ir), s.total.1.max(r.total_ir));
            }
            None => out.push(FixedCostSummary {
                entry: r.entry.clone(),
                states: 1,
                code: (r.code_ir, r.code_ir),
                libm: (r.libm_ir, r.libm_ir),
                total: (r.total_ir, r.total_ir),
            }),
        }
    }
    out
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

/// One target of the issue, judged from the data.
#[derive(Clone, Debug, PartialEq)]
pub struct Target {
    /// Short name, `(a)` ... `(d)` and what it is about.
    pub label: &'static str,
    /// What is required.
    pub required: String,
    /// What was measured or counted.
    pub measured: String,
    /// Whether it is met; `None` when there is nothing to judge.
    pub met: Option<bool>,
}

/// The targets: (a) speed-up of the complete model, (b) its trigonometric calls, square roots
/// and arithmetic, (c) the simplified model's share of arithmetic, (d) its time per call.
pub fn targets(data: &ReportData) -> Vec<Target> {
    let complete = data.ops(COMPLETE);
    let simplified = data.ops(SIMPLIFIED);
    let not_measured = || "not measured".to_string();
    let mut list = Vec::new();

    let speed_up = data.speed_up(COMPLETE);
    list.push(Target {
        label: "(a) speed-up, complete inverse dynamics",
        required: format!("generated at least {MIN_SPEED_UP}x faster than the reference"),
        measured: speed_up.map_or_else(not_measured, |s| format!("{s:.1}x")),
        met: speed_up.map(|s| s >= MIN_SPEED_UP),
    });
    list.push(Target {
        label: "(b) trigonometric calls, complete",
        required: "atan2 = 0".into(),
        measured: complete.map_or_else(not_measured, |o| o.atan2.to_string()),
        met: complete.map(|o| o.atan2 == 0),
    });
    list.push(Target {
        label: "(b) square roots, complete",
        required: format!("sqrt = {COMPLETE_SQRT} (one per leg)"),
        measured: complete.map_or_else(not_measured, |o| o.sqrt.to_string()),
        met: complete.map(|o| o.sqrt == COMPLETE_SQRT),
    });
    list.push(Target {
        label: "(b) arithmetic, complete",
        required: format!("at most {MAX_COMPLETE_ARITHMETIC} operations"),
        measured: complete.map_or_else(not_measured, |o| o.arithmetic().to_string()),
        met: complete.map(|o| o.arithmetic() <= MAX_COMPLETE_ARITHMETIC),
    });
    let fraction = match (simplified, complete) {
        (Some(s), Some(c)) if c.arithmetic() > 0 => Some((
            s.arithmetic() as f64 / c.arithmetic() as f64,
            s.arithmetic(),
            c.arithmetic(),
        )),
        _ => None,
    };
    list.push(Target {
        label: "(c) simplified against complete",
        required: format!(
            "at most {:.0} % of the complete model's arithmetic",
            100.0 * MAX_SIMPLIFIED_FRACTION
        ),
        measured: fraction.map_or_else(not_measured, |(f, s, c)| {
            format!("{:.1} % ({s} / {c})", 100.0 * f)
        }),
        met: fraction.map(|(f, _, _)| f <= MAX_SIMPLIFIED_FRACTION),
    });
    let ns = data.timings.mean(COMPLETE, "generated");
    list.push(Target {
        label: "(d) time per call, complete",
        required: format!("under {MAX_COMPLETE_NS:.0} ns"),
        measured: ns.map_or_else(not_measured, |t| format!("{t:.1} ns")),
        met: ns.map(|t| t < MAX_COMPLETE_NS),
    });
    list
}

fn yes_no(met: Option<bool>) -> &'static str {
    match met {
        Some(true) => "yes",
        Some(false) => "**NO**",
        None => "not judged",
    }
}

fn ns(x: Option<f64>) -> String {
    x.map_or_else(|| "-".to_string(), |t| format!("{t:.1}"))
}

/// The markdown report.
pub fn render(data: &ReportData) -> String {
    let mut md = String::new();
    render_header(&mut md, data);
    render_targets(&mut md, data);
    render_main_table(&mut md, data);
    render_peers(&mut md, data);
    render_example_motion(&mut md, data);
    render_wrapper(&mut md, data);
    render_fixed_cost(&mut md, &data.fixed_cost, &data.generated_fingerprint);
    render_f32_accuracy(&mut md, &data.f32_accuracy);
    render_precision(&mut md, data);
    render_atan2(&mut md, data);
    render_batch(&mut md, data);
    md.push_str(&crate::cost_facts::render_section(
        &data.cost_facts,
        &data.entry_points,
    ));
    render_estimates(&mut md, data);
    render_method(&mut md);
    md
}

fn render_header(md: &mut String, data: &ReportData) {
    md.push_str("# Benchmarks\n\n");
    md.push_str(
        "<!-- Written by `cargo xtask report` (xtask/src/report.rs); do not edit by hand. -->\n\n",
    );
    md.push_str(
        "Refresh this file from the workspace root, on an otherwise idle machine (the benches \
         take about 6 minutes; the scripts are optional: without their tables the sections \
         say how to make them):\n\n```sh\n",
    );
    for c in REFRESH_COMMANDS {
        md.push_str(c);
        md.push('\n');
    }
    md.push_str("```\n\n");
    let m = &data.machine;
    let _ = writeln!(
        md,
        "- Machine: {}, {} logical CPUs, {}",
        m.cpu, m.logical_cpus, m.os
    );
    let _ = writeln!(
        md,
        "- Versions: agile-wrist {} (generated code for the robot \"{}\"), {}",
        data.crate_version, data.robot, data.rustc
    );
    let _ = writeln!(
        md,
        "- Benchmarks saved: {}; report written: {}",
        data.measured.as_deref().unwrap_or("unknown"),
        data.written
    );
    md.push('\n');
    if !data.generated_up_to_date {
        md.push_str(
            "**Warning: the checked-in generated code (`generated/src/agile_wrist.rs`) is not \
             what the generator makes now, so the operation counts below may not describe the \
             measured code. Regenerate it (`UPDATE_GENERATED=1 cargo test --workspace --test \
             generated_code`), then rerun the benches and this report.**\n\n",
        );
    }
}

fn render_targets(md: &mut String, data: &ReportData) {
    md.push_str("## Targets\n\n");
    md.push_str("| target | required | measured | met |\n|---|---|---|---|\n");
    let list = targets(data);
    for t in &list {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} |",
            t.label,
            t.required,
            t.measured,
            yes_no(t.met)
        );
    }
    md.push('\n');
    let missed: Vec<&str> = list
        .iter()
        .filter(|t| t.met == Some(false))
        .map(|t| t.label)
        .collect();
    let unjudged = list.iter().filter(|t| t.met.is_none()).count();
    if missed.is_empty() && unjudged == 0 {
        md.push_str("All targets are met.\n\n");
    } else {
        if !missed.is_empty() {
            let _ = writeln!(md, "**Not met: {}.**", missed.join("; "));
        }
        if unjudged > 0 {
            let _ = writeln!(
                md,
                "{unjudged} target(s) could not be judged (not measured)."
            );
        }
        md.push('\n');
    }
}

fn render_main_table(md: &mut String, data: &ReportData) {
    md.push_str("## Time per call and operation counts\n\n");
    let _ = writeln!(
        md,
        "| entry point | {} | generated [ns/call] | reference [ns/call] | speed-up \
         | arithmetic ops/ns | wrapper overhead [ns/call] |",
        OpCounts::COLUMN_NAMES.join(" | ")
    );
    let _ = writeln!(
        md,
        "|---|{}--:|--:|--:|--:|--:|",
        "--:|".repeat(OpCounts::COLUMN_NAMES.len())
    );
    let overhead = wrapper_overhead(&data.timings);
    for e in &data.entry_points {
        let o = e.ops;
        let generated = data.timings.mean(&e.name, "generated");
        let reference = data.timings.mean(&e.name, "reference");
        let speed_up = data.speed_up(&e.name);
        let per_ns = generated.map(|t| o.arithmetic() as f64 / t);
        let wrapper = if e.name == COMPLETE {
            overhead.map_or_else(|| "-".into(), |(d, _)| format!("{d:+.1}"))
        } else {
            "-".into()
        };
        let counts = o.columns().map(|n| n.to_string()).join(" | ");
        let _ = writeln!(
            md,
            "| `{}` | {counts} | {} | {} | {} | {} | {} |",
            e.name,
            ns(generated),
            ns(reference),
            speed_up.map_or_else(|| "-".into(), |s| format!("{s:.1}x")),
            per_ns.map_or_else(|| "-".into(), |p| format!("{p:.2}")),
            wrapper,
        );
    }
    md.push_str(
        "\nOperation counts are the generator's (`agile-wrist ops`), after simplification and \
         dead-code elimination; arithmetic = add/sub + mul + div + neg (sqrt and atan2 are \
         counted apart). Arithmetic ops/ns = arithmetic / generated ns per call. Times are \
         criterion's mean over a batch of 1,024 random reachable states; the wrapper overhead \
         (safe wrapper minus raw function, complete model only) is detailed below.\n\n",
    );
    let with_atan2: Vec<String> = data
        .entry_points
        .iter()
        .filter(|e| e.ops.atan2 > 0)
        .map(|e| format!("`{}` ({} calls)", e.name, e.ops.atan2))
        .collect();
    if !with_atan2.is_empty() {
        let which = match agile_wrist_codegen::Options::generated_crate(
            agile_wrist_codegen::Precision::F64,
        )
        .atan2
        {
            agile_wrist_codegen::Atan2::BranchFree => {
                "call the generated branch-free `atan2` (docs/model.md section 13: 1 division, \
                 21 multiplications, 21 additions and about 20 integer operations per call, no \
                 branch); the fixed-cost section compares it with the system libm's"
            }
            agile_wrist_codegen::Atan2::Platform => {
                "call the system libm's `atan2`; the fixed-cost section shows the instructions \
                 spent there"
            }
        };
        let _ = writeln!(md, "{} {which}.\n", with_atan2.join(" and "));
    }
}

fn render_peers(md: &mut String, data: &ReportData) {
    md.push_str(&crate::casadi_peer::render_section(
        &data.casadi_peer,
        data.timings.mean(COMPLETE, "reference"),
    ));
}

fn render_example_motion(md: &mut String, data: &ReportData) {
    md.push_str("## Example motion\n\n");
    md.push_str(
        "Complete inverse dynamics over the example motion of docs/model.md section 8 (1,000 instants, \
         `EulerMotion::example().sample(999)`):\n\n",
    );
    md.push_str("| engine | per instant [ns] | whole motion [µs] |\n|---|--:|--:|\n");
    for id in ["generated", "reference"] {
        let t = data.timings.mean(EXAMPLE_MOTION, id);
        let _ = writeln!(
            md,
            "| {id} | {} | {} |",
            ns(t),
            // ns per instant x 1,000 instants / 1,000 ns per us.
            t.map_or_else(
                || "-".into(),
                |t| format!("{:.1}", t * EXAMPLE_INSTANTS / 1000.0)
            )
        );
    }
    if let Some(s) = data.speed_up(EXAMPLE_MOTION) {
        let _ = writeln!(md, "\nSpeed-up over the whole motion: {s:.1}x.");
    }
    md.push('\n');
}

/// Wrapper minus raw time per call \[ns\] and as a fraction of the raw time.
fn wrapper_overhead(t: &Timings) -> Option<(f64, f64)> {
    let raw = t.mean(WRAPPER_OVERHEAD, "raw")?;
    let wrapper = t.mean(WRAPPER_OVERHEAD, "wrapper")?;
    Some((wrapper - raw, (wrapper - raw) / raw))
}

fn render_wrapper(md: &mut String, data: &ReportData) {
    md.push_str("## Safe wrapper overhead\n\n");
    let t = &data.timings;
    let (Some(raw), Some(wrapper), Some((d, f))) = (
        t.mean(WRAPPER_OVERHEAD, "raw"),
        t.mean(WRAPPER_OVERHEAD, "wrapper"),
        wrapper_overhead(t),
    ) else {
        md.push_str("Not measured.\n\n");
        return;
    };
    let _ = writeln!(
        md,
        "`agile_wrist::generated::inverse_dynamics(&motion, DynamicModel::Complete)` (checks \
         that the inputs are finite and R a rotation, converts to arrays, calls the generated \
         function, turns the validity figures into errors) takes {wrapper:.1} ns per call \
         against {raw:.1} ns for the raw `inverse_dynamics_complete` on the same batch: \
         {d:+.1} ns ({:+.0} %).\n",
        100.0 * f
    );
}

fn render_fixed_cost(md: &mut String, fixed: &Result<FixedCost, PathBuf>, current: &str) {
    md.push_str("## Fixed cost (callgrind instruction counts)\n\n");
    let table = match fixed {
        Ok(table) => table,
        Err(path) => {
            let _ = writeln!(
                md,
                "Not measured: `{}` is missing. Run `scripts/fixed-cost.sh` (needs valgrind), \
                 then this report again.\n",
                path.display()
            );
            return;
        }
    };
    md.push_str(
        "Instructions executed by one call of each generated entry point (`Ir`, counted by \
         `valgrind --tool=callgrind` with collection on only inside the `#[inline(never)]` \
         wrapper of `probes/src/bin/fixed_cost.rs`), one process per state. \"Generated code\" is \
         everything but libm: `sqrt` compiles to one instruction and `atan2` is the generated \
         branch-free function (docs/model.md section 13). The rows `atan2` and \
         `atan2_platform` measure one call of the generated `atan2` and of the system libm's \
         (`f64::atan2`, whose path depends on its arguments) at the plane point listed with \
         each state.\n\n",
    );
    if !table.meta.is_empty() {
        let meta: Vec<String> = table
            .meta
            .iter()
            .map(|(k, v)| format!("{k}: {v}"))
            .collect();
        let _ = writeln!(md, "Measured with {}.\n", meta.join("; "));
    }
    let measured = table
        .meta
        .iter()
        .find(|(k, _)| k == FINGERPRINT_KEY)
        .map(|(_, v)| v.as_str());
    if measured.is_some_and(|m| m != current) {
        let _ = writeln!(
            md,
            "**Stale: these counts were measured on other generated code (fingerprint {}, the \
             code now is {current}). Rerun `scripts/fixed-cost.sh`, then this report.**\n",
            measured.unwrap_or_default()
        );
    }
    md.push_str("| state | description |\n|---|---|\n");
    let mut seen: Vec<&str> = Vec::new();
    for r in &table.rows {
        if !seen.contains(&r.state.as_str()) {
            seen.push(&r.state);
            let _ = writeln!(md, "| {} | {} |", r.state, r.description);
        }
    }
    md.push_str(
        "\n| entry point | state | generated code [Ir] | libm [Ir] | total [Ir] |\n\
         |---|---|--:|--:|--:|\n",
    );
    for r in &table.rows {
        let _ = writeln!(
            md,
            "| `{}` | {} | {} | {} | {} |",
            r.entry, r.state, r.code_ir, r.libm_ir, r.total_ir
        );
    }
    md.push_str(
        "\n| entry point | states | generated code [Ir] | same in every state | libm [Ir] |\n\
         |---|--:|--:|---|--:|\n",
    );
    let summary = summarize_fixed_cost(&table.rows);
    for s in &summary {
        let _ = writeln!(
            md,
            "| `{}` | {} | {} | {} | {} |",
            s.entry,
            s.states,
            ir_range(s.code),
            if s.entry == PLATFORM_ATAN2_ROW {
                "(libm, for comparison)"
            } else if s.fixed() {
                "yes"
            } else {
                "**NO**"
            },
            ir_range(s.libm)
        );
    }
    md.push('\n');
    let calls_libm: Vec<String> = summary
        .iter()
        .filter(|s| s.entry != PLATFORM_ATAN2_ROW && s.libm.1 > 0)
        .map(|s| format!("`{}`", s.entry))
        .collect();
    // The platform's atan2 is measured for comparison: its cost is not the generated code's.
    let generated: Vec<&FixedCostSummary> = summary
        .iter()
        .filter(|s| s.entry != PLATFORM_ATAN2_ROW)
        .collect();
    let all_fixed = generated.iter().all(|s| s.fixed());
    if all_fixed && calls_libm.is_empty() {
        md.push_str(
            "The generated code executes the same number of instructions in every state, for \
             every entry point, and calls nothing in libm: the cost of a call does not depend \
             on its input.\n\n",
        );
    } else if all_fixed {
        let _ = writeln!(
            md,
            "The generated code executes the same number of instructions in every state, for \
             every entry point; only the instructions spent inside libm vary (called by {}).\n",
            calls_libm.join(", ")
        );
    } else {
        md.push_str(
            "**The generated code does NOT execute the same number of instructions in every \
             state** (see the rows marked NO).\n\n",
        );
    }
}

/// The section "f32 accuracy": the probe's table, or how to make it.
fn render_f32_accuracy(md: &mut String, a: &Result<F32Accuracy, PathBuf>) {
    md.push_str("## f32 accuracy\n\n");
    let a = match a {
        Ok(a) => a,
        Err(path) => {
            let _ = writeln!(
                md,
                "Not measured: `{}` is missing. Run `{F32_ACCURACY_COMMAND}`, then this report \
                 again.\n",
                path.display()
            );
            return;
        }
    };
    md.push_str(
        "Largest error of the `f32` generated code (`agile_wrist_generated::f32`, feature `f32`; \
         constants rounded once from `f64` at generation, `f32` arithmetic throughout) against \
         the `f64` reference, the state rounded to `f32` on input (measured by the \
         `f32-accuracy` probe, `agile_wrist_probes::f32_accuracy`):\n\n",
    );
    md.push_str(
        "| states | count | angles, absolute [rad] | joint rates and accelerations, relative | \
         torques, complete, relative to max abs(tau) | torques, simplified, relative to max abs(tau) |\n\
         |---|--:|--:|--:|--:|--:|\n",
    );
    let cells = |figures: [f64; 4]| {
        let cells: Vec<String> = figures.iter().map(|x| format!("{x:.1e}")).collect();
        cells.join(" | ")
    };
    let _ = writeln!(
        md,
        "| example motion | {} | {} |",
        a.example.states,
        cells(a.example.figures())
    );
    let _ = writeln!(
        md,
        "| random regular states (Euler angles within +-0.5 rad, rates within +-2 rad/s, accelerations within +-20 rad/s^2) | {} | {} |",
        a.random.states,
        cells(a.random.figures())
    );
    let _ = writeln!(
        md,
        "| the same kind of states, another seed, recorded tail measurement (`cargo test --release -p agile-wrist-conformance --test f32_accuracy -- --ignored`) | {} | {} |",
        a.tail.states,
        cells(a.tail.figures())
    );
    let _ = writeln!(
        md,
        "| bound of the test `conformance/tests/f32_accuracy.rs` (about 2x the tail, 4x for angles) | - | {} |\n",
        cells(a.bounds)
    );
    md.push_str(
        "Relative errors of rates and accelerations are taken against the largest magnitude of \
         the same quantity over the three legs, torque errors against the largest torque of the \
         state. The relative torque errors have a long tail (5.6e-6 over 10^5 states, 2.9e-5 \
         over 10^7): the largest come from states where the three torques nearly cancel (max \
         abs(tau) = 6.1e-3 N m at the worst one, about 1 N m along a smooth motion), where the \
         absolute error is 1.8e-7 N m. The C backend in `f32` (`agile-wrist codegen --lang c --precision f32`) computes \
         the same operations in the same order and is tested against the same bounds.\n\n",
    );
}

fn render_estimates(md: &mut String, data: &ReportData) {
    md.push_str("## All criterion estimates\n\n");
    md.push_str(
        "| benchmark | bench target | mean [ns/call] | 95 % interval of the mean | median [ns/call] |\n\
         |---|---|--:|---|--:|\n",
    );
    for b in benchmarks(&data.entry_points) {
        match data.timings.get(&b.group, b.id) {
            Some(e) => {
                let _ = writeln!(
                    md,
                    "| `{}` | `{}` | {:.1} | {:.1} to {:.1} | {:.1} |",
                    b.name(),
                    b.bench,
                    e.mean,
                    e.mean_lower,
                    e.mean_upper,
                    e.median
                );
            }
            None => {
                let _ = writeln!(md, "| `{}` | `{}` | - | - | - |", b.name(), b.bench);
            }
        }
    }
    md.push('\n');
}

fn render_method(md: &mut String) {
    md.push_str(
        "## How the numbers are made\n\n\
         - Inputs (`agile_wrist_conformance::states`): 1,024 distinct states from `rand`'s `StdRng` \
         with a fixed seed (the generator of the tests, `agile_wrist_conformance::random`): Euler angles within +-0.5 rad, rates within +-2 rad/s, accelerations within \
         +-20 rad/s^2, through `PlatformMotion::from_euler`; a candidate is kept only when both \
         engines evaluate every entry point without error. Row-major arrays for the generated \
         code are made before timing.\n\
         - Per call: each criterion iteration is a pass over the whole batch; the benches \
         return the pass time divided by the number of calls (`iter_custom`), so criterion's \
         printed times and the saved `mean`/`median` are ns per call, and its throughput \
         (`Throughput::Elements(1)`) is calls per second. Inputs and outputs go through \
         `std::hint::black_box`.\n\
         - Criterion 0.8 (`benches/common/mod.rs`): 50 samples, 1 s warm-up, 4 s measurement \
         per benchmark; the report \
         reads `<criterion dir>/<group>/<id>/new/estimates.json` and uses the mean for every \
         figure and target.\n\
         - The machine (/proc/cpuinfo) and `rustc --version` (`$RUSTC` if set) are read when \
         the report is written, so write it on the machine and with the toolchain that ran the \
         benches; the date of the benchmarks is that of the newest estimates file.\n\
         - Operation counts come from the generator at report time \
         (`agile_wrist::codegen::entry_points`), which the tests keep identical to the \
         checked-in generated code.\n\
         - CasADi (`scripts/casadi-peer.sh`, optional, needs PyPI): the same inverse dynamics \
         as CasADi SX expressions (`scripts/casadi_peer.py`, from docs/model.md and \
         robots/agile-wrist.toml), C from CasADi's `CodeGenerator` with CSE, cc -O3, a C \
         harness timing loops over the benchmarks' 1,024 states (written by the `casadi-peer` \
         probe from `agile_wrist_conformance::states`, with the reference torques); the \
         generated Rust is timed by that program with the same loop, interleaved in the same \
         run; both must match the reference to 1e-10 relative. Read from \
         `--casadi-peer` (default target/casadi-peer.tsv). SymPy is not measured.\n",
    );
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

/// Reads the estimates of every benchmark under `dir`, with the modification time of the
/// newest file; [`ReportError::MissingEstimates`] when any is missing.
pub fn load_timings(
    dir: &Path,
    list: &[Benchmark],
) -> Result<(Timings, Option<SystemTime>), ReportError> {
    let mut timings = Timings::default();
    let mut newest: Option<SystemTime> = None;
    let mut missing = Vec::new();
    let mut commands: Vec<String> = Vec::new();
    for b in list {
        let path = b.estimates_path(dir);
        let text = match std::fs::read_to_string(&path) {
            Ok(text) => text,
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                missing.push(b.name());
                let command = format!("`cargo bench -p agile-wrist --bench {}`", b.bench);
                if !commands.contains(&command) {
                    commands.push(command);
                }
                continue;
            }
            Err(source) => return Err(ReportError::Read { path, source }),
        };
        let estimate = parse_estimates(&text).map_err(|source| ReportError::Estimates {
            benchmark: b.name(),
            path: path.clone(),
            source,
        })?;
        timings.insert(&b.group, b.id, estimate);
        if let Ok(modified) = std::fs::metadata(&path).and_then(|m| m.modified()) {
            newest = Some(newest.map_or(modified, |n| n.max(modified)));
        }
    }
    if !missing.is_empty() {
        return Err(ReportError::MissingEstimates {
            dir: dir.to_path_buf(),
            missing,
            commands,
        });
    }
    Ok((timings, newest))
}

/// Reads the cost-facts table; `Err(path)` inside `Ok` when the file does not exist.
pub fn load_cost_facts(path: &Path) -> Result<Result<CostFacts, PathBuf>, ReportError> {
    match crate::tsv::read_table(path) {
        Ok(text) => parse_cost_facts(&text)
            .map(Ok)
            .map_err(|e| ReportError::CostFacts(e.to_string())),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(Err(path.to_path_buf())),
        Err(e) => Err(ReportError::CostFacts(format!(
            "cannot read {}: {e}",
            path.display()
        ))),
    }
}

/// Reads the CasADi peer table; `Err(path)` inside `Ok` when the file does not exist.
pub fn load_casadi_peer(path: &Path) -> Result<Result<CasadiPeer, PathBuf>, ReportError> {
    match crate::tsv::read_table(path) {
        Ok(text) => parse_casadi_peer(&text)
            .map(Ok)
            .map_err(|e| ReportError::CasadiPeer(format!("{}: {e}", path.display()))),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(Err(path.to_path_buf())),
        Err(e) => Err(ReportError::CasadiPeer(format!(
            "cannot read {}: {e}",
            path.display()
        ))),
    }
}

/// Reads the f32 accuracy table; `Err(path)` inside `Ok` when the file does not exist.
pub fn load_f32_accuracy(path: &Path) -> Result<Result<F32Accuracy, PathBuf>, ReportError> {
    match crate::tsv::read_table(path) {
        Ok(text) => parse_f32_accuracy(&text)
            .map(Ok)
            .map_err(|e| ReportError::F32Accuracy(format!("{}: {e}", path.display()))),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(Err(path.to_path_buf())),
        Err(e) => Err(ReportError::F32Accuracy(format!(
            "cannot read {}: {e}",
            path.display()
        ))),
    }
}

/// Reads the fixed-cost table; `Err(path)` inside `Ok` when the file does not exist.
pub fn load_fixed_cost(path: &Path) -> Result<Result<FixedCost, PathBuf>, ReportError> {
    match crate::tsv::read_table(path) {
        Ok(text) => parse_fixed_cost(&text)
            .map(Ok)
            .map_err(|source| ReportError::FixedCost {
                path: path.to_path_buf(),
                source,
            }),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(Err(path.to_path_buf())),
        Err(source) => Err(ReportError::Read {
            path: path.to_path_buf(),
            source,
        }),
    }
}

/// The machine this runs on: /proc/cpuinfo where there is one.
pub fn read_machine() -> Machine {
    let (cpu, cpus) = std::fs::read_to_string("/proc/cpuinfo")
        .map(|text| parse_cpuinfo(&text))
        .unwrap_or((None, None));
    Machine {
        cpu: cpu.unwrap_or_else(|| "unknown CPU".into()),
        logical_cpus: cpus
            .or_else(|| std::thread::available_parallelism().ok().map(|n| n.get()))
            .unwrap_or(1),
        os: format!("{} {}", std::env::consts::OS, std::env::consts::ARCH),
    }
}

/// `rustc --version` of `$RUSTC` or of the `rustc` on the path.
pub fn read_rustc_version() -> String {
    let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    std::process::Command::new(rustc)
        .arg("--version")
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "rustc (version unknown: `rustc --version` failed)".into())
}

/// `YYYY-MM-DD HH:MM UTC` of a number of seconds since the Unix epoch.
pub fn format_utc(seconds: u64) -> String {
    let days = (seconds / 86_400) as i64;
    let rest = seconds % 86_400;
    let (y, m, d) = civil_from_days(days);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02} UTC",
        rest / 3600,
        rest % 3600 / 60
    )
}

/// Year, month, day of a day count since 1970-01-01 (proleptic Gregorian calendar,
/// H. Hinnant's `civil_from_days`).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = yoe + era * 400 + i64::from(m <= 2);
    (y, m, d)
}

fn utc(time: SystemTime) -> String {
    format_utc(
        time.duration_since(UNIX_EPOCH)
            .map(|d| d.as_secs())
            .unwrap_or(0),
    )
}

/// Whether the checked-in generated code (read from the workspace) is what the generator
/// makes for the example robot now.
pub fn generated_up_to_date() -> bool {
    let path = checked_in::workspace_root().join(checked_in::GENERATED_SOURCE);
    std::fs::read_to_string(path).is_ok_and(|text| text == checked_in::generated_source())
}

/// FNV-1a (64 bits) of `text`, as 16 hex digits: a fingerprint, not a cryptographic hash.
pub fn fingerprint(text: &str) -> String {
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    format!("{hash:016x}")
}

/// Fingerprint of the generated code of the example robot as the generator makes it now (the
/// checked-in copy when `freshness` passes); the fixed-cost probe prints it
/// (`fixed-cost --fingerprint`) so the report can tell whether the instruction counts were
/// measured on the same code.
pub fn generated_fingerprint() -> String {
    fingerprint(&checked_in::generated_source())
}

/// Key of the fixed-cost metadata line that holds [`generated_fingerprint`].
pub const FINGERPRINT_KEY: &str = "generated code";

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
        measured: newest.map(utc),
        written: utc(SystemTime::now()),
        fixed_cost: load_fixed_cost(&args.fixed_cost)?,
        generated_up_to_date: generated_up_to_date(),
        generated_fingerprint: generated_fingerprint(),
        f32_accuracy: load_f32_accuracy(&args.f32_accuracy)?,
        cost_facts: load_cost_facts(&args.cost_facts)?,
        casadi_peer: load_casadi_peer(&args.casadi_peer)?,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::f32_accuracy::F32Errors;

    #[test]
    fn report_has_the_f32_accuracy_section_with_measurements_and_bounds() {
        let text = render(&fixture());
        let section = text
            .split("## f32 accuracy\n")
            .nth(1)
            .expect("f32 accuracy section");
        let section = section.split("\n## ").next().unwrap_or(section);
        assert!(
            section.contains("| example motion | 1000 | 3.1e-7 | 1.2e-6 | 5.5e-7 | 3.6e-7 |"),
            "{section}"
        );
        assert!(
            section.contains("| 10000 | 3.4e-7 | 5.8e-7 | 1.7e-6 | 2.5e-6 |"),
            "{section}"
        );
        assert!(
            section.contains("| 10000000 | 3.7e-7 | 4.9e-6 | 2.9e-5 | 2.0e-5 |"),
            "{section}"
        );
        assert!(
            section.contains(
                "(about 2x the tail, 4x for angles) | - | 1.5e-6 | 1.0e-5 | 6.0e-5 | 6.0e-5 |"
            ),
            "{section}"
        );
    }

    /// An estimates.json as criterion 0.8 writes it (shortened: the fields it has and we read).
    fn estimates_json(mean: f64, median: f64) -> String {
        format!(
            r#"{{"mean":{{"confidence_interval":{{"confidence_level":0.95,"lower_bound":{},"upper_bound":{}}},"point_estimate":{mean},"standard_error":0.5}},"median":{{"confidence_interval":{{"confidence_level":0.95,"lower_bound":{median},"upper_bound":{median}}},"point_estimate":{median},"standard_error":0.1}},"median_abs_dev":{{"confidence_interval":{{"confidence_level":0.95,"lower_bound":0.1,"upper_bound":0.3}},"point_estimate":0.2,"standard_error":0.05}},"slope":null,"std_dev":{{"confidence_interval":{{"confidence_level":0.95,"lower_bound":1.0,"upper_bound":2.0}},"point_estimate":1.5,"standard_error":0.2}}}}"#,
            mean - 1.0,
            mean + 1.0
        )
    }

    fn ops(
        add_sub: usize,
        mul: usize,
        div: usize,
        neg: usize,
        sqrt: usize,
        atan2: usize,
    ) -> OpCounts {
        OpCounts {
            add_sub,
            mul,
            div,
            neg,
            sqrt,
            atan2,
        }
    }

    fn entry(name: &str, o: OpCounts) -> EntryPoint {
        EntryPoint {
            name: name.to_string(),
            ops: o,
        }
    }

    fn estimate(mean: f64) -> Estimate {
        Estimate {
            mean,
            mean_lower: mean - 1.0,
            mean_upper: mean + 1.0,
            median: mean,
        }
    }

    /// A fixture: complete 638 arithmetic (232 + 396 + 7 + 3), simplified 397, 90 ns generated
    /// against 1,890 ns reference (21x).
    fn fixture() -> ReportData {
        let mut timings = Timings::default();
        for (group, generated, reference) in [
            ("inverse_kinematics", 50.0, 950.0),
            ("kinematics", 180.0, 1430.0),
            (COMPLETE, 90.0, 1890.0),
            (SIMPLIFIED, 57.0, 1870.0),
            (EXAMPLE_MOTION, 88.0, 1800.0),
        ] {
            timings.insert(group, "generated", estimate(generated));
            timings.insert(group, "reference", estimate(reference));
        }
        timings.insert(WRAPPER_OVERHEAD, "raw", estimate(90.0));
        timings.insert(WRAPPER_OVERHEAD, "wrapper", estimate(120.0));
        for name in PRECISION_ENTRY_POINTS {
            timings.insert(&precision_group(name), "f64", estimate(100.0));
            timings.insert(&precision_group(name), "f32", estimate(80.0));
        }
        ReportData {
            robot: "Agile Wrist".into(),
            entry_points: vec![
                entry("inverse_kinematics", ops(76, 127, 3, 9, 3, 9)),
                entry("kinematics", ops(179, 298, 6, 9, 3, 9)),
                entry(COMPLETE, ops(232, 396, 7, 3, 3, 0)),
                entry(SIMPLIFIED, ops(144, 243, 7, 3, 3, 0)),
            ],
            timings,
            machine: Machine {
                cpu: "Test CPU".into(),
                logical_cpus: 2,
                os: "linux x86_64".into(),
            },
            crate_version: "0.1.0".into(),
            rustc: "rustc 1.95.0".into(),
            measured: Some("2026-01-02 03:04 UTC".into()),
            written: "2026-01-02 03:05 UTC".into(),
            fixed_cost: Err(PathBuf::from("target/fixed-cost.tsv")),
            generated_up_to_date: true,
            generated_fingerprint: "0123456789abcdef".into(),
            cost_facts: Err(PathBuf::from("target/cost-facts.tsv")),
            casadi_peer: Err(PathBuf::from("target/casadi-peer.tsv")),
            f32_accuracy: Ok(F32Accuracy {
                example: F32Errors {
                    states: 1000,
                    angle_abs: 3.1e-7,
                    rate_rel: 1.2e-6,
                    tau_complete_rel: 5.5e-7,
                    tau_simplified_rel: 3.6e-7,
                },
                random: F32Errors {
                    states: 10000,
                    angle_abs: 3.4e-7,
                    rate_rel: 5.8e-7,
                    tau_complete_rel: 1.7e-6,
                    tau_simplified_rel: 2.5e-6,
                },
                tail: F32Errors {
                    states: 10_000_000,
                    angle_abs: 3.66e-7,
                    rate_rel: 4.89e-6,
                    tau_complete_rel: 2.93e-5,
                    tau_simplified_rel: 1.99e-5,
                },
                bounds: [1.5e-6, 1e-5, 6e-5, 6e-5],
            }),
        }
    }

    #[test]
    fn batch_table_gives_speed_ups_and_the_target_verdict() {
        let mut data = fixture();
        let group = BATCH_GROUPS[0].0;
        for (id, mean) in [
            ("scalar", 72.0),
            ("batch", 24.0),
            ("batch_sse2", 36.0),
            ("batch_portable", 70.0),
            (BATCH_PAR, 12.0),
        ] {
            data.timings.insert(group, id, estimate(mean));
        }
        let mut md = String::new();
        render_batch(&mut md, &data);
        assert!(md.contains("## Batch evaluation"), "{md}");
        assert!(
            md.contains(&format!(
                "| `{group}` | 72.0 | 24.0 | 36.0 | 70.0 | 12.0 | 3.00x | 2.00x | 25 | yes |"
            )),
            "{md}"
        );
        // Unmeasured groups show dashes, not a verdict.
        let f32_group = BATCH_GROUPS[1].0;
        assert!(
            md.contains(&format!(
                "| `{f32_group}` | - | - | - | - | - | - | - | 15 | - |"
            )),
            "{md}"
        );
    }

    #[test]
    fn estimates_are_read_from_criterion_json() {
        let e = parse_estimates(&estimates_json(88.5, 87.25)).expect("valid estimates");
        assert_eq!(
            e,
            Estimate {
                mean: 88.5,
                mean_lower: 87.5,
                mean_upper: 89.5,
                median: 87.25
            }
        );
    }

    #[test]
    fn malformed_estimates_name_the_problem() {
        assert!(matches!(
            parse_estimates("{not json"),
            Err(EstimateError::Json(_))
        ));
        assert_eq!(
            parse_estimates(r#"{"mean":{"point_estimate":1.0}}"#),
            Err(EstimateError::Field {
                field: "/mean/confidence_interval/lower_bound"
            })
        );
        let negative =
            estimates_json(88.5, 87.25).replace("\"point_estimate\":88.5", "\"point_estimate\":-1");
        assert_eq!(
            parse_estimates(&negative),
            Err(EstimateError::Field {
                field: "/mean/point_estimate"
            })
        );
    }

    #[test]
    fn benchmark_paths_follow_criterion_layout() {
        let list = benchmarks(&fixture().entry_points);
        // 4 entry points x 2 engines, example motion x 2, wrapper x 2, precision 4 x 2,
        // atan2 2 precisions x 2, batch 3 x 4.
        assert_eq!(list.len(), 8 + 2 + 2 + 8 + 4 + 12);
        assert_eq!(list[20].name(), "atan2_f64/branch_free");
        assert_eq!(list[23].bench, "atan2");
        assert_eq!(
            list[0].estimates_path(Path::new("target/criterion")),
            Path::new("target/criterion/inverse_kinematics/generated/new/estimates.json")
        );
        assert_eq!(list[11].name(), "wrapper_overhead/wrapper");
        assert_eq!(list[11].bench, "wrapper_overhead");
        assert_eq!(
            list[12].estimates_path(Path::new("c")),
            Path::new("c/precision_inverse_kinematics/f64/new/estimates.json")
        );
        assert_eq!(list[19].bench, "precision");
    }

    #[test]
    fn targets_are_judged_from_the_data() {
        let list = targets(&fixture());
        let met: Vec<Option<bool>> = list.iter().map(|t| t.met).collect();
        // 21x, atan2 0, sqrt 3, 638 <= 850, 397/638 = 62.2 % > 60 %, 90 ns < 150 ns.
        assert_eq!(
            met,
            [
                Some(true),
                Some(true),
                Some(true),
                Some(true),
                Some(false),
                Some(true)
            ]
        );
        assert_eq!(list[0].measured, "21.0x");
        assert_eq!(list[4].measured, "62.2 % (397 / 638)");
    }

    #[test]
    fn slow_or_unmeasured_targets_are_reported() {
        let mut data = fixture();
        data.timings.insert(COMPLETE, "generated", estimate(200.0));
        let list = targets(&data);
        assert_eq!(list[0].met, Some(false), "1890 / 200 < 20");
        assert_eq!(list[5].met, Some(false), "200 ns >= 150 ns");
        data.timings = Timings::default();
        let list = targets(&data);
        assert_eq!(list[0].met, None);
        assert_eq!(list[0].measured, "not measured");
        assert_eq!(list[1].met, Some(true), "op counts need no timing");
    }

    #[test]
    fn report_has_the_table_targets_and_peers() {
        let md = render(&fixture());
        for expected in [
            "cargo xtask report --out BENCHMARKS.md",
            "Test CPU, 2 logical CPUs, linux x86_64",
            "agile-wrist 0.1.0",
            "rustc 1.95.0",
            "| `inverse_dynamics_complete` | 232 | 396 | 7 | 3 | 638 | 3 | 0 | 90.0 | 1890.0 | 21.0x | 7.09 | +30.0 |",
            "| (c) simplified against complete | at most 60 % of the complete model's arithmetic | 62.2 % (397 / 638) | **NO** |",
            "**Not met: (c) simplified against complete.**",
            "## Compared with other code generators\n\nNot measured: `target/casadi-peer.tsv` is missing. Run `scripts/casadi-peer.sh`",
            "+30.0 ns (+33 %)",
            "| generated | 88.0 | 88.0 |",
            "Not measured: `target/fixed-cost.tsv` is missing",
            "| `wrapper_overhead/raw` | `wrapper_overhead` | 90.0 | 89.0 to 91.0 | 90.0 |",
        ] {
            assert!(md.contains(expected), "missing {expected:?} in\n{md}");
        }
    }

    #[test]
    fn stale_generated_code_is_flagged() {
        assert!(!render(&fixture()).contains("Warning"));
        let mut data = fixture();
        data.generated_up_to_date = false;
        let md = render(&data);
        assert!(
            md.contains("**Warning: the checked-in generated code"),
            "{md}"
        );
    }

    #[test]
    fn report_says_all_targets_met_when_they_are() {
        let mut data = fixture();
        data.entry_points[3].ops = ops(100, 200, 7, 3, 3, 0);
        let md = render(&data);
        assert!(md.contains("All targets are met."), "{md}");
        assert!(!md.contains("**NO**"), "{md}");
    }

    const FIXED_COST: &str = "# valgrind: valgrind-3.19.0\n# date: 2026-01-02\n\
        entry\tstate\tcode_ir\tlibm_ir\ttotal_ir\tdescription\n\
        inverse_kinematics\thome\t450\t1200\t1650\thome pose\n\
        inverse_kinematics\ttilted\t450\t1283\t1733\ttilted pose\n\
        inverse_dynamics_complete\thome\t1500\t0\t1500\thome pose\n\
        inverse_dynamics_complete\ttilted\t1500\t0\t1500\ttilted pose\n";

    #[test]
    fn fixed_cost_table_is_parsed_and_summarized() {
        let table = parse_fixed_cost(FIXED_COST).expect("valid table");
        assert_eq!(table.meta[0], ("valgrind".into(), "valgrind-3.19.0".into()));
        assert_eq!(table.rows.len(), 4);
        let summary = summarize_fixed_cost(&table.rows);
        assert_eq!(summary.len(), 2);
        assert!(summary.iter().all(FixedCostSummary::fixed));
        assert_eq!(summary[0].libm, (1200, 1283));
        let mut data = fixture();
        data.fixed_cost = Ok(table);
        let md = render(&data);
        for expected in [
            "| `inverse_kinematics` | 2 | 450 | yes | 1200 to 1283 |",
            "| tilted | tilted pose |",
            "same number of instructions in every state, for every entry point",
            "Measured with valgrind: valgrind-3.19.0; date: 2026-01-02.",
        ] {
            assert!(md.contains(expected), "missing {expected:?} in\n{md}");
        }
    }

    #[test]
    fn fixed_cost_of_other_generated_code_is_flagged_stale() {
        let mut data = fixture();
        let same = format!(
            "# generated code: {}\n{FIXED_COST}",
            data.generated_fingerprint
        );
        data.fixed_cost = Ok(parse_fixed_cost(&same).expect("valid table"));
        assert!(!render(&data).contains("Stale"));
        let other = format!("# generated code: ffffffffffffffff\n{FIXED_COST}");
        data.fixed_cost = Ok(parse_fixed_cost(&other).expect("valid table"));
        let md = render(&data);
        assert!(md.contains("**Stale: these counts were measured on other generated code (fingerprint ffffffffffffffff"), "{md}");
    }

    #[test]
    fn fingerprint_is_fnv1a_64() {
        assert_eq!(fingerprint(""), "cbf29ce484222325");
        assert_eq!(fingerprint("a"), "af63dc4c8601ec8c");
    }

    /// What makes stale fixed-cost counts detectable: FNV-1a maps any one-byte edit of the
    /// generated code to another fingerprint (each step is a bijection of the state).
    #[test]
    fn fingerprint_changes_with_any_one_byte_edit_of_the_generated_code() {
        let source = checked_in::generated_source();
        let original = fingerprint(&source);
        let bytes = source.as_bytes();
        let step = (bytes.len() / 97).max(1);
        for position in (0..bytes.len()).step_by(step).chain([bytes.len() - 1]) {
            let mut edited = bytes.to_vec();
            // Flipping the lowest bit keeps an ASCII byte ASCII, so the text stays UTF-8.
            if !edited[position].is_ascii() {
                continue;
            }
            edited[position] ^= 1;
            let edited = String::from_utf8(edited).expect("still UTF-8");
            assert_ne!(
                fingerprint(&edited),
                original,
                "byte {position} of the generated code changed without changing the fingerprint"
            );
        }
    }

    /// An estimates.json with the given mean, interval of the mean and median.
    fn estimates_with(mean: f64, lower: f64, upper: f64, median: f64) -> String {
        serde_json::json!({
            "mean": {
                "confidence_interval": {"confidence_level": 0.95, "lower_bound": lower, "upper_bound": upper},
                "point_estimate": mean,
                "standard_error": 0.5
            },
            "median": {"point_estimate": median}
        })
        .to_string()
    }

    #[test]
    fn zero_means_are_refused() {
        // All zeros would give a "NaNx" speed-up.
        assert_eq!(
            parse_estimates(&estimates_with(0.0, 0.0, 0.0, 0.0)),
            Err(EstimateError::NotPositive { mean: 0.0 })
        );
        assert_eq!(
            parse_estimates(&estimates_with(0.0, 0.0, 1.0, 0.5)),
            Err(EstimateError::NotPositive { mean: 0.0 })
        );
    }

    #[test]
    fn inverted_or_missed_confidence_intervals_are_refused() {
        for (mean, lower, upper) in [(85.0, 90.0, 80.0), (95.0, 80.0, 90.0), (75.0, 80.0, 90.0)] {
            assert_eq!(
                parse_estimates(&estimates_with(mean, lower, upper, mean)),
                Err(EstimateError::Interval { lower, mean, upper }),
                "mean {mean}, interval {lower} to {upper}"
            );
        }
        // The bounds may touch the mean.
        assert!(parse_estimates(&estimates_with(80.0, 80.0, 80.0, 80.0)).is_ok());
    }

    #[test]
    fn a_refused_estimate_names_its_benchmark_and_file() {
        let dir = tempfile::tempdir().expect("temporary folder");
        let list = benchmarks(&fixture().entry_points);
        for b in &list {
            let path = b.estimates_path(dir.path());
            std::fs::create_dir_all(path.parent().expect("a parent")).expect("create folder");
            let json = if b.name() == "inverse_dynamics_complete/generated" {
                estimates_with(0.0, 0.0, 0.0, 0.0)
            } else {
                estimates_json(90.0, 90.0)
            };
            std::fs::write(&path, json).expect("write estimates");
        }
        let err = load_timings(dir.path(), &list).expect_err("a zero mean");
        let message = err.to_string();
        let file = Path::new("inverse_dynamics_complete/generated/new/estimates.json");
        assert!(
            matches!(&err, ReportError::Estimates { benchmark, path, source: EstimateError::NotPositive { .. } }
                if benchmark == "inverse_dynamics_complete/generated" && path.ends_with(file)),
            "{err:?}"
        );
        assert!(
            message.contains("inverse_dynamics_complete/generated")
                && message.contains(&dir.path().join(file).display().to_string()),
            "{message}"
        );
    }

    #[test]
    fn fixed_cost_counts_that_overflow_are_refused_with_their_line() {
        // 2^64 - 1 + 1 wraps to 0 in release and panics in debug.
        let text = "# valgrind: valgrind-3.19.0\n\
            entry\tstate\tcode_ir\tlibm_ir\ttotal_ir\tdescription\n\
            ik\thome\t18446744073709551615\t1\t0\td\n";
        let err = parse_fixed_cost(text).expect_err("counts that do not add up");
        assert_eq!(err.line, 3, "{err}");
        assert!(err.message.contains("overflows"), "{err}");
        let max = "ik\thome\t18446744073709551615\t0\t18446744073709551615\td\n";
        assert!(parse_fixed_cost(max).is_ok(), "2^64 - 1 + 0 adds up");
    }

    #[test]
    fn varying_fixed_cost_is_reported() {
        let text = FIXED_COST.replace("1500\t0\t1500\ttilted", "1510\t0\t1510\ttilted");
        let mut data = fixture();
        data.fixed_cost = Ok(parse_fixed_cost(&text).expect("valid table"));
        let md = render(&data);
        assert!(
            md.contains("| `inverse_dynamics_complete` | 2 | 1500 to 1510 | **NO** | 0 |"),
            "{md}"
        );
        assert!(md.contains("does NOT execute the same number"), "{md}");
    }

    #[test]
    fn malformed_fixed_cost_rows_are_rejected_with_line_numbers() {
        let bad = "entry\tstate\tcode_ir\tlibm_ir\ttotal_ir\tdescription\nik\thome\t1\t2\n";
        assert_eq!(parse_fixed_cost(bad).map_err(|e| e.line), Err(2));
        let sum = "ik\thome\t1\t2\t4\td\n";
        let message = parse_fixed_cost(sum).expect_err("wrong sum").message;
        assert!(message.contains("is not total_ir"), "{message}");
        assert!(parse_fixed_cost("ik\thome\tmany\t2\t4\td\n").is_err());
        assert!(parse_fixed_cost("# only: comments\n").is_err());
    }

    #[test]
    fn cpuinfo_gives_model_and_processor_count() {
        let text = "processor\t: 0\nvendor_id\t: AuthenticAMD\nmodel name\t: AMD EPYC 7B13\n\n\
                    processor\t: 1\nmodel name\t: AMD EPYC 7B13\n";
        assert_eq!(parse_cpuinfo(text), (Some("AMD EPYC 7B13".into()), Some(2)));
        assert_eq!(parse_cpuinfo(""), (None, None));
    }

    #[test]
    fn utc_dates_are_civil_dates() {
        assert_eq!(format_utc(0), "1970-01-01 00:00 UTC");
        assert_eq!(format_utc(951_782_400), "2000-02-29 00:00 UTC");
        assert_eq!(
            format_utc(1_709_164_800 + 3600 + 120),
            "2024-02-29 01:02 UTC"
        );
        assert_eq!(format_utc(1_767_225_599), "2025-12-31 23:59 UTC");
    }
}

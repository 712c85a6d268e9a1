//! Criterion's saved estimates: which benchmarks the report reads (bench target, group, id),
//! where criterion saves them, and the mean, interval and median of each.
//!
//! Times: the benches in `benches/` hand criterion the time of ONE call (the time of a pass
//! over a batch of inputs divided by the number of calls in it), so the `mean` and `median`
//! saved in `<criterion dir>/<group>/<id>/new/estimates.json` are nanoseconds per call. The
//! report uses the mean (`mean.point_estimate`) for every figure and target, and lists the
//! median and the 95 % confidence interval of the mean beside it.

use std::collections::BTreeMap;
use std::io;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use serde_json::Value;

use agile_wrist_codegen::EntryPoint;

use crate::report::{ReportError, COMPLETE, SIMPLIFIED};

/// Default `--criterion-dir`: where `cargo bench` saves criterion's results.
pub const DEFAULT_CRITERION_DIR: &str = "target/criterion";
/// The bench target (`benches/<name>.rs`) of the per-entry-point benchmarks.
pub const ENTRY_POINTS_BENCH: &str = "entry_points";
/// Group (and bench target) of the whole example motion.
pub const EXAMPLE_MOTION: &str = "example_motion";
/// Instants of the example motion in its benchmark.
pub const EXAMPLE_INSTANTS: f64 = 1000.0;
/// Group (and bench target) of the safe wrapper against the raw function.
pub const WRAPPER_OVERHEAD: &str = "wrapper_overhead";
/// The bench target of the branch-free atan2 against the platform's (`benches/atan2.rs`).
pub const ATAN2_BENCH: &str = "atan2";
/// Its criterion groups, one per precision.
pub const ATAN2_GROUPS: [&str; 2] = ["atan2_f64", "atan2_f32"];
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
/// The bench target of f32 against f64 (`benches/precision.rs`).
pub const PRECISION_BENCH: &str = "precision";
/// The entry points timed in both precisions.
pub const PRECISION_ENTRY_POINTS: [&str; 4] =
    ["inverse_kinematics", "kinematics", COMPLETE, SIMPLIFIED];
/// Criterion group of an entry point in the precision bench: `precision_<entry point>`.
pub fn precision_group(entry: &str) -> String {
    format!("precision_{entry}")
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
    /// Whether the report renders without it (`-` in its cells): the reference timing of an
    /// entry point, which exists only where the reference implements the entry point (the
    /// bench times the generated code alone otherwise).
    pub optional: bool,
}
impl Benchmark {
    fn new(bench: &'static str, group: &str, id: &'static str) -> Self {
        Self {
            bench,
            group: group.to_string(),
            id,
            optional: false,
        }
    }

    fn optional(self) -> Self {
        Self {
            optional: true,
            ..self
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
/// Every benchmark the report reads: `generated` and (where the reference has the entry point,
/// optional) `reference` for each entry point (group named after it), the example motion and
/// the wrapper overhead.
pub fn benchmarks(entries: &[EntryPoint]) -> Vec<Benchmark> {
    let mut list = Vec::new();
    for e in entries {
        list.push(Benchmark::new(ENTRY_POINTS_BENCH, &e.name, "generated"));
        list.push(Benchmark::new(ENTRY_POINTS_BENCH, &e.name, "reference").optional());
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
            Err(e) if e.kind() == io::ErrorKind::NotFound && b.optional => continue,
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
/// Reads the optional `par` estimates of the batch groups into `timings` (when saved).
pub fn load_batch_par(dir: &Path, timings: &mut Timings) -> Result<(), ReportError> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::fixture::{estimates_json, estimates_with, fixture};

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
}

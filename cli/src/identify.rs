//! `agile-wrist identify`: the base parameters of a wrist from a log of its encoders and
//! motor torques (docs/model.md section 6, "Identification from logs"; the library is
//! `agile-wrist-ident`).
//!
//! Writes `parameters.csv` (name, estimate, std dev, relative std dev per base parameter) and
//! `fit.svg` (measured against predicted torque per actuator) into `--out`, staged: a bad log
//! or any other error leaves the folder as it was. The summary goes to stdout.

use std::fmt::Write as _;
use std::io;
use std::path::{Path, PathBuf};

use clap::Args;

use agile_wrist::RobotParams;
use agile_wrist_ident::base::{base_parameters, explain};
use agile_wrist_ident::filter::DEFAULT_CUTOFF_FRACTION;
use agile_wrist_ident::fit::{identify, validate, FitError, Fitted, Identified, Validation};
use agile_wrist_ident::log::{read_path, LogError};
use agile_wrist_params::ParamsError;

use crate::output::{OutputError, Staging};
use crate::plot::{self, Panel, PlotError, TimeSeriesPlot};

/// The long help of `agile-wrist identify`.
pub const IDENTIFY_HELP: &str = "\
    Identify the base parameters (the combinations of masses, first moments, inertias, rotor \
    inertias and friction that the torques determine; --explain lists them) from a log of the \
    actuator encoders and motor torques.\n\n\
    The log is a CSV file with the columns t,phi10_A,phi10_B,phi10_C,tau_A,tau_B,tau_C (any \
    order; t [s] uniformly sampled, encoder angles [rad], motor torques [N m]) and optionally \
    qw,qx,qy,qz (a measured attitude: the first sample's picks the assembly mode, the home \
    pose's nearest otherwise). Bad logs are refused with line and column, nothing written.\n\n\
    The attitude comes from the encoders (direct kinematics, then tracking); the rates and \
    accelerations from the encoders low-passed (zero-phase Butterworth, order 4 forward and \
    backward, cut-off --cutoff, default a fortieth of the sampling rate: 25 Hz at 1 kHz) and \
    differentiated; the torques and every regressor column pass the same filter (parallel \
    filtering), the edges are dropped and the rest decimated to twice the cut-off. Weighted \
    least squares (weights from each actuator's residual) give the estimate, its standard \
    deviations and the condition number.\n\n\
    With --out: DIR/parameters.csv (name,estimate,std_dev,relative_std_dev) and DIR/fit.svg \
    (measured against predicted torque per actuator). With --validate: the relative RMS torque \
    error of the prediction on a second log.";

/// Arguments of `agile-wrist identify`.
#[derive(Clone, Debug, Args)]
pub struct IdentifyArgs {
    /// The log: t,phi10_A,phi10_B,phi10_C,tau_A,tau_B,tau_C, optionally qw,qx,qy,qz (see above).
    #[arg(long, value_name = "LOG.csv")]
    pub data: Option<PathBuf>,
    /// Robot parameters (TOML); the built-in Agile Wrist when omitted.
    #[arg(long, value_name = "FILE.toml")]
    pub robot: Option<PathBuf>,
    /// Output folder (created if missing) for parameters.csv and fit.svg; nothing is written
    /// without it.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// A second log: the relative RMS error of the torques the estimate predicts on it.
    #[arg(long, value_name = "LOG2.csv")]
    pub validate: Option<PathBuf>,
    /// Cut-off of the low-pass filter in Hz (default: a fortieth of the sampling rate).
    #[arg(long, value_name = "HZ")]
    pub cutoff: Option<f64>,
    /// Print which standard parameters each base parameter combines (the regrouping).
    #[arg(long)]
    pub explain: bool,
}

/// The outputs, in the order of the staging (`ident::consistent`'s `identified.toml` joins
/// them).
const OUTPUTS: [&str; 3] = ["parameters.csv", "fit.svg", "identified.toml"];

/// Why `identify` failed.
#[derive(Debug, thiserror::Error)]
pub enum IdentifyError {
    /// Neither a log nor --explain.
    #[error("identify needs --data LOG.csv (or --explain alone, for the regrouping)")]
    Usage,
    /// The robot file.
    #[error("invalid robot file {}: {source}", path.display())]
    Robot {
        /// The file.
        path: PathBuf,
        /// What was wrong.
        source: ParamsError,
    },
    /// A log could not be read or was refused.
    #[error("{}: {source}", path.display())]
    Log {
        /// The log file.
        path: PathBuf,
        /// What was wrong (with line and column).
        source: LogError,
    },
    /// The identification failed (a sample without attitude, a singularity, not excited).
    #[error("{}: {source}", path.display())]
    Fit {
        /// The log file.
        path: PathBuf,
        /// What went wrong.
        source: FitError,
    },
    /// No physically consistent robot near the file matches the estimate (docs/model.md
    /// section 6, "Physically consistent parameters").
    #[error("no physically consistent parameters for the estimate: {0}")]
    Consistent(#[source] agile_wrist_ident::consistent::ConsistentError),
    /// The output folder.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The plot.
    #[error("cannot draw fit.svg: {0}")]
    Plot(#[from] PlotError),
    /// The report could not be written to stdout.
    #[error("cannot write to stdout: {0}")]
    Stdout(#[source] io::Error),
}

fn load_robot(args: &IdentifyArgs) -> Result<(RobotParams, String), IdentifyError> {
    match &args.robot {
        Some(path) => RobotParams::load(path)
            .map(|p| (p, path.display().to_string()))
            .map_err(|source| IdentifyError::Robot {
                path: path.clone(),
                source,
            }),
        None => Ok((RobotParams::agile_wrist(), "built-in".into())),
    }
}

fn read_log(path: &Path) -> Result<agile_wrist_ident::log::Log, IdentifyError> {
    read_path(path).map_err(|source| IdentifyError::Log {
        path: path.to_path_buf(),
        source,
    })
}

/// Runs `agile-wrist identify` (module documentation).
///
/// # Errors
/// [`IdentifyError`]; the output folder is then as it was.
pub fn run(args: &IdentifyArgs, stdout: &mut impl io::Write) -> Result<(), IdentifyError> {
    let (params, robot) = load_robot(args)?;
    let mut report = String::new();
    if args.explain {
        let base = base_parameters(&params).map_err(|source| IdentifyError::Robot {
            path: args.robot.clone().unwrap_or_default(),
            source,
        })?;
        report.push_str(&explain(&base));
    }
    let Some(data) = &args.data else {
        if args.explain {
            return write(stdout, &report);
        }
        return Err(IdentifyError::Usage);
    };
    // The folder is checked before anything is computed.
    let mut staging = args
        .out
        .as_ref()
        .map(|dir| Staging::prepare(dir, &OUTPUTS))
        .transpose()?;
    let log = read_log(data)?;
    let fit_error = |path: &PathBuf| {
        let path = path.clone();
        move |source| IdentifyError::Fit { path, source }
    };
    let model = identify(&params, &log, args.cutoff).map_err(fit_error(data))?;
    let validation = match &args.validate {
        Some(path) => Some((
            path,
            validate(&model, &read_log(path)?).map_err(fit_error(path))?,
        )),
        None => None,
    };
    report.push_str(&summary(&model, &robot, data, log.len(), log.period()));
    if let Some((path, v)) = &validation {
        report.push_str(&validation_summary(path, v));
    }
    let consistent = consistent_robot(&model).map_err(IdentifyError::Consistent)?;
    // What the consistency step costs in fit: the consistent robot's prediction of the same
    // log, against the unconstrained estimate's.
    let cost = |estimate: &[f64]| {
        let mut m = model.clone();
        m.fit.estimate = estimate.to_vec();
        validate(&m, &log).map(|v| v.relative_rms)
    };
    let free = cost(&model.fit.estimate).map_err(fit_error(data))?;
    let held = cost(&consistent.base).map_err(fit_error(data))?;
    let _ = writeln!(
        report,
        "physically consistent parameters (pseudo-inertia >= 0 per body, {} rounds of cuts): \
         relative rms torque error on the log {held:.4e} against {free:.4e} unconstrained",
        consistent.rounds
    );
    if let Some(staging) = staging.as_mut() {
        staging.write_all(0, parameters_csv(&model).as_bytes())?;
        let svg = plot::time_series_svg(&fit_plot(&model.fitted, &robot))?;
        staging.write_all(1, svg.as_bytes())?;
        let mut identified = consistent.params.clone();
        identified.name = format!("{} (identified)", model.params.name);
        staging.write_all(2, identified.to_toml_string().as_bytes())?;
    }
    if let Some(staging) = staging {
        for path in staging.commit()? {
            let _ = writeln!(report, "wrote {}", path.display());
        }
    }
    write(stdout, &report)
}

/// The physically consistent robot nearest the robot file whose base parameters fit the
/// estimate, each weighted by its standard deviation (`ident::consistent`).
fn consistent_robot(
    model: &agile_wrist_ident::fit::Identified,
) -> Result<agile_wrist_ident::consistent::Consistent, agile_wrist_ident::consistent::ConsistentError>
{
    use agile_wrist_ident::consistent::{consistent_parameters, BaseMatch, ConsistentOptions};
    // A standard deviation of 0 (a noise-free log) would make the match exact: floor it at
    // 1e-9 of the parameter, far below any real log's.
    let sigma: Vec<f64> = model
        .fit
        .std_dev
        .iter()
        .zip(&model.fit.estimate)
        .map(|(s, e)| s.max(1e-9 * e.abs()).max(f64::MIN_POSITIVE))
        .collect();
    let options = ConsistentOptions {
        base_match: BaseMatch::Weighted(sigma),
        ..ConsistentOptions::default()
    };
    consistent_parameters(&model.params, &model.base, &model.fit.estimate, &options)
}

fn write(stdout: &mut impl io::Write, text: &str) -> Result<(), IdentifyError> {
    stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
        .map_err(IdentifyError::Stdout)
}

/// parameters.csv: `name,estimate,std_dev,relative_std_dev`, one base parameter a line, SI
/// units, numbers that read back exactly (`inf` for the relative deviation of an estimate of
/// 0).
pub fn parameters_csv(model: &Identified) -> String {
    let f = &model.fit;
    let mut out = String::from("name,estimate,std_dev,relative_std_dev\n");
    for j in 0..f.names.len() {
        let _ = writeln!(
            out,
            "{},{},{},{}",
            f.names[j], f.estimate[j], f.std_dev[j], f.relative_std_dev[j]
        );
    }
    out
}

fn fit_plot(fitted: &Fitted, robot: &str) -> TimeSeriesPlot {
    let panels = ["A", "B", "C"]
        .iter()
        .enumerate()
        .map(|(i, leg)| Panel {
            caption: format!("actuator {leg}"),
            y_label: format!("tau_{leg} [N m]"),
            series: vec![
                (
                    "measured (filtered)".into(),
                    fitted.measured.iter().map(|t| t[i]).collect(),
                ),
                (
                    "predicted".into(),
                    fitted.predicted.iter().map(|t| t[i]).collect(),
                ),
            ],
        })
        .collect();
    TimeSeriesPlot {
        title: format!("Identification ({robot}): measured and predicted torques"),
        t: fitted.t.clone(),
        panels,
    }
}

fn summary(model: &Identified, robot: &str, data: &Path, samples: usize, period: f64) -> String {
    let f = &model.fit;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Identified robot \"{}\" ({robot}) from {} ({samples} samples at {:.6} Hz, {:.3} s): \
         {} regressor, low-pass cut-off {} Hz (default {:.6} Hz), {} samples fitted",
        model.params.name,
        data.display(),
        1.0 / period,
        period * (samples - 1) as f64,
        model.regressor.name(),
        model.cutoff,
        DEFAULT_CUTOFF_FRACTION / period,
        f.samples
    );
    let _ = writeln!(
        out,
        "condition number of the weighted base regressor: {:.1}",
        f.condition
    );
    for (i, leg) in ["A", "B", "C"].iter().enumerate() {
        let _ = writeln!(
            out,
            "actuator {leg}: residual rms {:.4e} N m (weight from sigma {:.4e} N m)",
            f.residual_rms[i], f.sigma[i]
        );
    }
    let _ = writeln!(
        out,
        "{:<18} {:>15} {:>12} {:>9}",
        "base parameter", "estimate", "std dev", "rel. std"
    );
    for j in 0..f.names.len() {
        let _ = writeln!(
            out,
            "{:<18} {:>+15.6e} {:>12.3e} {:>8.2}%",
            f.names[j],
            f.estimate[j],
            f.std_dev[j],
            100.0 * f.relative_std_dev[j]
        );
    }
    out
}

fn validation_summary(path: &Path, v: &Validation) -> String {
    format!(
        "validation on {} ({} samples): relative rms torque error {:.4e} (A {:.4e}, B {:.4e}, C {:.4e})\n",
        path.display(),
        v.fitted.t.len(),
        v.relative_rms,
        v.per_actuator[0],
        v.per_actuator[1],
        v.per_actuator[2]
    )
}

impl From<IdentifyError> for crate::common::CliError {
    fn from(error: IdentifyError) -> Self {
        crate::common::CliError::command(error)
    }
}

//! `agile-wrist simulate`: the motion of the wrist under motor torques given over time
//! ([`crate::torque_file`]), by the forward simulation of `agile_wrist::simulation`.
//!
//! The torques are interpolated linearly between the samples and never extrapolated: the
//! simulation runs from the first to the last sample time, in equal steps of at most `--dt`.
//! It writes `motion.csv` ([`CSV_HEADER`], one row per step, the initial state first) and
//! `motion.svg` (actuated angles and angular velocity over time).
//!
//! Order of the work: the torque file is read and checked (nothing is written for a bad
//! file), the output folder is checked, then the simulation runs. When the motion leaves the
//! workspace or reaches a singularity, the states computed up to there are written (the
//! folder then holds that shorter motion) and the command fails with a message that says so.
//! When not even the initial state can be evaluated, nothing is written.
//!
//! The states are streamed into the staged table as they are computed
//! (`agile_wrist::simulation::simulate_each`) and the plotted ones thinned ([`Thinning`]):
//! memory stays a few MB (5.5 MB at 10^6 steps) whatever the number of steps.
//!
//! The command owns its arguments ([`SimulateArgs`], long help [`SIMULATE_HELP`]), its run
//! ([`run`], then [`execute`] for the command line) and its report ([`report`]).

use std::fmt::Write as _;
use std::fs::File;
use std::io;
use std::path::{Path, PathBuf};

use clap::Args;
use nalgebra::{UnitQuaternion, Vector3};

use agile_wrist::simulation::{simulate_each, Sample, State, TorqueTable};
use agile_wrist::{DynamicModel, RobotParams};

use crate::args;
use crate::common::{load_robot, write_stdout, CliError};
use crate::csv_table::{ParseError, ReadError};
use crate::engine::{EngineArg, EngineMismatch};
use crate::output::{wrote_lines, OutputError, StagedTable, Staging};
use crate::plot::{self, Panel, PlotError, TimeSeriesPlot};
use crate::torque_file;

/// File name of the simulated motion.
pub const CSV_FILE: &str = "motion.csv";
/// File name of its plot.
pub const PLOT_FILE: &str = "motion.svg";
/// The header of [`CSV_FILE`] (without the line break).
pub const CSV_HEADER: &str = "t,qw,qx,qy,qz,wx,wy,wz,phi10_A,phi10_B,phi10_C";
/// At least this many and at most about twice as many states are plotted; longer simulations
/// are thinned evenly ([`Thinning`]; the curves are smooth at the integrator's step).
pub const PLOT_POINTS: usize = 2000;

/// The long help of `agile-wrist simulate`.
pub const SIMULATE_HELP: &str = "\
    Simulate the wrist under motor torques given over time (forward dynamics, docs/model.md \
    section 11): reads a CSV file of torques, writes motion.csv and motion.svg into the output \
    folder.\n\n\
    The torque file's first line names the columns t [s] (strictly increasing) and tau_A, \
    tau_B, tau_C [N m] (torque of each motor on its proximal link about +z1), in any order; \
    other columns are an error. Every further non-blank line is one sample. The torques are \
    interpolated linearly between samples and never extrapolated: the simulation runs from the \
    first to the last t, in equal steps of at most --dt (the span divided by dt, rounded up).\n\n\
    The integrator is a Runge-Kutta method of order 4 on the rotation group (RKMK4: the \
    attitude is advanced by the exponential of a rotation vector, so it stays a unit \
    quaternion). Note that linear interpolation of the torques is only second-order accurate \
    in the sample spacing: with torques sampled at 1 kHz along the example motion it costs \
    about 4e-6 rad, far more than the integrator at dt = 1 ms.\n\n\
    motion.csv has the columns t,qw,qx,qy,qz,wx,wy,wz,phi10_A,phi10_B,phi10_C: the attitude \
    as a unit quaternion in nalgebra's sense (platform to T0 components, qw >= 0), the angular \
    velocity [rad/s] in T0 components and the actuated angles [rad], one row per step, the \
    initial state first. motion.svg plots the actuated angles and the angular velocity.\n\n\
    When the motion leaves the workspace or reaches a singularity, or a step would turn the \
    platform by more than 0.1 rad (the motion is too fast for --dt, or the fixed step diverges \
    as a leg nears its singularity, where the links' inertia grows without bound), the states \
    computed up to there are written, the error says where it stopped, and the exit code is 1. Errors in the \
    torque file name the line and column and leave the output folder as it was.";

/// Which dynamic model to simulate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Model {
    /// All seven bodies with their full inertia (docs/model.md section 6).
    #[default]
    Complete,
    /// Distal links as point masses (docs/model.md section 6).
    Simplified,
}

impl From<Model> for DynamicModel {
    fn from(m: Model) -> Self {
        match m {
            Model::Complete => DynamicModel::Complete,
            Model::Simplified => DynamicModel::Simplified,
        }
    }
}

/// Arguments of `agile-wrist simulate`.
#[derive(Clone, Debug, Args)]
pub struct SimulateArgs {
    /// The torques: a CSV file with the columns t, tau_A, tau_B, tau_C (see above).
    #[arg(long, value_name = "FILE.csv")]
    pub torques: PathBuf,
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Robot parameters (TOML); the built-in Agile Wrist when omitted.
    #[arg(long, value_name = "FILE.toml")]
    pub robot: Option<PathBuf>,
    /// Largest time step, in seconds.
    #[arg(long, value_name = "S", default_value_t = agile_wrist::simulation::DEFAULT_DT, value_parser = parse_dt, allow_hyphen_values = true)]
    pub dt: f64,
    /// Initial attitude (unit quaternion, platform to T0 components; norms within 1e-6 of 1
    /// are renormalised) and angular velocity (rad/s, T0 components); the home pose at rest by default.
    #[arg(long, value_name = "qw,qx,qy,qz,wx,wy,wz", value_parser = parse_initial, allow_hyphen_values = true)]
    pub initial: Option<(UnitQuaternion<f64>, Vector3<f64>)>,
    /// The dynamic model.
    #[arg(long, value_enum, default_value_t = Model::Complete)]
    pub model: Model,
    /// Implementation of the model (`generated`: the example robot only).
    #[arg(long, value_enum, default_value_t = EngineArg::Reference)]
    pub engine: EngineArg,
}

/// Parses `--dt`: a positive finite number of seconds.
fn parse_dt(text: &str) -> Result<f64, String> {
    let [dt] = args::fixed::<1>(text, "--dt")?;
    if dt > 0.0 {
        Ok(dt)
    } else {
        Err(format!("the time step must be positive, got {dt} s"))
    }
}

/// Parses `--initial qw,qx,qy,qz,wx,wy,wz`.
fn parse_initial(text: &str) -> Result<(UnitQuaternion<f64>, Vector3<f64>), String> {
    let v = args::fixed::<7>(text, "--initial")?;
    let q = args::unit_quaternion([v[0], v[1], v[2], v[3]], "the attitude of --initial")?;
    Ok((q, Vector3::new(v[4], v[5], v[6])))
}

/// What [`run`] does.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulateConfig {
    /// The torque file.
    pub torques: PathBuf,
    /// Folder of the results; created if missing.
    pub out_dir: PathBuf,
    /// Largest time step `[s]`.
    pub dt: f64,
    /// Initial attitude (platform to T0 components) and angular velocity (T0, `[rad/s]`).
    pub initial: (UnitQuaternion<f64>, Vector3<f64>),
    /// The dynamic model simulated.
    pub model: DynamicModel,
    /// The implementation of the model.
    pub engine: EngineArg,
}

/// What [`run`] computed and wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulateOutput {
    /// Number of states written (steps + 1).
    pub states: usize,
    /// Number of torque samples read.
    pub torque_samples: usize,
    /// First and last time `[s]`.
    pub t_range: (f64, f64),
    /// The step used `[s]` (the span divided by the number of steps).
    pub step: f64,
    /// The files written.
    pub files: Vec<PathBuf>,
}

/// Why `simulate` failed.
#[derive(Debug, thiserror::Error)]
pub enum SimulateError {
    /// The engine cannot evaluate this robot.
    #[error(transparent)]
    Engine(#[from] EngineMismatch),
    /// The torque file cannot be read.
    #[error("cannot read the torque file {}: {source}", path.display())]
    Read {
        /// The torque file.
        path: PathBuf,
        /// What went wrong.
        source: std::io::Error,
    },
    /// The torque file is malformed.
    #[error("{}: {source}", path.display())]
    Parse {
        /// The torque file.
        path: PathBuf,
        /// Where and what.
        source: ParseError,
    },
    /// The output folder cannot take the results.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The plot could not be drawn.
    #[error("cannot draw {PLOT_FILE}: {0}")]
    Plot(PlotError),
    /// The simulation could not start (bad step, or the initial state cannot be evaluated);
    /// nothing was written.
    #[error("{message}; nothing was written")]
    NotStarted {
        /// What went wrong.
        message: String,
    },
    /// The simulation stopped early (singularity, out of the workspace); the states up to
    /// there were written.
    #[error(
        "{message}; the simulation stopped there: {} hold the {states} states computed from \
         t = {} s to t = {} s",
        files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>().join(" and "),
        t_range.0,
        t_range.1
    )]
    Stopped {
        /// Why it stopped.
        message: String,
        /// States written.
        states: usize,
        /// First and last time written `[s]`.
        t_range: (f64, f64),
        /// The files written.
        files: Vec<PathBuf>,
    },
}

/// Reads and checks the torque file as it streams by: the table of torques.
pub fn load_torques(path: &Path) -> Result<(TorqueTable, usize), SimulateError> {
    let read_error = |source| SimulateError::Read {
        path: path.to_path_buf(),
        source,
    };
    let file = File::open(path).map_err(read_error)?;
    let samples = torque_file::read(file).map_err(|error| match error {
        ReadError::Io(source) => read_error(source),
        ReadError::Parse(source) => SimulateError::Parse {
            path: path.to_path_buf(),
            source,
        },
    })?;
    let n = samples.len();
    let (t, tau) = samples.iter().map(|s| (s.t, s.tau)).unzip();
    // read() guarantees what new() checks: at least two finite, increasing samples.
    let table = TorqueTable::new(t, tau).map_err(|e| SimulateError::NotStarted {
        message: format!("{}: {e}", path.display()),
    })?;
    Ok((table, n))
}

/// One line of [`CSV_FILE`]: every number as `{:.16e}` (reads back to the same `f64`).
pub fn csv_row(sample: &Sample) -> String {
    let s = &sample.state;
    let q = s.attitude;
    // The representative with qw >= 0 (docs/model.md section 11).
    let sign = if q.w < 0.0 { -1.0 } else { 1.0 };
    let values = [
        s.t,
        sign * q.w,
        sign * q.i,
        sign * q.j,
        sign * q.k,
        s.w.x,
        s.w.y,
        s.w.z,
        sample.phi10[0],
        sample.phi10[1],
        sample.phi10[2],
    ];
    let mut line = String::with_capacity(values.len() * 25);
    for (j, value) in values.iter().enumerate() {
        if j > 0 {
            line.push(',');
        }
        let _ = write!(line, "{:.16e}", value + 0.0);
    }
    line.push('\n');
    line
}

/// The plot of the simulated states: actuated angles and angular velocity over time.
pub fn motion_plot(samples: &[Sample], title: &str) -> TimeSeriesPlot {
    let series = |name: &str, f: &dyn Fn(&Sample) -> [f64; 3], suffixes: [&str; 3]| {
        suffixes
            .iter()
            .enumerate()
            .map(|(k, s)| {
                (
                    format!("{name}{s}"),
                    samples.iter().map(|x| f(x)[k]).collect(),
                )
            })
            .collect::<Vec<(String, Vec<f64>)>>()
    };
    TimeSeriesPlot {
        title: title.to_string(),
        t: samples.iter().map(|s| s.state.t).collect(),
        panels: vec![
            Panel {
                caption: "Actuated angles".into(),
                y_label: "phi10 [rad]".into(),
                series: series("phi10_", &|s| s.phi10, ["A", "B", "C"]),
            },
            Panel {
                caption: "Angular velocity of the platform (T0 components)".into(),
                y_label: "w [rad/s]".into(),
                series: series("w", &|s| s.state.w.into(), ["x", "y", "z"]),
            },
        ],
    }
}

/// The states worth plotting, chosen as they stream by without knowing how many will come:
/// every `stride`-th state, the stride doubling (and every other kept state dropped) whenever
/// more than `2 PLOT_POINTS` are kept, and the last state. So between [`PLOT_POINTS`] and
/// `2 PLOT_POINTS + 1` evenly spaced states are kept (all of them for shorter simulations),
/// whatever the number of steps.
#[derive(Clone, Debug, Default)]
pub struct Thinning {
    stride: usize,
    seen: usize,
    kept: Vec<Sample>,
    last: Option<Sample>,
}

impl Thinning {
    /// No state yet.
    pub fn new() -> Self {
        Self {
            stride: 1,
            ..Self::default()
        }
    }

    /// Adds the next state (in time order).
    pub fn push(&mut self, sample: &Sample) {
        if self.seen.is_multiple_of(self.stride) {
            self.kept.push(*sample);
            if self.kept.len() > 2 * PLOT_POINTS {
                let mut index = 0;
                self.kept.retain(|_| {
                    index += 1;
                    index % 2 == 1
                });
                self.stride *= 2;
            }
        }
        self.seen += 1;
        self.last = Some(*sample);
    }

    /// The kept states, in time order, the last state included.
    pub fn finish(mut self) -> Vec<Sample> {
        if let Some(last) = self.last {
            if self.kept.last().map(|s| s.state.t) != Some(last.state.t) {
                self.kept.push(last);
            }
        }
        self.kept
    }
}

/// Streams the states of a simulation into the staged [`CSV_FILE`] (row by row, through a
/// buffer) and keeps the few that are plotted: memory stays bounded whatever the number of
/// steps.
struct MotionWriter {
    table: StagedTable,
    plot: Thinning,
    states: usize,
    t_range: (f64, f64),
}

impl MotionWriter {
    fn new(staging: &mut Staging) -> Result<Self, OutputError> {
        Ok(Self {
            table: staging.table(0, CSV_HEADER)?,
            plot: Thinning::new(),
            states: 0,
            t_range: (0.0, 0.0),
        })
    }

    fn push(&mut self, sample: &Sample) -> Result<(), OutputError> {
        self.table.write_line(&csv_row(sample))?;
        self.plot.push(sample);
        if self.states == 0 {
            self.t_range.0 = sample.state.t;
        }
        self.t_range.1 = sample.state.t;
        self.states += 1;
        Ok(())
    }

    /// Flushes the table, draws the plot and moves both into place.
    fn finish(self, mut staging: Staging, title: &str) -> Result<Vec<PathBuf>, SimulateError> {
        self.table.finish()?;
        let samples = self.plot.finish();
        let svg = if samples.len() >= 2 {
            plot::time_series_svg(&motion_plot(&samples, title)).map_err(SimulateError::Plot)?
        } else {
            // A single state (stopped at the first step): an empty figure says so.
            empty_plot(title)
        };
        staging.write_all(1, svg.as_bytes())?;
        Ok(staging.commit()?)
    }
}

/// A minimal SVG document saying that there is nothing to plot.
fn empty_plot(title: &str) -> String {
    format!(
        "<svg width=\"960\" height=\"200\" xmlns=\"http://www.w3.org/2000/svg\">\
         <rect width=\"960\" height=\"200\" fill=\"white\"/>\
         <text x=\"480\" y=\"100\" text-anchor=\"middle\" font-family=\"sans-serif\" \
         font-size=\"20\">{title}: only the initial state, nothing to plot</text></svg>\n"
    )
}

/// Simulates the wrist under the torques of `config.torques` and writes [`CSV_FILE`] and
/// [`PLOT_FILE`] into `config.out_dir` (see the module documentation).
pub fn run(params: &RobotParams, config: &SimulateConfig) -> Result<SimulateOutput, SimulateError> {
    let engine = config.engine.engine(params)?;
    let (mut table, torque_samples) = load_torques(&config.torques)?;
    let staging = Staging::prepare(&config.out_dir, &[CSV_FILE, PLOT_FILE])?;
    let (t0, t1) = table.range();
    let initial = State {
        t: t0,
        attitude: config.initial.0,
        w: config.initial.1,
    };
    let name = config
        .torques
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| config.torques.display().to_string());
    let title = format!(
        "Simulated motion under {name} ({} model)",
        model_name(config.model)
    );
    let mut staging = staging;
    let mut writer = MotionWriter::new(&mut staging)?;
    let outcome = simulate_each(
        &*engine,
        config.model,
        initial,
        t1,
        config.dt,
        &mut table,
        |sample| writer.push(sample),
    )?;
    match outcome {
        Ok(()) => {
            let states = writer.states;
            let files = writer.finish(staging, &title)?;
            Ok(SimulateOutput {
                states,
                torque_samples,
                t_range: (t0, t1),
                step: (t1 - t0) / (states - 1) as f64,
                files,
            })
        }
        // Dropping the staging removes the table's header: nothing is written.
        Err(error) if writer.states == 0 => Err(SimulateError::NotStarted {
            message: error.to_string(),
        }),
        Err(error) => {
            let (states, t_range) = (writer.states, writer.t_range);
            let files = writer.finish(staging, &title)?;
            Err(SimulateError::Stopped {
                message: error.to_string(),
                states,
                t_range,
                files,
            })
        }
    }
}

/// `complete` or `simplified`.
pub fn model_name(model: DynamicModel) -> &'static str {
    match model {
        DynamicModel::Complete => "complete",
        DynamicModel::Simplified => "simplified",
    }
}

/// `agile-wrist simulate`: loads the robot, runs [`run`] and prints the [`report`].
pub fn execute(args: &SimulateArgs, stdout: &mut impl io::Write) -> Result<(), CliError> {
    let (params, robot) = load_robot(args.robot.as_deref())?;
    let config = SimulateConfig {
        torques: args.torques.clone(),
        out_dir: args.out.clone(),
        dt: args.dt,
        initial: args
            .initial
            .unwrap_or((UnitQuaternion::identity(), Vector3::zeros())),
        model: args.model.into(),
        engine: args.engine,
    };
    let output = run(&params, &config)?;
    write_stdout(stdout, &report(&params, &robot, &config, &output))
}

/// The text printed after a successful `simulate` run.
pub fn report(
    params: &RobotParams,
    robot: &str,
    config: &SimulateConfig,
    output: &SimulateOutput,
) -> String {
    let (t0, t1) = output.t_range;
    let mut text = format!(
        "Simulated robot \"{}\" ({robot}), {} model ({} engine), under the torques of {} ({} samples, \
         interpolated linearly): {} states from t = {t0} s to t = {t1} s, step {} s \
         (RKMK4, order 4)\n",
        params.name,
        model_name(config.model),
        config.engine.name(),
        config.torques.display(),
        output.torque_samples,
        output.states,
        output.step,
    );
    text.push_str(&wrote_lines(&output.files));
    text
}

impl From<SimulateError> for CliError {
    fn from(error: SimulateError) -> Self {
        CliError::command(error)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_at(t: f64) -> Sample {
        Sample {
            state: State::home(t),
            phi10: [t; 3],
            omega10: Vector3::zeros(),
            work: 0.0,
        }
    }

    #[test]
    fn thinning_keeps_evenly_spaced_states_and_the_last_whatever_their_number() {
        for n in [
            1,
            2,
            PLOT_POINTS,
            2 * PLOT_POINTS + 1,
            2 * PLOT_POINTS + 2,
            1_000_003,
        ] {
            let mut thinning = Thinning::new();
            for j in 0..n {
                thinning.push(&sample_at(j as f64));
            }
            let kept = thinning.finish();
            let t: Vec<f64> = kept.iter().map(|s| s.state.t).collect();
            if n <= 2 * PLOT_POINTS {
                assert_eq!(t.len(), n, "all {n} kept");
            } else {
                assert!(
                    (PLOT_POINTS..=2 * PLOT_POINTS + 2).contains(&t.len()),
                    "{n}: {} kept",
                    t.len()
                );
            }
            assert_eq!(t[0], 0.0);
            assert_eq!(t[t.len() - 1], (n - 1) as f64, "the last state is kept");
            // Evenly spaced but for the last.
            let stride = if t.len() > 2 { t[1] - t[0] } else { 1.0 };
            for pair in t[..t.len() - 1].windows(2) {
                assert_eq!(pair[1] - pair[0], stride, "{n} states");
            }
        }
    }

    #[test]
    fn rows_have_the_header_s_columns_and_qw_non_negative() {
        let sample = Sample {
            state: State {
                t: 0.5,
                attitude: UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
                    -0.6, 0.0, 0.0, 0.8,
                )),
                w: Vector3::new(1.0, 2.0, 3.0),
            },
            phi10: [0.1, 0.2, 0.3],
            omega10: Vector3::zeros(),
            work: 0.0,
        };
        let row = csv_row(&sample);
        let values: Vec<f64> = row
            .trim_end()
            .split(',')
            .map(|f| f.parse().expect("number"))
            .collect();
        assert_eq!(values.len(), CSV_HEADER.split(',').count());
        assert_eq!(values[..5], [0.5, 0.6, 0.0, 0.0, -0.8]);
        assert_eq!(values[8..], [0.1, 0.2, 0.3]);
        assert!(!row.contains("-0e0"), "{row}");
    }
}

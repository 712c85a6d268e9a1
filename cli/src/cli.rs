//! The command-line program `agile-wrist`: argument parsing and the report on stdout.
//!
//! `main` only parses the arguments, calls [`run`] and turns a [`CliError`] into a message on
//! stderr and exit code 1. Reports go to stdout, except where stdout carries data (`codegen
//! --out -`): the status line then goes to stderr.

use std::io;
use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand};
use nalgebra::{UnitQuaternion, Vector3};

use agile_wrist::{DynamicModel, RobotParams};
use agile_wrist_codegen::{
    ensure_file_contents, entry_points, generate, generate_c, Atan2, COptions, CPrefix, FileError,
    FileStatus, MathBackend, OpCounts, Options, Precision, PrefixError, Update,
};
use agile_wrist_params::ParamsError;

use crate::args;
use crate::example::{self, EngineArg, ExampleConfig, ExampleError, ExampleOutput};
use crate::fk::{self, FkError};
use crate::output::{OutputError, Staging};
use crate::simulate::{self, SimulateConfig, SimulateError, SimulateOutput};
use crate::torques::{self, TorquesConfig, TorquesError, TorquesOutput};
use crate::workspace::{self, WorkspaceConfig, WorkspaceError, WorkspaceOutput};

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
    Example(ExampleArgs),
    /// Torques and powers of the actuators along your own motion: reads a CSV file of sampled
    /// attitudes, writes torques.csv (the columns of example.csv), torques.svg and powers.svg
    /// into the output folder and prints the summary (the full story in [`TORQUES_HELP`]).
    #[command(long_about = TORQUES_HELP)]
    Torques(TorquesArgs),
    /// Generate straight-line Rust (what `agile-wrist-codegen` does from build.rs) or C99
    /// (`--lang c`: `DIR/<prefix>model.h` and `DIR/<prefix>model.c`) for a robot.
    Codegen(CodegenArgs),
    /// Print the operation counts of every generated entry point for a robot.
    Ops(OpsArgs),
    /// Direct kinematics: print every assembly mode of the platform for the actuated angles,
    /// one line `qw,qx,qy,qz,residual` each, nearest first (the full story in [`FK_HELP`]).
    #[command(long_about = FK_HELP)]
    Fk(FkArgs),
    /// Simulate the wrist under motor torques given over time: reads a CSV file t,tau_A,
    /// tau_B,tau_C, writes motion.csv and motion.svg (the full story in [`SIMULATE_HELP`]).
    #[command(long_about = SIMULATE_HELP)]
    Simulate(SimulateArgs),
    /// Map the orientation workspace in tilt-and-torsion coordinates, coloured by the inverse
    /// condition number of K: workspace.csv and one polar SVG map per torsion (the full story
    /// in [`WORKSPACE_HELP`]).
    #[command(long_about = WORKSPACE_HELP)]
    Workspace(WorkspaceArgs),
    /// Design a periodic excitation trajectory for identification: excitation.csv (the
    /// `torques --motion` format at 1 kHz, with the actuated angles), excitation.svg and the
    /// condition number reached.
    Excite(crate::excite::ExciteArgs),
}

/// The long help of `agile-wrist workspace`.
pub const WORKSPACE_HELP: &str = "\
    Map the orientation workspace in Bonev's tilt-and-torsion coordinates (docs/model.md \
    section 11): the attitude Rz(azimuth) Ry(tilt) Rz(torsion - azimuth), azimuth 0 to 360 deg \
    (4 N steps), tilt 0 to --max-tilt (N steps, both ends), for each torsion.\n\n\
    At each point the reference kinematics decides: regular points get the inverse condition \
    number of K, sigma_min / sigma_max from the singular values (1 = isotropic, 0 = parallel \
    singularity), and det K; leg and parallel singularities (the engines' tolerances) and \
    unreachable points are marked.\n\n\
    workspace.csv has the columns azimuth_deg,tilt_deg,torsion_deg,reachable,inv_cond,det_k: \
    reachable is 1 or 0; at a singular point inv_cond is 0 (its limit there) and det_k empty; \
    at an unreachable point both are empty. workspace_torsion_{T}.svg is a polar map per \
    torsion T: tilt as the radius, azimuth as the angle (0 along x0, counter-clockwise seen \
    from above), colour bar for inv_cond, red for singular and grey for unreachable points.";

/// Arguments of `agile-wrist workspace`.
#[derive(Clone, Debug, Args)]
pub struct WorkspaceArgs {
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Robot parameters (TOML); the built-in Agile Wrist when omitted.
    #[arg(long, value_name = "FILE.toml")]
    pub robot: Option<PathBuf>,
    /// Torsions in degrees, comma-separated: one map each.
    #[arg(long, value_name = "DEG,...", default_value = "0", value_parser = parse_torsions, allow_hyphen_values = true)]
    pub torsion: Torsions,
    /// Number of tilt steps from 0 to --max-tilt (the azimuth gets 4 times as many), 2 to 360.
    #[arg(long, value_name = "N", default_value_t = workspace::DEFAULT_RESOLUTION, value_parser = parse_resolution)]
    pub resolution: usize,
    /// Largest tilt in degrees, above 0 and at most 180.
    #[arg(long, value_name = "DEG", default_value_t = workspace::DEFAULT_MAX_TILT, value_parser = parse_max_tilt, allow_hyphen_values = true)]
    pub max_tilt: f64,
    /// Implementation of the model (`generated`: the example robot only).
    #[arg(long, value_enum, default_value_t = EngineArg::Reference)]
    pub engine: EngineArg,
}

/// The torsions of `--torsion`, in degrees.
#[derive(Clone, Debug, PartialEq)]
pub struct Torsions(pub Vec<f64>);

fn parse_torsions(text: &str) -> Result<Torsions, String> {
    let values = args::numbers(text, "--torsion")?;
    if let Some(bad) = values.iter().find(|t| t.abs() > 360.0) {
        return Err(format!(
            "torsions are in degrees, within [-360, 360]; got {bad}"
        ));
    }
    Ok(Torsions(values))
}

fn parse_resolution(text: &str) -> Result<usize, String> {
    let n: i128 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a whole number"))?;
    if (2..=workspace::MAX_RESOLUTION as i128).contains(&n) {
        Ok(n as usize)
    } else {
        Err(format!(
            "the resolution must be from 2 to {}, got {n}",
            workspace::MAX_RESOLUTION
        ))
    }
}

fn parse_max_tilt(text: &str) -> Result<f64, String> {
    let [t] = args::fixed::<1>(text, "--max-tilt")?;
    if t > 0.0 && t <= 180.0 {
        Ok(t)
    } else {
        Err(format!(
            "the largest tilt must be above 0 and at most 180 deg, got {t}"
        ))
    }
}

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

/// The long help of `agile-wrist fk`.
pub const FK_HELP: &str = "\
    Direct kinematics: every assembly mode of the platform for the three actuated angles, \
    from the reference implementation (docs/model.md section 11).\n\n\
    Each assembly is printed on one line as qw,qx,qy,qz,residual: the platform attitude as a \
    unit quaternion in nalgebra's sense (platform to T0 components, R = a_P0 is the transpose \
    of its rotation matrix, as in the motion file of `torques`), with qw >= 0, and the closure \
    residual max |z2 . z3 - cos(gamma)| over the legs. The lines are sorted by the rotation \
    angle to --near, or to the home pose (R = I) without it. Numbers are written so that they \
    read back to the same f64.\n\n\
    When the legs cannot close (no real solution), nothing is printed on stdout, the error \
    says so on stderr and the exit code is 1.";

/// Arguments of `agile-wrist fk`.
#[derive(Clone, Debug, Args)]
pub struct FkArgs {
    /// The actuated angles phi10 of legs A, B, C in rad, comma-separated.
    #[arg(long, value_name = "A,B,C", value_parser = args::parse_phi10, allow_hyphen_values = true)]
    pub phi10: [f64; 3],
    /// Robot parameters (TOML); the built-in Agile Wrist when omitted.
    #[arg(long, value_name = "FILE.toml")]
    pub robot: Option<PathBuf>,
    /// Sort the assemblies by their rotation angle to this attitude (a unit quaternion,
    /// platform to T0 components; norms within 1e-6 of 1 are renormalised).
    #[arg(long, value_name = "qw,qx,qy,qz", value_parser = args::parse_near, allow_hyphen_values = true)]
    pub near: Option<UnitQuaternion<f64>>,
    /// Implementation of the model: `reference` finds every assembly; `generated` (the
    /// example robot only) tracks the one nearest to --near (the home pose without it).
    #[arg(long, value_enum, default_value_t = EngineArg::Reference)]
    pub engine: EngineArg,
}

/// The long help of `agile-wrist torques`: the motion file and how missing rates are
/// derived (see [`crate::motion_file`] and [`crate::sampled`]).
pub const TORQUES_HELP: &str = "\
    Torques and powers of the actuators along your own motion: reads a CSV file of sampled \
    attitudes, writes torques.csv (the columns of example.csv), torques.svg and powers.svg \
    into the output folder and prints the summary.\n\n\
    The motion file's first line names the columns, in any order: t [s] (strictly \
    increasing); qw,qx,qy,qz, the platform attitude as a unit quaternion in nalgebra's sense \
    (platform to T0 components; R = a_P0 is the transpose of its rotation matrix; norms \
    within 1e-6 of 1 are renormalised, others refused); optionally wx,wy,wz, the angular \
    velocity [rad/s], and ex,ey,ez, the angular acceleration [rad/s^2], both in T0 \
    components, each group complete or absent. Other columns are an error. Every further \
    non-blank line is one sample.\n\n\
    Without wx,wy,wz and ex,ey,ez, they are derived from the samples: at each sample the \
    neighbouring attitudes are taken relative to it and log-mapped to rotation vectors, w is \
    their three-point derivative and e their four-point second derivative on the actual \
    (possibly irregular) sample times, one-sided at the ends. Both errors are O(h^2) in the \
    time step h, and both are exact for a uniform rotation about a fixed axis. This needs at \
    least 3 samples (4 for e), and at most pi/2 rad of rotation within one stencil. With \
    wx,wy,wz but no ex,ey,ez, e is the three-point derivative of the given w (O(h^2), at \
    least 3 samples).\n\n\
    Errors name the line and column (1-based, as a text editor shows them) or the instant \
    and the leg, and leave the previous results in the folder intact.";

/// Where the generated code takes `sqrt` and `atan2` from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Math {
    /// `f64::sqrt`, `f64::atan2` (the crate uses std).
    Std,
    /// `libm::sqrt`, `libm::atan2` (a no_std crate depending on libm).
    Libm,
    /// std with the crate's `std` feature, libm without (as `agile-wrist-generated`).
    StdFeature,
}

impl From<Math> for MathBackend {
    fn from(m: Math) -> Self {
        match m {
            Math::Std => MathBackend::Std,
            Math::Libm => MathBackend::Libm,
            Math::StdFeature => MathBackend::StdFeature,
        }
    }
}

/// The language of the generated code.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Lang {
    /// One Rust file (a module body).
    Rust,
    /// A C99 header and source: `<prefix>model.h`, `<prefix>model.c`.
    C,
}

/// The floating-point type of the generated code.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PrecisionArg {
    /// `f64` / `double`.
    F64,
    /// `f32` / `float` (constants rounded once from f64 at generation).
    F32,
}

impl From<PrecisionArg> for Precision {
    fn from(p: PrecisionArg) -> Self {
        match p {
            PrecisionArg::F64 => Precision::F64,
            PrecisionArg::F32 => Precision::F32,
        }
    }
}

/// Which `atan2` the generated angles use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Atan2Arg {
    /// The generator's branch-free polynomial: the same instructions for every input, at most
    /// 2 ulp from the platform's (docs/model.md section 13).
    BranchFree,
    /// The platform's `atan2` (std, libm or `<math.h>`): correctly rounded on glibc, with a
    /// cost that depends on the argument.
    Platform,
}

impl From<Atan2Arg> for Atan2 {
    fn from(a: Atan2Arg) -> Self {
        match a {
            Atan2Arg::BranchFree => Atan2::BranchFree,
            Atan2Arg::Platform => Atan2::Platform,
        }
    }
}

/// Arguments of `agile-wrist codegen`.
#[derive(Clone, Debug, Args)]
pub struct CodegenArgs {
    /// Robot parameters (TOML); the built-in Agile Wrist when omitted.
    #[arg(long, value_name = "FILE.toml")]
    pub robot: Option<PathBuf>,
    /// The Rust file to write (rewritten only when its content changes; a link to a file
    /// replaces the file and keeps the link), or `-` for stdout (then only the code goes to
    /// stdout, the status line to stderr; likewise for a device, a pipe or a descriptor link
    /// such as `/dev/stdout`, which are written in place, never replaced); with `--lang c`, the
    /// folder that receives `<prefix>model.h` and `<prefix>model.c` (created if missing).
    #[arg(long, value_name = "FILE.rs|DIR")]
    pub out: PathBuf,
    /// Where `sqrt` and `atan2` come from (Rust only).
    #[arg(long, value_enum, default_value_t = Math::Std)]
    pub math: Math,
    /// The language of the code.
    #[arg(long, value_enum, default_value_t = Lang::Rust)]
    pub lang: Lang,
    /// The floating-point type of every number.
    #[arg(long, value_enum, default_value_t = PrecisionArg::F64)]
    pub precision: PrecisionArg,
    /// Which `atan2` the angles use.
    #[arg(long, value_enum, default_value_t = Atan2Arg::BranchFree)]
    pub atan2: Atan2Arg,
    /// Start of every public C name (`--lang c` only; default `awm_`, so that the code
    /// coexists with the C ABI of `capi/`, whose names start with `aw_`): the start of a C
    /// identifier, at most 36 bytes, that makes no name C reserves (no leading `_`, no `is`,
    /// `to`, `str`, `mem` and a lowercase letter, no include guard `E...` or `SIG...`, ...).
    #[arg(long, value_name = "PREFIX")]
    pub prefix: Option<String>,
    /// Also emit the batch forms of every entry point (modules `batch`, `batch_sse2`,
    /// `batch_avx`: several states per instruction; Rust only).
    #[arg(long)]
    pub batch: bool,
}

/// Arguments of `agile-wrist ops`.
#[derive(Clone, Debug, Args)]
pub struct OpsArgs {
    /// Robot parameters (TOML); the built-in Agile Wrist when omitted.
    #[arg(long, value_name = "FILE.toml")]
    pub robot: Option<PathBuf>,
}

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

/// Arguments of `agile-wrist torques`.
#[derive(Clone, Debug, Args)]
pub struct TorquesArgs {
    /// The motion: a CSV file with the columns t, qw, qx, qy, qz and optionally wx, wy, wz
    /// and ex, ey, ez (see above).
    #[arg(long, value_name = "FILE.csv")]
    pub motion: PathBuf,
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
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

/// Why a command failed; the message names the problem and, where there is one, the file.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The robot file could not be read, parsed or validated.
    #[error("{}", robot_message(path, source))]
    Robot {
        /// The robot file given with `--robot`.
        path: PathBuf,
        /// What was wrong with it.
        source: ParamsError,
    },
    /// The example failed (model error at some instant, or writing the results).
    #[error(transparent)]
    Example(#[from] ExampleError),
    /// `torques` failed (the motion file, a model error at some instant, or the results).
    #[error(transparent)]
    Torques(#[from] TorquesError),
    /// The file given with `--out` (generated code) could not be written.
    #[error(transparent)]
    Write(#[from] FileError),
    /// `fk` found no assembly, or the direct kinematics failed.
    #[error(transparent)]
    Fk(#[from] FkError),
    /// `simulate` failed or stopped early (the message says what was written).
    #[error(transparent)]
    Simulate(#[from] SimulateError),
    /// `workspace` failed.
    #[error(transparent)]
    Workspace(#[from] WorkspaceError),
    /// `excite` failed.
    #[error(transparent)]
    Excite(#[from] crate::excite::ExciteError),
    /// The report could not be written to stdout.
    #[error("cannot write to stdout: {0}")]
    Stdout(#[source] io::Error),
    /// The status line could not be written to stderr.
    #[error("cannot write to stderr: {0}")]
    Stderr(#[source] io::Error),
    /// The generator refused the robot (parameters that did not come from the loader).
    #[error("cannot generate code: invalid robot parameters: {0}")]
    Generate(#[source] ParamsError),
    /// Options that do not go together.
    #[error("{0}")]
    Usage(String),
    /// `--prefix` is not the start of a C identifier.
    #[error(transparent)]
    Prefix(#[from] PrefixError),
    /// The folder of `--lang c --out DIR` cannot take the header and source (not a folder,
    /// an output name taken by a folder, not writable, ...); nothing was changed.
    #[error(transparent)]
    Output(#[from] OutputError),
}

fn robot_message(path: &std::path::Path, source: &ParamsError) -> String {
    match source {
        // The IO message already names the file.
        ParamsError::Io { .. } => format!("cannot read the robot file {source}"),
        _ => format!("invalid robot file {}: {source}", path.display()),
    }
}

/// Runs the command `cli`, writing the report to `stdout` (or `stderr` when stdout carries
/// the data).
pub fn run(
    cli: &Cli,
    stdout: &mut impl io::Write,
    stderr: &mut impl io::Write,
) -> Result<(), CliError> {
    match &cli.command {
        Command::Example(args) => run_example(args, stdout),
        Command::Torques(args) => run_torques(args, stdout),
        Command::Codegen(args) => run_codegen(args, stdout, stderr),
        Command::Ops(args) => run_ops(args, stdout),
        Command::Fk(args) => run_fk(args, stdout),
        Command::Simulate(args) => run_simulate(args, stdout),
        Command::Workspace(args) => run_workspace(args, stdout),
        Command::Excite(args) => {
            let (params, robot) = load_robot(args.robot.as_deref())?;
            let spec = args.spec();
            let (excitation, files) = crate::excite::run(&params, &spec, &args.out)?;
            let text = crate::excite::summary(&robot, &spec, &excitation, &files);
            write_stdout(stdout, &text)
        }
    }
}

/// The robot of `--robot`, or the built-in Agile Wrist, with a description for reports.
fn load_robot(path: Option<&Path>) -> Result<(RobotParams, String), CliError> {
    match path {
        Some(path) => {
            let params = RobotParams::load(path).map_err(|source| CliError::Robot {
                path: path.to_path_buf(),
                source,
            })?;
            Ok((params, path.display().to_string()))
        }
        None => Ok((RobotParams::agile_wrist(), "built-in".to_string())),
    }
}

fn write_stdout(stdout: &mut impl io::Write, text: &str) -> Result<(), CliError> {
    stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
        .map_err(CliError::Stdout)
}

/// `agile-wrist codegen`: generates code for the robot and writes it when it changed; with
/// `--out -`, writes it to `stdout` and the status line to `stderr`.
pub fn run_codegen(
    args: &CodegenArgs,
    stdout: &mut impl io::Write,
    stderr: &mut impl io::Write,
) -> Result<(), CliError> {
    if args.lang == Lang::C {
        return run_codegen_c(args, stdout);
    }
    if args.prefix.is_some() {
        return Err(CliError::Usage(
            "--prefix names C functions and types; use it with --lang c".into(),
        ));
    }
    let (params, _) = load_robot(args.robot.as_deref())?;
    let code = generate(
        &params,
        &Options {
            math: args.math.into(),
            precision: args.precision.into(),
            atan2: args.atan2.into(),
            batch: args.batch,
        },
    )
    .map_err(CliError::Generate)?;
    if args.out.as_os_str() == "-" {
        write_stdout(stdout, &code)?;
        let status = format!(
            "wrote the code to stdout ({} lines, robot \"{}\")\n",
            code.lines().count(),
            params.name
        );
        return stderr
            .write_all(status.as_bytes())
            .and_then(|()| stderr.flush())
            .map_err(CliError::Stderr);
    }
    let status = ensure_file_contents(&args.out, &code, Update::Write)?;
    let line = format!(
        "{} {} ({} lines, robot \"{}\")\n",
        verb(status),
        args.out.display(),
        code.lines().count(),
        params.name
    );
    if status == FileStatus::Streamed {
        // The stream may be this process's own stdout (`--out /dev/stdout > robot.rs`): the
        // status line must not land in the code.
        return stderr
            .write_all(line.as_bytes())
            .and_then(|()| stderr.flush())
            .map_err(CliError::Stderr);
    }
    write_stdout(stdout, &line)
}

/// The verb of a status line.
fn verb(status: FileStatus) -> &'static str {
    match status {
        FileStatus::Unchanged => "unchanged",
        FileStatus::Written | FileStatus::Streamed => "wrote",
    }
}

/// `agile-wrist codegen --lang c`: writes `<prefix>model.h` and `<prefix>model.c` into the
/// `--out` folder (each only when it changed), together: both are staged in temporary files
/// and replaced at the end ([`Staging`]), so an error (a folder named `aw_model.c`, a full
/// disk, `--out` not a folder) leaves both files as they were, never a header and a source
/// of different precisions or prefixes.
fn run_codegen_c(args: &CodegenArgs, stdout: &mut impl io::Write) -> Result<(), CliError> {
    if args.batch {
        return Err(CliError::Usage(
            "--batch emits Rust batch forms; the C backend has none".into(),
        ));
    }
    if args.math != Math::Std {
        return Err(CliError::Usage(
            "--math chooses Rust's math functions; C code uses <math.h>".into(),
        ));
    }
    if args.out.as_os_str() == "-" {
        return Err(CliError::Usage(
            "--lang c writes two files (header and source): give a folder with --out DIR".into(),
        ));
    }
    let options = COptions {
        precision: args.precision.into(),
        atan2: args.atan2.into(),
        prefix: CPrefix::new(args.prefix.as_deref().unwrap_or(CPrefix::DEFAULT))?,
    };
    let (params, _) = load_robot(args.robot.as_deref())?;
    let (header, source) = generate_c(&params, &options).map_err(CliError::Generate)?;
    let outputs = [
        (options.header_name(), &header),
        (options.source_name(), &source),
    ];
    // A file that already holds its new text is left alone (nothing downstream rebuilds);
    // anything unreadable counts as changed, and Staging says what is wrong with it.
    let unchanged = outputs.clone().map(|(name, text)| {
        std::fs::read(args.out.join(name)).is_ok_and(|old| old == text.as_bytes())
    });
    let changed: Vec<&str> = outputs
        .iter()
        .zip(unchanged)
        .filter(|(_, same)| !same)
        .map(|((name, _), _)| name.as_str())
        .collect();
    if !changed.is_empty() {
        let mut staging = Staging::prepare(&args.out, &changed)?;
        let texts = outputs.iter().zip(unchanged).filter(|(_, same)| !same);
        for (index, ((_, text), _)) in texts.enumerate() {
            staging.write_all(index, text.as_bytes())?;
        }
        staging.commit()?;
    }
    let mut report = String::new();
    for ((name, text), same) in outputs.iter().zip(unchanged) {
        report.push_str(&format!(
            "{} {} ({} lines, robot \"{}\")\n",
            if same { "unchanged" } else { "wrote" },
            args.out.join(name).display(),
            text.lines().count(),
            params.name
        ));
    }
    write_stdout(stdout, &report)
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
pub fn run_ops(args: &OpsArgs, stdout: &mut impl io::Write) -> Result<(), CliError> {
    let (params, _) = load_robot(args.robot.as_deref())?;
    let table = ops_table(&params).map_err(CliError::Generate)?;
    write_stdout(stdout, &table)
}

/// `agile-wrist fk`: prints every assembly mode (see [`FK_HELP`]).
pub fn run_fk(args: &FkArgs, stdout: &mut impl io::Write) -> Result<(), CliError> {
    let (params, _) = load_robot(args.robot.as_deref())?;
    let found = fk::find(args.engine, &params, args.phi10, args.near.as_ref())?;
    write_stdout(stdout, &fk::format_assemblies(&found))
}

/// `agile-wrist simulate`: loads the robot, runs [`simulate::run`] and prints the report.
pub fn run_simulate(args: &SimulateArgs, stdout: &mut impl io::Write) -> Result<(), CliError> {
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
    let output = simulate::run(&params, &config)?;
    write_stdout(stdout, &simulate_report(&params, &robot, &config, &output))
}

/// The text printed after a successful `simulate` run.
pub fn simulate_report(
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
        simulate::model_name(config.model),
        config.engine.name(),
        config.torques.display(),
        output.torque_samples,
        output.states,
        output.step,
    );
    for file in &output.files {
        text.push_str(&format!("wrote {}\n", file.display()));
    }
    text
}

/// `agile-wrist workspace`: maps the workspace and prints a summary per torsion.
pub fn run_workspace(args: &WorkspaceArgs, stdout: &mut impl io::Write) -> Result<(), CliError> {
    let (params, robot) = load_robot(args.robot.as_deref())?;
    let config = WorkspaceConfig {
        out_dir: args.out.clone(),
        torsions: args.torsion.0.clone(),
        max_tilt: args.max_tilt,
        resolution: args.resolution,
        engine: args.engine,
    };
    let output = workspace::run(&params, &config)?;
    write_stdout(stdout, &workspace_report(&params, &robot, &config, &output))
}

/// The text printed after a successful `workspace` run.
pub fn workspace_report(
    params: &RobotParams,
    robot: &str,
    config: &WorkspaceConfig,
    output: &WorkspaceOutput,
) -> String {
    let mut text = format!(
        "Workspace of robot \"{}\" ({robot}), {} engine: tilt 0 to {} deg in {} steps, azimuth 0 to 360 \
         deg in {} steps, {} points per torsion\n",
        params.name,
        config.engine.name(),
        config.max_tilt,
        config.resolution,
        4 * config.resolution,
        output.points
    );
    for (torsion, reachable, singular, lo, hi) in &output.summary {
        let range = if lo <= hi {
            format!("inverse condition number {lo:.3} to {hi:.3}")
        } else {
            "no regular point".to_string()
        };
        text.push_str(&format!(
            "torsion {torsion} deg: {reachable} reachable ({singular} singular), {} unreachable; \
             {range}\n",
            output.points - reachable
        ));
    }
    for file in &output.files {
        text.push_str(&format!("wrote {}\n", file.display()));
    }
    text
}

/// `agile-wrist example`: loads the robot, runs [`example::run`] and prints the report.
pub fn run_example(args: &ExampleArgs, stdout: &mut impl io::Write) -> Result<(), CliError> {
    let (params, robot) = load_robot(args.robot.as_deref())?;
    let config = ExampleConfig {
        out_dir: args.out.clone(),
        steps: args.steps,
        engine: args.engine,
    };
    let output = example::run(&params, &config)?;
    write_stdout(stdout, &report(&params, &robot, &config, &output))
}

/// `agile-wrist torques`: loads the robot, runs [`torques::run`] and prints the report.
pub fn run_torques(args: &TorquesArgs, stdout: &mut impl io::Write) -> Result<(), CliError> {
    let (params, robot) = load_robot(args.robot.as_deref())?;
    let config = TorquesConfig {
        motion: args.motion.clone(),
        out_dir: args.out.clone(),
        engine: args.engine,
    };
    let output = torques::run(&params, &config)?;
    write_stdout(stdout, &torques_report(&params, &robot, &config, &output))
}

/// The text printed after a successful `torques` run: what was run, whether the rates were
/// derived, the summary table and the files written.
pub fn torques_report(
    params: &RobotParams,
    robot: &str,
    config: &TorquesConfig,
    output: &TorquesOutput,
) -> String {
    let results = &output.output;
    let (t0, t1) = results.t_range;
    let mut text = format!(
        "Motion {}: robot \"{}\" ({robot}), {} engine, {} instants from t = {t0} s to t = {t1} s\n",
        config.motion.display(),
        params.name,
        config.engine.name(),
        results.instants,
    );
    let how = "from the sampled attitudes (log-mapped relative rotations, three- and \
               four-point formulas on the sample times, error O(h^2))";
    text.push_str(&match (output.derived.w, output.derived.e) {
        (true, true) => format!("angular velocity w and acceleration e derived {how}\n"),
        (false, true) => "angular velocity w read from the file; acceleration e derived from \
                          it (three-point formula, error O(h^2))\n"
            .to_string(),
        (true, false) => {
            format!("angular velocity w derived {how}; acceleration e read from the file\n")
        }
        (false, false) => "angular velocity w and acceleration e read from the file\n".to_string(),
    });
    text.push('\n');
    text.push_str(&example::format_summary(&results.summary));
    text.push('\n');
    for file in &results.files {
        text.push_str(&format!("wrote {}\n", file.display()));
    }
    text
}

/// The text printed after a successful example run: what was run, the summary table and the
/// files written.
pub fn report(
    params: &RobotParams,
    robot: &str,
    config: &ExampleConfig,
    output: &ExampleOutput,
) -> String {
    let (t0, t1) = output.t_range;
    let mut text = format!(
        "Example motion (docs/model.md section 8): robot \"{}\" ({robot}), {} engine, \
         {} instants from t = {t0} s to t = {t1} s\n\n",
        params.name,
        config.engine.name(),
        output.instants,
    );
    text.push_str(&example::format_summary(&output.summary));
    text.push('\n');
    for file in &output.files {
        text.push_str(&format!("wrote {}\n", file.display()));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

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

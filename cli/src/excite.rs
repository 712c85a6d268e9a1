//! `agile-wrist excite`: designs a periodic excitation trajectory for identification
//! (`agile_wrist_ident::excite`) and writes it as a motion file of `torques --motion`
//! ([`crate::motion_file`], with the actuated angles `phi10_A..C` for the encoders), a plot and
//! a summary.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;

use agile_wrist::RobotParams;
use agile_wrist_ident::excite::{self, Evaluator, Excitation, ExcitationError, ExcitationSpec};

use crate::common::{load_robot, write_stdout, CliError};
use crate::output::{OutputError, Staging};
use crate::plot::{self, Panel, PlotError, TimeSeriesPlot};

/// File name of the trajectory (the motion-file format).
pub const CSV_FILE: &str = "excitation.csv";
/// File name of the plot.
pub const SVG_FILE: &str = "excitation.svg";

/// The header of [`CSV_FILE`].
pub const HEADER: &str = "t,qw,qx,qy,qz,wx,wy,wz,ex,ey,ez,phi10_A,phi10_B,phi10_C";

/// Arguments of `agile-wrist excite`.
#[derive(Clone, Debug, Args)]
pub struct ExciteArgs {
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Robot parameters (TOML); the built-in Agile Wrist when omitted (the generated code: any
    /// other robot uses the reference, much slower).
    #[arg(long, value_name = "FILE.toml")]
    pub robot: Option<PathBuf>,
    /// Period of the trajectory (s).
    #[arg(long, value_name = "S", default_value_t = 10.0)]
    pub duration: f64,
    /// Harmonics per Euler angle (2 to 20).
    #[arg(long, value_name = "N", default_value_t = 5)]
    pub harmonics: usize,
    /// Largest tilt of the platform axis from vertical (deg).
    #[arg(long, value_name = "DEG", default_value_t = 30.0)]
    pub max_tilt: f64,
    /// Largest actuator rate |omega10| (rad/s).
    #[arg(long, value_name = "RAD_S", default_value_t = 3.0)]
    pub max_rate: f64,
    /// Largest actuator acceleration |epsilon10| (rad/s^2).
    #[arg(long, value_name = "RAD_S2", default_value_t = 30.0)]
    pub max_accel: f64,
    /// Smallest inverse condition number of K along the trajectory.
    #[arg(long, value_name = "X", default_value_t = 0.3)]
    pub min_inv_cond: f64,
    /// Nelder-Mead iterations per run (3 runs).
    #[arg(long, value_name = "N", default_value_t = 1000)]
    pub iterations: u64,
}

impl ExciteArgs {
    /// The specification of these arguments (the rest at its defaults).
    pub fn spec(&self) -> ExcitationSpec {
        ExcitationSpec {
            duration: self.duration,
            harmonics: self.harmonics,
            max_tilt: self.max_tilt.to_radians(),
            max_rate: self.max_rate,
            max_acceleration: self.max_accel,
            min_inv_cond: self.min_inv_cond,
            iterations: self.iterations,
            ..ExcitationSpec::default()
        }
    }
}

/// Why `excite` failed.
#[derive(Debug, thiserror::Error)]
pub enum ExciteError {
    /// The robot has no base parameters (invalid).
    #[error("invalid robot: {0}")]
    Robot(#[from] agile_wrist_codegen::ParamsError),
    /// The design failed.
    #[error(transparent)]
    Design(#[from] ExcitationError),
    /// The plot could not be drawn.
    #[error("cannot draw {SVG_FILE}: {0}")]
    Plot(#[from] PlotError),
    /// The output folder.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// A number as its shortest round-trip text, in exponent form when tiny (so that 4e-34 does
/// not print as 33 zeros).
fn number(x: f64) -> String {
    if x != 0.0 && x.abs() < 1e-4 {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// The trajectory as CSV text (the motion-file format, shortest round-trip numbers).
pub fn csv_text(excitation: &Excitation) -> String {
    let mut text = String::with_capacity(200 * excitation.samples.len());
    text.push_str(HEADER);
    text.push('\n');
    for s in &excitation.samples {
        let q = s.motion.attitude();
        let q = if q.w < 0.0 {
            -q.into_inner()
        } else {
            q.into_inner()
        };
        let (w, e, phi) = (s.motion.w, s.motion.e, s.point.phi10);
        let row = [
            s.t, q.w, q.i, q.j, q.k, w.x, w.y, w.z, e.x, e.y, e.z, phi[0], phi[1], phi[2],
        ];
        let fields: Vec<String> = row.into_iter().map(number).collect();
        text.push_str(&fields.join(","));
        text.push('\n');
    }
    text
}

/// The plot: Euler angles, actuated angles, actuator rates.
pub fn svg_text(excitation: &Excitation) -> Result<String, PlotError> {
    let t: Vec<f64> = excitation.samples.iter().map(|s| s.t).collect();
    let euler = |k: usize| -> Vec<f64> {
        t.iter()
            .map(|&t| excitation.trajectory.euler(t).0[k].to_degrees())
            .collect()
    };
    let per_leg = |f: &dyn Fn(&excite::ExcitationSample) -> [f64; 3]| -> Vec<(String, Vec<f64>)> {
        (0..3)
            .map(|i| {
                (
                    ["A", "B", "C"][i].to_string(),
                    excitation.samples.iter().map(|s| f(s)[i]).collect(),
                )
            })
            .collect()
    };
    plot::time_series_svg(&TimeSeriesPlot {
        title: format!(
            "Excitation trajectory (cond {:.1})",
            excitation.condition_number
        ),
        t: t.clone(),
        panels: vec![
            Panel {
                caption: "Euler angles".into(),
                y_label: "angle [deg]".into(),
                series: (0..3)
                    .map(|k| (format!("alpha{}", k + 1), euler(k)))
                    .collect(),
            },
            Panel {
                caption: "Actuated angles phi10".into(),
                y_label: "angle [rad]".into(),
                series: per_leg(&|s| s.point.phi10),
            },
            Panel {
                caption: "Actuator rates omega10".into(),
                y_label: "rate [rad/s]".into(),
                series: per_leg(&|s| s.point.omega10),
            },
        ],
    })
}

/// Designs the excitation for `params` and writes [`CSV_FILE`] and [`SVG_FILE`] into `out`
/// (the folder is checked first and replaced all at once); returns the design and the files.
pub fn run(
    params: &RobotParams,
    spec: &ExcitationSpec,
    out: &std::path::Path,
) -> Result<(Excitation, Vec<PathBuf>), ExciteError> {
    let evaluator = Evaluator::for_robot(params)?;
    let mut staging = Staging::prepare(out, &[CSV_FILE, SVG_FILE])?;
    let excitation = excite::design(spec, &evaluator)?;
    let svg = svg_text(&excitation)?;
    staging.write_all(0, csv_text(&excitation).as_bytes())?;
    staging.write_all(1, svg.as_bytes())?;
    let files = staging.commit()?;
    Ok((excitation, files))
}

/// `agile-wrist excite`: loads the robot, designs and writes the excitation, prints the
/// summary.
pub fn execute(args: &ExciteArgs, stdout: &mut impl std::io::Write) -> Result<(), CliError> {
    let (params, robot) = load_robot(args.robot.as_deref())?;
    let spec = args.spec();
    let (excitation, files) = run(&params, &spec, &args.out)?;
    write_stdout(stdout, &summary(&robot, &spec, &excitation, &files))
}

impl From<ExciteError> for CliError {
    fn from(error: ExciteError) -> Self {
        CliError::command(error)
    }
}

/// The summary printed after a run.
pub fn summary(
    robot: &str,
    spec: &ExcitationSpec,
    excitation: &Excitation,
    files: &[PathBuf],
) -> String {
    let mut text = format!(
        "Excitation for robot {robot}: period {} s, {} harmonics, max tilt {:.1} deg, max rate \
         {} rad/s, max acceleration {} rad/s^2, min inverse condition number of K {}\n",
        spec.duration,
        spec.harmonics,
        spec.max_tilt.to_degrees(),
        spec.max_rate,
        spec.max_acceleration,
        spec.min_inv_cond
    );
    let _ = writeln!(
        text,
        "condition number of the column-scaled base regressor over the {} samples (1 kHz): {:.3} \
         (start {:.1}); {} evaluations in {:.1} s",
        excitation.samples.len(),
        excitation.condition_number,
        excitation.start_condition_number,
        excitation.evaluations,
        excitation.elapsed.as_secs_f64()
    );
    for file in files {
        let _ = writeln!(text, "wrote {}", file.display());
    }
    text
}

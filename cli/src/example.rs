//! The example of the paper (docs/model.md section 8): the Agile Wrist follows the example Euler-angle
//! motion; every instant gives the actuated joint angles, rates and accelerations and the
//! torques and powers of the complete and the simplified dynamic model.
//!
//! The computations are small pure functions ([`evaluate`], [`compute_rows`], [`summarise`],
//! [`write_csv`], [`format_summary`], [`torque_plot`], [`power_plot`]); [`run`] puts them
//! together and is the only function here that touches the file system.

use std::fmt::Write as _;
use std::io;
use std::path::{Path, PathBuf};

use agile_wrist::reference::{self, Dynamics};
use agile_wrist::trajectory::EulerMotion;
use agile_wrist::{generated, DynamicModel, Leg, ModelError, PlatformMotion, RobotParams};

use crate::plot::{self, ComparisonPlot, PlotError};

/// The implementation of the model that evaluates the example.
///
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, clap::ValueEnum)]
pub enum Engine {
    /// The nalgebra reference implementation of docs/model.md, written to be read next to the paper.
    #[default]
    Reference,
    /// The generated straight-line code of `agile-wrist-generated` (see `agile_wrist::generated`);
    /// built for the example robot only.
    Generated,
}

impl Engine {
    /// The name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Engine::Reference => "reference",
            Engine::Generated => "generated",
        }
    }
}

/// Actuator torques and powers of one dynamic model at one instant, legs A, B, C.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActuatorLoads {
    /// tau_i: torque of motor i on its proximal link about +z1 `[N m]`.
    pub tau: [f64; 3],
    /// p_i = tau_i omega10_i `[W]`.
    pub power: [f64; 3],
}

/// Everything the example reports at one instant; per-leg arrays are in the order A, B, C.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// Time t `[s]`.
    pub t: f64,
    /// Actuated angles phi10 `[rad]`.
    pub phi10: [f64; 3],
    /// Elbow angles phi21 `[rad]`.
    pub phi21: [f64; 3],
    /// Platform joint angles phi32 `[rad]`.
    pub phi32: [f64; 3],
    /// Actuator rates omega10 `[rad/s]`.
    pub omega10: [f64; 3],
    /// Actuator accelerations epsilon10 `[rad/s^2]`.
    pub epsilon10: [f64; 3],
    /// Torques and powers of the complete model.
    pub complete: ActuatorLoads,
    /// Torques and powers of the simplified model.
    pub simplified: ActuatorLoads,
}

/// Number of numbers in a [`Row`] (and of columns in the CSV file).
pub const COLUMNS: usize = 28;

/// The header line of `example.csv` (without the line break), matching [`Row::values`].
pub const CSV_HEADER: &str = "t,phi10_A,phi10_B,phi10_C,phi21_A,phi21_B,phi21_C,\
phi32_A,phi32_B,phi32_C,omega10_A,omega10_B,omega10_C,epsilon10_A,epsilon10_B,epsilon10_C,\
tau_complete_A,tau_complete_B,tau_complete_C,power_complete_A,power_complete_B,power_complete_C,\
tau_simplified_A,tau_simplified_B,tau_simplified_C,\
power_simplified_A,power_simplified_B,power_simplified_C";

impl Row {
    /// The row as the columns of [`CSV_HEADER`], in that order.
    pub fn values(&self) -> [f64; COLUMNS] {
        let groups = [
            self.phi10,
            self.phi21,
            self.phi32,
            self.omega10,
            self.epsilon10,
            self.complete.tau,
            self.complete.power,
            self.simplified.tau,
            self.simplified.power,
        ];
        let mut values = [0.0; COLUMNS];
        values[0] = self.t;
        for (chunk, group) in values[1..].chunks_exact_mut(3).zip(groups) {
            chunk.copy_from_slice(&group);
        }
        values
    }

    /// The loads of `model`.
    pub fn loads(&self, model: DynamicModel) -> &ActuatorLoads {
        match model {
            DynamicModel::Complete => &self.complete,
            DynamicModel::Simplified => &self.simplified,
        }
    }
}

/// Why the example could not be run.
#[derive(Debug, thiserror::Error)]
pub enum ExampleError {
    /// The motion must be sampled with at least one step.
    #[error("the number of steps must be at least 1")]
    NoSteps,
    /// The generated engine holds code for one robot only.
    #[error(
        "the generated engine holds code for the example robot \"{expected}\", not for \"{given}\"; \
         use --engine reference, or generate code for this robot with `agile-wrist codegen`"
    )]
    EngineRobotMismatch {
        /// Name of the robot the generated code was built for.
        expected: String,
        /// Name of the robot asked for.
        given: String,
    },
    /// The model failed at one instant of the motion.
    #[error("the {engine} model failed at t = {t} s: {source}")]
    Model {
        /// The engine that failed.
        engine: &'static str,
        /// Time of the failing instant `[s]`.
        t: f64,
        /// What went wrong.
        source: ModelError,
    },
    /// The output folder could not be created.
    #[error("cannot create the output folder {}: {source}", path.display())]
    CreateDir {
        /// The folder.
        path: PathBuf,
        /// What went wrong.
        source: io::Error,
    },
    /// A file could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        source: io::Error,
    },
    /// A plot could not be drawn.
    #[error("cannot draw {name}: {source}")]
    Plot {
        /// File name of the plot.
        name: &'static str,
        /// What went wrong.
        source: PlotError,
    },
}

/// Evaluates `engine` for the platform motion `motion` at time `t` `[s]`.
pub fn evaluate(
    engine: Engine,
    params: &RobotParams,
    t: f64,
    motion: &PlatformMotion,
) -> Result<Row, ModelError> {
    let (joints, complete, simplified) = match engine {
        Engine::Reference => (
            reference::kinematics(params, motion)?.joints(),
            reference::inverse_dynamics(params, motion, DynamicModel::Complete)?,
            reference::inverse_dynamics(params, motion, DynamicModel::Simplified)?,
        ),
        Engine::Generated => (
            generated::kinematics(motion)?,
            generated::inverse_dynamics(motion, DynamicModel::Complete)?,
            generated::inverse_dynamics(motion, DynamicModel::Simplified)?,
        ),
    };
    let loads = |d: Dynamics| ActuatorLoads {
        tau: d.tau.into(),
        power: d.power.into(),
    };
    Ok(Row {
        t,
        phi10: joints.angles.phi10,
        phi21: joints.angles.phi21,
        phi32: joints.angles.phi32,
        omega10: joints.omega[0],
        epsilon10: joints.epsilon[0],
        complete: loads(complete),
        simplified: loads(simplified),
    })
}

/// Evaluates `engine` at every sample `(t, motion)`; the error names the first failing instant.
pub fn compute_rows(
    engine: Engine,
    params: &RobotParams,
    samples: &[(f64, PlatformMotion)],
) -> Result<Vec<Row>, ExampleError> {
    samples
        .iter()
        .map(|(t, motion)| {
            evaluate(engine, params, *t, motion).map_err(|source| ExampleError::Model {
                engine: engine.name(),
                t: *t,
                source,
            })
        })
        .collect()
}

/// Writes [`CSV_HEADER`] and one line per row; every number as `{:.16e}` (17 significant
/// digits, so it reads back to the same `f64`).
pub fn write_csv<W: io::Write>(mut out: W, rows: &[Row]) -> io::Result<()> {
    writeln!(out, "{CSV_HEADER}")?;
    for row in rows {
        let mut line = String::with_capacity(COLUMNS * 25);
        for (j, value) in row.values().iter().enumerate() {
            if j > 0 {
                line.push(',');
            }
            // Writing into a String cannot fail.
            let _ = write!(line, "{value:.16e}");
        }
        writeln!(out, "{line}")?;
    }
    out.flush()
}

/// Integral of the piecewise-linear interpolant of the samples `(t[j], y[j])` (trapezoid
/// rule). Extra samples of the longer slice are ignored; fewer than two samples give 0.
pub fn trapezoid(t: &[f64], y: &[f64]) -> f64 {
    t.windows(2)
        .zip(y.windows(2))
        .map(|(t, y)| 0.5 * (t[1] - t[0]) * (y[0] + y[1]))
        .sum()
}

/// Integral of `|y|` for the piecewise-linear interpolant of the samples: the trapezoid rule,
/// except that an interval where `y` changes sign is split at its zero crossing, so the result
/// is consistent with [`trapezoid`] (`trapezoid_abs >= |trapezoid|`, equal when `y` keeps its
/// sign).
pub fn trapezoid_abs(t: &[f64], y: &[f64]) -> f64 {
    t.windows(2)
        .zip(y.windows(2))
        .map(|(t, y)| {
            let h = t[1] - t[0];
            let (a, b) = (y[0], y[1]);
            if a * b < 0.0 {
                // Two triangles meeting at the zero crossing.
                0.5 * h * (a * a + b * b) / (a.abs() + b.abs())
            } else {
                0.5 * h * (a.abs() + b.abs())
            }
        })
        .sum()
}

/// Largest absolute value of the samples (0 for none; NaN samples are ignored).
pub fn peak_abs(y: &[f64]) -> f64 {
    y.iter().fold(0.0, |peak: f64, v| peak.max(v.abs()))
}

/// Summary of one actuator under one dynamic model over the whole motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActuatorSummary {
    /// The actuator (leg).
    pub leg: Leg,
    /// The dynamic model.
    pub model: DynamicModel,
    /// max |tau| `[N m]`.
    pub peak_torque: f64,
    /// max |p| `[W]`.
    pub peak_power: f64,
    /// Net work, the integral of p over the motion `[J]` (trapezoid rule).
    pub net_work: f64,
    /// The integral of |p| over the motion `[J]`, see [`trapezoid_abs`].
    pub absolute_work: f64,
}

/// Peaks and work for every actuator and model, ordered by leg (A, B, C), then model
/// (complete, simplified).
pub fn summarise(rows: &[Row]) -> Vec<ActuatorSummary> {
    let t: Vec<f64> = rows.iter().map(|row| row.t).collect();
    let mut summary = Vec::with_capacity(6);
    for leg in Leg::ALL {
        let i = leg.index();
        for model in DynamicModel::ALL {
            let tau: Vec<f64> = rows.iter().map(|row| row.loads(model).tau[i]).collect();
            let power: Vec<f64> = rows.iter().map(|row| row.loads(model).power[i]).collect();
            summary.push(ActuatorSummary {
                leg,
                model,
                peak_torque: peak_abs(&tau),
                peak_power: peak_abs(&power),
                net_work: trapezoid(&t, &power),
                absolute_work: trapezoid_abs(&t, &power),
            });
        }
    }
    summary
}

/// The summary as an aligned text table, one line per actuator and model, ending in a line
/// break.
pub fn format_summary(summary: &[ActuatorSummary]) -> String {
    let header = [
        "actuator",
        "model",
        "peak |tau| [N m]",
        "peak |p| [W]",
        "net work [J]",
        "int |p| dt [J]",
    ];
    let mut lines: Vec<[String; 6]> = vec![header.map(String::from)];
    for s in summary {
        lines.push([
            s.leg.to_string(),
            s.model.to_string(),
            format_number(s.peak_torque),
            format_number(s.peak_power),
            format_number(s.net_work),
            format_number(s.absolute_work),
        ]);
    }
    let mut widths = [0; 6];
    for line in &lines {
        for (width, cell) in widths.iter_mut().zip(line) {
            *width = (*width).max(cell.chars().count());
        }
    }
    let mut table = String::new();
    for (n, line) in lines.iter().enumerate() {
        let mut text = String::new();
        for (j, (cell, width)) in line.iter().zip(widths).enumerate() {
            // Text columns to the left, numbers to the right.
            let _ = if j < 2 {
                write!(text, "{cell:<width$}  ")
            } else {
                write!(text, "{cell:>width$}  ")
            };
        }
        table.push_str(text.trim_end());
        table.push('\n');
        if n == 0 {
            let total = widths.iter().sum::<usize>() + 2 * (widths.len() - 1);
            table.push_str(&"-".repeat(total));
            table.push('\n');
        }
    }
    table
}

/// A number for the summary table: fixed point with six decimals, scientific notation when
/// that would hide the leading digits or be very long.
fn format_number(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        format!("{x:.6}")
    } else {
        format!("{x:.4e}")
    }
}

/// The loads of one kind (torque or power) of every model and leg as plot data.
fn comparison(
    rows: &[Row],
    title: &str,
    quantity: &str,
    symbol: &str,
    unit: &str,
    pick: fn(&ActuatorLoads) -> [f64; 3],
) -> ComparisonPlot {
    let series = |model| {
        Leg::ALL.map(|leg| {
            rows.iter()
                .map(|row| pick(row.loads(model))[leg.index()])
                .collect()
        })
    };
    ComparisonPlot {
        title: title.to_string(),
        quantity: quantity.to_string(),
        symbol: symbol.to_string(),
        unit: unit.to_string(),
        t: rows.iter().map(|row| row.t).collect(),
        complete: series(DynamicModel::Complete),
        simplified: series(DynamicModel::Simplified),
    }
}

/// Plot data of the actuator torques `[N m]`, complete against simplified model.
pub fn torque_plot(rows: &[Row]) -> ComparisonPlot {
    comparison(
        rows,
        "Actuator torques along the example motion",
        "torque",
        "tau",
        "N m",
        |loads| loads.tau,
    )
}

/// Plot data of the actuator powers `[W]`, complete against simplified model.
pub fn power_plot(rows: &[Row]) -> ComparisonPlot {
    comparison(
        rows,
        "Actuator powers along the example motion",
        "power",
        "p",
        "W",
        |loads| loads.power,
    )
}

/// What [`run`] does.
#[derive(Clone, Debug, PartialEq)]
pub struct ExampleConfig {
    /// Folder of the results; created if missing.
    pub out_dir: PathBuf,
    /// Number of time steps: the motion is sampled at `steps + 1` instants (at least 1).
    pub steps: usize,
    /// The implementation of the model.
    pub engine: Engine,
}

/// What [`run`] computed and wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct ExampleOutput {
    /// One row per instant.
    pub rows: Vec<Row>,
    /// See [`summarise`].
    pub summary: Vec<ActuatorSummary>,
    /// The files written: `example.csv`, `torques.svg`, `powers.svg`.
    pub files: Vec<PathBuf>,
}

/// File name of the table of results.
pub const CSV_FILE: &str = "example.csv";
/// File name of the torque plot.
pub const TORQUE_FILE: &str = "torques.svg";
/// File name of the power plot.
pub const POWER_FILE: &str = "powers.svg";

/// Runs the example motion of docs/model.md section 8 for `params` and writes [`CSV_FILE`],
/// [`TORQUE_FILE`] and [`POWER_FILE`] into `config.out_dir`.
///
/// Everything is computed (and every plot drawn) before the first file is written, so a model
/// error leaves no partial results behind.
pub fn run(params: &RobotParams, config: &ExampleConfig) -> Result<ExampleOutput, ExampleError> {
    if config.steps == 0 {
        return Err(ExampleError::NoSteps);
    }
    let example_robot = RobotParams::agile_wrist();
    if config.engine == Engine::Generated && *params != example_robot {
        return Err(ExampleError::EngineRobotMismatch {
            expected: example_robot.name,
            given: params.name.clone(),
        });
    }
    let samples = EulerMotion::example().sample(config.steps);
    let rows = compute_rows(config.engine, params, &samples)?;
    let summary = summarise(&rows);

    let mut csv = Vec::new();
    write_csv(&mut csv, &rows).map_err(|source| ExampleError::Io {
        path: config.out_dir.join(CSV_FILE),
        source,
    })?;
    let torques =
        plot::comparison_svg(&torque_plot(&rows)).map_err(|source| ExampleError::Plot {
            name: TORQUE_FILE,
            source,
        })?;
    let powers = plot::comparison_svg(&power_plot(&rows)).map_err(|source| ExampleError::Plot {
        name: POWER_FILE,
        source,
    })?;

    std::fs::create_dir_all(&config.out_dir).map_err(|source| ExampleError::CreateDir {
        path: config.out_dir.clone(),
        source,
    })?;
    let mut files = Vec::with_capacity(3);
    for (name, content) in [
        (CSV_FILE, csv.as_slice()),
        (TORQUE_FILE, torques.as_bytes()),
        (POWER_FILE, powers.as_bytes()),
    ] {
        files.push(write_file(&config.out_dir, name, content)?);
    }
    Ok(ExampleOutput {
        rows,
        summary,
        files,
    })
}

fn write_file(dir: &Path, name: &str, content: &[u8]) -> Result<PathBuf, ExampleError> {
    let path = dir.join(name);
    std::fs::write(&path, content).map_err(|source| ExampleError::Io {
        path: path.clone(),
        source,
    })?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;

    fn row(t: f64, power: f64) -> Row {
        let loads = ActuatorLoads {
            tau: [power, -2.0 * power, 0.5],
            power: [power, -2.0 * power, 0.0],
        };
        Row {
            t,
            phi10: [1.0, 2.0, 3.0],
            phi21: [4.0, 5.0, 6.0],
            phi32: [7.0, 8.0, 9.0],
            omega10: [10.0, 11.0, 12.0],
            epsilon10: [13.0, 14.0, 15.0],
            complete: loads,
            simplified: ActuatorLoads {
                tau: loads.tau.map(|x| 10.0 * x),
                power: loads.power.map(|x| 10.0 * x),
            },
        }
    }

    #[test]
    fn trapezoid_is_exact_for_linear_functions() {
        let t = [0.0, 0.25, 1.0, 2.0];
        let y: Vec<f64> = t.iter().map(|t| 3.0 * t - 1.0).collect();
        // integral of 3t - 1 over [0, 2] = 6 - 2 = 4
        assert!((trapezoid(&t, &y) - 4.0).abs() < 1e-12);
    }

    #[test]
    fn trapezoid_of_fewer_than_two_samples_is_zero() {
        assert_eq!(trapezoid(&[], &[]), 0.0);
        assert_eq!(trapezoid(&[1.0], &[5.0]), 0.0);
        assert_eq!(trapezoid_abs(&[1.0], &[5.0]), 0.0);
    }

    #[test]
    fn trapezoid_converges_to_the_integral_of_sin() {
        let n = 1000;
        let t: Vec<f64> = (0..=n).map(|j| PI * j as f64 / n as f64).collect();
        let y: Vec<f64> = t.iter().map(|t| t.sin()).collect();
        let error = (trapezoid(&t, &y) - 2.0).abs();
        assert!(error < 1e-5, "error {error}");
    }

    #[test]
    fn trapezoid_abs_splits_intervals_at_the_zero_crossing() {
        // y = 2t - 1 on [0, 1]: two triangles of area 1/4 each.
        let t = [0.0, 1.0];
        let y = [-1.0, 1.0];
        assert_eq!(trapezoid(&t, &y), 0.0);
        assert!((trapezoid_abs(&t, &y) - 0.5).abs() < 1e-15);
        // Without a sign change it is the trapezoid rule of |y|.
        assert!((trapezoid_abs(&[0.0, 2.0], &[-1.0, -3.0]) - 4.0).abs() < 1e-15);
    }

    #[test]
    fn trapezoid_abs_bounds_the_net_integral() {
        let t: Vec<f64> = (0..=50).map(|j| j as f64 / 50.0).collect();
        let y: Vec<f64> = t.iter().map(|t| (7.0 * t).sin() + 0.2).collect();
        let net = trapezoid(&t, &y);
        let abs = trapezoid_abs(&t, &y);
        assert!(abs >= net.abs(), "abs {abs} net {net}");
        let positive: Vec<f64> = y.iter().map(|v| v + 2.0).collect();
        assert!((trapezoid_abs(&t, &positive) - trapezoid(&t, &positive)).abs() < 1e-14);
    }

    #[test]
    fn peak_abs_takes_the_largest_magnitude() {
        assert_eq!(peak_abs(&[]), 0.0);
        assert_eq!(peak_abs(&[1.0, -3.5, 2.0]), 3.5);
        assert_eq!(peak_abs(&[f64::NAN, -1.0]), 1.0);
    }

    #[test]
    fn csv_header_has_one_name_per_value() {
        let names: Vec<&str> = CSV_HEADER.split(',').collect();
        assert_eq!(names.len(), COLUMNS);
        assert_eq!(names[0], "t");
        assert_eq!(names[1], "phi10_A");
        assert_eq!(names[16], "tau_complete_A");
        assert_eq!(names[27], "power_simplified_C");
    }

    #[test]
    fn row_values_follow_the_header_order() {
        let r = row(0.5, 2.0);
        let v = r.values();
        assert_eq!(v[0], 0.5);
        assert_eq!(&v[1..4], &r.phi10);
        assert_eq!(&v[13..16], &r.epsilon10);
        assert_eq!(&v[16..19], &r.complete.tau);
        assert_eq!(&v[19..22], &r.complete.power);
        assert_eq!(&v[22..25], &r.simplified.tau);
        assert_eq!(&v[25..28], &r.simplified.power);
    }

    #[test]
    fn csv_numbers_read_back_exactly() {
        let mut r = row(0.1, 1.0 / 3.0);
        r.phi10 = [-PI / 4.0, 1e-300, -123456.789];
        let mut out = Vec::new();
        write_csv(&mut out, &[r, row(0.2, -1.0)]).expect("write to a Vec");
        let text = String::from_utf8(out).expect("utf-8");
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        assert_eq!(lines[0], CSV_HEADER);
        let parsed: Vec<f64> = lines[1]
            .split(',')
            .map(|s| s.parse().expect("number"))
            .collect();
        assert_eq!(parsed.as_slice(), r.values().as_slice());
        assert!(
            lines[1].starts_with("1.0000000000000001e-1,"),
            "{}",
            lines[1]
        );
    }

    #[test]
    fn summary_has_peaks_and_work_per_leg_and_model() {
        // Complete power of leg A: p = t on [0, 1], net work 1/2.
        let rows: Vec<Row> = (0..=10)
            .map(|j| {
                let t = j as f64 / 10.0;
                row(t, t)
            })
            .collect();
        let summary = summarise(&rows);
        assert_eq!(summary.len(), 6);
        let a_complete = summary[0];
        assert_eq!(
            (a_complete.leg, a_complete.model),
            (Leg::A, DynamicModel::Complete)
        );
        assert!((a_complete.net_work - 0.5).abs() < 1e-14);
        assert!((a_complete.absolute_work - 0.5).abs() < 1e-14);
        assert_eq!(a_complete.peak_torque, 1.0);
        assert_eq!(a_complete.peak_power, 1.0);
        let a_simplified = summary[1];
        assert_eq!(a_simplified.model, DynamicModel::Simplified);
        assert!((a_simplified.net_work - 5.0).abs() < 1e-13);
        let b_complete = summary[2];
        assert_eq!(b_complete.leg, Leg::B);
        assert!((b_complete.net_work + 1.0).abs() < 1e-14);
        assert!((b_complete.absolute_work - 1.0).abs() < 1e-14);
        assert_eq!(b_complete.peak_torque, 2.0);
        let c_complete = summary[4];
        assert_eq!(c_complete.peak_torque, 0.5);
        assert_eq!(c_complete.net_work, 0.0);
    }

    #[test]
    fn summary_table_is_aligned() {
        let rows: Vec<Row> = (0..=4).map(|j| row(j as f64 / 4.0, j as f64)).collect();
        let table = format_summary(&summarise(&rows));
        let lines: Vec<&str> = table.lines().collect();
        assert_eq!(lines.len(), 2 + 6, "{table}");
        assert!(lines[0].starts_with("actuator"));
        assert!(lines[1].chars().all(|c| c == '-'));
        // Every data line ends at the same column (numbers are right-aligned).
        let width = lines[1].len();
        for line in &lines[2..] {
            assert_eq!(line.len(), width, "{table}");
        }
        assert!(lines[2].starts_with("A         complete"), "{table}");
    }

    #[test]
    fn numbers_switch_to_scientific_notation_when_tiny_or_huge() {
        assert_eq!(format_number(0.0), "0.000000");
        assert_eq!(format_number(-1.5), "-1.500000");
        assert_eq!(format_number(2.5e-5), "2.5000e-5");
        assert_eq!(format_number(3.0e7), "3.0000e7");
    }

    #[test]
    fn plot_data_has_one_series_per_leg_and_model() {
        let rows: Vec<Row> = (0..=4).map(|j| row(j as f64 / 4.0, j as f64)).collect();
        let plot = torque_plot(&rows);
        assert_eq!(plot.t.len(), 5);
        assert_eq!(plot.complete[1][4], -8.0);
        assert_eq!(plot.simplified[2][0], 5.0);
        assert_eq!(power_plot(&rows).unit, "W");
    }
}

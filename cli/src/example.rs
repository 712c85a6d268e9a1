//! The example of the paper (docs/model.md section 8): the Agile Wrist follows the example Euler-angle
//! motion; every instant gives the actuated joint angles, rates and accelerations and the
//! torques and powers of the complete and the simplified dynamic model.
//!
//! The computations are small pure functions ([`evaluate`], [`compute_rows`], [`summarise`],
//! [`write_csv`], [`format_summary`], [`torque_plot`], [`power_plot`]). [`Recorder`] streams
//! rows into the output folder (the table row by row, the summary accumulated, the plotted
//! rows decimated), so memory stays bounded however many instants there are (7 MB peak at 10^6 instants); `example` and
//! `torques` both write their results through it. [`run`] is the example itself.

use std::fmt::Write as _;
use std::fs::File;
use std::io::{self, BufWriter, Write as _};
use std::path::PathBuf;

use agile_wrist::reference::Dynamics;
use agile_wrist::trajectory::EulerMotion;
use agile_wrist::{
    DynamicModel, Engine, GeneratedEngine, Leg, ModelError, PlatformMotion, ReferenceEngine,
    RobotParams,
};

use crate::output::{OutputError, Staging};
use crate::plot::{self, ComparisonPlot, PlotError};

/// The implementation of the model, as chosen with `--engine`: the command line's mirror of
/// the runtime's engines ([`ReferenceEngine`], [`GeneratedEngine`]), so that clap stays out of
/// the library; [`EngineArg::engine`] maps it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, clap::ValueEnum)]
pub enum EngineArg {
    /// The nalgebra reference implementation of docs/model.md, written to be read next to the paper.
    #[default]
    Reference,
    /// The generated straight-line code of `agile-wrist-generated` (see `agile_wrist::generated`);
    /// built for the example robot only.
    Generated,
}

impl EngineArg {
    /// The name used on the command line and in reports (the runtime engine's
    /// [`Engine::name`]).
    pub fn name(self) -> &'static str {
        match self {
            EngineArg::Reference => "reference",
            EngineArg::Generated => "generated",
        }
    }

    /// The runtime's engine for the robot `params`: the reference for any robot, the
    /// generated code for the example robot only ([`check_engine`] refuses another one).
    pub fn engine(self, params: &RobotParams) -> Result<Box<dyn Engine>, ExampleError> {
        check_engine(self, params)?;
        Ok(match self {
            EngineArg::Reference => Box::new(ReferenceEngine::new(params.clone())),
            EngineArg::Generated => Box::new(GeneratedEngine),
        })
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
        "the generated engine holds code for the example robot \"{expected}\" only, and this \
         robot is another one: {difference}; use --engine reference, or generate code for this \
         robot with `agile-wrist codegen`"
    )]
    EngineRobotMismatch {
        /// Name of the robot the generated code was built for.
        expected: String,
        /// The first parameter that differs, with both values (see [`first_difference`]).
        difference: String,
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
    /// The results could not be written.
    #[error(transparent)]
    Record(#[from] RecordError),
}

/// Why [`Recorder`] could not write the results.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The output folder cannot take them, or writing failed.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A plot could not be drawn.
    #[error("cannot draw {name}: {source}")]
    Plot {
        /// File name of the plot.
        name: &'static str,
        /// What went wrong.
        source: PlotError,
    },
}

impl From<OutputError> for ExampleError {
    fn from(error: OutputError) -> Self {
        ExampleError::Record(RecordError::Output(error))
    }
}

/// The first parameter in which `given` differs from `expected`, in the order of the robot
/// file, as `"gravity differs: [0, 0, -9.81] expected, [0, 0, -9.8] given"`; `None` when
/// every number is the same. Numbers are compared as numbers (0 and -0 agree) and shown in
/// their shortest exact form. The name is not compared: it is a label, and the generated code
/// of one robot is right for every robot with the same numbers.
pub fn first_difference(expected: &RobotParams, given: &RobotParams) -> Option<String> {
    numeric_fields(expected)
        .into_iter()
        .zip(numeric_fields(given))
        .find(|((_, a, _), (_, b, _))| a != b)
        .map(|((field, _, a), (_, _, b))| format!("{field} differs: {a} expected, {b} given"))
}

/// Every numeric field of `p`: its name, its numbers and how it is shown.
fn numeric_fields(p: &RobotParams) -> Vec<(String, Vec<f64>, String)> {
    let field = |name: &str, values: &[f64]| (name.to_string(), values.to_vec(), list(values));
    let modes = p.modes.map(f64::from);
    let mut fields = vec![
        field("leg_azimuths", &p.leg_azimuths),
        field("theta_b", &[p.theta_b]),
        field("beta", &[p.beta]),
        field("gamma", &[p.gamma]),
        field("theta_p", &[p.theta_p]),
        field("delta_p", &[p.delta_p]),
        field("r", &[p.r]),
        field("modes", &modes),
        field("gravity", &p.gravity),
    ];
    for (name, body) in [
        ("proximal", &p.proximal),
        ("distal", &p.distal),
        ("platform", &p.platform),
    ] {
        fields.push((
            format!("{name}.mass"),
            vec![body.mass],
            body.mass.to_string(),
        ));
        fields.push((format!("{name}.com"), body.com.to_vec(), list(&body.com)));
        let rows: Vec<String> = body.inertia.iter().map(|row| list(row)).collect();
        fields.push((
            format!("{name}.inertia"),
            body.inertia.concat(),
            format!("[{}]", rows.join(", ")),
        ));
    }
    // Scalars without brackets.
    for (_, values, shown) in &mut fields {
        if let [x] = values.as_slice() {
            *shown = x.to_string();
        }
    }
    fields
}

/// `[a, b, c]` with every number in its shortest exact form.
fn list(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(f64::to_string).collect();
    format!("[{}]", items.join(", "))
}

/// Evaluates `engine` for the platform motion `motion` at time `t` `[s]`.
pub fn evaluate(engine: &dyn Engine, t: f64, motion: &PlatformMotion) -> Result<Row, ModelError> {
    let joints = engine.kinematics(motion)?;
    let complete = engine.inverse_dynamics(motion, DynamicModel::Complete)?;
    let simplified = engine.inverse_dynamics(motion, DynamicModel::Simplified)?;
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
    engine: &dyn Engine,
    samples: &[(f64, PlatformMotion)],
) -> Result<Vec<Row>, ExampleError> {
    samples
        .iter()
        .map(|(t, motion)| {
            evaluate(engine, *t, motion).map_err(|source| ExampleError::Model {
                engine: engine.name(),
                t: *t,
                source,
            })
        })
        .collect()
}

/// Writes [`CSV_HEADER`] and one line per row (see [`write_csv_row`]).
pub fn write_csv<W: io::Write>(mut out: W, rows: &[Row]) -> io::Result<()> {
    writeln!(out, "{CSV_HEADER}")?;
    for row in rows {
        write_csv_row(&mut out, row)?;
    }
    out.flush()
}

/// Writes one line of the table: every number as `{:.16e}` (17 significant digits, so it
/// reads back to the same `f64`).
pub fn write_csv_row<W: io::Write>(mut out: W, row: &Row) -> io::Result<()> {
    let mut line = String::with_capacity(COLUMNS * 25);
    for (j, value) in row.values().iter().enumerate() {
        if j > 0 {
            line.push(',');
        }
        // Writing into a String cannot fail.
        let _ = write!(line, "{value:.16e}");
    }
    line.push('\n');
    out.write_all(line.as_bytes())
}

/// The trapezoid rule on one interval of length `h` with end values `a` and `b`.
fn trapezoid_step(h: f64, a: f64, b: f64) -> f64 {
    0.5 * h * (a + b)
}

/// The integral of `|y|` on one interval of length `h` of the linear interpolant from `a` to
/// `b`, split at the zero crossing when the sign changes (see [`trapezoid_abs`]).
fn trapezoid_abs_step(h: f64, a: f64, b: f64) -> f64 {
    if a * b < 0.0 {
        // Two triangles meeting at the zero crossing.
        0.5 * h * (a * a + b * b) / (a.abs() + b.abs())
    } else {
        0.5 * h * (a.abs() + b.abs())
    }
}

/// Integral of the piecewise-linear interpolant of the samples `(t[j], y[j])` (trapezoid
/// rule). Extra samples of the longer slice are ignored; fewer than two samples give 0.
pub fn trapezoid(t: &[f64], y: &[f64]) -> f64 {
    t.windows(2)
        .zip(y.windows(2))
        .map(|(t, y)| trapezoid_step(t[1] - t[0], y[0], y[1]))
        .sum()
}

/// Integral of `|y|` for the piecewise-linear interpolant of the samples: the trapezoid rule,
/// except that an interval where `y` changes sign is split at its zero crossing, so the result
/// is consistent with [`trapezoid`] (`trapezoid_abs >= |trapezoid|`, equal when `y` keeps its
/// sign).
pub fn trapezoid_abs(t: &[f64], y: &[f64]) -> f64 {
    t.windows(2)
        .zip(y.windows(2))
        .map(|(t, y)| trapezoid_abs_step(t[1] - t[0], y[0], y[1]))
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
/// (complete, simplified), from all rows at once: the definition that [`SummaryAccumulator`]
/// computes row by row.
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

/// The (leg, model) pairs of a summary, in its order.
fn actuators() -> impl Iterator<Item = (Leg, DynamicModel)> {
    Leg::ALL
        .into_iter()
        .flat_map(|leg| DynamicModel::ALL.map(|model| (leg, model)))
}

/// The summary of [`summarise`], accumulated one row at a time in constant memory: running
/// peaks and trapezoid sums over the intervals between consecutive rows, term by term as
/// [`trapezoid`] and [`trapezoid_abs`] add them, so both give the same numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct SummaryAccumulator {
    /// The previous row's time `[s]` and powers, per (leg, model) in summary order `[W]`.
    previous: Option<(f64, [f64; 6])>,
    /// Running figures, in summary order.
    summary: Vec<ActuatorSummary>,
}

impl Default for SummaryAccumulator {
    fn default() -> Self {
        Self::new()
    }
}

impl SummaryAccumulator {
    /// No rows yet: zero peaks and work.
    pub fn new() -> Self {
        Self {
            previous: None,
            summary: actuators()
                .map(|(leg, model)| ActuatorSummary {
                    leg,
                    model,
                    peak_torque: 0.0,
                    peak_power: 0.0,
                    net_work: 0.0,
                    absolute_work: 0.0,
                })
                .collect(),
        }
    }

    /// Adds the next row (rows in time order).
    pub fn push(&mut self, row: &Row) {
        let mut powers = [0.0; 6];
        for (k, s) in self.summary.iter_mut().enumerate() {
            let loads = row.loads(s.model);
            let (tau, p) = (loads.tau[s.leg.index()], loads.power[s.leg.index()]);
            s.peak_torque = s.peak_torque.max(tau.abs());
            s.peak_power = s.peak_power.max(p.abs());
            if let Some((t, previous)) = self.previous {
                s.net_work += trapezoid_step(row.t - t, previous[k], p);
                s.absolute_work += trapezoid_abs_step(row.t - t, previous[k], p);
            }
            powers[k] = p;
        }
        self.previous = Some((row.t, powers));
    }

    /// The summary of the rows pushed so far, as [`summarise`] orders it.
    pub fn summary(&self) -> Vec<ActuatorSummary> {
        self.summary.clone()
    }
}

/// At most this many rows are plotted unreduced; longer motions are decimated
/// ([`PlotDecimator`]).
pub const PLOT_ALL_UP_TO: usize = 2000;
/// Number of time buckets of a decimated plot: a few pixels of the 960 px wide figure each.
pub const PLOT_BUCKETS: usize = 250;
/// The series a plotted row carries: torque and power of every leg and model.
const PLOT_SERIES: usize = 12;

/// The values of the plotted series of `row`: complete tau, complete p, simplified tau,
/// simplified p, each for legs A, B, C.
fn plot_series(row: &Row) -> [f64; PLOT_SERIES] {
    let mut values = [0.0; PLOT_SERIES];
    let groups = [
        row.complete.tau,
        row.complete.power,
        row.simplified.tau,
        row.simplified.power,
    ];
    for (chunk, group) in values.chunks_exact_mut(3).zip(groups) {
        chunk.copy_from_slice(&group);
    }
    values
}

/// The rows worth plotting, chosen as they stream by (min/max decimation) without knowing
/// how many will come: up to [`PLOT_ALL_UP_TO`] rows are all kept; beyond, the rows are split
/// into buckets of consecutive rows, and each bucket keeps its first and last row and, for
/// every series, the rows where it is smallest and largest. Whenever there are more than
/// `2 PLOT_BUCKETS` buckets, neighbouring buckets are merged in pairs (the candidates of the
/// merged bucket are chosen among those of the two, which is exact: the extremes of a union
/// are extremes of a part), so the bucket size doubles and between [`PLOT_BUCKETS`] and
/// `2 PLOT_BUCKETS` buckets remain. Every peak therefore stays in the plot, the curve between
/// buckets stays continuous, and at most `2 PLOT_BUCKETS * 26` rows are kept (typically 2 or
/// 3 per bucket for a smooth motion), whatever the number of rows.
#[derive(Clone, Debug)]
pub struct PlotDecimator {
    /// Rows per bucket (1 while every row is kept).
    bucket_size: usize,
    /// Rows pushed so far.
    pushed: usize,
    /// Every row, while there are at most [`PLOT_ALL_UP_TO`].
    all: Vec<Row>,
    /// The candidates of the finished buckets, each in time order with their index.
    buckets: Vec<Vec<(usize, Row)>>,
    /// Candidates of the current bucket: first, last, then the smallest and largest row of
    /// every series.
    bucket: Vec<(usize, Row)>,
}

impl Default for PlotDecimator {
    fn default() -> Self {
        Self::new()
    }
}

impl PlotDecimator {
    /// No rows yet.
    pub fn new() -> Self {
        Self {
            bucket_size: 1,
            pushed: 0,
            all: Vec::new(),
            buckets: Vec::new(),
            bucket: Vec::with_capacity(2 + 2 * PLOT_SERIES),
        }
    }

    /// Rows per bucket now (1 while every row is kept).
    pub fn bucket_size(&self) -> usize {
        self.bucket_size
    }

    /// Adds the next row (rows in time order).
    pub fn push(&mut self, row: &Row) {
        let index = self.pushed;
        self.pushed += 1;
        if self.bucket_size == 1 {
            self.all.push(*row);
            if self.all.len() > PLOT_ALL_UP_TO {
                // Too many to keep all: buckets from here on.
                self.bucket_size = PLOT_ALL_UP_TO.div_ceil(PLOT_BUCKETS);
                for (k, row) in std::mem::take(&mut self.all).iter().enumerate() {
                    self.add(k, row);
                }
            }
            return;
        }
        self.add(index, row);
    }

    /// Adds row `index` to the current bucket, closing it when full.
    fn add(&mut self, index: usize, row: &Row) {
        add_candidate(&mut self.bucket, index, row);
        if (index + 1).is_multiple_of(self.bucket_size) {
            self.close_bucket();
        }
    }

    /// Moves the current bucket's distinct candidates, in time order, to the finished buckets;
    /// merges buckets in pairs when there are too many.
    fn close_bucket(&mut self) {
        if self.bucket.is_empty() {
            return;
        }
        self.buckets
            .push(distinct(std::mem::take(&mut self.bucket)));
        if self.buckets.len() > 2 * PLOT_BUCKETS {
            // Buckets are aligned on multiples of their size: those within one chunk of twice
            // the size become one (the first candidate of a bucket is its first row).
            self.bucket_size *= 2;
            let size = self.bucket_size;
            let mut merged: Vec<Vec<(usize, Row)>> = Vec::with_capacity(PLOT_BUCKETS + 1);
            for bucket in std::mem::take(&mut self.buckets) {
                let chunk = bucket[0].0 / size;
                match merged.last_mut() {
                    Some(last) if last[0].0 / size == chunk => {
                        let mut union = Vec::with_capacity(2 + 2 * PLOT_SERIES);
                        for (index, row) in last.iter().chain(&bucket) {
                            add_candidate(&mut union, *index, row);
                        }
                        *last = distinct(union);
                    }
                    _ => merged.push(bucket),
                }
            }
            self.buckets = merged;
        }
    }

    /// The rows to plot, in time order.
    pub fn finish(mut self) -> Vec<Row> {
        if self.bucket_size == 1 {
            return self.all;
        }
        self.close_bucket();
        self.buckets
            .into_iter()
            .flat_map(|bucket| bucket.into_iter().map(|(_, row)| row))
            .collect()
    }
}

/// Adds row `index` (later than every row of `bucket`) to the candidates of a bucket: first,
/// last, then the (min, max) of every series.
fn add_candidate(bucket: &mut Vec<(usize, Row)>, index: usize, row: &Row) {
    if bucket.is_empty() {
        bucket.resize(2 + 2 * PLOT_SERIES, (index, *row));
        return;
    }
    bucket[1] = (index, *row);
    let values = plot_series(row);
    for (k, value) in values.iter().enumerate() {
        if *value < plot_series(&bucket[2 + 2 * k].1)[k] {
            bucket[2 + 2 * k] = (index, *row);
        }
        if *value > plot_series(&bucket[3 + 2 * k].1)[k] {
            bucket[3 + 2 * k] = (index, *row);
        }
    }
}

/// The candidates in time order, each once.
fn distinct(mut bucket: Vec<(usize, Row)>) -> Vec<(usize, Row)> {
    bucket.sort_by_key(|(index, _)| *index);
    bucket.dedup_by_key(|(index, _)| *index);
    bucket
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

/// Plot data of the actuator torques `[N m]`, complete against simplified model, titled
/// "Actuator torques along {motion}".
pub fn torque_plot(rows: &[Row], motion: &str) -> ComparisonPlot {
    comparison(
        rows,
        &format!("Actuator torques along {motion}"),
        "torque",
        "tau",
        "N m",
        |loads| loads.tau,
    )
}

/// Plot data of the actuator powers `[W]`, complete against simplified model, titled
/// "Actuator powers along {motion}".
pub fn power_plot(rows: &[Row], motion: &str) -> ComparisonPlot {
    comparison(
        rows,
        &format!("Actuator powers along {motion}"),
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
    pub engine: EngineArg,
}

/// What [`run`] (or [`Recorder::finish`]) computed and wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct ExampleOutput {
    /// Number of instants (rows of the table).
    pub instants: usize,
    /// Time of the first and the last instant `[s]`.
    pub t_range: (f64, f64),
    /// See [`summarise`].
    pub summary: Vec<ActuatorSummary>,
    /// The files written: the table, `torques.svg`, `powers.svg`.
    pub files: Vec<PathBuf>,
}

/// File name of the table of results.
pub const CSV_FILE: &str = "example.csv";
/// File name of the torque plot.
pub const TORQUE_FILE: &str = "torques.svg";
/// File name of the power plot.
pub const POWER_FILE: &str = "powers.svg";

/// Writes the results of a motion into an output folder as they are computed: the table
/// (streamed into a temporary file), the summary (accumulated) and the two plots (from the
/// decimated rows). Memory stays bounded (about 3 MB of plotted rows at most) whatever the
/// number of rows. Nothing replaces the previous results before [`Recorder::finish`]; dropping
/// a recorder (an error on the way) leaves them intact and removes the temporary files.
#[derive(Debug)]
pub struct Recorder {
    staging: Staging,
    csv: BufWriter<File>,
    csv_path: PathBuf,
    summary: SummaryAccumulator,
    plot: PlotDecimator,
    instants: usize,
    t_range: (f64, f64),
}

impl Recorder {
    /// Checks and prepares the folder `dir` (see [`Staging::prepare`]) for the table
    /// `csv_name`, [`TORQUE_FILE`] and [`POWER_FILE`], and writes the table's header.
    pub fn new(dir: &std::path::Path, csv_name: &str) -> Result<Self, RecordError> {
        let mut staging = Staging::prepare(dir, &[csv_name, TORQUE_FILE, POWER_FILE])?;
        let (file, path) = staging.file(0);
        let csv_path = path.to_path_buf();
        let write_error = |source| OutputError::Write {
            path: csv_path.clone(),
            source,
        };
        let mut csv = BufWriter::new(file.try_clone().map_err(write_error)?);
        writeln!(csv, "{CSV_HEADER}").map_err(write_error)?;
        Ok(Self {
            staging,
            csv,
            csv_path,
            summary: SummaryAccumulator::new(),
            plot: PlotDecimator::new(),
            instants: 0,
            t_range: (0.0, 0.0),
        })
    }

    /// Records the next row (rows in time order).
    pub fn push(&mut self, row: &Row) -> Result<(), RecordError> {
        write_csv_row(&mut self.csv, row).map_err(|source| OutputError::Write {
            path: self.csv_path.clone(),
            source,
        })?;
        self.summary.push(row);
        self.plot.push(row);
        if self.instants == 0 {
            self.t_range.0 = row.t;
        }
        self.t_range.1 = row.t;
        self.instants += 1;
        Ok(())
    }

    /// Draws the plots (titled "... along {motion}"), writes them and moves all results into
    /// place.
    pub fn finish(self, motion: &str) -> Result<ExampleOutput, RecordError> {
        let Self {
            mut staging,
            csv,
            csv_path,
            summary,
            plot,
            instants,
            t_range,
        } = self;
        csv.into_inner()
            .map_err(|e| e.into_error())
            .map_err(|source| OutputError::Write {
                path: csv_path,
                source,
            })?;
        let rows = plot.finish();
        for (index, name, data) in [
            (1, TORQUE_FILE, torque_plot(&rows, motion)),
            (2, POWER_FILE, power_plot(&rows, motion)),
        ] {
            let svg =
                plot::comparison_svg(&data).map_err(|source| RecordError::Plot { name, source })?;
            staging.write_all(index, svg.as_bytes())?;
        }
        let files = staging.commit()?;
        Ok(ExampleOutput {
            instants,
            t_range,
            summary: summary.summary(),
            files,
        })
    }
}

/// Refuses the generated engine for a robot other than the example robot, naming the first
/// parameter that differs.
pub fn check_engine(engine: EngineArg, params: &RobotParams) -> Result<(), ExampleError> {
    let example_robot = RobotParams::agile_wrist();
    let renamed = RobotParams {
        name: example_robot.name.clone(),
        ..params.clone()
    };
    if engine == EngineArg::Generated && renamed != example_robot {
        return Err(ExampleError::EngineRobotMismatch {
            difference: first_difference(&example_robot, params)
                .unwrap_or_else(|| "the parameters differ".to_string()),
            expected: example_robot.name,
        });
    }
    Ok(())
}

/// Runs the example motion of docs/model.md section 8 for `params` and writes [`CSV_FILE`],
/// [`TORQUE_FILE`] and [`POWER_FILE`] into `config.out_dir`.
///
/// The robot and the output folder are checked before anything is computed; rows are written
/// as they are computed, and the files replace the previous results only once everything has
/// been computed and written (see [`Recorder`]), so an error leaves the previous results
/// intact.
pub fn run(params: &RobotParams, config: &ExampleConfig) -> Result<ExampleOutput, ExampleError> {
    if config.steps == 0 {
        return Err(ExampleError::NoSteps);
    }
    let engine = config.engine.engine(params)?;
    let mut recorder = Recorder::new(&config.out_dir, CSV_FILE)?;
    let motion = EulerMotion::example();
    // The instants of EulerMotion::times, one at a time instead of all in memory.
    for j in 0..=config.steps {
        let t = motion.duration * j as f64 / config.steps as f64;
        let row = evaluate(&*engine, t, &motion.at(t)).map_err(|source| ExampleError::Model {
            engine: engine.name(),
            t,
            source,
        })?;
        recorder.push(&row)?;
    }
    Ok(recorder.finish("the example motion")?)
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
    fn csv_header_names_each_value_by_quantity_and_leg() {
        // The documented format: t, then each quantity of `Row::values` for legs A, B, C, the
        // loads as <quantity>_<model>_<leg> with the models in DynamicModel::ALL order.
        let mut expected = vec!["t".to_string()];
        let mut groups: Vec<String> = ["phi10", "phi21", "phi32", "omega10", "epsilon10"]
            .map(String::from)
            .to_vec();
        for model in DynamicModel::ALL {
            groups.push(format!("tau_{model}"));
            groups.push(format!("power_{model}"));
        }
        for group in &groups {
            expected.extend(Leg::ALL.map(|leg| format!("{group}_{leg}")));
        }
        assert_eq!(CSV_HEADER, expected.join(","));
        assert_eq!(expected.len(), row(0.0, 1.0).values().len());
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
    fn incremental_summary_equals_the_batch_summary_along_the_example_motion() {
        let params = RobotParams::agile_wrist();
        let samples = EulerMotion::example().sample(40);
        let rows =
            compute_rows(&ReferenceEngine::new(params.clone()), &samples).expect("example motion");
        let mut accumulator = SummaryAccumulator::new();
        for row in &rows {
            accumulator.push(row);
        }
        let batch = summarise(&rows);
        assert_eq!(accumulator.summary(), batch);
        assert!(batch.iter().all(|s| s.net_work != 0.0), "{batch:?}");

        // Powers that change sign, so the split at zero crossings is exercised too.
        let rows = wiggly_rows(1000);
        let mut accumulator = SummaryAccumulator::new();
        for row in &rows {
            accumulator.push(row);
        }
        let batch = summarise(&rows);
        assert_eq!(accumulator.summary(), batch);
        assert!(
            batch[0].absolute_work > 1.5 * batch[0].net_work.abs(),
            "{batch:?}"
        );
    }

    #[test]
    fn incremental_summary_of_no_rows_and_one_row() {
        let empty = SummaryAccumulator::new().summary();
        assert_eq!(empty, summarise(&[]));
        let mut one = SummaryAccumulator::new();
        one.push(&row(0.5, -3.0));
        assert_eq!(one.summary(), summarise(&[row(0.5, -3.0)]));
        assert_eq!(one.summary()[0].peak_power, 3.0);
    }

    /// Rows with wiggling loads and one spike per series at a different instant each.
    fn wiggly_rows(n: usize) -> Vec<Row> {
        (0..n)
            .map(|j| {
                let t = j as f64 / n as f64;
                let mut r = row(t, (40.0 * t).sin() + 0.1 * (900.0 * t).cos());
                let spike = |k: usize| {
                    if j == 37 + 1009 * k {
                        50.0 + k as f64
                    } else {
                        0.0
                    }
                };
                r.complete.tau[0] += spike(0);
                r.complete.tau[2] -= spike(1);
                r.complete.power[1] += spike(2);
                r.simplified.tau[1] -= spike(3);
                r.simplified.power[2] += spike(4);
                r
            })
            .collect()
    }

    #[test]
    fn decimation_keeps_the_extreme_values_of_every_series_and_bounds_the_rows() {
        // Row counts that end the stream at different stages of the merging.
        for n in [PLOT_ALL_UP_TO + 1, 5_003, 100_000] {
            let rows = wiggly_rows(n);
            let mut decimator = PlotDecimator::new();
            for r in &rows {
                decimator.push(r);
            }
            let size = decimator.bucket_size();
            let kept = decimator.finish();
            assert!(
                kept.len() <= 2 * PLOT_BUCKETS * (2 + 2 * PLOT_SERIES),
                "{}",
                kept.len()
            );
            let buckets = rows.len().div_ceil(size);
            assert!(
                (PLOT_BUCKETS..=2 * PLOT_BUCKETS + 1).contains(&buckets),
                "{n} rows: {buckets} buckets of {size}"
            );
            if n == 100_000 {
                assert!(kept.len() < rows.len() / 10, "{} rows kept", kept.len());
            }
            assert_eq!(kept.first(), rows.first());
            assert_eq!(kept.last(), rows.last());
            assert!(kept.windows(2).all(|w| w[0].t < w[1].t), "time order");
            let extremes = |rows: &[Row]| {
                let mut lo = [f64::INFINITY; PLOT_SERIES];
                let mut hi = [f64::NEG_INFINITY; PLOT_SERIES];
                for r in rows {
                    for (k, v) in plot_series(r).iter().enumerate() {
                        lo[k] = lo[k].min(*v);
                        hi[k] = hi[k].max(*v);
                    }
                }
                (lo, hi)
            };
            assert_eq!(extremes(&kept), extremes(&rows));
            // Every bucket keeps its own extremes and ends (peaks stay visible locally).
            for bucket in rows.chunks(size) {
                let inside: Vec<Row> = kept
                    .iter()
                    .filter(|r| r.t >= bucket[0].t && r.t <= bucket[bucket.len() - 1].t)
                    .copied()
                    .collect();
                assert_eq!(
                    extremes(&inside),
                    extremes(bucket),
                    "bucket at t = {}",
                    bucket[0].t
                );
                assert_eq!(inside.first(), bucket.first());
                assert_eq!(inside.last(), bucket.last());
            }
        }
    }

    #[test]
    fn short_motions_are_plotted_whole() {
        let rows = wiggly_rows(PLOT_ALL_UP_TO);
        let mut decimator = PlotDecimator::new();
        for r in &rows {
            decimator.push(r);
        }
        assert_eq!(decimator.finish(), rows);
    }

    #[test]
    fn first_difference_names_the_field_and_both_values() {
        let expected = RobotParams::agile_wrist();
        assert_eq!(first_difference(&expected, &expected), None);
        let mut given = expected.clone();
        given.name = "another name".into();
        assert_eq!(
            first_difference(&expected, &given),
            None,
            "names are labels"
        );
        given.gravity = [0.0, 0.0, -9.8];
        given.distal.inertia[1][2] = 1e-3;
        assert_eq!(
            first_difference(&expected, &given).as_deref(),
            Some("gravity differs: [0, 0, -9.81] expected, [0, 0, -9.8] given")
        );
        let mut given = expected.clone();
        given.modes[2] = -1;
        assert_eq!(
            first_difference(&expected, &given).as_deref(),
            Some("modes differs: [1, 1, 1] expected, [1, 1, -1] given")
        );
        let mut given = expected.clone();
        given.r = 0.2;
        assert_eq!(
            first_difference(&expected, &given).as_deref(),
            Some("r differs: 0.15 expected, 0.2 given")
        );
        let mut given = expected.clone();
        given.distal.inertia[1][2] = 1e-3;
        let message = first_difference(&expected, &given).expect("differs");
        assert!(
            message.starts_with("distal.inertia differs: [["),
            "{message}"
        );
        assert!(
            message.contains("[0, 0.02025, 0.001], [-0.0064"),
            "{message}"
        );
        assert!(message.ends_with("0.010125]] given"), "{message}");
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
        let plot = torque_plot(&rows, "a test motion");
        assert_eq!(plot.title, "Actuator torques along a test motion");
        assert_eq!(plot.t.len(), 5);
        assert_eq!(plot.complete[1][4], -8.0);
        assert_eq!(plot.simplified[2][0], 5.0);
        assert_eq!(power_plot(&rows, "it").unit, "W");
    }
}

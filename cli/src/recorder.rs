//! The results of a motion, shared by `example` and `torques`: every instant evaluated into a
//! [`Row`] ([`evaluate`]: joint angles, rates, accelerations, torques and powers of both
//! dynamic models), the table of rows ([`CSV_HEADER`], [`write_csv_row`]), the plot data
//! ([`torque_plot`], [`power_plot`]) and [`Recorder`], which streams rows into the output
//! folder (the table row by row, the summary accumulated, the plotted rows decimated by
//! [`PlotDecimator`]), so memory stays bounded however many instants there are (7 MB peak at
//! 10^6 instants).

use std::fmt::Write as _;
use std::io;
use std::path::PathBuf;

use agile_wrist::reference::Dynamics;
use agile_wrist::{DynamicModel, Engine, Leg, ModelError, PlatformMotion};

use crate::output::{OutputError, StagedTable, Staging};
use crate::plot::{self, ComparisonPlot, PlotError};
use crate::summary::{ActuatorSummary, SummaryAccumulator};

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

/// Writes [`CSV_HEADER`] and one line per row (see [`write_csv_row`]).
pub fn write_csv<W: io::Write>(mut out: W, rows: &[Row]) -> io::Result<()> {
    writeln!(out, "{CSV_HEADER}")?;
    for row in rows {
        write_csv_row(&mut out, row)?;
    }
    out.flush()
}

/// Writes one line of the table ([`csv_line`]).
pub fn write_csv_row<W: io::Write>(mut out: W, row: &Row) -> io::Result<()> {
    out.write_all(csv_line(row).as_bytes())
}

/// One line of the table, with its line break: every number as `{:.16e}` (17 significant
/// digits, so it reads back to the same `f64`).
pub fn csv_line(row: &Row) -> String {
    let mut line = String::with_capacity(COLUMNS * 25);
    for (j, value) in row.values().iter().enumerate() {
        if j > 0 {
            line.push(',');
        }
        // Writing into a String cannot fail.
        let _ = write!(line, "{value:.16e}");
    }
    line.push('\n');
    line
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

/// What [`Recorder::finish`] wrote, and the figures of the motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Recorded {
    /// Number of instants (rows of the table).
    pub instants: usize,
    /// Time of the first and the last instant `[s]`.
    pub t_range: (f64, f64),
    /// See [`crate::summary::summarise`].
    pub summary: Vec<ActuatorSummary>,
    /// The files written: the table, `torques.svg`, `powers.svg`.
    pub files: Vec<PathBuf>,
}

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
    table: StagedTable,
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
        let table = staging.table(0, CSV_HEADER)?;
        Ok(Self {
            staging,
            table,
            summary: SummaryAccumulator::new(),
            plot: PlotDecimator::new(),
            instants: 0,
            t_range: (0.0, 0.0),
        })
    }

    /// Records the next row (rows in time order).
    pub fn push(&mut self, row: &Row) -> Result<(), RecordError> {
        self.table.write_line(&csv_line(row))?;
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
    pub fn finish(self, motion: &str) -> Result<Recorded, RecordError> {
        let Self {
            mut staging,
            table,
            summary,
            plot,
            instants,
            t_range,
        } = self;
        table.finish()?;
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
        Ok(Recorded {
            instants,
            t_range,
            summary: summary.summary(),
            files,
        })
    }
}

/// Rows made up for the tests of the recorder and the summary.
#[cfg(test)]
pub(crate) mod test_rows {
    use super::*;

    pub fn row(t: f64, power: f64) -> Row {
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

    /// Rows with wiggling loads and one spike per series at a different instant each.
    pub fn wiggly_rows(n: usize) -> Vec<Row> {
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
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::test_rows::{row, wiggly_rows};
    use super::*;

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

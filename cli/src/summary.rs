//! The summary of a recorded motion: peaks and work of every actuator under both dynamic
//! models, from all rows at once ([`summarise`]) or accumulated row by row in constant memory
//! ([`SummaryAccumulator`], the same numbers), and its aligned text table
//! ([`format_summary`]), printed by `example` and `torques`.

use std::fmt::Write as _;

use agile_wrist::{DynamicModel, Leg};

use crate::recorder::Row;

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

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use agile_wrist::trajectory::EulerMotion;
    use agile_wrist::{ReferenceEngine, RobotParams};

    use super::*;
    use crate::recorder::evaluate;
    use crate::recorder::test_rows::{row, wiggly_rows};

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
        let engine = ReferenceEngine::new(params.clone());
        let rows = samples
            .iter()
            .map(|(t, motion)| evaluate(&engine, *t, motion))
            .collect::<Result<Vec<Row>, _>>()
            .expect("example motion");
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
}

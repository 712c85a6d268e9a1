//! The targets of the issue, judged from the report's data: (a) speed-up of the complete
//! model, (b) its trigonometric calls, square roots and arithmetic, (c) the simplified model's
//! share of arithmetic, (d) its time per call.

use crate::report::{ReportData, COMPLETE, SIMPLIFIED};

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::fixture::{estimate, fixture};
    use crate::report::inputs::estimates::Timings;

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
}

//! The markdown of the report, one module per section (or group of sections), every table a
//! [`Table`](crate::report::markdown::Table); [`render`] puts them in order.

pub mod cost_facts;
pub mod f32_accuracy;
pub mod fixed_cost;
pub mod method;
pub mod peers;
pub mod summary;
pub mod timings;

use crate::report::{ReportData, COMPLETE};

/// The markdown report.
pub fn render(data: &ReportData) -> String {
    let mut md = String::new();
    summary::render_header(&mut md, data);
    summary::render_targets(&mut md, data);
    summary::render_main_table(&mut md, data);
    md.push_str(&peers::render_section(
        &data.casadi_peer,
        data.timings.mean(COMPLETE, "reference"),
    ));
    timings::render_example_motion(&mut md, data);
    timings::render_wrapper(&mut md, data);
    fixed_cost::render_fixed_cost(&mut md, &data.fixed_cost, &data.generated_fingerprint);
    f32_accuracy::render_f32_accuracy(&mut md, &data.f32_accuracy);
    timings::render_precision(&mut md, data);
    timings::render_atan2(&mut md, data);
    timings::render_batch(&mut md, data);
    md.push_str(&cost_facts::render_section(
        &data.cost_facts,
        &data.entry_points,
    ));
    timings::render_estimates(&mut md, data);
    method::render_method(&mut md);
    md
}

/// The verdict on a target: `yes`, `**NO**` or `not judged`.
pub fn yes_no(met: Option<bool>) -> &'static str {
    match met {
        Some(true) => "yes",
        Some(false) => "**NO**",
        None => "not judged",
    }
}
/// A time per call \[ns\] to one decimal, `-` when not measured.
pub fn ns(x: Option<f64>) -> String {
    x.map_or_else(|| "-".to_string(), |t| format!("{t:.1}"))
}

/// `a / b` as `1.23x`, `-` when either is not measured.
pub fn ratio(a: Option<f64>, b: Option<f64>) -> String {
    match (a, b) {
        (Some(a), Some(b)) => format!("{:.2}x", a / b),
        _ => "-".to_string(),
    }
}
/// `lo` or `lo to hi`: a range of instruction counts.
pub fn ir_range((lo, hi): (u64, u64)) -> String {
    if lo == hi {
        lo.to_string()
    } else {
        format!("{lo} to {hi}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::fixture::{fixture, ops};

    #[test]
    fn report_has_the_table_targets_and_peers() {
        let md = render(&fixture());
        for expected in [
            "cargo xtask report --out BENCHMARKS.md",
            "Test CPU, 2 logical CPUs, linux x86_64",
            "agile-wrist 0.1.0",
            "rustc 1.95.0",
            "| `inverse_dynamics_complete` | 232 | 396 | 7 | 3 | 638 | 3 | 0 | 90.0 | 1890.0 | 21.0x | 7.09 | +30.0 |",
            "| (c) simplified against complete | at most 60 % of the complete model's arithmetic | 62.2 % (397 / 638) | **NO** |",
            "**Not met: (c) simplified against complete.**",
            "## Compared with other code generators\n\nNot measured: `target/casadi-peer.tsv` is missing. Run `scripts/casadi-peer.sh`",
            "+30.0 ns (+33 %)",
            "| generated | 88.0 | 88.0 |",
            "Not measured: `target/fixed-cost.tsv` is missing",
            "| `wrapper_overhead/raw` | `wrapper_overhead` | 90.0 | 89.0 to 91.0 | 90.0 |",
        ] {
            assert!(md.contains(expected), "missing {expected:?} in\n{md}");
        }
    }
    #[test]
    fn stale_generated_code_is_flagged() {
        assert!(!render(&fixture()).contains("Warning"));
        let mut data = fixture();
        data.generated_up_to_date = false;
        let md = render(&data);
        assert!(
            md.contains("**Warning: the checked-in generated code"),
            "{md}"
        );
    }
    #[test]
    fn report_says_all_targets_met_when_they_are() {
        let mut data = fixture();
        data.entry_points[3].ops = ops(100, 200, 7, 3, 3, 0);
        let md = render(&data);
        assert!(md.contains("All targets are met."), "{md}");
        assert!(!md.contains("**NO**"), "{md}");
    }
}

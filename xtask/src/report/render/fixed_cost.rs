//! The section "Fixed cost": callgrind's instruction counts per entry point and state, and
//! whether the generated code executes the same number in every state.

use std::fmt::Write as _;
use std::path::PathBuf;

use super::ir_range;
use crate::report::fingerprint::FINGERPRINT_KEY;
use crate::report::inputs::fixed_cost::{
    summarize_fixed_cost, FixedCost, FixedCostSummary, PLATFORM_ATAN2_ROW,
};
use crate::report::markdown::{Align, Table};

/// The section, or how to measure it; `current` is the fingerprint of the generated code now.
pub fn render_fixed_cost(md: &mut String, fixed: &Result<FixedCost, PathBuf>, current: &str) {
    md.push_str("## Fixed cost (callgrind instruction counts)\n\n");
    let table = match fixed {
        Ok(table) => table,
        Err(path) => {
            let _ = writeln!(
                md,
                "Not measured: `{}` is missing. Run `scripts/fixed-cost.sh` (needs valgrind), \
                 then this report again.\n",
                path.display()
            );
            return;
        }
    };
    md.push_str(
        "Instructions executed by one call of each generated entry point (`Ir`, counted by \
         `valgrind --tool=callgrind` with collection on only inside the `#[inline(never)]` \
         wrapper of `probes/src/bin/fixed_cost.rs`), one process per state. \"Generated code\" is \
         everything but libm: `sqrt` compiles to one instruction and `atan2` is the generated \
         branch-free function (docs/model.md section 13). The rows `atan2` and \
         `atan2_platform` measure one call of the generated `atan2` and of the system libm's \
         (`f64::atan2`, whose path depends on its arguments) at the plane point listed with \
         each state.\n\n",
    );
    if !table.meta.is_empty() {
        let meta: Vec<String> = table
            .meta
            .iter()
            .map(|(k, v)| format!("{k}: {v}"))
            .collect();
        let _ = writeln!(md, "Measured with {}.\n", meta.join("; "));
    }
    let measured = table
        .meta
        .iter()
        .find(|(k, _)| k == FINGERPRINT_KEY)
        .map(|(_, v)| v.as_str());
    if measured.is_some_and(|m| m != current) {
        let _ = writeln!(
            md,
            "**Stale: these counts were measured on other generated code (fingerprint {}, the \
             code now is {current}). Rerun `scripts/fixed-cost.sh`, then this report.**\n",
            measured.unwrap_or_default()
        );
    }
    let mut states = Table::new([("state", Align::Left), ("description", Align::Left)]);
    let mut seen: Vec<&str> = Vec::new();
    for r in &table.rows {
        if !seen.contains(&r.state.as_str()) {
            seen.push(&r.state);
            states.row([r.state.as_str(), r.description.as_str()]);
        }
    }
    md.push_str(&states.render());
    let mut rows = Table::new([
        ("entry point", Align::Left),
        ("state", Align::Left),
        ("generated code [Ir]", Align::Right),
        ("libm [Ir]", Align::Right),
        ("total [Ir]", Align::Right),
    ]);
    for r in &table.rows {
        rows.row([
            format!("`{}`", r.entry),
            r.state.clone(),
            r.code_ir.to_string(),
            r.libm_ir.to_string(),
            r.total_ir.to_string(),
        ]);
    }
    md.push('\n');
    md.push_str(&rows.render());
    let mut per_entry = Table::new([
        ("entry point", Align::Left),
        ("states", Align::Right),
        ("generated code [Ir]", Align::Right),
        ("same in every state", Align::Left),
        ("libm [Ir]", Align::Right),
    ]);
    let summary = summarize_fixed_cost(&table.rows);
    for s in &summary {
        let same = if s.entry == PLATFORM_ATAN2_ROW {
            "(libm, for comparison)"
        } else if s.fixed() {
            "yes"
        } else {
            "**NO**"
        };
        per_entry.row([
            format!("`{}`", s.entry),
            s.states.to_string(),
            ir_range(s.code),
            same.to_string(),
            ir_range(s.libm),
        ]);
    }
    md.push('\n');
    md.push_str(&per_entry.render());
    md.push('\n');
    let calls_libm: Vec<String> = summary
        .iter()
        .filter(|s| s.entry != PLATFORM_ATAN2_ROW && s.libm.1 > 0)
        .map(|s| format!("`{}`", s.entry))
        .collect();
    // The platform's atan2 is measured for comparison: its cost is not the generated code's.
    let generated: Vec<&FixedCostSummary> = summary
        .iter()
        .filter(|s| s.entry != PLATFORM_ATAN2_ROW)
        .collect();
    let all_fixed = generated.iter().all(|s| s.fixed());
    if all_fixed && calls_libm.is_empty() {
        md.push_str(
            "The generated code executes the same number of instructions in every state, for \
             every entry point, and calls nothing in libm: the cost of a call does not depend \
             on its input.\n\n",
        );
    } else if all_fixed {
        let _ = writeln!(
            md,
            "The generated code executes the same number of instructions in every state, for \
             every entry point; only the instructions spent inside libm vary (called by {}).\n",
            calls_libm.join(", ")
        );
    } else {
        md.push_str(
            "**The generated code does NOT execute the same number of instructions in every \
             state** (see the rows marked NO).\n\n",
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::fixture::{fixture, FIXED_COST};
    use crate::report::inputs::fixed_cost::parse_fixed_cost;
    use crate::report::render::render;

    #[test]
    fn fixed_cost_table_is_parsed_and_summarized() {
        let table = parse_fixed_cost(FIXED_COST).expect("valid table");
        assert_eq!(table.meta[0], ("valgrind".into(), "valgrind-3.19.0".into()));
        assert_eq!(table.rows.len(), 4);
        let summary = summarize_fixed_cost(&table.rows);
        assert_eq!(summary.len(), 2);
        assert!(summary.iter().all(FixedCostSummary::fixed));
        assert_eq!(summary[0].libm, (1200, 1283));
        let mut data = fixture();
        data.fixed_cost = Ok(table);
        let md = render(&data);
        for expected in [
            "| `inverse_kinematics` | 2 | 450 | yes | 1200 to 1283 |",
            "| tilted | tilted pose |",
            "same number of instructions in every state, for every entry point",
            "Measured with valgrind: valgrind-3.19.0; date: 2026-01-02.",
        ] {
            assert!(md.contains(expected), "missing {expected:?} in\n{md}");
        }
    }
    #[test]
    fn fixed_cost_of_other_generated_code_is_flagged_stale() {
        let mut data = fixture();
        let same = format!(
            "# generated code: {}\n{FIXED_COST}",
            data.generated_fingerprint
        );
        data.fixed_cost = Ok(parse_fixed_cost(&same).expect("valid table"));
        assert!(!render(&data).contains("Stale"));
        let other = format!("# generated code: ffffffffffffffff\n{FIXED_COST}");
        data.fixed_cost = Ok(parse_fixed_cost(&other).expect("valid table"));
        let md = render(&data);
        assert!(md.contains("**Stale: these counts were measured on other generated code (fingerprint ffffffffffffffff"), "{md}");
    }
    #[test]
    fn varying_fixed_cost_is_reported() {
        let text = FIXED_COST.replace("1500\t0\t1500\ttilted", "1510\t0\t1510\ttilted");
        let mut data = fixture();
        data.fixed_cost = Ok(parse_fixed_cost(&text).expect("valid table"));
        let md = render(&data);
        assert!(
            md.contains("| `inverse_dynamics_complete` | 2 | 1500 to 1510 | **NO** | 0 |"),
            "{md}"
        );
        assert!(md.contains("does NOT execute the same number"), "{md}");
    }
}

//! The head of the report: how to refresh it, the machine and versions, the targets and the
//! table of time per call and operation counts.

use std::fmt::Write as _;

use agile_wrist_codegen::OpCounts;

use super::timings::wrapper_overhead;
use super::{ns, yes_no};
use crate::report::markdown::{Align, Table};
use crate::report::targets::targets;
use crate::report::{ReportData, COMPLETE, REFRESH_COMMANDS};

pub fn render_header(md: &mut String, data: &ReportData) {
    md.push_str("# Benchmarks\n\n");
    md.push_str(
        "<!-- Written by `cargo xtask report` (xtask/src/report/); do not edit by hand. -->\n\n",
    );
    md.push_str(
        "Refresh this file from the workspace root, on an otherwise idle machine (the benches \
         take about 6 minutes; the scripts are optional: without their tables the sections \
         say how to make them):\n\n```sh\n",
    );
    for c in REFRESH_COMMANDS {
        md.push_str(c);
        md.push('\n');
    }
    md.push_str("```\n\n");
    let m = &data.machine;
    let _ = writeln!(
        md,
        "- Machine: {}, {} logical CPUs, {}",
        m.cpu, m.logical_cpus, m.os
    );
    let _ = writeln!(
        md,
        "- Versions: agile-wrist {} (generated code for the robot \"{}\"), {}",
        data.crate_version, data.robot, data.rustc
    );
    let _ = writeln!(
        md,
        "- Benchmarks saved: {}; report written: {}",
        data.measured.as_deref().unwrap_or("unknown"),
        data.written
    );
    md.push('\n');
    if !data.generated_up_to_date {
        md.push_str(
            "**Warning: the checked-in generated code (`generated/src/agile_wrist.rs`) is not \
             what the generator makes now, so the operation counts below may not describe the \
             measured code. Regenerate it (`UPDATE_GENERATED=1 cargo test --workspace --test \
             generated_code`), then rerun the benches and this report.**\n\n",
        );
    }
}

pub fn render_targets(md: &mut String, data: &ReportData) {
    md.push_str("## Targets\n\n");
    let list = targets(data);
    let mut table = Table::new(["target", "required", "measured", "met"].map(|c| (c, Align::Left)));
    for t in &list {
        table.row([
            t.label.to_string(),
            t.required.clone(),
            t.measured.clone(),
            yes_no(t.met).to_string(),
        ]);
    }
    md.push_str(&table.render());
    md.push('\n');
    let missed: Vec<&str> = list
        .iter()
        .filter(|t| t.met == Some(false))
        .map(|t| t.label)
        .collect();
    let unjudged = list.iter().filter(|t| t.met.is_none()).count();
    if missed.is_empty() && unjudged == 0 {
        md.push_str("All targets are met.\n\n");
    } else {
        if !missed.is_empty() {
            let _ = writeln!(md, "**Not met: {}.**", missed.join("; "));
        }
        if unjudged > 0 {
            let _ = writeln!(
                md,
                "{unjudged} target(s) could not be judged (not measured)."
            );
        }
        md.push('\n');
    }
}

pub fn render_main_table(md: &mut String, data: &ReportData) {
    md.push_str("## Time per call and operation counts\n\n");
    let columns = std::iter::once(("entry point", Align::Left)).chain(
        OpCounts::COLUMN_NAMES
            .into_iter()
            .chain([
                "generated [ns/call]",
                "reference [ns/call]",
                "speed-up",
                "arithmetic ops/ns",
                "wrapper overhead [ns/call]",
            ])
            .map(|c| (c, Align::Right)),
    );
    let mut table = Table::new(columns);
    let overhead = wrapper_overhead(&data.timings);
    for e in &data.entry_points {
        let o = e.ops;
        let generated = data.timings.mean(&e.name, "generated");
        let reference = data.timings.mean(&e.name, "reference");
        let speed_up = data.speed_up(&e.name);
        let per_ns = generated.map(|t| o.arithmetic() as f64 / t);
        let wrapper = if e.name == COMPLETE {
            overhead.map_or_else(|| "-".into(), |(d, _)| format!("{d:+.1}"))
        } else {
            "-".into()
        };
        let cells = std::iter::once(format!("`{}`", e.name))
            .chain(o.columns().map(|n| n.to_string()))
            .chain([
                ns(generated),
                ns(reference),
                speed_up.map_or_else(|| "-".into(), |s| format!("{s:.1}x")),
                per_ns.map_or_else(|| "-".into(), |p| format!("{p:.2}")),
                wrapper,
            ]);
        table.row(cells);
    }
    md.push_str(&table.render());
    md.push_str(
        "\nOperation counts are the generator's (`agile-wrist ops`), after simplification and \
         dead-code elimination; arithmetic = add/sub + mul + div + neg (sqrt and atan2 are \
         counted apart). Arithmetic ops/ns = arithmetic / generated ns per call. Times are \
         criterion's mean over a batch of 1,024 random reachable states; the wrapper overhead \
         (safe wrapper minus raw function, complete model only) is detailed below.\n\n",
    );
    let with_atan2: Vec<String> = data
        .entry_points
        .iter()
        .filter(|e| e.ops.atan2 > 0)
        .map(|e| format!("`{}` ({} calls)", e.name, e.ops.atan2))
        .collect();
    if !with_atan2.is_empty() {
        let which = match agile_wrist_codegen::Options::generated_crate(
            agile_wrist_codegen::Precision::F64,
        )
        .atan2
        {
            agile_wrist_codegen::Atan2::BranchFree => {
                "call the generated branch-free `atan2` (docs/model.md section 13: 1 division, \
                 21 multiplications, 21 additions and about 20 integer operations per call, no \
                 branch); the fixed-cost section compares it with the system libm's"
            }
            agile_wrist_codegen::Atan2::Platform => {
                "call the system libm's `atan2`; the fixed-cost section shows the instructions \
                 spent there"
            }
        };
        let _ = writeln!(md, "{} {which}.\n", with_atan2.join(" and "));
    }
}

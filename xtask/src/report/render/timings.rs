//! The sections read from criterion's estimates beside the main table: the example motion, the
//! safe wrapper, f32 against f64, atan2, the batch forms and the list of all estimates.

use std::fmt::Write as _;

use super::{ir_range, ns, ratio, yes_no};
use crate::report::inputs::estimates::*;
use crate::report::inputs::fixed_cost::{summarize_fixed_cost, PLATFORM_ATAN2_ROW};
use crate::report::markdown::{Align, Table};
use crate::report::ReportData;

/// The complete inverse dynamics over the example motion, both engines.
pub fn render_example_motion(md: &mut String, data: &ReportData) {
    md.push_str("## Example motion\n\n");
    md.push_str(
        "Complete inverse dynamics over the example motion of docs/model.md section 8 (1,000 instants, \
         `EulerMotion::example().sample(999)`):\n\n",
    );
    let mut table = Table::new([
        ("engine", Align::Left),
        ("per instant [ns]", Align::Right),
        ("whole motion [µs]", Align::Right),
    ]);
    for id in ["generated", "reference"] {
        let t = data.timings.mean(EXAMPLE_MOTION, id);
        // ns per instant x 1,000 instants / 1,000 ns per us.
        let whole = t.map_or_else(
            || "-".into(),
            |t| format!("{:.1}", t * EXAMPLE_INSTANTS / 1000.0),
        );
        table.row([id.to_string(), ns(t), whole]);
    }
    md.push_str(&table.render());
    if let Some(s) = data.speed_up(EXAMPLE_MOTION) {
        let _ = writeln!(md, "\nSpeed-up over the whole motion: {s:.1}x.");
    }
    md.push('\n');
}

/// Wrapper minus raw time per call \[ns\] and as a fraction of the raw time.
pub fn wrapper_overhead(t: &Timings) -> Option<(f64, f64)> {
    let raw = t.mean(WRAPPER_OVERHEAD, "raw")?;
    let wrapper = t.mean(WRAPPER_OVERHEAD, "wrapper")?;
    Some((wrapper - raw, (wrapper - raw) / raw))
}

/// The safe wrapper against the raw generated function.
pub fn render_wrapper(md: &mut String, data: &ReportData) {
    md.push_str("## Safe wrapper overhead\n\n");
    let t = &data.timings;
    let (Some(raw), Some(wrapper), Some((d, f))) = (
        t.mean(WRAPPER_OVERHEAD, "raw"),
        t.mean(WRAPPER_OVERHEAD, "wrapper"),
        wrapper_overhead(t),
    ) else {
        md.push_str("Not measured.\n\n");
        return;
    };
    let _ = writeln!(
        md,
        "`agile_wrist::generated::inverse_dynamics(&motion, DynamicModel::Complete)` (checks \
         that the inputs are finite and R a rotation, converts to arrays, calls the generated \
         function, turns the validity figures into errors) takes {wrapper:.1} ns per call \
         against {raw:.1} ns for the raw `inverse_dynamics_complete` on the same batch: \
         {d:+.1} ns ({:+.0} %).\n",
        100.0 * f
    );
}

/// The f32-against-f64 time table: per entry point, both times and their ratio.
pub fn render_precision(md: &mut String, data: &ReportData) {
    md.push_str("## f32 against f64 (time)\n\n");
    md.push_str(
        "The generated code of the example robot in both precisions \
         (`agile_wrist_generated` and `agile_wrist_generated::f32`), on the same states (the \
         f32 inputs rounded once from the f64 ones), `cargo bench -p agile-wrist --bench \
         precision`.\n\n",
    );
    let mut table = Table::new([
        ("entry point", Align::Left),
        ("f64 [ns/call]", Align::Right),
        ("f32 [ns/call]", Align::Right),
        ("f64 / f32", Align::Right),
    ]);
    for name in PRECISION_ENTRY_POINTS {
        let group = precision_group(name);
        let (f64_ns, f32_ns) = (
            data.timings.mean(&group, "f64"),
            data.timings.mean(&group, "f32"),
        );
        table.row([
            format!("`{name}`"),
            ns(f64_ns),
            ns(f32_ns),
            ratio(f64_ns, f32_ns),
        ]);
    }
    md.push_str(&table.render());
    md.push('\n');
}

/// The generated `atan2` against the platform's: time per call and, from the fixed-cost
/// table, instructions per call.
pub fn render_atan2(md: &mut String, data: &ReportData) {
    md.push_str("## atan2: branch-free against the platform\n\n");
    md.push_str(
        "The generated `atan2` (docs/model.md section 13: at most 2 ulp from the platform's, \
         no branch) against the system libm's `atan2` (glibc, correctly rounded), on the same \
         1,024 points of [-1, 1]^2, `cargo bench -p agile-wrist --bench atan2`.\n\n",
    );
    let mut table = Table::new([
        ("precision", Align::Left),
        ("branch-free [ns/call]", Align::Right),
        ("platform [ns/call]", Align::Right),
        ("platform / branch-free", Align::Right),
    ]);
    for (group, precision) in ATAN2_GROUPS.iter().zip(["f64", "f32"]) {
        let (ours, platform) = (
            data.timings.mean(group, "branch_free"),
            data.timings.mean(group, "platform"),
        );
        table.row([
            precision.to_string(),
            ns(ours),
            ns(platform),
            ratio(platform, ours),
        ]);
    }
    md.push_str(&table.render());
    if let Ok(table) = &data.fixed_cost {
        let summary = summarize_fixed_cost(&table.rows);
        let find = |entry: &str| summary.iter().find(|s| s.entry == entry);
        if let (Some(ours), Some(platform)) = (find("atan2"), find(PLATFORM_ATAN2_ROW)) {
            let _ = writeln!(
                md,
                "\nInstructions per call (callgrind, f64, at the {} plane points of the \
                 fixed-cost states): branch-free {}, platform {}.",
                ours.states,
                ir_range(ours.total),
                ir_range(platform.total)
            );
        }
    }
    md.push('\n');
}

/// The batch table: per group, the time per state of every form and the speed-ups.
pub fn render_batch(md: &mut String, data: &ReportData) {
    md.push_str("## Batch evaluation\n\n");
    md.push_str(
        "The batch forms (`agile_wrist::batch`, bit-identical to the scalar functions) beside \
         the scalar generated function, in one criterion run on the same 4,096 random reachable \
         states, time per state [ns] (`cargo bench -p agile-wrist --bench batch --features \
         rayon`). `batch`: the safe wrapper, which runs the AVX module (256-bit vectors: 4 `f64` \
         or 8 `f32` states per instruction) when the CPU has AVX; `SSE2`: the 128-bit module (2 \
         or 4 states), the x86-64 baseline; `portable`: the array module, compiled for the \
         baseline target; `par`: the wrapper split across all cores by rayon (`-` when not \
         measured).\n\n",
    );
    let mut table = Table::new(
        std::iter::once(("group", Align::Left))
            .chain(
                [
                    "scalar",
                    "batch",
                    "SSE2",
                    "portable",
                    "par",
                    "scalar / batch",
                    "batch / par",
                    "target",
                ]
                .map(|c| (c, Align::Right)),
            )
            .chain([("met", Align::Left)]),
    );
    for (group, target) in BATCH_GROUPS {
        let t = |id: &str| data.timings.mean(group, id);
        let batch = t("batch");
        let met = match (target, batch) {
            (Some(target), Some(b)) => yes_no(Some(b <= target)),
            _ => "-",
        };
        table.row([
            format!("`{group}`"),
            ns(t("scalar")),
            ns(batch),
            ns(t("batch_sse2")),
            ns(t("batch_portable")),
            ns(t(BATCH_PAR)),
            ratio(t("scalar"), batch),
            ratio(batch, t(BATCH_PAR)),
            target.map_or_else(|| "-".to_string(), |x| format!("{x:.0}")),
            met.to_string(),
        ]);
    }
    md.push_str(&table.render());
    md.push('\n');
    // Beside the measured peer: CasADi's complete model, from its own run (peers section).
    let casadi = data
        .casadi_peer
        .as_ref()
        .ok()
        .and_then(|p| p.get("casadi", "complete"))
        .map(|row| row.ns);
    let complete = |group: &str, id: &str| data.timings.mean(group, id);
    if let (Some(casadi), Some(f64_batch), Some(f32_batch)) = (
        casadi,
        complete("batch_inverse_dynamics_complete_f64", "batch"),
        complete("batch_inverse_dynamics_complete_f32", "batch"),
    ) {
        let par = |group: &str| {
            complete(group, BATCH_PAR)
                .map_or_else(String::new, |p| format!(", {:.1}x with rayon", casadi / p))
        };
        let _ = writeln!(
            md,
            "Beside CasADi's generated C for the same complete inverse dynamics ({casadi:.1} ns \
             per call, measured in the peers section's own run on this machine): the f64 batch \
             is {:.1}x faster per state{}, the f32 batch {:.1}x{}.\n",
            casadi / f64_batch,
            par("batch_inverse_dynamics_complete_f64"),
            casadi / f32_batch,
            par("batch_inverse_dynamics_complete_f32"),
        );
    }
}

/// Every estimate the report read, with its interval and median.
pub fn render_estimates(md: &mut String, data: &ReportData) {
    md.push_str("## All criterion estimates\n\n");
    let mut table = Table::new([
        ("benchmark", Align::Left),
        ("bench target", Align::Left),
        ("mean [ns/call]", Align::Right),
        ("95 % interval of the mean", Align::Left),
        ("median [ns/call]", Align::Right),
    ]);
    for b in benchmarks(&data.entry_points) {
        let (name, bench) = (format!("`{}`", b.name()), format!("`{}`", b.bench));
        match data.timings.get(&b.group, b.id) {
            Some(e) => table.row([
                name,
                bench,
                format!("{:.1}", e.mean),
                format!("{:.1} to {:.1}", e.mean_lower, e.mean_upper),
                format!("{:.1}", e.median),
            ]),
            None => table.row([name, bench, "-".into(), "-".into(), "-".into()]),
        };
    }
    md.push_str(&table.render());
    md.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::fixture::{estimate, fixture};

    #[test]
    fn batch_table_gives_speed_ups_and_the_target_verdict() {
        let mut data = fixture();
        let group = BATCH_GROUPS[0].0;
        for (id, mean) in [
            ("scalar", 72.0),
            ("batch", 24.0),
            ("batch_sse2", 36.0),
            ("batch_portable", 70.0),
            (BATCH_PAR, 12.0),
        ] {
            data.timings.insert(group, id, estimate(mean));
        }
        let mut md = String::new();
        render_batch(&mut md, &data);
        assert!(md.contains("## Batch evaluation"), "{md}");
        assert!(
            md.contains(&format!(
                "| `{group}` | 72.0 | 24.0 | 36.0 | 70.0 | 12.0 | 3.00x | 2.00x | 25 | yes |"
            )),
            "{md}"
        );
        // Unmeasured groups show dashes, not a verdict.
        let f32_group = BATCH_GROUPS[1].0;
        assert!(
            md.contains(&format!(
                "| `{f32_group}` | - | - | - | - | - | - | - | 15 | - |"
            )),
            "{md}"
        );
    }
}

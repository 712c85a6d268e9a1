//! The section "Cost facts": per entry point, the generator's operation counts and, per target,
//! code size and stack frame (`inputs::cost_facts`).

use agile_wrist_codegen::EntryPoint;

use crate::report::inputs::cost_facts::{CostFacts, TARGETS};
use crate::report::markdown::{Align, Table};

/// The `code / stack` cells of `entry` on every target (`-` where not measured).
fn target_cells<'a>(facts: &'a CostFacts, entry: &'a str) -> impl Iterator<Item = String> + 'a {
    TARGETS.iter().map(move |(target, _)| {
        match facts.rows.get(&(entry.to_string(), target.to_string())) {
            Some((code, stack)) => format!("{code} / {stack}"),
            None => "-".to_string(),
        }
    })
}

/// The "Cost facts" section: per entry point, the generator's operation counts and, per
/// target, code size and stack; `Err(path)` says how to measure.
pub fn render_section(
    facts: &Result<CostFacts, std::path::PathBuf>,
    entries: &[EntryPoint],
) -> String {
    let mut md = String::from("## Cost facts\n\n");
    let facts = match facts {
        Ok(f) => f,
        Err(path) => {
            md.push_str(&format!(
                "Not measured: `{}` is missing. Run `scripts/cost-facts.sh` (installs \
                 gcc-arm-none-eabi if needed), then write the report again.\n\n",
                path.display()
            ));
            return md;
        }
    };
    md.push_str(
        "Machine code [bytes] and stack frame [bytes] of one call of each entry point, per \
         target (`scripts/cost-facts.sh`); operation counts from the generator (`agile-wrist \
         ops`). C: `agile-wrist codegen --lang c`, size from `nm -S`, stack from gcc's \
         `-fstack-usage`. Rust: the `extern \"C\"` functions of `agile-wrist-capi` (each the \
         generated function inlined behind its null checks), stack from the disassembly: \
         pushes, the `sub` of %rsp and the deepest use of the red zone. The Rust functions \
         have the branch-free `atan2` inlined; the C functions call `aw_atan2` (row `atan2`) \
         where gcc does not inline it, and its size is not included in theirs.\n\n",
    );
    if !facts.meta.is_empty() {
        let meta: Vec<String> = facts
            .meta
            .iter()
            .map(|(k, v)| format!("{k}: {v}"))
            .collect();
        md.push_str(&format!("Measured with {}.\n\n", meta.join("; ")));
    }
    let descriptions: Vec<String> = TARGETS
        .iter()
        .map(|(_, description)| format!("{description}: code / stack [bytes]"))
        .collect();
    let mut table = Table::new(
        [("entry point".to_string(), Align::Left)]
            .into_iter()
            .chain(
                ["arithmetic", "sqrt", "atan2"]
                    .map(String::from)
                    .into_iter()
                    .chain(descriptions)
                    .map(|c| (c, Align::Right)),
            ),
    );
    for e in entries {
        let counts = [e.ops.arithmetic(), e.ops.sqrt, e.ops.atan2].map(|n| n.to_string());
        table.row(
            std::iter::once(format!("`{}`", e.name))
                .chain(counts)
                .chain(target_cells(facts, &e.name)),
        );
    }
    if facts.rows.keys().any(|(entry, _)| entry == "atan2") {
        let counts = ["`atan2` (branch-free)", "-", "-", "-"].map(String::from);
        table.row(counts.into_iter().chain(target_cells(facts, "atan2")));
    }
    md.push_str(&table.render());
    md.push('\n');
    md
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::inputs::cost_facts::parse_cost_facts;
    use agile_wrist_codegen::OpCounts;

    const TABLE: &str = "# gcc: gcc 12.2.0\n# date: 2026-12-15 19:59 UTC\n\
        entry\ttarget\tcode_bytes\tstack_bytes\n\
        inverse_dynamics_complete\tc-cortex-m4f-f32\t4106\t304\n\
        inverse_dynamics_complete\trust-x86-64\t5949\t1032\n";

    #[test]
    fn cost_facts_table_is_parsed_and_rendered_with_the_operation_counts() {
        let facts = parse_cost_facts(TABLE).expect("valid table");
        assert_eq!(facts.meta.len(), 2);
        let entries = vec![EntryPoint {
            name: "inverse_dynamics_complete".into(),
            ops: OpCounts {
                add_sub: 228,
                mul: 381,
                div: 4,
                neg: 3,
                sqrt: 3,
                atan2: 0,
            },
        }];
        let md = render_section(&Ok(facts), &entries);
        assert!(
            md.contains(
                "| `inverse_dynamics_complete` | 616 | 3 | 0 | 5949 / 1032 | - | 4106 / 304 | - |"
            ),
            "{md}"
        );
        assert!(md.contains("gcc: gcc 12.2.0"), "{md}");
    }

    #[test]
    fn malformed_cost_facts_name_the_line_and_a_missing_table_says_how_to_measure() {
        let err = parse_cost_facts("entry\ttarget\tcode_bytes\tstack_bytes\na\tb\tx\t1\n")
            .expect_err("not a number");
        assert_eq!(err.line, 2);
        let err = parse_cost_facts("a\tb\n").expect_err("two cells");
        assert!(err.to_string().contains("4 tab-separated"), "{err}");
        let md = render_section(&Err("target/cost-facts.tsv".into()), &[]);
        assert!(md.contains("scripts/cost-facts.sh"), "{md}");
    }
}

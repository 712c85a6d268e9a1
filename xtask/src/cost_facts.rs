//! Cost facts of the generated entry points (machine-code size and stack frame per target),
//! measured by `scripts/cost-facts.sh` into `target/cost-facts.tsv` and rendered into
//! BENCHMARKS.md's "Cost facts" section with the generator's operation counts.
//!
//! The table: `# key: value` lines (tool versions, date), a header line starting with
//! `entry`, then tab-separated `entry target code_bytes stack_bytes` rows.

use std::collections::BTreeMap;

use agile_wrist_codegen::EntryPoint;

/// Default `--cost-facts`: the table written by `scripts/cost-facts.sh`.
pub const DEFAULT_COST_FACTS: &str = "target/cost-facts.tsv";

/// Targets in the order of the table's columns, with their description.
pub const TARGETS: [(&str, &str); 4] = [
    (
        "rust-x86-64",
        "Rust, x86-64 (agile-wrist-capi, profile capi = release)",
    ),
    ("c-x86-64-f64", "C f64, x86-64 (gcc -O2)"),
    (
        "c-cortex-m4f-f32",
        "C f32, Cortex-M4F (-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -O2)",
    ),
    (
        "c-cortex-m7-f64",
        "C f64, Cortex-M7 (-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -O2)",
    ),
];

/// The measurement.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CostFacts {
    /// `# key: value` lines, in order.
    pub meta: Vec<(String, String)>,
    /// (entry point, target) -> (code bytes, stack bytes).
    pub rows: BTreeMap<(String, String), (u64, u64)>,
}

/// A malformed line of the table.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("cost-facts table, line {line}: {message}")]
pub struct CostFactsError {
    /// 1-based line number.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

/// Parses the table of `scripts/cost-facts.sh`.
pub fn parse_cost_facts(text: &str) -> Result<CostFacts, CostFactsError> {
    let table = crate::tsv::split(text, &["entry", "target", "code_bytes", "stack_bytes"])
        .map_err(|(line, message)| CostFactsError { line, message })?;
    let mut facts = CostFacts {
        meta: table.meta,
        ..CostFacts::default()
    };
    for (line, [entry, target, code, stack]) in table.rows {
        let err = |message: String| CostFactsError { line, message };
        let number = |s: &str, what: &str| {
            s.parse::<u64>()
                .map_err(|_| err(format!("{what} `{s}` is not a number of bytes")))
        };
        facts.rows.insert(
            (entry.to_string(), target.to_string()),
            (number(code, "code size")?, number(stack, "stack")?),
        );
    }
    Ok(facts)
}

/// The `code / stack` cells of `entry` on every target (`-` where not measured), ending the row.
fn push_target_cells(md: &mut String, facts: &CostFacts, entry: &str) {
    for (target, _) in TARGETS {
        match facts.rows.get(&(entry.to_string(), target.to_string())) {
            Some((code, stack)) => md.push_str(&format!(" {code} / {stack} |")),
            None => md.push_str(" - |"),
        }
    }
    md.push('\n');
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
    md.push_str("| entry point | arithmetic | sqrt | atan2 |");
    for (_, description) in TARGETS {
        md.push_str(&format!(" {description}: code / stack [bytes] |"));
    }
    md.push_str("\n|---|--:|--:|--:|");
    md.push_str(&"--:|".repeat(TARGETS.len()));
    md.push('\n');
    for e in entries {
        md.push_str(&format!(
            "| `{}` | {} | {} | {} |",
            e.name,
            e.ops.arithmetic(),
            e.ops.sqrt,
            e.ops.atan2
        ));
        push_target_cells(&mut md, facts, &e.name);
    }
    if facts.rows.keys().any(|(entry, _)| entry == "atan2") {
        md.push_str("| `atan2` (branch-free) | - | - | - |");
        push_target_cells(&mut md, facts, "atan2");
    }
    md.push('\n');
    md
}

#[cfg(test)]
mod tests {
    use super::*;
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

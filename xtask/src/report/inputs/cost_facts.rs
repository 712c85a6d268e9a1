//! Cost facts of the generated entry points (machine-code size and stack frame per target),
//! measured by `scripts/cost-facts.sh` into `target/cost-facts.tsv`, rendered into
//! BENCHMARKS.md's "Cost facts" section (`render::cost_facts`) with the generator's operation
//! counts.
//!
//! The table: `# key: value` lines (tool versions, date), a header line starting with
//! `entry`, then tab-separated `entry target code_bytes stack_bytes` rows.

use std::collections::BTreeMap;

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
    let table = super::tsv::split(text, &["entry", "target", "code_bytes", "stack_bytes"])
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

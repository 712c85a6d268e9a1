//! The table of `scripts/fixed-cost.sh`: callgrind's instruction counts of one call of each
//! generated entry point at each state of the fixed-cost probe, and their range per entry point.

/// Default `--fixed-cost`: the table written by `scripts/fixed-cost.sh`.
pub const DEFAULT_FIXED_COST: &str = "target/fixed-cost.tsv";
/// One row of `scripts/fixed-cost.sh`'s table: instructions of one entry point at one state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FixedCostRow {
    /// Entry point.
    pub entry: String,
    /// Name of the state.
    pub state: String,
    /// Instructions executed in the generated code (everything but libm).
    pub code_ir: u64,
    /// Instructions executed in libm (`atan2`; `sqrt` is an instruction, not a call).
    pub libm_ir: u64,
    /// All instructions of the call.
    pub total_ir: u64,
    /// What the state is.
    pub description: String,
}
/// The callgrind measurement: `# key: value` lines of the file and its rows.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct FixedCost {
    /// Metadata (`valgrind`, `rustc`, `cpu`, `date`, ...) in file order.
    pub meta: Vec<(String, String)>,
    /// The rows in file order.
    pub rows: Vec<FixedCostRow>,
}
/// What was wrong with the fixed-cost table.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("line {line}: {message}")]
pub struct FixedCostError {
    /// 1-based line number.
    pub line: usize,
    /// What was wrong.
    pub message: String,
}
/// Parses the table of `scripts/fixed-cost.sh`: `# key: value` lines, a header line starting
/// with `entry`, then tab-separated `entry state code_ir libm_ir total_ir description` rows.
pub fn parse_fixed_cost(text: &str) -> Result<FixedCost, FixedCostError> {
    let mut table = FixedCost::default();
    for (n, line) in text.lines().enumerate() {
        let line_no = n + 1;
        let err = |message: String| FixedCostError {
            line: line_no,
            message,
        };
        if let Some(comment) = line.strip_prefix('#') {
            if let Some((k, v)) = comment.split_once(':') {
                table
                    .meta
                    .push((k.trim().to_string(), v.trim().to_string()));
            }
            continue;
        }
        if line.trim().is_empty() || line.starts_with("entry\t") {
            continue;
        }
        let fields: Vec<&str> = line.split('\t').collect();
        let [entry, state, code, libm, total, description] = fields[..] else {
            return Err(err(format!(
                "expected 6 tab-separated fields, found {}",
                fields.len()
            )));
        };
        let count = |name: &str, text: &str| {
            text.trim()
                .parse::<u64>()
                .map_err(|_| err(format!("{name} `{text}` is not a whole number")))
        };
        let row = FixedCostRow {
            entry: entry.to_string(),
            state: state.to_string(),
            code_ir: count("code_ir", code)?,
            libm_ir: count("libm_ir", libm)?,
            total_ir: count("total_ir", total)?,
            description: description.to_string(),
        };
        // Checked: counts near u64::MAX must not wrap (release) or panic (debug).
        match row.code_ir.checked_add(row.libm_ir) {
            Some(sum) if sum == row.total_ir => {}
            Some(sum) => {
                return Err(err(format!(
                    "code_ir + libm_ir = {sum} is not total_ir = {}",
                    row.total_ir
                )))
            }
            None => {
                return Err(err(format!(
                    "code_ir + libm_ir = {} + {} overflows, so it is not total_ir = {}",
                    row.code_ir, row.libm_ir, row.total_ir
                )))
            }
        }
        table.rows.push(row);
    }
    if table.rows.is_empty() {
        return Err(FixedCostError {
            line: text.lines().count(),
            message: "no rows".into(),
        });
    }
    Ok(table)
}
/// The fixed-cost row of the platform's `atan2`, measured for comparison only.
pub const PLATFORM_ATAN2_ROW: &str = "atan2_platform";
/// Instruction counts of one entry point over all measured states.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FixedCostSummary {
    /// Entry point.
    pub entry: String,
    /// Number of states.
    pub states: usize,
    /// Fewest and most instructions in the generated code.
    pub code: (u64, u64),
    /// Fewest and most instructions in libm.
    pub libm: (u64, u64),
    /// Fewest and most instructions in all (per state, not the sum of the two ranges).
    pub total: (u64, u64),
}
impl FixedCostSummary {
    /// The generated code executes the same number of instructions in every state.
    pub fn fixed(&self) -> bool {
        self.code.0 == self.code.1
    }
}
/// Per entry point (in order of first appearance), the range of instruction counts.
pub fn summarize_fixed_cost(rows: &[FixedCostRow]) -> Vec<FixedCostSummary> {
    let mut out: Vec<FixedCostSummary> = Vec::new();
    for r in rows {
        match out.iter_mut().find(|s| s.entry == r.entry) {
            Some(s) => {
                s.states += 1;
                s.code = (s.code.0.min(r.code_ir), s.code.1.max(r.code_ir));
                s.libm = (s.libm.0.min(r.libm_ir), s.libm.1.max(r.libm_ir));
                s.total = (s.total.0.min(r.total_ir), s.total.1.max(r.total_ir));
            }
            None => out.push(FixedCostSummary {
                entry: r.entry.clone(),
                states: 1,
                code: (r.code_ir, r.code_ir),
                libm: (r.libm_ir, r.libm_ir),
                total: (r.total_ir, r.total_ir),
            }),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_cost_counts_that_overflow_are_refused_with_their_line() {
        // 2^64 - 1 + 1 wraps to 0 in release and panics in debug.
        let text = "# valgrind: valgrind-3.19.0\n\
            entry\tstate\tcode_ir\tlibm_ir\ttotal_ir\tdescription\n\
            ik\thome\t18446744073709551615\t1\t0\td\n";
        let err = parse_fixed_cost(text).expect_err("counts that do not add up");
        assert_eq!(err.line, 3, "{err}");
        assert!(err.message.contains("overflows"), "{err}");
        let max = "ik\thome\t18446744073709551615\t0\t18446744073709551615\td\n";
        assert!(parse_fixed_cost(max).is_ok(), "2^64 - 1 + 0 adds up");
    }
    #[test]
    fn malformed_fixed_cost_rows_are_rejected_with_line_numbers() {
        let bad = "entry\tstate\tcode_ir\tlibm_ir\ttotal_ir\tdescription\nik\thome\t1\t2\n";
        assert_eq!(parse_fixed_cost(bad).map_err(|e| e.line), Err(2));
        let sum = "ik\thome\t1\t2\t4\td\n";
        let message = parse_fixed_cost(sum).expect_err("wrong sum").message;
        assert!(message.contains("is not total_ir"), "{message}");
        assert!(parse_fixed_cost("ik\thome\tmany\t2\t4\td\n").is_err());
        assert!(parse_fixed_cost("# only: comments\n").is_err());
    }
}

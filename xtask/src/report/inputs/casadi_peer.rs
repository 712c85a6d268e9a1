//! CasADi as a measured peer: the table written by `scripts/casadi-peer.sh` (CasADi SX emitted
//! as C and the generated Rust, timed in one run on the benchmarks' states), rendered as the
//! section "Compared with other code generators" by `render::peers`.
//!
//! The table: `# key: value` lines (casadi and cc versions, date, machine, timing), a header
//! line starting with `implementation`, then tab-separated rows
//! `implementation model ns_per_call arithmetic instructions trig sqrt max_rel_error`, where
//! implementation is `casadi` or `rust`, model `complete` or `simplified`, ns_per_call the
//! median time of one call \[ns\], instructions CasADi's `n_instructions()` (`-` for Rust) and
//! max_rel_error the largest over the states of max_i |tau_i - ref_i| / max_i |ref_i|.

/// Default `--casadi-peer`: the table written by `scripts/casadi-peer.sh`.
pub const DEFAULT_CASADI_PEER: &str = "target/casadi-peer.tsv";

/// Implementations of the table, with the name the report gives them.
pub const IMPLEMENTATIONS: [(&str, &str); 2] = [
    ("casadi", "CasADi SX (CSE on) emitted as C, cc -O3"),
    ("rust", "agile-wrist generated Rust"),
];

/// Models of the table.
pub const MODELS: [&str; 2] = ["complete", "simplified"];

/// One measured implementation and model.
#[derive(Clone, Debug, PartialEq)]
pub struct PeerRow {
    /// `casadi` or `rust`.
    pub implementation: String,
    /// `complete` or `simplified`.
    pub model: String,
    /// Median time of one call \[ns\].
    pub ns: f64,
    /// Arithmetic operations (CasADi: add, sub, mul, div, neg, sq, twice, inv instructions).
    pub arithmetic: u64,
    /// CasADi's `n_instructions()`, inputs, outputs and constants included; `None` for Rust.
    pub instructions: Option<u64>,
    /// Calls of trigonometric functions (sin, cos, atan2, acos, ...).
    pub trig: u64,
    /// Calls of sqrt.
    pub sqrt: u64,
    /// Largest relative torque error against the reference over the states.
    pub max_rel_error: f64,
}

/// The measurement.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CasadiPeer {
    /// `# key: value` lines, in order.
    pub meta: Vec<(String, String)>,
    /// The rows in file order.
    pub rows: Vec<PeerRow>,
}

impl CasadiPeer {
    /// The row of `implementation` and `model`, if measured.
    pub fn get(&self, implementation: &str, model: &str) -> Option<&PeerRow> {
        self.rows
            .iter()
            .find(|r| r.implementation == implementation && r.model == model)
    }
}

/// A malformed line of the table.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("casadi-peer table, line {line}: {message}")]
pub struct CasadiPeerError {
    /// 1-based line number.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

/// Shortest time per call accepted \[ns\]: a tenth of a cycle at 1 GHz (an entry point of
/// hundreds of operations takes tens of ns); anything shorter is not a measurement.
pub const MIN_NS: f64 = 0.1;
/// Longest time per call accepted \[ns\]: one second.
pub const MAX_NS: f64 = 1e9;
/// Largest relative torque error accepted: the tolerance `scripts/casadi_peer.py` checks
/// before it writes the table (`TOLERANCE`); a larger error means that the two programs do
/// not compute the same model, and their times cannot be compared.
pub const MAX_REL_ERROR: f64 = 1e-10;

/// The columns of the table, as `scripts/casadi_peer.py` writes them.
pub const COLUMNS: [&str; 8] = [
    "implementation",
    "model",
    "ns_per_call",
    "arithmetic",
    "instructions",
    "trig",
    "sqrt",
    "max_rel_error",
];

/// Parses and validates the table of `scripts/casadi-peer.sh`: the header before the rows;
/// times within [`MIN_NS`, `MAX_NS`] ns, errors within [0, [`MAX_REL_ERROR`]], counts whole
/// numbers, instructions given for CasADi and `-` for Rust; each implementation and model
/// known and listed once, and every pair of them present (the report compares them).
pub fn parse_casadi_peer(text: &str) -> Result<CasadiPeer, CasadiPeerError> {
    let split = super::tsv::split(text, &COLUMNS)
        .map_err(|(line, message)| CasadiPeerError { line, message })?;
    let mut table = CasadiPeer {
        meta: split.meta,
        ..CasadiPeer::default()
    };
    for (line, [implementation, model, ns, arithmetic, instructions, trig, sqrt, error]) in
        split.rows
    {
        let err = |message: String| CasadiPeerError { line, message };
        if !IMPLEMENTATIONS.iter().any(|(k, _)| *k == implementation) {
            return Err(err(format!(
                "unknown implementation `{implementation}` (casadi or rust)"
            )));
        }
        if !MODELS.contains(&model) {
            return Err(err(format!(
                "unknown model `{model}` (complete or simplified)"
            )));
        }
        let count = |s: &str, what: &str| {
            s.parse::<u64>()
                .map_err(|_| err(format!("{what} `{s}` is not a whole number")))
        };
        let ns = match ns.parse::<f64>() {
            Ok(t) if (MIN_NS..=MAX_NS).contains(&t) => t,
            Ok(t) if t.is_finite() && t > 0.0 => {
                return Err(err(format!(
                    "time per call {ns} ns is outside [{MIN_NS}, {MAX_NS:e}] ns, not a \
                     measurement of one call"
                )))
            }
            _ => {
                return Err(err(format!(
                    "time per call `{ns}` is not a finite positive number of ns"
                )))
            }
        };
        let max_rel_error = match error.parse::<f64>() {
            Ok(e) if (0.0..=MAX_REL_ERROR).contains(&e) => e,
            Ok(e) if e.is_finite() && e > 0.0 => {
                return Err(err(format!(
                    "max relative error {error} exceeds {MAX_REL_ERROR:e} (the tolerance of \
                     scripts/casadi_peer.py): this {implementation} {model} does not compute \
                     the model's torques"
                )))
            }
            _ => {
                return Err(err(format!(
                    "max relative error `{error}` is not a finite number >= 0"
                )))
            }
        };
        let instructions = match (implementation, instructions) {
            ("rust", "-") => None,
            ("rust", s) => {
                return Err(err(format!(
                    "instructions `{s}` on a rust row: CasADi's n_instructions() exists for \
                     CasADi only, write `-`"
                )))
            }
            (_, s) => Some(count(s, "instructions")?),
        };
        let row = PeerRow {
            implementation: implementation.to_string(),
            model: model.to_string(),
            ns,
            arithmetic: count(arithmetic, "arithmetic")?,
            instructions,
            trig: count(trig, "trig")?,
            sqrt: count(sqrt, "sqrt")?,
            max_rel_error,
        };
        if table.get(implementation, model).is_some() {
            return Err(err(format!("{implementation} {model} is listed twice")));
        }
        table.rows.push(row);
    }
    let last_line = text.lines().count().max(1);
    if table.rows.is_empty() {
        return Err(CasadiPeerError {
            line: last_line,
            message: "no rows".into(),
        });
    }
    for (implementation, _) in IMPLEMENTATIONS {
        for model in MODELS {
            if table.get(implementation, model).is_none() {
                return Err(CasadiPeerError {
                    line: last_line,
                    message: format!(
                        "the table has no {implementation} {model} row; the report compares \
                         every implementation for both models"
                    ),
                });
            }
        }
    }
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;

    const FIXTURE: &str = "\
# casadi: 3.8.2
# cc: cc (Debian 12.2.0-14) 12.2.0 -O3
# date: 2026-01-02 03:04 UTC
implementation\tmodel\tns_per_call\tarithmetic\tinstructions\ttrig\tsqrt\tmax_rel_error
casadi\tcomplete\t378.92\t1518\t1608\t18\t0\t3.73e-15
rust\tcomplete\t93.83\t616\t-\t0\t3\t4.69e-15
casadi\tsimplified\t223.12\t940\t1016\t9\t0\t3.39e-15
rust\tsimplified\t67.10\t351\t-\t0\t3\t3.46e-15
";

    #[test]
    fn fixture_table_parses_with_meta_and_rows() {
        let t = parse_casadi_peer(FIXTURE).expect("fixture parses");
        assert_eq!(t.meta[0], ("casadi".into(), "3.8.2".into()));
        assert_eq!(t.rows.len(), 4);
        let c = t.get("casadi", "complete").expect("casadi complete");
        assert_eq!(
            (c.arithmetic, c.instructions, c.trig, c.sqrt),
            (1518, Some(1608), 18, 0)
        );
        assert_eq!(
            t.get("rust", "simplified").map(|r| r.instructions),
            Some(None)
        );
    }

    #[test]
    fn bad_rows_are_refused_naming_the_line() {
        let header = "implementation\tmodel\tns_per_call\tarithmetic\tinstructions\ttrig\tsqrt\tmax_rel_error\n";
        for (row, message) in [
            (
                "casadi\tcomplete\tNaN\t1\t2\t3\t0\t1e-15",
                "time per call `NaN`",
            ),
            (
                "casadi\tcomplete\tinf\t1\t2\t3\t0\t1e-15",
                "time per call `inf`",
            ),
            (
                "casadi\tcomplete\t0\t1\t2\t3\t0\t1e-15",
                "time per call `0`",
            ),
            (
                "casadi\tcomplete\t-5\t1\t2\t3\t0\t1e-15",
                "time per call `-5`",
            ),
            (
                "casadi\tcomplete\t5\t1\t2\t3\t0\tnan",
                "max relative error `nan`",
            ),
            (
                "casadi\tcomplete\t5\t1.5\t2\t3\t0\t1e-15",
                "arithmetic `1.5`",
            ),
            (
                "casadi\tcomplete\t5\t1\t2\t3\t0",
                "expected 8 tab-separated cells, found 7",
            ),
            (
                "sympy\tcomplete\t5\t1\t2\t3\t0\t1e-15",
                "unknown implementation `sympy`",
            ),
            ("rust\tfull\t5\t1\t-\t3\t0\t1e-15", "unknown model `full`"),
            (
                "rust\tcomplete\t1e-320\t1\t-\t3\t0\t1e-15",
                "time per call 1e-320 ns is outside [0.1, 1e9] ns",
            ),
            (
                "rust\tcomplete\t2e9\t1\t-\t3\t0\t1e-15",
                "time per call 2e9 ns is outside",
            ),
            (
                "casadi\tcomplete\t5\t1\t2\t3\t0\t0.9",
                "max relative error 0.9 exceeds 1e-10",
            ),
            (
                "casadi\tcomplete\t5\t1\t2\t3\t0\t1e300",
                "max relative error 1e300 exceeds 1e-10",
            ),
            (
                "rust\tcomplete\t5\t1\t1608\t3\t0\t1e-15",
                "instructions `1608` on a rust row",
            ),
            (
                "casadi\tcomplete\t5\t1\t-\t3\t0\t1e-15",
                "instructions `-` is not a whole number",
            ),
        ] {
            let text = format!("# casadi: 3.8.2\n{header}{row}\n");
            let e = parse_casadi_peer(&text).expect_err(row);
            assert_eq!(e.line, 3, "{row}: {e}");
            assert!(e.message.contains(message), "{row}: {e}");
            // Every refusal names the file's line through the error's display.
            assert!(
                e.to_string().starts_with("casadi-peer table, line 3: "),
                "{e}"
            );
        }
        // Rows without the header line.
        let rows = FIXTURE
            .lines()
            .filter(|l| !l.starts_with("implementation"))
            .collect::<Vec<_>>()
            .join("\n");
        let e = parse_casadi_peer(&rows).expect_err("no header");
        assert_eq!(e.line, 4, "{e}");
        assert!(e.message.contains("a row before the header line"), "{e}");
        // A table of Rust rows only, or without one of the four rows.
        let rust_only: String = FIXTURE
            .lines()
            .filter(|l| !l.starts_with("casadi\t"))
            .map(|l| format!("{l}\n"))
            .collect();
        let e = parse_casadi_peer(&rust_only).expect_err("rust only");
        assert!(
            e.message.contains("the table has no casadi complete row"),
            "{e}"
        );
        // CRLF line breaks read as LF ones; a CR alone is named.
        let crlf = FIXTURE.replace('\n', "\r\n");
        assert_eq!(parse_casadi_peer(&crlf), parse_casadi_peer(FIXTURE));
        let cr = FIXTURE.replace('\n', "\r");
        let e = parse_casadi_peer(&cr).expect_err("CR line breaks");
        assert_eq!(e.line, 1, "{e}");
        assert!(e.message.contains("carriage return"), "{e}");
        let twice =
            format!("{header}rust\tcomplete\t5\t1\t-\t0\t3\t0\nrust\tcomplete\t6\t1\t-\t0\t3\t0\n");
        let e = parse_casadi_peer(&twice).expect_err("listed twice");
        assert_eq!(
            (e.line, e.message.as_str()),
            (3, "rust complete is listed twice")
        );
        assert!(parse_casadi_peer(header).is_err(), "a table without rows");
    }
}

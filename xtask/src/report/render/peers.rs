//! The section "Compared with other code generators": CasADi against the generated Rust, from
//! the table of `scripts/casadi-peer.sh` (`inputs::casadi_peer`).

use std::fmt::Write as _;
use std::path::PathBuf;

use crate::report::inputs::casadi_peer::{CasadiPeer, IMPLEMENTATIONS, MODELS};
use crate::report::markdown::{Align, Table};

/// `num / den` as `1.23x`; `-` for a zero denominator.
fn ratio(num: f64, den: f64) -> String {
    if den > 0.0 {
        format!("{:.2}x", num / den)
    } else {
        "-".into()
    }
}

/// The section "Compared with other code generators"; `Err(path)` says how to measure.
/// `reference_ns` is criterion's mean of the reference, complete model, if measured.
pub fn render_section(peer: &Result<CasadiPeer, PathBuf>, reference_ns: Option<f64>) -> String {
    let mut md = String::from("## Compared with other code generators\n\n");
    let peer = match peer {
        Ok(p) => p,
        Err(path) => {
            let _ = write!(
                md,
                "Not measured: `{}` is missing. Run `scripts/casadi-peer.sh` (installs casadi \
                 from PyPI into a virtual environment under target/), then write the report \
                 again.\n\n",
                path.display()
            );
            return md;
        }
    };
    md.push_str(
        "CasADi SX expressions of the same complete and simplified inverse dynamics (docs/model.md \
         sections 4-6 written as a CasADi user would: rotation matrices with sin and cos of the \
         joint angles, the 3x3 velocity and acceleration systems, the virtual-work sum, a 3x3 \
         solve), emitted as C by CasADi's `CodeGenerator` with CSE and compiled with cc -O3 \
         as its own translation unit, against the generated Rust: both checked against the \
         reference and timed in the same run of `scripts/casadi-peer.sh`, on the benchmarks' \
         1,024 states, C and Rust loops interleaved; times are medians over all loops.\n\n",
    );
    if !peer.meta.is_empty() {
        let meta: Vec<String> = peer.meta.iter().map(|(k, v)| format!("{k}: {v}")).collect();
        let _ = writeln!(md, "Measured with {}.\n", meta.join("; "));
    }
    let mut rows = Table::new(
        [("implementation", Align::Left), ("model", Align::Left)]
            .into_iter()
            .chain(
                [
                    "arithmetic operations",
                    "CasADi instructions",
                    "trigonometric calls",
                    "sqrt",
                    "time per call [ns]",
                    "max relative error vs reference",
                ]
                .map(|c| (c, Align::Right)),
            ),
    );
    for model in MODELS {
        for (key, name) in IMPLEMENTATIONS {
            if let Some(r) = peer.get(key, model) {
                rows.row([
                    name.to_string(),
                    model.to_string(),
                    r.arithmetic.to_string(),
                    r.instructions.map_or_else(|| "-".into(), |n| n.to_string()),
                    r.trig.to_string(),
                    r.sqrt.to_string(),
                    format!("{:.1}", r.ns),
                    format!("{:.1e}", r.max_rel_error),
                ]);
            }
        }
    }
    md.push_str(&rows.render());
    let mut ratios = Table::new([
        ("model", Align::Left),
        ("CasADi / generated Rust, arithmetic", Align::Right),
        ("CasADi / generated Rust, time", Align::Right),
    ]);
    for model in MODELS {
        if let (Some(c), Some(r)) = (peer.get("casadi", model), peer.get("rust", model)) {
            ratios.row([
                model.to_string(),
                ratio(c.arithmetic as f64, r.arithmetic as f64),
                ratio(c.ns, r.ns),
            ]);
        }
    }
    md.push('\n');
    md.push_str(&ratios.render());
    md.push_str(
        "\nArithmetic: CasADi's add, sub, mul, div, neg, sq, twice and inv instructions after \
         its CSE; CasADi instructions also count inputs, outputs and constants. Trigonometric \
         calls and sqrt are counted in the body of the generated C (CasADi folds what it can: \
         the Agile Wrist's cos(beta) = cos(gamma) = 0 make D = 0 and acos(D / rho) a constant, \
         so neither acos nor rho's sqrt is left). The generated Rust's counts are the \
         generator's (table above).",
    );
    if let Some(t) = reference_ns {
        let _ = write!(
            md,
            " The reference (nalgebra), complete model, takes {t:.1} ns per call (criterion, \
             above)."
        );
    }
    md.push_str(" SymPy is not measured.\n\n");
    md
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::inputs::casadi_peer::parse_casadi_peer;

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
    fn section_shows_measured_rows_and_ratios() {
        let md = render_section(&Ok(parse_casadi_peer(FIXTURE).unwrap()), Some(1890.0));
        for expected in [
            "| CasADi SX (CSE on) emitted as C, cc -O3 | complete | 1518 | 1608 | 18 | 0 | 378.9 | 3.7e-15 |",
            "| agile-wrist generated Rust | complete | 616 | - | 0 | 3 | 93.8 | 4.7e-15 |",
            "| agile-wrist generated Rust | simplified | 351 | - | 0 | 3 | 67.1 | 3.5e-15 |",
            "| complete | 2.46x | 4.04x |",
            "| simplified | 2.68x | 3.33x |",
            "Measured with casadi: 3.8.2; cc: cc (Debian 12.2.0-14) 12.2.0 -O3; date: 2026-01-02 03:04 UTC.",
            "takes 1890.0 ns per call",
        ] {
            assert!(md.contains(expected), "missing {expected:?} in\n{md}");
        }
        assert!(!md.contains("quoted"), "{md}");
    }

    #[test]
    fn missing_table_says_how_to_measure() {
        let md = render_section(&Err(PathBuf::from("target/casadi-peer.tsv")), None);
        assert!(
            md.contains(
                "Not measured: `target/casadi-peer.tsv` is missing. Run `scripts/casadi-peer.sh`"
            ),
            "{md}"
        );
        assert!(!md.contains("| complete |"), "{md}");
    }
}

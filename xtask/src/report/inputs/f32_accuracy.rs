//! The table of the `f32` accuracy measurement: written by the `f32-accuracy` program of
//! `agile-wrist-probes` (which runs the generated code against the reference), read by the
//! report. Writer and reader share this module, so the format has one definition.
//!
//! The table: `# key: value` lines, a header line starting with `set`, then tab-separated
//! rows `set states angle_abs rate_rel tau_complete_rel tau_simplified_rel`, one per set:
//! `example` (the example motion), `random` (random regular states), `tail` (the recorded
//! tail measurement behind the bounds) and `bound` (the bounds of the test, `-` states).

/// Default `--f32-accuracy`: the table written by the `f32-accuracy` probe.
pub const DEFAULT_F32_ACCURACY: &str = "target/f32-accuracy.tsv";

/// The command that writes [`DEFAULT_F32_ACCURACY`], from the workspace root.
pub const F32_ACCURACY_COMMAND: &str =
    "cargo run --release -p agile-wrist-probes --bin f32-accuracy";

/// The columns of the table.
pub const COLUMNS: [&str; 6] = [
    "set",
    "states",
    "angle_abs",
    "rate_rel",
    "tau_complete_rel",
    "tau_simplified_rel",
];

/// The sets of the table, in order.
pub const SETS: [&str; 4] = ["example", "random", "tail", "bound"];

/// The largest errors over a set of states.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct F32Errors {
    /// States evaluated (every one regular for the reference).
    pub states: usize,
    /// Largest absolute error of a joint angle \[rad\].
    pub angle_abs: f64,
    /// Largest relative error of a joint rate or acceleration (relative to its group).
    pub rate_rel: f64,
    /// Largest error of a torque of the complete model relative to max |tau|.
    pub tau_complete_rel: f64,
    /// The same for the simplified model.
    pub tau_simplified_rel: f64,
}

impl F32Errors {
    /// The figures in the order of the table's columns: angle, rates, torques (complete,
    /// simplified).
    pub fn figures(&self) -> [f64; 4] {
        [
            self.angle_abs,
            self.rate_rel,
            self.tau_complete_rel,
            self.tau_simplified_rel,
        ]
    }

    fn from_figures(states: usize, [angle_abs, rate_rel, c, s]: [f64; 4]) -> Self {
        Self {
            states,
            angle_abs,
            rate_rel,
            tau_complete_rel: c,
            tau_simplified_rel: s,
        }
    }
}

/// The measurement of BENCHMARKS.md's section "f32 accuracy".
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct F32Accuracy {
    /// Over the example motion.
    pub example: F32Errors,
    /// Over the random regular states.
    pub random: F32Errors,
    /// The recorded tail measurement behind the bounds (another seed, many more states).
    pub tail: F32Errors,
    /// The bounds of the test, in the order of [`F32Errors::figures`].
    pub bounds: [f64; 4],
}

/// The table of `a`, as the probe writes it: every number the shortest decimal that reads back
/// to the same `f64`, so that the report renders what was measured.
pub fn to_tsv(a: &F32Accuracy) -> String {
    let mut text = String::from(
        "# f32 accuracy: agile_wrist_generated::f32 against the f64 reference \
         (agile-wrist-probes, f32-accuracy)\n",
    );
    text.push_str(&COLUMNS.join("\t"));
    text.push('\n');
    let mut row = |set: &str, states: String, figures: [f64; 4]| {
        let cells: Vec<String> = figures.iter().map(|x| format!("{x:e}")).collect();
        text.push_str(&format!("{set}\t{states}\t{}\n", cells.join("\t")));
    };
    for (set, e) in [
        ("example", &a.example),
        ("random", &a.random),
        ("tail", &a.tail),
    ] {
        row(set, e.states.to_string(), e.figures());
    }
    row("bound", "-".into(), a.bounds);
    text
}

/// A malformed line of the table.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("f32-accuracy table, line {line}: {message}")]
pub struct F32AccuracyError {
    /// 1-based line number.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

/// Parses and validates the table of [`to_tsv`]: every set of [`SETS`] exactly once, a whole
/// number of states (`-` for `bound`), figures finite and non-negative.
pub fn parse_f32_accuracy(text: &str) -> Result<F32Accuracy, F32AccuracyError> {
    let split = super::tsv::split(text, &COLUMNS)
        .map_err(|(line, message)| F32AccuracyError { line, message })?;
    let mut sets: [Option<F32Errors>; 4] = [None; 4];
    for (line, [set, states, figures @ ..]) in split.rows {
        let err = |message: String| F32AccuracyError { line, message };
        let k = SETS
            .iter()
            .position(|s| *s == set)
            .ok_or_else(|| err(format!("unknown set `{set}` ({})", SETS.join(", "))))?;
        if sets[k].is_some() {
            return Err(err(format!("set `{set}` listed twice")));
        }
        let states = match (set, states) {
            ("bound", "-") => 0,
            ("bound", other) => {
                return Err(err(format!("states of `bound` are `{other}`, not `-`")))
            }
            (_, n) => n
                .parse::<usize>()
                .map_err(|_| err(format!("states `{n}` is not a whole number")))?,
        };
        let mut values = [0.0; 4];
        for ((slot, cell), column) in values.iter_mut().zip(figures).zip(&COLUMNS[2..]) {
            *slot = cell
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x >= 0.0)
                .ok_or_else(|| err(format!("{column} `{cell}` is not a non-negative number")))?;
        }
        sets[k] = Some(F32Errors::from_figures(states, values));
    }
    let line = text.lines().count();
    let missing = |k: usize| F32AccuracyError {
        line,
        message: format!("no row for set `{}`", SETS[k]),
    };
    let get = |k: usize| sets[k].ok_or_else(|| missing(k));
    Ok(F32Accuracy {
        example: get(0)?,
        random: get(1)?,
        tail: get(2)?,
        bounds: get(3)?.figures(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> F32Accuracy {
        let e = |states, x: f64| F32Errors::from_figures(states, [x, 2.0 * x, 3.0 * x, 4.0 * x]);
        F32Accuracy {
            example: e(1000, 3.1e-7),
            random: e(10_000, 1.0 / 3.0 * 1e-6),
            tail: e(10_000_000, 3.66e-7),
            bounds: [1.5e-6, 1e-5, 6e-5, 6e-5],
        }
    }

    #[test]
    fn the_written_table_reads_back_to_the_same_numbers() {
        let a = sample();
        assert_eq!(parse_f32_accuracy(&to_tsv(&a)), Ok(a));
    }

    #[test]
    fn malformed_tables_name_the_line() {
        let text = to_tsv(&sample());
        let missing: String = text
            .lines()
            .filter(|l| !l.starts_with("tail"))
            .map(|l| format!("{l}\n"))
            .collect();
        assert!(parse_f32_accuracy(&missing)
            .expect_err("no tail")
            .message
            .contains("`tail`"));
        let twice = format!("{text}example\t1\t0\t0\t0\t0\n");
        assert_eq!(parse_f32_accuracy(&twice).map_err(|e| e.line), Err(7));
        let negative = text.replacen("3.1e-7", "-3.1e-7", 1);
        assert_eq!(parse_f32_accuracy(&negative).map_err(|e| e.line), Err(3));
        let nan = text.replacen("3.1e-7", "NaN", 1);
        assert!(parse_f32_accuracy(&nan).is_err());
        let counted_bound = text.replace("bound\t-", "bound\t5");
        assert!(parse_f32_accuracy(&counted_bound).is_err());
        assert!(parse_f32_accuracy(&text.replace("random\t", "randomly\t")).is_err());
    }
}

//! The section "f32 accuracy": the errors of the `f32` generated code against the `f64`
//! reference, from the table of the `f32-accuracy` probe (`inputs::f32_accuracy`).

use std::fmt::Write as _;
use std::path::PathBuf;

use crate::report::inputs::f32_accuracy::{F32Accuracy, F32_ACCURACY_COMMAND};
use crate::report::markdown::{Align, Table};

/// The section "f32 accuracy": the probe's table, or how to make it.
pub fn render_f32_accuracy(md: &mut String, a: &Result<F32Accuracy, PathBuf>) {
    md.push_str("## f32 accuracy\n\n");
    let a = match a {
        Ok(a) => a,
        Err(path) => {
            let _ = writeln!(
                md,
                "Not measured: `{}` is missing. Run `{F32_ACCURACY_COMMAND}`, then this report \
                 again.\n",
                path.display()
            );
            return;
        }
    };
    md.push_str(
        "Largest error of the `f32` generated code (`agile_wrist_generated::f32`, feature `f32`; \
         constants rounded once from `f64` at generation, `f32` arithmetic throughout) against \
         the `f64` reference, the state rounded to `f32` on input (measured by the \
         `f32-accuracy` probe, `agile_wrist_probes::f32_accuracy`):\n\n",
    );
    let mut table = Table::new([
        ("states", Align::Left),
        ("count", Align::Right),
        ("angles, absolute [rad]", Align::Right),
        ("joint rates and accelerations, relative", Align::Right),
        ("torques, complete, relative to max abs(tau)", Align::Right),
        (
            "torques, simplified, relative to max abs(tau)",
            Align::Right,
        ),
    ]);
    let row = |table: &mut Table, name: &str, states: String, figures: [f64; 4]| {
        let cells = figures.iter().map(|x| format!("{x:.1e}"));
        table.row([name.to_string(), states].into_iter().chain(cells));
    };
    row(
        &mut table,
        "example motion",
        a.example.states.to_string(),
        a.example.figures(),
    );
    row(
        &mut table,
        "random regular states (Euler angles within +-0.5 rad, rates within +-2 rad/s, accelerations within +-20 rad/s^2)",
        a.random.states.to_string(),
        a.random.figures(),
    );
    row(
        &mut table,
        "the same kind of states, another seed, recorded tail measurement (`cargo test --release -p agile-wrist-conformance --test f32_accuracy -- --ignored`)",
        a.tail.states.to_string(),
        a.tail.figures(),
    );
    row(
        &mut table,
        "bound of the test `conformance/tests/f32_accuracy.rs` (about 2x the tail, 4x for angles)",
        "-".into(),
        a.bounds,
    );
    md.push_str(&table.render());
    md.push('\n');
    md.push_str(
        "Relative errors of rates and accelerations are taken against the largest magnitude of \
         the same quantity over the three legs, torque errors against the largest torque of the \
         state. The relative torque errors have a long tail (5.6e-6 over 10^5 states, 2.9e-5 \
         over 10^7): the largest come from states where the three torques nearly cancel (max \
         abs(tau) = 6.1e-3 N m at the worst one, about 1 N m along a smooth motion), where the \
         absolute error is 1.8e-7 N m. The C backend in `f32` (`agile-wrist codegen --lang c --precision f32`) computes \
         the same operations in the same order and is tested against the same bounds.\n\n",
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::fixture::fixture;
    use crate::report::render::render;

    #[test]
    fn report_has_the_f32_accuracy_section_with_measurements_and_bounds() {
        let text = render(&fixture());
        let section = text
            .split("## f32 accuracy\n")
            .nth(1)
            .expect("f32 accuracy section");
        let section = section.split("\n## ").next().unwrap_or(section);
        assert!(
            section.contains("| example motion | 1000 | 3.1e-7 | 1.2e-6 | 5.5e-7 | 3.6e-7 |"),
            "{section}"
        );
        assert!(
            section.contains("| 10000 | 3.4e-7 | 5.8e-7 | 1.7e-6 | 2.5e-6 |"),
            "{section}"
        );
        assert!(
            section.contains("| 10000000 | 3.7e-7 | 4.9e-6 | 2.9e-5 | 2.0e-5 |"),
            "{section}"
        );
        assert!(
            section.contains(
                "(about 2x the tail, 4x for angles) | - | 1.5e-6 | 1.0e-5 | 6.0e-5 | 6.0e-5 |"
            ),
            "{section}"
        );
    }

    #[test]
    fn a_missing_table_says_how_to_measure_it() {
        let mut md = String::new();
        render_f32_accuracy(&mut md, &Err(PathBuf::from("target/f32-accuracy.tsv")));
        assert!(
            md.contains("Not measured: `target/f32-accuracy.tsv` is missing.")
                && md.contains(F32_ACCURACY_COMMAND),
            "{md}"
        );
    }
}

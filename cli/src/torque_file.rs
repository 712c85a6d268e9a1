//! The torque file of `agile-wrist simulate`: a CSV table of the motor torques over time.
//!
//! Line 1 is the header; it names the columns `t` (time `[s]`, strictly increasing) and
//! `tau_A, tau_B, tau_C` (torque of each motor on its proximal link about +z1 `[N m]`,
//! docs/model.md section 6), in any order; any other column is an error. Every other non-blank
//! line is one sample, parsed as in the motion file of `torques` ([`crate::motion_file`]):
//! surrounding spaces and a final `\r` are ignored, blank lines skipped, and errors name the
//! line and the column as a text editor shows them (both 1-based).

use nalgebra::Vector3;

use crate::motion_file::{
    check_increasing, header_names, numeric_row, required_columns, table, ParseError,
};

/// The columns, all required.
pub const COLUMNS: [&str; 4] = ["t", "tau_A", "tau_B", "tau_C"];

/// One sample of the torque file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorqueSample {
    /// Line of the file it comes from (1-based).
    pub line: usize,
    /// Time `[s]`.
    pub t: f64,
    /// Torques of motors A, B, C `[N m]`.
    pub tau: Vector3<f64>,
}

fn error(line: usize, column: Option<usize>, problem: String) -> ParseError {
    ParseError {
        line,
        column,
        problem,
    }
}

/// The index of every column of [`COLUMNS`] in a data line, and the header's names.
fn layout(header: &str) -> Result<([usize; 4], Vec<&str>), ParseError> {
    let names = header_names(header, &COLUMNS, &COLUMNS.join(", "))?;
    Ok((required_columns(&names, COLUMNS)?, names))
}

/// Parses the text of a torque file (see the module documentation); at least two samples.
pub fn parse(text: &str) -> Result<Vec<TorqueSample>, ParseError> {
    let (header, rows) = table(text, &COLUMNS)?;
    let (index, names) = layout(header)?;
    let mut samples: Vec<TorqueSample> = Vec::new();
    for (line_number, line) in rows {
        let row = numeric_row(line_number, line, &names)?;
        let [t, a, b, c] = index.map(|i| row[i].1);
        check_increasing(
            line_number,
            row[index[0]].0,
            t,
            samples.last().map(|p| (p.line, p.t)),
        )?;
        samples.push(TorqueSample {
            line: line_number,
            t,
            tau: Vector3::new(a, b, c),
        });
    }
    if samples.len() < 2 {
        return Err(error(
            text.lines().count().max(1),
            None,
            format!(
                "the file has {} sample{}; the simulation needs at least 2 (it runs from the \
                 first to the last t)",
                samples.len(),
                if samples.len() == 1 { "" } else { "s" }
            ),
        ));
    }
    Ok(samples)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn problem(text: &str) -> ParseError {
        parse(text).expect_err("must be refused")
    }

    #[test]
    fn columns_in_any_order() {
        let s = parse("tau_C, t,tau_A,tau_B\n3,0,1,2\n\n6,0.5,4,5\r\n").expect("valid");
        assert_eq!(s.len(), 2);
        assert_eq!(
            (s[0].line, s[0].t, s[0].tau),
            (2, 0.0, Vector3::new(1.0, 2.0, 3.0))
        );
        assert_eq!(
            (s[1].line, s[1].t, s[1].tau),
            (4, 0.5, Vector3::new(4.0, 5.0, 6.0))
        );
    }

    #[test]
    fn problems_are_located_by_line_and_column() {
        let e = problem("t,tau_A,tau_B,tau_C\n0,1,2,3\n1,1,x,3\n");
        assert_eq!(
            e.to_string(),
            "line 3, column 5: `x` in column tau_B is not a number"
        );
        let e = problem("t,tau_A,tau_B,tau_C\n0,1,2,inf\n1,0,0,0\n");
        assert_eq!((e.line, e.column), (2, Some(7)));
        let e = problem("t,tau_A,tau_B,tau_C\n0,1,2\n");
        assert_eq!((e.line, e.column), (2, Some(6)));
        let e = problem("t,tau_A,tau_B,tau_C\n0,1,2,3\n0,1,2,3\n");
        assert_eq!((e.line, e.column), (3, Some(1)));
        assert!(e.problem.contains("does not increase"), "{e}");
        let e = problem("t,tau_A,tau_B,tau_c\n");
        assert_eq!((e.line, e.column), (1, Some(15)));
        assert!(e.problem.contains("unknown column `tau_c`"), "{e}");
        let e = problem("t,tau_A,tau_B\n");
        assert!(e.problem.contains("lacks the column `tau_C`"), "{e}");
        let e = problem("t,tau_A,tau_B,tau_C\n0,1,2,3\n");
        assert!(e.problem.contains("at least 2"), "{e}");
        let e = problem("t,tau_A,t,tau_C\n");
        assert!(e.problem.contains("appears twice"), "{e}");
    }
}

//! The torque file of `agile-wrist simulate`: a CSV table of the motor torques over time.
//!
//! Line 1 is the header; it names the columns `t` (time `[s]`, strictly increasing) and
//! `tau_A, tau_B, tau_C` (torque of each motor on its proximal link about +z1 `[N m]`,
//! docs/model.md section 6), in any order; any other column is an error. Every other non-blank
//! line is one sample, parsed as in the motion file of `torques` ([`crate::motion_file`]):
//! surrounding spaces and a final `\r` are ignored, blank lines skipped, and errors name the
//! line and the column as a text editor shows them (both 1-based). The file is read as it
//! streams by ([`read`], over [`crate::csv_table`]), at most
//! [`crate::csv_table::MAX_FILE_BYTES`]; only the samples are kept.

use std::io::Read;

use nalgebra::Vector3;

use crate::csv_table::{error, CsvReader, ParseError, ReadError, Record};
use crate::motion_file::{check_increasing, header_names, numeric_row, required_columns};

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

/// The index of every column of [`COLUMNS`] in a data line, and the header's names.
fn layout<'a>(header: &Record<'a>) -> Result<([usize; 4], Vec<&'a str>), ParseError> {
    let names = header_names(header, &COLUMNS, &COLUMNS.join(", "))?;
    Ok((required_columns(&names, COLUMNS)?, names))
}

/// Parses the text of a torque file (see the module documentation); at least two samples.
pub fn parse(text: &str) -> Result<Vec<TorqueSample>, ParseError> {
    read(text.as_bytes()).map_err(ReadError::into_parse)
}

/// Reads a torque file from `input` record by record (see the module documentation); at
/// least two samples.
pub fn read(input: impl Read) -> Result<Vec<TorqueSample>, ReadError> {
    let mut reader = CsvReader::new(input, None);
    let header_missing = || {
        ReadError::Parse(error(
            1,
            None,
            format!(
                "the file must start with a header naming the columns, e.g. `{}`",
                COLUMNS.join(",")
            ),
        ))
    };
    let header = reader
        .next_record()?
        .filter(|h| h.line == 1 && !h.is_blank())
        .ok_or_else(header_missing)?;
    let (index, names) = layout(&header).map_err(ReadError::Parse)?;
    let names: Vec<String> = names.into_iter().map(String::from).collect();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let mut samples: Vec<TorqueSample> = Vec::new();
    while let Some(record) = reader.next_record()? {
        if record.is_blank() {
            continue;
        }
        let sample = sample(&record, index, &names, samples.last()).map_err(ReadError::Parse)?;
        samples.push(sample);
    }
    if samples.len() < 2 {
        return Err(ReadError::Parse(error(
            reader.lines_read().max(1),
            None,
            format!(
                "the file has {} sample{}; the simulation needs at least 2 (it runs from the \
                 first to the last t)",
                samples.len(),
                if samples.len() == 1 { "" } else { "s" }
            ),
        )));
    }
    Ok(samples)
}

/// The sample of a data line, whose time must exceed the `previous` sample's.
fn sample(
    record: &Record<'_>,
    index: [usize; 4],
    names: &[&str],
    previous: Option<&TorqueSample>,
) -> Result<TorqueSample, ParseError> {
    let row = numeric_row(record, names)?;
    let [t, a, b, c] = index.map(|i| row[i].1);
    check_increasing(
        record.line,
        row[index[0]].0,
        t,
        previous.map(|p| (p.line, p.t)),
    )?;
    Ok(TorqueSample {
        line: record.line,
        t,
        tau: Vector3::new(a, b, c),
    })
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

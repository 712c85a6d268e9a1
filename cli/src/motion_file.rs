//! The motion file of `agile-wrist torques`: a CSV table of the platform's attitude over time.
//!
//! Line 1 is the header; it names the columns, in any order:
//!
//! | column | meaning |
//! |---|---|
//! | `t` | time `[s]`, strictly increasing |
//! | `qw, qx, qy, qz` | attitude as a unit quaternion in nalgebra's (active) sense: platform to T0 components, so R = a_P0 = rot(q)^T (docs/model.md section 11) |
//! | `wx, wy, wz` | optional: angular velocity, T0 components `[rad/s]` |
//! | `ex, ey, ez` | optional: angular acceleration, T0 components `[rad/s^2]` |
//! | `phi10_A, phi10_B, phi10_C` | optional: the actuated angles `[rad]` (written by `excite` for the encoders' reference; not read) |
//!
//! A group of three comes complete or not at all. Any other column is an error, so that a
//! misspelt `wx` cannot silently turn into derived rates. Every other non-blank line is one
//! sample with one number per column (surrounding spaces and a final `\r` are ignored; blank
//! lines are skipped). Quaternions within 1e-6 of unit norm are renormalised; others are
//! refused. Errors name the line and the column as a text editor shows them (both 1-based,
//! the column counted in characters). The file is read as it streams by ([`MotionReader`],
//! over [`crate::csv_table`]), at most [`MAX_FILE_BYTES`], lines at most [`MAX_LINE_BYTES`].

use std::io::Read;

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use crate::csv_table::{error, CsvReader, Record};
pub use crate::csv_table::{ParseError, ReadError, MAX_FILE_BYTES};

/// How far `|q|` may be from 1 for the quaternion to be renormalised rather than refused.
pub const NORM_TOLERANCE: f64 = 1e-6;

/// The columns that must be present.
pub const REQUIRED: [&str; 5] = ["t", "qw", "qx", "qy", "qz"];

/// The optional angular velocity columns (all or none).
pub const RATE_COLUMNS: [&str; 3] = ["wx", "wy", "wz"];
/// The optional angular acceleration columns (all or none).
pub const ACCELERATION_COLUMNS: [&str; 3] = ["ex", "ey", "ez"];

/// The optional actuated-angle columns (all or none; accepted and not read).
pub const ENCODER_COLUMNS: [&str; 3] = ["phi10_A", "phi10_B", "phi10_C"];

/// One sample of the motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Line of the file it comes from (1-based).
    pub line: usize,
    /// Time `[s]`.
    pub t: f64,
    /// Attitude (platform to T0 components), renormalised.
    pub q: UnitQuaternion<f64>,
    /// Angular velocity, T0 components `[rad/s]`, when the file gives it.
    pub w: Option<Vector3<f64>>,
    /// Angular acceleration, T0 components `[rad/s^2]`, when the file gives it.
    pub e: Option<Vector3<f64>>,
}

/// The header's column names, each one of `known` and none twice; `columns` lists the known
/// columns for the message. Shared with the torque file of `simulate`.
pub fn header_names<'a>(
    header: &Record<'a>,
    known: &[&str],
    columns: &str,
) -> Result<Vec<&'a str>, ParseError> {
    let header_fields = &header.fields;
    let mut names: Vec<&str> = Vec::with_capacity(header_fields.len());
    for (column, name) in header_fields {
        if !known.contains(name) {
            let shown = if name.is_empty() { "(empty)" } else { name };
            return Err(error(
                1,
                Some(*column),
                format!("unknown column `{shown}` in the header; the columns are {columns}"),
            ));
        }
        if let Some(first) = names.iter().position(|n| n == name) {
            return Err(error(
                1,
                Some(*column),
                format!(
                    "column `{name}` appears twice (first at column {})",
                    header_fields[first].0
                ),
            ));
        }
        names.push(name);
    }
    Ok(names)
}

/// Where each of `required` stands among the header's `names`, or the error naming the first
/// one missing.
pub fn required_columns<const N: usize>(
    names: &[&str],
    required: [&str; N],
) -> Result<[usize; N], ParseError> {
    let mut index = [0; N];
    for (slot, name) in index.iter_mut().zip(required) {
        *slot = names.iter().position(|n| *n == name).ok_or_else(|| {
            error(
                1,
                None,
                format!(
                    "the header lacks the column `{name}` (required: {})",
                    required.join(", ")
                ),
            )
        })?;
    }
    Ok(index)
}

/// The numbers of a data line, each with the column where it starts: one finite number per
/// column of the header's `names`, or the error at the first field that is not.
pub fn numeric_row(record: &Record<'_>, names: &[&str]) -> Result<Vec<(usize, f64)>, ParseError> {
    let (line_number, row) = (record.line, &record.fields);
    let width = names.len();
    if row.len() != width {
        // Point at the first extra field, or just past the end of a short line.
        let column = match row.get(width) {
            Some((column, _)) => *column,
            None => record.end,
        };
        return Err(error(
            line_number,
            Some(column),
            format!("{} fields, but the header names {width}", row.len()),
        ));
    }
    let mut values = Vec::with_capacity(width);
    for ((column, field), name) in row.iter().zip(names) {
        let value: f64 = field.parse().map_err(|_| {
            error(
                line_number,
                Some(*column),
                format!("`{field}` in column {name} is not a number"),
            )
        })?;
        if !value.is_finite() {
            return Err(error(
                line_number,
                Some(*column),
                format!("`{field}` in column {name} is not a finite number"),
            ));
        }
        values.push((*column, value));
    }
    Ok(values)
}

/// The error when the time `t` of line `line_number` (at `column`) does not increase from the
/// previous sample's `(line, t)`.
pub fn check_increasing(
    line_number: usize,
    column: usize,
    t: f64,
    previous: Option<(usize, f64)>,
) -> Result<(), ParseError> {
    match previous {
        Some((line, before)) if t <= before => Err(error(
            line_number,
            Some(column),
            format!("t = {t} s does not increase (line {line} has t = {before} s)"),
        )),
        _ => Ok(()),
    }
}

/// Index of every column in a data line.
struct Layout {
    index: [usize; 5],
    rates: Option<[usize; 3]>,
    accelerations: Option<[usize; 3]>,
    names: Vec<String>,
}

fn layout(header: &Record<'_>) -> Result<Layout, ParseError> {
    let known: Vec<&str> = REQUIRED
        .iter()
        .chain(&RATE_COLUMNS)
        .chain(&ACCELERATION_COLUMNS)
        .chain(&ENCODER_COLUMNS)
        .copied()
        .collect();
    let columns = format!(
        "{} (optional: {}, {} and {})",
        REQUIRED.join(", "),
        RATE_COLUMNS.join(", "),
        ACCELERATION_COLUMNS.join(", "),
        ENCODER_COLUMNS.join(", ")
    );
    let names: Vec<String> = header_names(header, &known, &columns)?
        .into_iter()
        .map(String::from)
        .collect();
    let find = |name: &str| names.iter().position(|n| n == name);
    let name_refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let index = required_columns(&name_refs, REQUIRED)?;
    let group = |group: [&str; 3]| -> Result<Option<[usize; 3]>, ParseError> {
        let found = group.map(find);
        match found {
            [Some(x), Some(y), Some(z)] => Ok(Some([x, y, z])),
            [None, None, None] => Ok(None),
            _ => {
                let missing: Vec<&str> = group
                    .iter()
                    .zip(found)
                    .filter(|(_, f)| f.is_none())
                    .map(|(n, _)| *n)
                    .collect();
                Err(error(
                    1,
                    None,
                    format!(
                        "the columns {} come together or not at all: {} missing",
                        group.join(", "),
                        missing.join(", ")
                    ),
                ))
            }
        }
    };
    group(ENCODER_COLUMNS)?;
    Ok(Layout {
        index,
        rates: group(RATE_COLUMNS)?,
        accelerations: group(ACCELERATION_COLUMNS)?,
        names,
    })
}

/// Parses the text of a motion file (see the module documentation).
pub fn parse(text: &str) -> Result<Vec<Sample>, ParseError> {
    let mut reader = MotionReader::new(text.as_bytes()).map_err(ReadError::into_parse)?;
    let mut samples = Vec::new();
    while let Some(sample) = reader.next_sample().map_err(ReadError::into_parse)? {
        samples.push(sample);
    }
    Ok(samples)
}

/// Longest line of a motion file \[bytes\]: far more than 13 numbers in any notation, so
/// that a file without line breaks (such as `/dev/zero`) is refused at its first line instead
/// of being held in memory.
pub const MAX_LINE_BYTES: usize = 1 << 16;

/// A motion file read sample by sample (the module documentation tells the format): memory
/// does not grow with the file, which may be up to [`MAX_FILE_BYTES`] long.
pub struct MotionReader<R> {
    reader: CsvReader<R>,
    layout: Layout,
    previous: Option<(usize, f64)>,
}

impl<R: Read> MotionReader<R> {
    /// Reads and checks the header.
    pub fn new(input: R) -> Result<Self, ReadError> {
        let mut reader = CsvReader::new(input, Some(MAX_LINE_BYTES));
        let header = reader
            .next_record()?
            .filter(|h| h.line == 1 && !h.is_blank())
            .ok_or_else(|| {
                ReadError::Parse(error(
                    1,
                    None,
                    format!(
                        "the file must start with a header naming the columns, e.g. `{}`",
                        REQUIRED.join(",")
                    ),
                ))
            })?;
        let layout = layout(&header).map_err(ReadError::Parse)?;
        Ok(Self {
            reader,
            layout,
            previous: None,
        })
    }

    /// Whether the file gives the angular velocity (`wx, wy, wz`).
    pub fn rates_given(&self) -> bool {
        self.layout.rates.is_some()
    }

    /// Whether the file gives the angular acceleration (`ex, ey, ez`).
    pub fn accelerations_given(&self) -> bool {
        self.layout.accelerations.is_some()
    }

    /// The next sample, `None` after the last one; the error "no samples" for a file with a
    /// header only.
    pub fn next_sample(&mut self) -> Result<Option<Sample>, ReadError> {
        loop {
            let Some(record) = self.reader.next_record()? else {
                if self.previous.is_none() {
                    return Err(ReadError::Parse(error(
                        self.reader.lines_read().max(1),
                        None,
                        "the file has a header but no samples".to_string(),
                    )));
                }
                return Ok(None);
            };
            if record.is_blank() {
                continue;
            }
            let sample = sample(&self.layout, self.previous, &record).map_err(ReadError::Parse)?;
            self.previous = Some((sample.line, sample.t));
            return Ok(Some(sample));
        }
    }
}

/// The sample of a data line, whose time must exceed the `previous` sample's `(line, t)`.
fn sample(
    layout: &Layout,
    previous: Option<(usize, f64)>,
    record: &Record<'_>,
) -> Result<Sample, ParseError> {
    let line_number = record.line;
    let names: Vec<&str> = layout.names.iter().map(String::as_str).collect();
    let row = numeric_row(record, &names)?;
    let values: Vec<f64> = row.iter().map(|&(_, value)| value).collect();
    let [it, iw, ix, iy, iz] = layout.index;
    let t = values[it];
    check_increasing(line_number, row[it].0, t, previous)?;
    let raw = Quaternion::new(values[iw], values[ix], values[iy], values[iz]);
    let norm = raw.norm();
    if (norm - 1.0).abs() > NORM_TOLERANCE {
        return Err(error(
            line_number,
            Some(row[iw].0),
            format!(
                "the quaternion (qw, qx, qy, qz) has norm {norm}; a unit quaternion is \
                 needed (norms within {NORM_TOLERANCE:e} of 1 are renormalised)"
            ),
        ));
    }
    let vector = |group: Option<[usize; 3]>| {
        group.map(|[x, y, z]| Vector3::new(values[x], values[y], values[z]))
    };
    Ok(Sample {
        line: line_number,
        t,
        q: UnitQuaternion::new_normalize(raw),
        w: vector(layout.rates),
        e: vector(layout.accelerations),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn problem(text: &str) -> ParseError {
        parse(text).expect_err("must be refused")
    }

    #[test]
    fn columns_in_any_order_with_optional_groups() {
        let samples = parse("qz, t ,qy,qx,qw\n0,0.5,0,0,1\n\n0.6,1.5,0,0,0.8\r\n").expect("valid");
        assert_eq!(samples.len(), 2);
        assert_eq!((samples[0].line, samples[0].t), (2, 0.5));
        assert_eq!(samples[1].line, 4);
        assert_eq!(samples[1].w, None);
        // (qw, qz) = (0.8, 0.6): a rotation about z by 2 atan2(0.6, 0.8).
        assert!((samples[1].q.angle() - 2.0 * 0.6f64.atan2(0.8)).abs() < 1e-15);

        let samples =
            parse("t,qw,qx,qy,qz,ex,ey,ez,wx,wy,wz\n0,1,0,0,0,1,2,3,4,5,6\n").expect("valid");
        assert_eq!(samples[0].w, Some(Vector3::new(4.0, 5.0, 6.0)));
        assert_eq!(samples[0].e, Some(Vector3::new(1.0, 2.0, 3.0)));
    }

    #[test]
    fn nearly_unit_quaternions_are_renormalised_and_others_refused() {
        let q = parse("t,qw,qx,qy,qz\n0,1.0000005,0,0,0\n").expect("within 1e-6")[0].q;
        assert_eq!(q.into_inner(), Quaternion::new(1.0, 0.0, 0.0, 0.0));
        let e = problem("t,qw,qx,qy,qz\n0,1,0,0,0\n1,  1.00001,0,0,0\n");
        assert_eq!((e.line, e.column), (3, Some(5)));
        assert!(e.problem.contains("norm 1.00001"), "{e}");
    }

    #[test]
    fn bad_fields_are_located_by_line_and_column() {
        let e = problem("t,qw,qx,qy,qz\n0,1,0,0,0\n1,1,zero,0,0\n");
        assert_eq!(
            e.to_string(),
            "line 3, column 5: `zero` in column qx is not a number"
        );
        let e = problem("t,qw,qx,qy,qz\n0,1,0,NaN,0\n");
        assert_eq!((e.line, e.column), (2, Some(7)));
        assert!(e.problem.contains("not a finite number"), "{e}");
        let e = problem("t,qw,qx,qy,qz\n0,1,0,0\n");
        assert_eq!((e.line, e.column), (2, Some(8)));
        assert!(
            e.problem.contains("4 fields, but the header names 5"),
            "{e}"
        );
        let e = problem("t,qw,qx,qy,qz\n0,1,0,0,0,7\n");
        assert_eq!((e.line, e.column), (2, Some(11)));
        let e = problem("t,qw,qx,qy,qz\n0,1,0,0,0\n\n0,1,0,0,0\n");
        assert_eq!((e.line, e.column), (4, Some(1)));
        assert!(
            e.problem.contains("does not increase (line 2 has t = 0 s)"),
            "{e}"
        );
    }

    #[test]
    fn header_problems_are_named() {
        let e = problem("t,qw,qx,qy,qz,wX\n");
        assert_eq!((e.line, e.column), (1, Some(15)));
        assert!(e.problem.contains("unknown column `wX`"), "{e}");
        let e = problem("t,qw,qx,t,qz\n");
        assert_eq!((e.line, e.column), (1, Some(9)));
        assert!(
            e.problem.contains("appears twice (first at column 1)"),
            "{e}"
        );
        let e = problem("t,qw,qx,qz\n");
        assert!(e.problem.contains("lacks the column `qy`"), "{e}");
        let e = problem("t,qw,qx,qy,qz,wx,wz\n");
        assert!(e.problem.contains("wy missing"), "{e}");
        assert_eq!(problem("").line, 1);
        let e = problem("t,qw,qx,qy,qz\n\n");
        assert!(e.problem.contains("no samples"), "{e}");
    }

    #[test]
    fn a_line_longer_than_the_limit_is_refused_with_its_number() {
        let long = format!("0,1,0,0,0{}", " ".repeat(MAX_LINE_BYTES));
        let e = problem(&format!("t,qw,qx,qy,qz\n0,1,0,0,0\n{long}\n"));
        assert_eq!(e.line, 3);
        assert!(e.problem.contains("longer than 65536 bytes"), "{e}");
        // Exactly at the limit (a final \r\n does not count) it is read.
        let at_limit = format!("1,1,0,0,0{}", " ".repeat(MAX_LINE_BYTES - 9));
        let samples = parse(&format!("\u{feff}t,qw,qx,qy,qz\n{at_limit}\r\n")).expect("valid");
        assert_eq!(samples[0].t, 1.0);
        let e = MotionReader::new(&b"t,qw,qx,qy,qz\n0,1,0,\xff0,0\n"[..])
            .and_then(|mut r| r.next_sample())
            .err()
            .map(ReadError::into_parse)
            .expect("not UTF-8");
        assert_eq!((e.line, e.column), (2, Some(7)));
    }

    #[test]
    fn non_utf8_bytes_are_located() {
        let e = MotionReader::new(&b"t,qw,qx,qy,qz\n0,\xff1,0,0,0\n"[..])
            .and_then(|mut r| r.next_sample())
            .err()
            .map(ReadError::into_parse)
            .expect("not UTF-8");
        assert_eq!((e.line, e.column), (2, Some(3)));
    }

    #[test]
    fn quotes_are_not_special_and_carriage_returns_alone_do_not_break_lines() {
        let e = problem("t,qw,qx,qy,qz\n\"0\",1,0,0,0\n");
        assert_eq!(
            e.to_string(),
            "line 2, column 1: `\"0\"` in column t is not a number"
        );
        let e = problem("t,qw,qx,qy,qz\r0,1,0,0,0\r");
        assert_eq!((e.line, e.column), (1, Some(12)));
        assert!(e.problem.contains("unknown column `qz\r0`"), "{e}");
    }

    #[test]
    fn the_header_must_be_the_first_line() {
        for text in [
            "\nt,qw,qx,qy,qz\n0,1,0,0,0\n",
            "  \nt,qw,qx,qy,qz\n",
            "\r\n",
        ] {
            let e = problem(text);
            assert_eq!((e.line, e.column), (1, None), "{text:?}");
            assert!(e.problem.contains("must start with a header"), "{e}");
        }
        let e = problem("t,qw,qx,qy,qz\n\n \n");
        assert_eq!(e.line, 3, "{e}");
        assert!(e.problem.contains("no samples"), "{e}");
    }
}

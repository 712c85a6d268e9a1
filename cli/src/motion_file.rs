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
//! the column counted in characters).

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// How far `|q|` may be from 1 for the quaternion to be renormalised rather than refused.
pub const NORM_TOLERANCE: f64 = 1e-6;

/// The columns that must be present.
pub const REQUIRED: [&str; 5] = ["t", "qw", "qx", "qy", "qz"];

/// Largest motion or torque file read \[bytes\]: 1 GiB, about 5 million samples of 13
/// numbers in full precision (the `example` command writes at most 10^7 instants, but only
/// its output, which nothing reads back whole).
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// The bytes of `path`, at most [`MAX_FILE_BYTES`]: a larger file, or an endless one such as
/// `/dev/zero`, is an error of kind `InvalidData` after reading one byte more than the limit,
/// never an exhausted memory.
pub fn read_capped(path: &std::path::Path) -> std::io::Result<Vec<u8>> {
    use std::io::Read as _;
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(too_large());
    }
    Ok(bytes)
}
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

/// Where and why the motion file is wrong.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("line {line}{}: {problem}", column.map(|c| format!(", column {c}")).unwrap_or_default())]
pub struct ParseError {
    /// Line (1-based).
    pub line: usize,
    /// Column in characters (1-based), when the problem is at one place of the line.
    pub column: Option<usize>,
    /// What is wrong.
    pub problem: String,
}

fn error(line: usize, column: Option<usize>, problem: String) -> ParseError {
    ParseError {
        line,
        column,
        problem,
    }
}

/// The fields of a line with the column (1-based, in characters) where each one's text
/// starts; the text is trimmed. Shared with the torque file of `simulate`.
pub fn fields(line: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut column = 1;
    for field in line.split(',') {
        let leading = field.chars().take_while(|c| c.is_whitespace()).count();
        out.push((column + leading, field.trim()));
        column += field.chars().count() + 1;
    }
    out
}

/// The header line and the non-blank data lines (with their 1-based numbers) of a CSV file:
/// a leading byte-order mark and final `\r`s are dropped. `example` names the columns for the
/// message when the header is missing. Shared with the torque file of `simulate`.
pub fn table<'a>(
    text: &'a str,
    example: &[&str],
) -> Result<(&'a str, impl Iterator<Item = (usize, &'a str)>), ParseError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text.lines().map(|l| l.strip_suffix('\r').unwrap_or(l));
    let header = lines
        .next()
        .filter(|h| !h.trim().is_empty())
        .ok_or_else(|| {
            error(
                1,
                None,
                format!(
                    "the file must start with a header naming the columns, e.g. `{}`",
                    example.join(",")
                ),
            )
        })?;
    let rows = lines
        .enumerate()
        .map(|(n, line)| (n + 2, line))
        .filter(|(_, line)| !line.trim().is_empty());
    Ok((header, rows))
}

/// The header's column names, each one of `known` and none twice; `columns` lists the known
/// columns for the message. Shared with the torque file of `simulate`.
pub fn header_names<'a>(
    header: &'a str,
    known: &[&str],
    columns: &str,
) -> Result<Vec<&'a str>, ParseError> {
    let header_fields = fields(header);
    let mut names: Vec<&str> = Vec::with_capacity(header_fields.len());
    for (column, name) in &header_fields {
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

/// The numbers of data line `line_number`, each with the column where it starts: one finite
/// number per column of the header's `names`, or the error at the first field that is not.
pub fn numeric_row(
    line_number: usize,
    line: &str,
    names: &[&str],
) -> Result<Vec<(usize, f64)>, ParseError> {
    let row = fields(line);
    let width = names.len();
    if row.len() != width {
        // Point at the first extra field, or just past the end of a short line.
        let column = match row.get(width) {
            Some((column, _)) => *column,
            None => line.chars().count() + 1,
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

fn layout(header: &str) -> Result<Layout, ParseError> {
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

/// Why a motion file cannot be read as it streams by.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// Reading failed (or the file is larger than [`MAX_FILE_BYTES`]).
    #[error(transparent)]
    Io(std::io::Error),
    /// The text is malformed.
    #[error(transparent)]
    Parse(ParseError),
}

impl ReadError {
    /// The parse error of text held in memory, where reading cannot fail.
    fn into_parse(self) -> ParseError {
        match self {
            ReadError::Parse(e) => e,
            ReadError::Io(e) => error(1, None, e.to_string()),
        }
    }
}

/// A motion file read sample by sample (the module documentation tells the format): memory
/// does not grow with the file, which may be up to [`MAX_FILE_BYTES`] long.
pub struct MotionReader<R> {
    reader: std::io::Take<R>,
    layout: Layout,
    /// The last line number read.
    line: usize,
    previous: Option<(usize, f64)>,
    buffer: Vec<u8>,
}

impl<R: std::io::BufRead> MotionReader<R> {
    /// Reads and checks the header.
    pub fn new(reader: R) -> Result<Self, ReadError> {
        let mut this = Self {
            reader: reader.take(MAX_FILE_BYTES + 1),
            layout: Layout {
                index: [0; 5],
                rates: None,
                accelerations: None,
                names: Vec::new(),
            },
            line: 0,
            previous: None,
            buffer: Vec::new(),
        };
        let header = this.read_line()?.filter(|h| !h.trim().is_empty());
        let header = header.ok_or_else(|| {
            ReadError::Parse(error(
                1,
                None,
                format!(
                    "the file must start with a header naming the columns, e.g. `{}`",
                    REQUIRED.join(",")
                ),
            ))
        })?;
        let header = header
            .strip_prefix('\u{feff}')
            .unwrap_or(&header)
            .to_string();
        this.layout = layout(&header).map_err(ReadError::Parse)?;
        Ok(this)
    }

    /// Whether the file gives the angular velocity (`wx, wy, wz`).
    pub fn rates_given(&self) -> bool {
        self.layout.rates.is_some()
    }

    /// Whether the file gives the angular acceleration (`ex, ey, ez`).
    pub fn accelerations_given(&self) -> bool {
        self.layout.accelerations.is_some()
    }

    /// The next line without its line break (and final `\r`), or `None` at the end.
    fn read_line(&mut self) -> Result<Option<String>, ReadError> {
        use std::io::{BufRead as _, Read as _};
        self.buffer.clear();
        let limit = MAX_LINE_BYTES as u64 + 2;
        let read = (&mut self.reader)
            .take(limit)
            .read_until(b'\n', &mut self.buffer)
            .map_err(ReadError::Io)?;
        if read == 0 {
            if self.reader.limit() == 0 {
                return Err(ReadError::Io(too_large()));
            }
            return Ok(None);
        }
        self.line += 1;
        if self.reader.limit() == 0 {
            return Err(ReadError::Io(too_large()));
        }
        if self.buffer.last() == Some(&b'\n') {
            self.buffer.pop();
        }
        if self.buffer.last() == Some(&b'\r') {
            self.buffer.pop();
        }
        if self.buffer.len() > MAX_LINE_BYTES {
            return Err(ReadError::Parse(error(
                self.line,
                None,
                format!("the line is longer than {MAX_LINE_BYTES} bytes"),
            )));
        }
        let text = std::str::from_utf8(&self.buffer).map_err(|e| {
            let column = 1 + String::from_utf8_lossy(&self.buffer[..e.valid_up_to()])
                .chars()
                .count();
            ReadError::Parse(error(
                self.line,
                Some(column),
                "the file is not UTF-8 text".to_string(),
            ))
        })?;
        Ok(Some(text.to_string()))
    }

    /// The next sample, `None` after the last one; the error "no samples" for a file with a
    /// header only.
    pub fn next_sample(&mut self) -> Result<Option<Sample>, ReadError> {
        loop {
            let Some(line) = self.read_line()? else {
                if self.previous.is_none() {
                    return Err(ReadError::Parse(error(
                        self.line.max(1),
                        None,
                        "the file has a header but no samples".to_string(),
                    )));
                }
                return Ok(None);
            };
            if line.trim().is_empty() {
                continue;
            }
            return self
                .sample(self.line, &line)
                .map(Some)
                .map_err(ReadError::Parse);
        }
    }

    /// The sample of data line `line_number`.
    fn sample(&mut self, line_number: usize, line: &str) -> Result<Sample, ParseError> {
        let layout = &self.layout;
        let names: Vec<&str> = layout.names.iter().map(String::as_str).collect();
        let row = numeric_row(line_number, line, &names)?;
        let values: Vec<f64> = row.iter().map(|&(_, value)| value).collect();
        let [it, iw, ix, iy, iz] = layout.index;
        let t = values[it];
        check_increasing(line_number, row[it].0, t, self.previous)?;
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
        self.previous = Some((line_number, t));
        Ok(Sample {
            line: line_number,
            t,
            q: UnitQuaternion::new_normalize(raw),
            w: vector(layout.rates),
            e: vector(layout.accelerations),
        })
    }
}

/// The error of a file longer than [`MAX_FILE_BYTES`] (as [`read_capped`] reports it).
fn too_large() -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::InvalidData,
        format!("the file is larger than {MAX_FILE_BYTES} bytes (1 GiB), the limit"),
    )
}

/// The text of a motion file's bytes, or the line where it stops being UTF-8.
pub fn text(bytes: &[u8]) -> Result<&str, ParseError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let valid = &bytes[..e.valid_up_to()];
        let line = 1 + valid.iter().filter(|b| **b == b'\n').count();
        let start = valid.iter().rposition(|b| *b == b'\n').map_or(0, |p| p + 1);
        let column = 1 + String::from_utf8_lossy(&valid[start..]).chars().count();
        error(line, Some(column), "the file is not UTF-8 text".to_string())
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
        let e = text(b"t,qw\n0,\xff1\n").expect_err("not UTF-8");
        assert_eq!((e.line, e.column), (2, Some(3)));
        assert_eq!(text(b"t\n").expect("text"), "t\n");
    }
}

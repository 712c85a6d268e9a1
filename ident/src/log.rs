//! A log of what a wrist measures: the actuator encoder angles and the motor torques, sampled
//! uniformly in time, read from CSV (`agile-wrist identify --data LOG.csv`).
//!
//! The first line names the columns `t,phi10_A,phi10_B,phi10_C,tau_A,tau_B,tau_C` (any order;
//! t \[s\], phi10 \[rad\], tau \[N m\], the torque of each motor on its proximal link about +z1),
//! optionally with `qw,qx,qy,qz` (a measured platform attitude, as a quaternion in nalgebra's
//! active sense, docs/model.md section 11: all four or none); other columns are an error, so
//! that a misspelt name is not silently ignored. Every further line is one sample.
//!
//! The file is read record by record (the `csv` crate's streaming reader) into columns, and
//! every check names the line (1-based, the header is line 1) and the column of the first
//! offending value: not a number, not finite, t not increasing, t not uniform within
//! [`UNIFORM_TOLERANCE`] of the median step. Whether the encoder angles are reachable is the
//! business of [`crate::attitude`], which names the line too.

use std::io;
use std::path::{Path, PathBuf};

/// The columns every log has, in the order of [`Log`]'s fields.
pub const REQUIRED_COLUMNS: [&str; 7] = [
    "t", "phi10_A", "phi10_B", "phi10_C", "tau_A", "tau_B", "tau_C",
];

/// The optional attitude columns (all four or none).
pub const ATTITUDE_COLUMNS: [&str; 4] = ["qw", "qx", "qy", "qz"];

/// Largest deviation of a time step from the median step, relative to it: the filters of [`crate::filter`] assume uniform sampling, and 1 % jitter of
/// the time stamps moves a 25 Hz component by far less than the filter's pass-band error at
/// the noise level of a real log.
pub const UNIFORM_TOLERANCE: f64 = 0.01;

/// Fewest samples a log must have to be read at all (a time step needs two); the filters
/// require more ([`crate::filter::Filter::min_samples`]).
pub const MIN_SAMPLES: usize = 3;

/// A log: one entry per sample in every column, t strictly increasing and uniform.
#[derive(Clone, Debug, PartialEq)]
pub struct Log {
    /// Sample times \[s\].
    pub t: Vec<f64>,
    /// Encoder angles phi10 of the actuators A, B, C \[rad\] per sample.
    pub phi10: Vec<[f64; 3]>,
    /// Motor torques tau of A, B, C \[N m\] per sample.
    pub tau: Vec<[f64; 3]>,
    /// Measured attitude (qw, qx, qy, qz) per sample, when the log has those columns.
    pub attitude: Option<Vec<[f64; 4]>>,
    /// The line of the file of each sample (1-based; the header is line 1), for errors found
    /// later ([`crate::attitude`]).
    pub lines: Vec<u64>,
}

impl Log {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether the log has no samples (never, for a log that [`read`] accepted).
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The sampling period \[s\]: the mean time step.
    pub fn period(&self) -> f64 {
        (self.t[self.len() - 1] - self.t[0]) / (self.len() - 1) as f64
    }
}

/// Why a log was refused; every variant names where.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// The file could not be opened or read.
    #[error("cannot read the log {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        source: io::Error,
    },
    /// The CSV itself is malformed (unequal numbers of fields, bad UTF-8, ...).
    #[error("line {line}: {message}")]
    Csv {
        /// Line of the file (1-based).
        line: u64,
        /// The CSV reader's message.
        message: String,
    },
    /// A required column is missing from the header (or some, but not all, attitude columns).
    #[error("the log has no column {column} (its header, line 1, needs t,phi10_A,phi10_B,phi10_C,tau_A,tau_B,tau_C and optionally all of qw,qx,qy,qz)")]
    MissingColumn {
        /// The missing column.
        column: String,
    },
    /// The header names a column twice, or one that a log does not have.
    #[error("line 1, column {index}: unexpected column `{column}` (a log has t,phi10_A,phi10_B,phi10_C,tau_A,tau_B,tau_C and optionally qw,qx,qy,qz, each once)")]
    UnexpectedColumn {
        /// The column's name as written.
        column: String,
        /// Its position in the header (1-based).
        index: usize,
    },
    /// A field is not a number.
    #[error("line {line}, column {column}: `{text}` is not a number")]
    NotANumber {
        /// Line of the file.
        line: u64,
        /// The column's name.
        column: &'static str,
        /// The field as written.
        text: String,
    },
    /// A field is NaN or infinite.
    #[error("line {line}, column {column}: {value} is not a finite number")]
    NonFinite {
        /// Line of the file.
        line: u64,
        /// The column's name.
        column: &'static str,
        /// The value read.
        value: f64,
    },
    /// The attitude quaternion of a sample has zero length.
    #[error("line {line}, columns qw,qx,qy,qz: the attitude quaternion has zero length")]
    ZeroQuaternion {
        /// Line of the file.
        line: u64,
    },
    /// Fewer samples than a log needs.
    #[error("the log is too short: {samples} samples, at least {needed} needed{reason}")]
    TooShort {
        /// Samples in the log.
        samples: usize,
        /// Samples needed.
        needed: usize,
        /// Why that many (empty or `" (...)"`).
        reason: String,
    },
    /// t does not increase.
    #[error("line {line}, column t: t = {t} s does not increase (the previous sample has t = {previous} s)")]
    NotIncreasing {
        /// Line of the file.
        line: u64,
        /// Its t \[s\].
        t: f64,
        /// The previous sample's t \[s\].
        previous: f64,
    },
    /// The time step differs from the median step by more than [`UNIFORM_TOLERANCE`].
    #[error("line {line}, column t: the time step {step} s differs from the median step {median} s by more than {} % (the filters need uniform sampling)", UNIFORM_TOLERANCE * 100.0)]
    NotUniform {
        /// Line of the file (the later sample of the step).
        line: u64,
        /// The step \[s\].
        step: f64,
        /// The median step \[s\].
        median: f64,
    },
}

/// Reads the log in the file `path` ([`read`]).
///
/// # Errors
/// [`LogError::Io`] when the file cannot be opened, otherwise those of [`read`].
pub fn read_path(path: &Path) -> Result<Log, LogError> {
    let file = std::fs::File::open(path).map_err(|source| LogError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    read(io::BufReader::new(file)).map_err(|e| match e {
        LogError::Io { source, .. } => LogError::Io {
            path: path.to_path_buf(),
            source,
        },
        other => other,
    })
}

/// Where each column of a log is in the file's records.
struct Layout {
    required: [usize; 7],
    attitude: Option<[usize; 4]>,
}

fn layout(header: &csv::StringRecord) -> Result<Layout, LogError> {
    let mut required = [None; 7];
    let mut attitude = [None; 4];
    for (index, name) in header.iter().enumerate() {
        let name = name.trim();
        let slot = if let Some(k) = REQUIRED_COLUMNS.iter().position(|c| *c == name) {
            &mut required[k]
        } else if let Some(k) = ATTITUDE_COLUMNS.iter().position(|c| *c == name) {
            &mut attitude[k]
        } else {
            return Err(LogError::UnexpectedColumn {
                column: name.to_owned(),
                index: index + 1,
            });
        };
        if slot.replace(index).is_some() {
            return Err(LogError::UnexpectedColumn {
                column: name.to_owned(),
                index: index + 1,
            });
        }
    }
    let missing = |names: &[&str], slots: &[Option<usize>]| {
        names
            .iter()
            .zip(slots)
            .find(|(_, s)| s.is_none())
            .map(|(n, _)| LogError::MissingColumn {
                column: (*n).to_owned(),
            })
    };
    if let Some(e) = missing(&REQUIRED_COLUMNS, &required) {
        return Err(e);
    }
    let attitude = if attitude.iter().all(Option::is_none) {
        None
    } else if let Some(e) = missing(&ATTITUDE_COLUMNS, &attitude) {
        return Err(e);
    } else {
        Some(attitude.map(|s| s.unwrap_or_default()))
    };
    Ok(Layout {
        required: required.map(|s| s.unwrap_or_default()),
        attitude,
    })
}

fn number(
    record: &csv::StringRecord,
    index: usize,
    column: &'static str,
    line: u64,
) -> Result<f64, LogError> {
    let text = record.get(index).unwrap_or("").trim();
    let value: f64 = text.parse().map_err(|_| LogError::NotANumber {
        line,
        column,
        text: text.to_owned(),
    })?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(LogError::NonFinite {
            line,
            column,
            value,
        })
    }
}

fn csv_error(e: csv::Error) -> LogError {
    let line = e.position().map_or(0, csv::Position::line);
    let message = e.to_string();
    match e.into_kind() {
        csv::ErrorKind::Io(source) => LogError::Io {
            path: PathBuf::new(),
            source,
        },
        _ => LogError::Csv { line, message },
    }
}

/// Reads a log (module documentation) from `reader`, record by record.
///
/// # Errors
/// A [`LogError`] naming the line and column of the first problem.
pub fn read(reader: impl io::Read) -> Result<Log, LogError> {
    let mut csv = csv::ReaderBuilder::new()
        .has_headers(true)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(reader);
    let header = csv.headers().map_err(csv_error)?.clone();
    let layout = layout(&header)?;
    let mut log = Log {
        t: Vec::new(),
        phi10: Vec::new(),
        tau: Vec::new(),
        attitude: layout.attitude.map(|_| Vec::new()),
        lines: Vec::new(),
    };
    let mut record = csv::StringRecord::new();
    while csv.read_record(&mut record).map_err(csv_error)? {
        let line = record.position().map_or(0, csv::Position::line);
        let mut v = [0.0; 7];
        for (k, value) in v.iter_mut().enumerate() {
            *value = number(&record, layout.required[k], REQUIRED_COLUMNS[k], line)?;
        }
        if let (Some(columns), Some(q)) = (layout.attitude, log.attitude.as_mut()) {
            let mut qv = [0.0; 4];
            for (k, value) in qv.iter_mut().enumerate() {
                *value = number(&record, columns[k], ATTITUDE_COLUMNS[k], line)?;
            }
            if qv.iter().all(|x| *x == 0.0) {
                return Err(LogError::ZeroQuaternion { line });
            }
            q.push(qv);
        }
        if let Some(&previous) = log.t.last() {
            // NaN cannot occur here (checked above).
            if v[0] <= previous {
                return Err(LogError::NotIncreasing {
                    line,
                    t: v[0],
                    previous,
                });
            }
        }
        log.t.push(v[0]);
        log.phi10.push([v[1], v[2], v[3]]);
        log.tau.push([v[4], v[5], v[6]]);
        log.lines.push(line);
    }
    if log.len() < MIN_SAMPLES {
        return Err(LogError::TooShort {
            samples: log.len(),
            needed: MIN_SAMPLES,
            reason: String::new(),
        });
    }
    check_uniform(&log)?;
    Ok(log)
}

fn check_uniform(log: &Log) -> Result<(), LogError> {
    // The median step: one bad step does not move it.
    let mut steps: Vec<f64> = log.t.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    let median = steps[steps.len() / 2];
    for k in 1..log.len() {
        let step = log.t[k] - log.t[k - 1];
        if (step - median).abs() > UNIFORM_TOLERANCE * median {
            return Err(LogError::NotUniform {
                line: log.lines[k],
                step,
                median,
            });
        }
    }
    Ok(())
}

/// The log as CSV text (the columns of [`REQUIRED_COLUMNS`], then the attitude's), each
/// number written so that it reads back exactly: for tests and the excitation's output.
pub fn to_csv(log: &Log) -> String {
    let mut out = REQUIRED_COLUMNS.join(",");
    if log.attitude.is_some() {
        out.push(',');
        out.push_str(&ATTITUDE_COLUMNS.join(","));
    }
    out.push('\n');
    for k in 0..log.len() {
        let [a, b, c] = log.phi10[k];
        let [ta, tb, tc] = log.tau[k];
        out.push_str(&format!("{},{a},{b},{c},{ta},{tb},{tc}", log.t[k]));
        if let Some(q) = &log.attitude {
            let [w, x, y, z] = q[k];
            out.push_str(&format!(",{w},{x},{y},{z}"));
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(rows: &[&str]) -> String {
        let mut s = "t,phi10_A,phi10_B,phi10_C,tau_A,tau_B,tau_C\n".to_owned();
        for r in rows {
            s.push_str(r);
            s.push('\n');
        }
        s
    }

    const ROW: &str = "-0.78,-0.78,-0.78,0.1,0.2,0.3";

    fn rows(n: usize) -> Vec<String> {
        (0..n)
            .map(|k| format!("{},{ROW}", k as f64 * 0.001))
            .collect()
    }

    fn read_rows(rows: &[String]) -> Result<Log, LogError> {
        let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
        read(text(&refs).as_bytes())
    }

    #[test]
    fn a_good_log_round_trips_through_to_csv() {
        let log = read_rows(&rows(5)).expect("good log");
        assert_eq!(log.len(), 5);
        assert_eq!(log.lines, vec![2, 3, 4, 5, 6]);
        assert_eq!(read(to_csv(&log).as_bytes()).expect("again"), log);
    }

    #[test]
    fn bad_logs_are_refused_naming_line_and_column() {
        let mut r = rows(5);
        r[2] = "0.002,-0.78,x,-0.78,0.1,0.2,0.3".to_owned();
        let e = read_rows(&r).unwrap_err().to_string();
        assert!(e.starts_with("line 4, column phi10_B: `x`"), "{e}");
        let mut r = rows(5);
        r[3] = "0.001,-0.78,-0.78,-0.78,0.1,0.2,0.3".into();
        let e = read_rows(&r).unwrap_err().to_string();
        assert!(
            e.starts_with("line 5, column t: t = 0.001 s does not increase"),
            "{e}"
        );
        let mut r = rows(5);
        r[4] = "0.0045,-0.78,-0.78,-0.78,0.1,0.2,0.3".into();
        let e = read_rows(&r).unwrap_err().to_string();
        assert!(
            e.starts_with("line 6, column t: the time step 0.00149"),
            "{e}"
        );
        let mut r = rows(5);
        r[1] = "0.001,-0.78,-0.78,-0.78,0.1,inf,0.3".into();
        let e = read_rows(&r).unwrap_err().to_string();
        assert!(
            e.starts_with("line 3, column tau_B: inf is not a finite"),
            "{e}"
        );
        let e = read_rows(&rows(2)).unwrap_err().to_string();
        assert!(e.contains("too short: 2 samples"), "{e}");
        let e = read("t,phi10_A,phi10_B,phi10_C,tau_A,tau_B\n0,1,2,3,4,5\n".as_bytes())
            .unwrap_err()
            .to_string();
        assert!(e.contains("no column tau_C"), "{e}");
        let e = read("t,phi10_A,phi10_B,phi10_C,tau_A,tau_B,tau_C,qw\n".as_bytes())
            .unwrap_err()
            .to_string();
        assert!(e.contains("no column qx"), "{e}");
        let e = read("t,phi10_A,phi10_B,phi10_C,tau_A,tau_B,tau_C,tau_X\n".as_bytes())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 1, column 8: unexpected column `tau_X`"),
            "{e}"
        );
        let mut r = rows(5);
        r[1] = "0.001,-0.78,-0.78".into();
        let e = read_rows(&r).unwrap_err().to_string();
        assert!(e.starts_with("line 3"), "{e}");
    }
}

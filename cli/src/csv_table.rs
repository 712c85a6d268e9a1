//! The CSV reader of the motion file ([`crate::motion_file`]) and the torque file
//! ([`crate::torque_file`]): the `csv` crate splits the stream into records, one at a time
//! (memory does not grow with the file), and this module turns each record into trimmed
//! fields located by line and column as a text editor shows them (both 1-based, the column
//! counted in characters), so that every error names the place.
//!
//! The dialect is the one the files always had: fields separated by `,`, lines by `\n` (a
//! final `\r` is dropped, so CRLF files read the same), no quoting (a `"` is part of the
//! field, and so an error), no comments; surrounding spaces are ignored, blank lines skipped,
//! a leading byte-order mark dropped. Because nothing is quoted, the fields of a record are
//! exactly the text of its line between commas, and the columns follow from their lengths.
//!
//! Limits: a file is read up to [`MAX_FILE_BYTES`]; beyond, reading fails with an error of
//! kind `InvalidData` after one byte more than the limit (an endless file such as `/dev/zero`
//! never exhausts memory). A reader may also limit the length of a line (the motion file:
//! [`crate::motion_file::MAX_LINE_BYTES`]); the line is then refused when its first byte
//! beyond the limit arrives, before the record is held in memory.

use std::io::{self, Read};

/// Largest motion or torque file read \[bytes\]: 1 GiB, about 5 million samples of 13
/// numbers in full precision (the `example` command writes at most 10^7 instants, but only
/// its output, which nothing reads back whole).
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// Where and why a file is wrong.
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

/// A [`ParseError`].
pub fn error(line: usize, column: Option<usize>, problem: String) -> ParseError {
    ParseError {
        line,
        column,
        problem,
    }
}

/// Why a file cannot be read as it streams by.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// Reading failed (or the file is larger than [`MAX_FILE_BYTES`]).
    #[error(transparent)]
    Io(io::Error),
    /// The text is malformed.
    #[error(transparent)]
    Parse(ParseError),
}

impl ReadError {
    /// The parse error of text held in memory, where reading cannot fail.
    pub fn into_parse(self) -> ParseError {
        match self {
            ReadError::Parse(e) => e,
            ReadError::Io(e) => error(1, None, e.to_string()),
        }
    }
}

/// One line of the file as a record: its fields, trimmed, each with the column where its text
/// starts.
#[derive(Clone, Debug, PartialEq)]
pub struct Record<'a> {
    /// Line (1-based).
    pub line: usize,
    /// `(column, trimmed text)` of every field, in order.
    pub fields: Vec<(usize, &'a str)>,
    /// The column just past the end of the line (its length in characters plus 1).
    pub end: usize,
}

/// A CSV file read record by record (see the module documentation).
pub struct CsvReader<R> {
    reader: csv::Reader<Limited<R>>,
    record: csv::ByteRecord,
    max_line: Option<usize>,
    first: bool,
}

impl<R: Read> CsvReader<R> {
    /// A reader of `input`, refusing lines longer than `max_line` bytes (the line break and a
    /// final `\r` not counted) when given.
    pub fn new(input: R, max_line: Option<usize>) -> Self {
        let reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .quoting(false)
            .terminator(csv::Terminator::Any(b'\n'))
            .from_reader(Limited::new(input, max_line));
        Self {
            reader,
            record: csv::ByteRecord::new(),
            max_line,
            first: true,
        }
    }

    /// Lines of the file read so far (all of them at its end), blank ones included.
    pub fn lines_read(&self) -> usize {
        self.reader.get_ref().lines()
    }

    /// The next record, blank lines included (see [`Record::is_blank`]); `None` at the end.
    pub fn next_record(&mut self) -> Result<Option<Record<'_>>, ReadError> {
        let more = self
            .reader
            .read_byte_record(&mut self.record)
            .map_err(read_error)?;
        if !more {
            return Ok(None);
        }
        // The csv crate gives a record the position where its reading began, before the
        // blank lines it skipped; its line is the one ended by the record's `\n` (or the last
        // line, unterminated, at the end of the file).
        let end = self.reader.position();
        let input = self.reader.get_ref();
        let unterminated = input.at_end_without_newline(end.byte());
        let line = end.line() as usize - usize::from(!unterminated);
        let first = std::mem::replace(&mut self.first, false);
        record(&self.record, line, first, self.max_line).map(Some)
    }
}

impl Record<'_> {
    /// Whether the line holds nothing but spaces.
    pub fn is_blank(&self) -> bool {
        matches!(self.fields.as_slice(), [(_, "")])
    }
}

/// The record of line `line` from the csv crate's fields: a leading byte-order mark (on the
/// `first` record) and a final `\r` dropped, the length checked against `max_line`, every
/// field decoded as UTF-8 (or the error at the first byte that is not) and located.
fn record(
    raw: &csv::ByteRecord,
    line: usize,
    first: bool,
    max_line: Option<usize>,
) -> Result<Record<'_>, ReadError> {
    let count = raw.len();
    let mut bytes: Vec<&[u8]> = raw.iter().collect();
    if first {
        if let Some(rest) = bytes[0].strip_prefix(b"\xef\xbb\xbf") {
            bytes[0] = rest;
        }
    }
    if let Some(last) = bytes[count - 1].strip_suffix(b"\r") {
        bytes[count - 1] = last;
    }
    let length = bytes.iter().map(|b| b.len()).sum::<usize>() + count - 1;
    if let Some(max) = max_line.filter(|max| length > *max) {
        return Err(ReadError::Parse(too_long(line, max)));
    }
    let mut fields = Vec::with_capacity(count);
    let mut column = 1;
    for field in bytes {
        let text = std::str::from_utf8(field).map_err(|e| {
            let valid = String::from_utf8_lossy(&field[..e.valid_up_to()]);
            ReadError::Parse(error(
                line,
                Some(column + valid.chars().count()),
                "the file is not UTF-8 text".to_string(),
            ))
        })?;
        let leading = text.chars().take_while(|c| c.is_whitespace()).count();
        fields.push((column + leading, text.trim()));
        column += text.chars().count() + 1;
    }
    Ok(Record {
        line,
        fields,
        end: column - 1,
    })
}

/// The error of a line longer than `max` bytes.
fn too_long(line: usize, max: usize) -> ParseError {
    error(line, None, format!("the line is longer than {max} bytes"))
}

/// The error of a file longer than [`MAX_FILE_BYTES`].
pub fn too_large() -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidData,
        format!("the file is larger than {MAX_FILE_BYTES} bytes (1 GiB), the limit"),
    )
}

/// A line over the limit, found while reading (carried through the csv crate's IO error).
#[derive(Debug, thiserror::Error)]
#[error("line {line} is longer than {max} bytes")]
struct LineTooLong {
    line: usize,
    max: usize,
}

/// The reading error of the csv crate: the IO error itself, or the line that is too long.
fn read_error(e: csv::Error) -> ReadError {
    let line = e.position().map_or(1, |p| p.line() as usize);
    match e.into_kind() {
        csv::ErrorKind::Io(io) => {
            match io.get_ref().and_then(|i| i.downcast_ref::<LineTooLong>()) {
                Some(long) => ReadError::Parse(too_long(long.line, long.max)),
                None => ReadError::Io(io),
            }
        }
        // Not produced by this reader's settings (byte records, flexible, no seeking); named
        // with the line all the same.
        other => ReadError::Parse(error(line, None, format!("{other:?}"))),
    }
}

/// The input under the csv crate: counts the lines, stops after [`MAX_FILE_BYTES`] and, when
/// asked, at the first byte of a line beyond `max_line` (a final `\r` allowed). The bytes
/// before a limit are handed on first, so the records before it are read as usual, and the
/// next read fails.
struct Limited<R> {
    inner: R,
    max_line: Option<usize>,
    total: u64,
    newlines: usize,
    /// Bytes since the last `\n`.
    in_line: usize,
    /// The error to return at the next read.
    pending: Option<io::Error>,
    /// The input has ended.
    ended: bool,
    /// The last byte read.
    last: Option<u8>,
}

impl<R> Limited<R> {
    fn new(inner: R, max_line: Option<usize>) -> Self {
        Self {
            inner,
            max_line,
            total: 0,
            newlines: 0,
            in_line: 0,
            pending: None,
            ended: false,
            last: None,
        }
    }

    /// Whether the input ended at byte `byte` without a final `\n`.
    fn at_end_without_newline(&self, byte: u64) -> bool {
        self.ended && byte == self.total && self.last.is_some_and(|b| b != b'\n')
    }

    /// Lines seen so far, as `str::lines` counts them (a last line without a break counts).
    fn lines(&self) -> usize {
        self.newlines + usize::from(self.in_line > 0)
    }
}

impl<R: Read> Read for Limited<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        if let Some(error) = self.pending.take() {
            return Err(error);
        }
        let n = self.inner.read(buf)?;
        if n == 0 && !buf.is_empty() {
            self.ended = true;
        }
        for (k, &byte) in buf[..n].iter().enumerate() {
            if self.total == MAX_FILE_BYTES {
                self.pending = Some(too_large());
            } else if byte != b'\n' && self.max_line.is_some_and(|max| self.in_line > max) {
                // One byte beyond the limit is a final `\r` or the line is too long.
                let max = self.max_line.unwrap_or_default();
                let line = self.newlines + 1;
                self.pending = Some(io::Error::new(
                    io::ErrorKind::InvalidData,
                    LineTooLong { line, max },
                ));
            }
            if self.pending.is_some() {
                if k == 0 {
                    return Err(self.pending.take().unwrap_or_else(too_large));
                }
                return Ok(k);
            }
            self.total += 1;
            self.last = Some(byte);
            if byte == b'\n' {
                self.newlines += 1;
                self.in_line = 0;
            } else {
                self.in_line += 1;
            }
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every record as its line and its `(column, field)`s.
    type Lines = Vec<(usize, Vec<(usize, String)>)>;

    fn records(bytes: &[u8], max_line: Option<usize>) -> Result<Lines, ReadError> {
        let mut reader = CsvReader::new(bytes, max_line);
        let mut out = Vec::new();
        while let Some(r) = reader.next_record()? {
            let fields = r.fields.iter().map(|(c, f)| (*c, f.to_string())).collect();
            out.push((r.line, fields));
        }
        Ok(out)
    }

    #[test]
    fn fields_are_trimmed_and_located_in_characters() {
        let got = records("a, é ,\"c\"\r\n\n  x\n".as_bytes(), None).expect("valid");
        assert_eq!(
            got,
            [
                (
                    1,
                    vec![(1, "a".into()), (4, "é".into()), (7, "\"c\"".into())]
                ),
                (3, vec![(3, "x".into())]),
            ]
        );
    }

    #[test]
    fn records_are_numbered_by_their_own_line_after_blank_lines_and_at_an_unterminated_end() {
        let got = records(b"\n\na\n\n\nb,c", None).expect("valid");
        assert_eq!(
            got.iter().map(|(line, _)| *line).collect::<Vec<_>>(),
            [3, 6]
        );
        assert_eq!(got[1].1, [(1, "b".to_string()), (3, "c".to_string())]);
    }

    #[test]
    fn a_bom_is_dropped_from_the_first_line_only() {
        let got = records(b"\xef\xbb\xbfa,b\n\xef\xbb\xbfc\n", None).expect("valid");
        assert_eq!(got[0].1, [(1, "a".to_string()), (3, "b".to_string())]);
        assert_eq!(got[1].1, [(1, "\u{feff}c".to_string())]);
    }

    #[test]
    fn the_line_limit_counts_bytes_without_the_line_break() {
        let mut text = b"h\n".to_vec();
        text.extend([b'x'; 10]);
        text.extend(b"\r\n");
        assert_eq!(records(&text, Some(10)).expect("at the limit").len(), 2);
        text.insert(3, b'y');
        let e = records(&text, Some(10)).err().map(ReadError::into_parse);
        assert_eq!(e, Some(too_long(2, 10)));
        // Far beyond the limit the reader stops at the first byte past it.
        let endless = std::io::repeat(b'0');
        let mut reader = CsvReader::new(endless, Some(1000));
        let e = reader.next_record().err().map(ReadError::into_parse);
        assert_eq!(e, Some(too_long(1, 1000)));
    }

    #[test]
    fn invalid_utf8_is_located_at_its_first_byte() {
        let e = records(b"a,b\nc,d\xffe\n", None)
            .err()
            .map(ReadError::into_parse);
        assert_eq!(e.map(|e| (e.line, e.column)), Some((2, Some(4))));
    }

    #[test]
    fn lines_are_counted_as_str_lines_counts_them() {
        for text in ["", "\n", "a\n\n", "a\nb", "a\r\n\r\n"] {
            let mut reader = CsvReader::new(text.as_bytes(), None);
            while reader.next_record().expect("valid").is_some() {}
            assert_eq!(reader.lines_read(), text.lines().count(), "{text:?}");
        }
    }
}

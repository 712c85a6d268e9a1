//! The tab-separated tables that the measurement scripts write (`scripts/cost-facts.sh`,
//! `scripts/casadi-peer.sh`, `scripts/fixed-cost.sh`): `# key: value` metadata lines, one
//! header line, blank lines ignored, then one row of cells per line (LF or CRLF line breaks).
//! [`read_table`] reads at most [`MAX_TABLE_BYTES`] of one.

use std::io::Read as _;
use std::path::Path;

/// Largest table read \[bytes\]: the scripts write a few kB; anything far larger (an endless
/// `/dev/zero`, a wrong file) is refused after reading one byte more, never held whole.
pub const MAX_TABLE_BYTES: u64 = 1 << 20;

/// The text of the table at `path`: at most [`MAX_TABLE_BYTES`] of UTF-8. A larger file or
/// one that is not UTF-8 text is an error of kind `InvalidData` saying so; a missing file
/// keeps its `NotFound` kind.
pub fn read_table(path: &Path) -> std::io::Result<String> {
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(MAX_TABLE_BYTES + 1)
        .read_to_end(&mut bytes)?;
    let invalid = |message: String| std::io::Error::new(std::io::ErrorKind::InvalidData, message);
    if bytes.len() as u64 > MAX_TABLE_BYTES {
        return Err(invalid(format!(
            "the file is larger than {MAX_TABLE_BYTES} bytes, far more than a measurement \
             table; is it the right file?"
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = 1 + valid.iter().filter(|b| **b == b'\n').count();
        invalid(format!("line {line} is not UTF-8 text"))
    })
}

/// A table split into its metadata and its rows.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Table<'a, const N: usize> {
    /// `(key, value)` of every `# key: value` line, in order.
    pub meta: Vec<(String, String)>,
    /// `(1-based line number, cells)` of every data row.
    pub rows: Vec<(usize, [&'a str; N])>,
}

/// Splits `text` into metadata and rows of exactly `N` cells; the header is the line whose
/// first cell is `columns[0]`, and it must come before the rows and name exactly `columns`,
/// in that order (a table whose columns are swapped or renamed would otherwise be read by
/// position, its numbers in the wrong fields). An error is `(line, message)`, for the
/// caller's error type: a row before the header, a header with other columns, a line of the
/// wrong width, a carriage return other than in a CRLF line break, a metadata line that is
/// not `# key: value`.
///
/// ```
/// let columns = ["entry", "size"];
/// let t = xtask::report::inputs::tsv::split("# cc: gcc\nentry\tsize\n\na\t1\n", &columns).unwrap();
/// assert_eq!(t.meta, vec![("cc".to_string(), "gcc".to_string())]);
/// assert_eq!(t.rows, vec![(4, ["a", "1"])]);
/// assert!(xtask::report::inputs::tsv::split("entry\tsize\na\t1\t2\n", &columns).is_err());
/// assert!(xtask::report::inputs::tsv::split("a\t1\n", &columns).is_err());
/// assert!(xtask::report::inputs::tsv::split("entry\tbytes\na\t1\n", &columns).is_err());
/// ```
pub fn split<'a, const N: usize>(
    text: &'a str,
    columns: &[&str; N],
) -> Result<Table<'a, N>, (usize, String)> {
    let mut table = Table {
        meta: Vec::new(),
        rows: Vec::new(),
    };
    let first_column = columns[0];
    let header = format!("{first_column}\t");
    let mut seen_header = false;
    // `lines` takes CRLF line breaks as well as LF.
    for (i, line) in text.lines().enumerate() {
        let line_no = i + 1;
        if line.contains('\r') {
            return Err((
                line_no,
                "a carriage return inside the line (line breaks of CR alone, or a stray CR): \
                 the table needs LF or CRLF line breaks"
                    .to_string(),
            ));
        }
        if let Some(meta) = line.strip_prefix("# ") {
            let (k, v) = meta
                .split_once(": ")
                .ok_or_else(|| (line_no, format!("`{line}` is not `# key: value`")))?;
            table.meta.push((k.to_string(), v.to_string()));
            continue;
        }
        if line.trim().is_empty() {
            continue;
        }
        let cells: Vec<&str> = line.split('\t').collect();
        if line.starts_with(&header) {
            if seen_header {
                return Err((line_no, "a second header line".to_string()));
            }
            if cells.len() != N {
                return Err((
                    line_no,
                    format!("the header has {} columns, expected {N}", cells.len()),
                ));
            }
            if let Some((i, (got, want))) = cells
                .iter()
                .zip(columns)
                .enumerate()
                .find(|(_, (got, want))| got != want)
            {
                return Err((
                    line_no,
                    format!(
                        "column {} of the header is `{got}`, expected `{want}` (the columns are \
                         {})",
                        i + 1,
                        columns.join(", ")
                    ),
                ));
            }
            seen_header = true;
            continue;
        }
        let row = <[&str; N]>::try_from(cells.as_slice()).map_err(|_| {
            (
                line_no,
                format!("expected {N} tab-separated cells, found {}", cells.len()),
            )
        })?;
        if !seen_header {
            return Err((
                line_no,
                format!("a row before the header line (which starts with `{first_column}`)"),
            ));
        }
        table.rows.push((line_no, row));
    }
    Ok(table)
}

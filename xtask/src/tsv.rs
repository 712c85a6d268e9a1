//! The tab-separated tables that the measurement scripts write (`scripts/cost-facts.sh`,
//! `scripts/casadi-peer.sh`): `# key: value` metadata lines, one header line, blank lines
//! ignored, then one row of cells per line.

/// A table split into its metadata and its rows.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Table<'a, const N: usize> {
    /// `(key, value)` of every `# key: value` line, in order.
    pub meta: Vec<(String, String)>,
    /// `(1-based line number, cells)` of every data row.
    pub rows: Vec<(usize, [&'a str; N])>,
}

/// Splits `text` into metadata and rows of exactly `N` cells; the header is the line whose
/// first cell is `first_column`. An error is `(line, message)`, for the caller's error type.
///
/// ```
/// let t = xtask::tsv::split::<2>("# cc: gcc\nentry\tsize\n\na\t1\n", "entry").unwrap();
/// assert_eq!(t.meta, vec![("cc".to_string(), "gcc".to_string())]);
/// assert_eq!(t.rows, vec![(4, ["a", "1"])]);
/// assert!(xtask::tsv::split::<2>("a\t1\t2\n", "entry").is_err());
/// ```
pub fn split<'a, const N: usize>(
    text: &'a str,
    first_column: &str,
) -> Result<Table<'a, N>, (usize, String)> {
    let mut table = Table {
        meta: Vec::new(),
        rows: Vec::new(),
    };
    let header = format!("{first_column}\t");
    for (i, line) in text.lines().enumerate() {
        let line_no = i + 1;
        if let Some(meta) = line.strip_prefix("# ") {
            let (k, v) = meta
                .split_once(": ")
                .ok_or_else(|| (line_no, format!("`{line}` is not `# key: value`")))?;
            table.meta.push((k.to_string(), v.to_string()));
            continue;
        }
        if line.trim().is_empty() || line.starts_with(&header) {
            continue;
        }
        let cells: Vec<&str> = line.split('\t').collect();
        let row = <[&str; N]>::try_from(cells.as_slice()).map_err(|_| {
            (
                line_no,
                format!("expected {N} tab-separated cells, found {}", cells.len()),
            )
        })?;
        table.rows.push((line_no, row));
    }
    Ok(table)
}

//! The one table type of the report: every section renders its tables through [`Table`], so
//! that the header, the alignment row and the cells are joined in one place.

/// How a column is aligned: text left (`---`), numbers right (`--:`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    /// Left-aligned (`---`).
    Left,
    /// Right-aligned (`--:`).
    Right,
}

/// A markdown table: a header, the alignment of each column, rows of cells.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Table {
    header: Vec<String>,
    align: Vec<Align>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with the columns `(name, alignment)` and no rows.
    pub fn new<S: Into<String>>(columns: impl IntoIterator<Item = (S, Align)>) -> Self {
        let (header, align) = columns.into_iter().map(|(n, a)| (n.into(), a)).unzip();
        Self {
            header,
            align,
            rows: Vec::new(),
        }
    }

    /// Appends a row.
    ///
    /// # Panics
    /// If it does not have one cell per column: a mistake of the renderer, which would
    /// otherwise shift every later cell of the row into the wrong column.
    pub fn row<S: Into<String>>(&mut self, cells: impl IntoIterator<Item = S>) -> &mut Self {
        let cells: Vec<String> = cells.into_iter().map(Into::into).collect();
        assert_eq!(
            cells.len(),
            self.header.len(),
            "a row of {} cells in a table of columns {:?}",
            cells.len(),
            self.header
        );
        self.rows.push(cells);
        self
    }

    /// The markdown: `| a | b |` lines, the alignment row `|---|--:|`, each line ended by a
    /// line feed.
    pub fn render(&self) -> String {
        let line = |cells: &[String]| format!("| {} |\n", cells.join(" | "));
        let mut md = line(&self.header);
        md.push('|');
        for a in &self.align {
            md.push_str(match a {
                Align::Left => "---|",
                Align::Right => "--:|",
            });
        }
        md.push('\n');
        for row in &self.rows {
            md.push_str(&line(row));
        }
        md
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_renders_header_alignment_and_rows() {
        let mut t = Table::new([("name", Align::Left), ("ns", Align::Right)]);
        t.row(["`a`", "1.0"]).row(["b", "-"]);
        assert_eq!(
            t.render(),
            "| name | ns |\n|---|--:|\n| `a` | 1.0 |\n| b | - |\n"
        );
        assert_eq!(
            Table::new([("only", Align::Left)]).render(),
            "| only |\n|---|\n"
        );
    }

    #[test]
    #[should_panic(expected = "a row of 1 cells")]
    fn a_row_of_the_wrong_width_is_refused() {
        Table::new([("a", Align::Left), ("b", Align::Left)]).row(["x"]);
    }
}

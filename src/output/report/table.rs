//! The CSV tables of a run as the report reads them.

use std::path::Path;

use super::{ReportError, read_text};
use crate::math::Real;

/// A CSV table of a run: its `#` definition lines, column names and rows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// The `#` lines, without the `# `.
    pub notes: Vec<String>,
    /// Column names.
    pub names: Vec<String>,
    /// Rows of cells.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// Parses the text of a talus CSV (rows of a different length are skipped).
    pub fn read_text(text: &str) -> Self {
        Self::parse(text, None).unwrap_or_default()
    }

    /// Reads a talus CSV; `None` when the file does not exist.
    pub fn read(path: &Path) -> Result<Option<Self>, ReportError> {
        if !path.exists() {
            return Ok(None);
        }
        let text = read_text(path)?;
        Self::parse(&text, Some(path)).map(Some)
    }

    /// `#` lines, the column names, then rows; with `strict`, a row of the wrong length is an
    /// error naming the file and line, else it is skipped.
    fn parse(text: &str, strict: Option<&Path>) -> Result<Self, ReportError> {
        let mut t = Table::default();
        for (k, line) in text.lines().enumerate() {
            if let Some(note) = line.strip_prefix('#') {
                t.notes.push(note.trim().to_string());
            } else if t.names.is_empty() {
                t.names = line.split(',').map(str::to_string).collect();
            } else {
                let row: Vec<String> = line.split(',').map(str::to_string).collect();
                if row.len() == t.names.len() {
                    t.rows.push(row);
                } else if let Some(path) = strict {
                    return Err(ReportError::Malformed {
                        path: path.to_path_buf(),
                        line: k + 1,
                        message: format!(
                            "expected {} cells (as the header names), found {}",
                            t.names.len(),
                            row.len()
                        ),
                    });
                }
            }
        }
        Ok(t)
    }

    /// The index of column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Column `name` as numbers (NaN where a cell is not one).
    pub fn numbers(&self, name: &str) -> Vec<Real> {
        match self.column(name) {
            Some(k) => self
                .rows
                .iter()
                .map(|r| r[k].parse().unwrap_or(Real::NAN))
                .collect(),
            None => Vec::new(),
        }
    }

    /// Pairs of two numeric columns.
    pub fn pairs(&self, x: &str, y: &str) -> Vec<(Real, Real)> {
        self.numbers(x).into_iter().zip(self.numbers(y)).collect()
    }
}

//! A CSV table written row by row: `#` lines defining each column, the column names, then
//! rows flushed as they come, so that a run that stops keeps them. `probes.csv`,
//! `dead_zones.csv` and `velocity_profiles.csv` are tables.

use std::path::Path;

use super::{FlushedFile, OutputError};

/// A table being written.
pub struct TableWriter {
    out: FlushedFile,
    columns: usize,
}

impl TableWriter {
    /// Creates the file with a title line, free notes, then one `# name: definition` line per
    /// column and the column names.
    pub fn create(
        path: &Path,
        title: &str,
        notes: &[String],
        columns: &[(String, String)],
    ) -> Result<Self, OutputError> {
        let mut out = FlushedFile::create(path)?;
        let mut head = format!("# {title}\n");
        for n in notes {
            head.push_str(&format!("# {n}\n"));
        }
        for (name, what) in columns {
            head.push_str(&format!("# {name}: {what}\n"));
        }
        head.push_str(
            &columns
                .iter()
                .map(|c| c.0.as_str())
                .collect::<Vec<_>>()
                .join(","),
        );
        head.push('\n');
        out.write(&head)?;
        Ok(Self {
            out,
            columns: columns.len(),
        })
    }

    /// Appends one row of already formatted cells.
    pub fn append(&mut self, cells: &[String]) -> Result<(), OutputError> {
        debug_assert_eq!(cells.len(), self.columns, "a row has one cell per column");
        let mut row = cells.join(",");
        row.push('\n');
        self.out.write(&row)
    }
}

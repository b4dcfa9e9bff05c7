//! A CSV table written row by row: `#` lines defining each column, the column names, then
//! rows flushed as they come, so that a run that stops keeps them. `probes.csv`,
//! `dead_zones.csv` and `velocity_profiles.csv` are tables.

use super::{FlushedFile, OutputError, Tables};

/// A table being written.
pub struct TableWriter {
    out: FlushedFile,
    columns: usize,
}

impl TableWriter {
    /// Creates the file `name` of `tables` with a title line, free notes, then one `# name:
    /// definition` line per column and the column names (or continues it, see
    /// [`Tables::continued`]).
    pub fn create(
        tables: &Tables,
        name: &str,
        title: &str,
        notes: &[String],
        columns: &[(String, String)],
    ) -> Result<Self, OutputError> {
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
        Ok(Self {
            out: FlushedFile::open(tables, name, &head)?,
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

/// The columns of a table with one group per structure: `t_s`, then for each structure k (1,
/// 2, …) a `w{k}_{suffix}` column per `(suffix, definition)` of `group`.
pub(crate) fn per_structure_columns(
    structures: usize,
    group: &[(&str, &str)],
) -> Vec<(String, String)> {
    let mut columns = vec![("t_s".to_string(), "simulated time (s)".to_string())];
    for w in 1..=structures {
        columns.extend(
            group
                .iter()
                .map(|(suffix, what)| (format!("w{w}_{suffix}"), what.to_string())),
        );
    }
    columns
}

/// The cells of a row of such a table: `t`, then each structure's values.
pub(crate) fn per_structure_row<const N: usize>(
    t: crate::math::Real,
    values: impl IntoIterator<Item = [crate::math::Real; N]>,
) -> Vec<String> {
    let mut cells = vec![t.to_string()];
    for v in values {
        cells.extend(v.map(|x| x.to_string()));
    }
    cells
}

/// A name as a cell: its commas, which would split the row, become semicolons.
pub(crate) fn name_cell(name: &str) -> String {
    name.replace(',', ";")
}

/// Column definitions as [`TableWriter::create`] takes them.
pub(crate) fn owned(columns: &[(&str, &str)]) -> Vec<(String, String)> {
    columns
        .iter()
        .map(|(name, what)| (name.to_string(), what.to_string()))
        .collect()
}

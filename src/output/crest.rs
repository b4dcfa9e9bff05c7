//! `crest.csv`: how high the flow runs up each structure and the mass beyond its crest, one
//! row per output time.

use super::table::{TableWriter, per_structure_columns, per_structure_row};
use super::{OutputError, Tables};
use crate::math::Real;
use crate::measure::crest::CrestFlow;

/// The file's name in the run directory.
pub const FILE: &str = "crest.csv";

/// Each structure's columns, as `w{k}_{suffix}`: suffix and definition.
pub const COLUMNS: &[(&str, &str)] = &[
    (
        "run_up_m",
        "run-up height: the highest material particle centre plus half a spacing, normal to the bed above the foot of the upstream face, over the particles from one structure height upstream of the foot to the crest's downstream edge; material = at least 3 neighbours within 2h; above the structure's height when the flow overtops (m)",
    ),
    (
        "mass_beyond_crest_kg_per_m",
        "mass downstream of the crest's downstream edge, plus the mass that left through the profile's downstream end (kg/m)",
    ),
];

/// Appends one row per output time, flushed at once.
pub struct CrestWriter {
    table: TableWriter,
}

impl CrestWriter {
    /// Creates the file: a note per structure (name, height), then each structure's columns.
    pub fn create(tables: &Tables, structures: &[(&str, Real)]) -> Result<Self, OutputError> {
        let notes: Vec<String> = structures
            .iter()
            .enumerate()
            .map(|(k, (name, height))| format!("w{} is `{name}`, {height} m high", k + 1))
            .collect();
        let table = TableWriter::create(
            tables,
            FILE,
            "talus run-up and overtopping at each structure",
            &notes,
            &per_structure_columns(structures.len(), COLUMNS),
        )?;
        Ok(Self { table })
    }

    /// Appends the flows at the crests at time `t` (s), one per structure.
    pub fn append(&mut self, t: Real, flows: &[CrestFlow]) -> Result<(), OutputError> {
        self.table.append(&per_structure_row(
            t,
            flows.iter().map(|f| [f.run_up, f.mass_beyond]),
        ))
    }
}

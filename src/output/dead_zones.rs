//! `dead_zones.csv`: the dead zone upstream of each structure, one row per output time.

use super::table::{TableWriter, per_structure_columns, per_structure_row};
use super::{OutputError, Tables};
use crate::math::Real;
use crate::measure::dead_zone::DeadZone;

/// The file's name in the run directory.
pub const FILE: &str = "dead_zones.csv";

/// Each structure's columns, as `w{k}_{suffix}`: suffix and definition.
pub const COLUMNS: &[(&str, &str)] = &[
    (
        "length_m",
        "dead-zone length L along the bed from the face (m)",
    ),
    ("s_upstream_m", "chainage of its upstream end (m)"),
    (
        "height_m",
        "largest height of near-rest material in it, normal to the bed, plus half a spacing (m)",
    ),
    ("mass_kg_per_m", "near-rest mass in it (kg per m of width)"),
];

/// Appends one row per output time, flushed at once.
pub struct DeadZonesWriter {
    table: TableWriter,
}

impl DeadZonesWriter {
    /// Creates the file: the definition at `rest_speed` (m/s), a note per structure (name,
    /// chainage of its face in m), then each structure's columns.
    pub fn create(
        tables: &Tables,
        rest_speed: Real,
        faces: &[(&str, Real)],
    ) -> Result<Self, OutputError> {
        let mut notes = vec![format!(
            "dead zone: bins one particle spacing long along s, from the face upstream; a bin is dead when it holds a near-rest material particle (speed below {rest_speed} m/s, at least 3 neighbours) within 1.5 spacings of the bed, covered when it holds no material particle within 1.5 spacings of the bed but near-rest material above, open otherwise; the zone runs from the face to the first open bin and ends on its last dead bin"
        )];
        notes.extend(
            faces
                .iter()
                .enumerate()
                .map(|(k, (name, s))| format!("w{} is `{name}`, face at s = {s} m", k + 1)),
        );
        let table = TableWriter::create(
            tables,
            FILE,
            "talus dead zones upstream of each structure",
            &notes,
            &per_structure_columns(faces.len(), COLUMNS),
        )?;
        Ok(Self { table })
    }

    /// Appends the dead zones at time `t` (s), one per structure.
    pub fn append(&mut self, t: Real, zones: &[DeadZone]) -> Result<(), OutputError> {
        self.table.append(&per_structure_row(
            t,
            zones
                .iter()
                .map(|z| [z.length, z.s_upstream, z.height, z.mass]),
        ))
    }
}

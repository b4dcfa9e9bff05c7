//! `face_pressure.csv`: the pressure over the height of each structure's face, one row per band
//! and output time.

use super::table::{TableWriter, name_cell, owned};
use super::{OutputError, Tables};
use crate::math::Real;
use crate::measure::impact::StructureLoad;

/// The file's name in the run directory.
pub const FILE: &str = "face_pressure.csv";

/// Column names and definitions.
pub const COLUMNS: &[(&str, &str)] = &[
    ("t_s", "simulated time (s)"),
    ("structure", "structure name"),
    (
        "along_face_m",
        "distance along the face from its lower end to the band's centre (m)",
    ),
    ("pressure_Pa", "pressure on the band (Pa)"),
];

/// Appends rows per output time, flushed at once.
pub struct FacePressureWriter {
    table: TableWriter,
}

impl FacePressureWriter {
    /// Creates the file with its definitions.
    pub fn create(tables: &Tables) -> Result<Self, OutputError> {
        let table = TableWriter::create(
            tables,
            FILE,
            "talus pressure distribution over the height of each structure's face, per output time",
            &["the face is the structure's most loaded segment; it is cut into bands one particle spacing long from its lower end; a band's pressure is the normal force of the particles nearest to it over the band's length".to_string()],
            &owned(COLUMNS),
        )?;
        Ok(Self { table })
    }

    /// Appends each band of each load's face at time `t` (s).
    pub fn append<'a>(
        &mut self,
        t: Real,
        loads: impl IntoIterator<Item = &'a StructureLoad>,
    ) -> Result<(), OutputError> {
        for l in loads {
            for (z, p) in &l.pressure_profile {
                self.table.append(&[
                    t.to_string(),
                    name_cell(&l.name),
                    z.to_string(),
                    p.to_string(),
                ])?;
            }
        }
        Ok(())
    }
}

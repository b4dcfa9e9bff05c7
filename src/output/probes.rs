//! `probes.csv`: the approaching flow at each structure's probe, one row per output time.

use super::table::{TableWriter, per_structure_columns, per_structure_row};
use super::{OutputError, Tables};
use crate::math::Real;
use crate::measure::column::ApproachFlow;

/// The file's name in the run directory.
pub const FILE: &str = "probes.csv";

/// Each structure's columns, as `w{k}_{suffix}`: suffix and definition.
pub const COLUMNS: &[(&str, &str)] = &[
    (
        "depth_m",
        "flow depth normal to the bed at the probe: highest material particle centre plus half a spacing, material = at least 3 neighbours within 2h, particles within one spacing of the probe's chainage (m)",
    ),
    (
        "density_kg_m3",
        "mass-weighted mean particle density there (kg/m³)",
    ),
    (
        "velocity_m_s",
        "depth-averaged velocity along the bed, mass-weighted, downhill positive (m/s)",
    ),
    ("froude", "Froude number v/sqrt(g h cos θ)"),
];

/// A structure's probe, as the file's notes name it.
pub struct ProbeSite<'a> {
    /// The structure's name.
    pub name: &'a str,
    /// Chainage of the probe (m).
    pub probe_s: Real,
    /// Chainage of the foot of the structure's upstream face (m).
    pub s_face: Real,
}

/// Appends one row per output time, flushed at once.
pub struct ProbesWriter {
    table: TableWriter,
}

impl ProbesWriter {
    /// Creates the file: a note per probe, then each structure's columns.
    pub fn create(tables: &Tables, sites: &[ProbeSite]) -> Result<Self, OutputError> {
        let notes: Vec<String> = sites
            .iter()
            .enumerate()
            .map(|(k, p)| {
                format!(
                    "w{} is `{}`, its probe at s = {} m, {} m upstream of its face",
                    k + 1,
                    p.name,
                    p.probe_s,
                    p.s_face - p.probe_s
                )
            })
            .collect();
        let table = TableWriter::create(
            tables,
            FILE,
            "talus approaching flow at each structure's probe",
            &notes,
            &per_structure_columns(sites.len(), COLUMNS),
        )?;
        Ok(Self { table })
    }

    /// Appends the approaching flows at time `t` (s), one per structure.
    pub fn append(&mut self, t: Real, flows: &[ApproachFlow]) -> Result<(), OutputError> {
        self.table.append(&per_structure_row(
            t,
            flows
                .iter()
                .map(|f| [f.depth, f.density, f.velocity, f.froude]),
        ))
    }
}

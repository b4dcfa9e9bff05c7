//! `timeseries.csv`: one row per output time.

use super::{FlushedFile, OutputError, Tables};
use crate::measure::FlowRecord;
use crate::measure::flow::MATERIAL_NEIGHBOURS;

/// The file's name in the run directory.
pub const FILE: &str = "timeseries.csv";

/// Column names, units and definitions.
pub const COLUMNS: &[(&str, &str)] = &[
    ("t_s", "simulated time (s)"),
    ("steps", "solver steps taken so far"),
    ("dt_s", "length of the last step (s)"),
    ("particles", "particles in the domain"),
    (
        "front_s_m",
        "front chainage (m): largest s of a particle with at least MATERIAL neighbours within 2h",
    ),
    (
        "front_speed_m_s",
        "front speed (m/s): change of front_s_m since the previous row over the time between them; 0 in the first row",
    ),
    ("max_speed_m_s", "largest particle speed (m/s)"),
    (
        "kinetic_energy_J_per_m",
        "kinetic energy sum of m|u|^2/2 (J per m of width)",
    ),
    (
        "potential_energy_J_per_m",
        "potential energy sum of m g z (J per m of width)",
    ),
    (
        "elastic_energy_J_per_m",
        "compression energy sum of m c^2 (ln(rho/rho0) + rho0/rho - 1) (J per m of width)",
    ),
    ("mass_kg_per_m", "mass in the domain (kg per m of width)"),
    (
        "outflow_mass_kg_per_m",
        "mass that left through an open end of the profile (kg per m of width)",
    ),
    (
        "escaped_mass_kg_per_m",
        "mass that left through the top or bottom of the domain (kg per m of width)",
    ),
    (
        "injected_mass_kg_per_m",
        "mass that entered through the inflow so far, its initial buffer included (kg per m of width)",
    ),
    (
        "wall_guard_count",
        "times so far the wall guard put a particle back in front of a wall",
    ),
    (
        "interior_fill",
        "mass-weighted median fill of the material's interior, the kernel sum of the rest volumes m/rho0 at the particles no wall touches and whose support is full (1 in the packing of the release); NaN where no particle has a full support or guards.dilation = \"off\"",
    ),
    (
        "dilated_fraction",
        "share of the interior's mass with a fill below guards.min_fill (0 while the interior holds fewer particles than one kernel support)",
    ),
    (
        "dilated_from_s_m",
        "smallest chainage of a dilated interior particle (m); NaN when none is",
    ),
    (
        "dilated_to_s_m",
        "largest chainage of a dilated interior particle (m); NaN when none is",
    ),
];

/// Appends rows to `timeseries.csv`, flushing each row so that a run that stops keeps them.
pub struct TimeseriesWriter {
    out: FlushedFile,
}

impl TimeseriesWriter {
    /// Creates the file and writes its header: `#` lines defining each column, then the
    /// column names.
    pub fn create(tables: &Tables) -> Result<Self, OutputError> {
        let mut head = String::from(
            "# talus time series; chainage s is the horizontal distance along the path from its first vertex\n",
        );
        for (name, what) in COLUMNS {
            let what = what.replace("MATERIAL", &MATERIAL_NEIGHBOURS.to_string());
            head.push_str(&format!("# {name}: {what}\n"));
        }
        head.push_str(&COLUMNS.iter().map(|c| c.0).collect::<Vec<_>>().join(","));
        head.push('\n');
        Ok(Self {
            out: FlushedFile::open(tables, FILE, &head)?,
        })
    }

    /// Appends one row.
    pub fn append(&mut self, r: &FlowRecord) -> Result<(), OutputError> {
        let row = format!(
            "{},{},{:e},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            r.time,
            r.steps,
            r.dt,
            r.particles,
            r.front,
            r.front_speed,
            r.max_speed,
            r.kinetic_energy,
            r.potential_energy,
            r.elastic_energy,
            r.mass,
            r.outflow_mass,
            r.escaped_mass,
            r.injected_mass,
            r.wall_guard,
            r.interior_fill,
            r.dilated_fraction,
            r.dilated_from_s,
            r.dilated_to_s,
        );
        self.write(&row)
    }

    fn write(&mut self, s: &str) -> Result<(), OutputError> {
        self.out.write(s)
    }
}

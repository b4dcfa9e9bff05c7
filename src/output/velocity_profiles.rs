//! `velocity_profiles.csv`: velocity profiles normal to the bed at the stations, one row per
//! layer: at each of a station's times, and over its window at the end of the run.

use super::table::{TableWriter, name_cell, owned};
use super::{OutputError, Tables};
use crate::math::Real;
use crate::measure::velocity_profile::Layer;

/// The file's name in the run directory.
pub const FILE: &str = "velocity_profiles.csv";

/// Column names and definitions.
pub const COLUMNS: &[(&str, &str)] = &[
    ("station", "station name"),
    ("s_m", "station chainage (m)"),
    (
        "t_from_s",
        "start of the averaging window, or the instant (s)",
    ),
    ("t_to_s", "end of the averaging window, or the instant (s)"),
    (
        "eta_m",
        "height of the layer's centre above the bed, normal to it (m)",
    ),
    (
        "u_along_m_s",
        "mean velocity along the bed, downhill positive (m/s)",
    ),
    (
        "u_normal_m_s",
        "mean velocity normal to the bed, away from it positive (m/s)",
    ),
    ("samples", "particle samples in the layer"),
    (
        "fill",
        "mean mass in the layer per instant over ρ₀ times the layer's area (the strip's width along x by one spacing normal to the bed): 1 for a full layer at rest density; Σ fill × spacing is the depth at rest density",
    ),
];

/// Appends profiles, flushed at once.
pub struct VelocityProfilesWriter {
    table: TableWriter,
}

impl VelocityProfilesWriter {
    /// Creates the file with its definitions.
    pub fn create(tables: &Tables) -> Result<Self, OutputError> {
        let table = TableWriter::create(
            tables,
            FILE,
            "talus velocity profiles normal to the bed at stations",
            &["each profile: every particle within the station's half width (default one spacing) of its chainage along x (splashes too: `fill` says how dense a layer is), in layers one spacing thick from the bed up; a layer's velocity is the mass-weighted mean of its particles' (over every output time of a window, for a window profile)".to_string()],
            &owned(COLUMNS),
        )?;
        Ok(Self { table })
    }

    /// Appends the profile of station `name` at chainage `s` (m), from `t0` to `t1` (s; the
    /// same for an instant).
    pub fn append(
        &mut self,
        name: &str,
        s: Real,
        [t0, t1]: [Real; 2],
        layers: &[Layer],
    ) -> Result<(), OutputError> {
        for l in layers {
            self.table.append(&[
                name_cell(name),
                s.to_string(),
                t0.to_string(),
                t1.to_string(),
                l.eta.to_string(),
                l.u_along.to_string(),
                l.u_normal.to_string(),
                l.samples.to_string(),
                l.fill.to_string(),
            ])?;
        }
        Ok(())
    }
}

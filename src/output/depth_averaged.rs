//! The files of a depth-averaged run that differ from the slice's: `timeseries.csv` (its own
//! columns), `hydrographs.csv` (h, u, q at each station), `snapshots/column_NNNNN.csv` (the
//! particles) and `summary.json` ([`DepthAveragedSummary`]). `envelopes.csv` and
//! `along_path.geojson` are the slice's formats ([`super::envelopes`], [`super::along_path`]).

use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::summary::{MapPoints, MassBalance, Status};
use super::table::TableWriter;
use super::{OutputError, Tables};
use crate::depth_averaged::DepthAveraged;
use crate::math::Real;
use crate::measure::depth_averaged::DepthAveragedRecord;
use crate::measure::runout::Runout;
use crate::output::resolved::InputFile;
use crate::scenario::scene::DepthAveragedDerived;

/// `summary.json`'s `model` for a depth-averaged run.
pub const MODEL: &str = "depth_averaged";

/// The hydrographs' file name in the run directory.
pub const HYDROGRAPHS: &str = "hydrographs.csv";

/// The columns of a depth-averaged run's `timeseries.csv`, with their definitions.
pub fn timeseries_columns(front_depth: Real) -> Vec<(String, String)> {
    [
        ("t_s", "simulated time (s)".to_string()),
        ("steps", "model steps taken so far".into()),
        ("particles", "particles on the bed".into()),
        (
            "front_s_m",
            format!(
                "front chainage (m): largest s of a particle whose own depth sigma/rho is at least {front_depth} m (depth_averaged.front_depth); empty when none is"
            ),
        ),
        (
            "max_speed_m_s",
            "largest particle speed |u| along the bed among those at least the front depth deep (m/s)".into(),
        ),
        ("max_depth_m", "largest particle depth sigma/rho (m)".into()),
        (
            "kinetic_energy_J_per_m",
            "kinetic energy sum of m u^2/2 (J per m of width; over the channel's width when depth_averaged.width sets one: J)".into(),
        ),
        (
            "potential_energy_J_per_m",
            "potential energy sum of m g z_bed(xi) at each particle's bed point (J per m of width; over the channel's width when depth_averaged.width sets one: J)".into(),
        ),
        ("mass_kg_per_m", "mass on the bed (kg per m of width; over the channel's width when depth_averaged.width sets one: kg)".into()),
        (
            "outflow_mass_kg_per_m",
            "mass that left over an end of the profile (kg per m of width; over the channel's width when depth_averaged.width sets one: kg)".into(),
        ),
    ]
    .into_iter()
    .map(|(n, d)| (n.to_string(), d))
    .collect()
}

/// The cells of one row of `timeseries.csv`.
pub fn timeseries_row(r: &DepthAveragedRecord) -> Vec<String> {
    let front = if r.front.is_finite() {
        r.front.to_string()
    } else {
        String::new()
    };
    vec![
        r.time.to_string(),
        r.steps.to_string(),
        r.particles.to_string(),
        front,
        r.max_speed.to_string(),
        r.max_depth.to_string(),
        r.kinetic_energy.to_string(),
        r.potential_energy.to_string(),
        r.mass.to_string(),
        r.outflow.to_string(),
    ]
}

/// Opens `hydrographs.csv`: one row per station and output time.
pub fn hydrographs(tables: &Tables, density: Real) -> Result<TableWriter, OutputError> {
    let columns: Vec<(String, String)> = [
        ("station", "the station's name".to_string()),
        ("s_m", "its chainage (m)".into()),
        ("t_s", "simulated time (s)".into()),
        (
            "depth_m",
            "flow depth normal to the bed, the kernel sum of the particles' volumes there (m)"
                .into(),
        ),
        (
            "speed_m_s",
            "depth-averaged speed along the bed, sum m_j u_j W / sum m_j W (m/s); 0 where no mass is"
                .into(),
        ),
        (
            "discharge_m2_s",
            "volume flux per metre of width q = depth x speed (m^2/s)".into(),
        ),
        (
            "mass_flux_kg_per_m_s",
            format!("mass flux per metre of width rho q (kg/(s m)), rho = {density} kg/m^3"),
        ),
        (
            "pressure_kpa",
            "impact pressure rho speed^2 (kPa)".into(),
        ),
    ]
    .into_iter()
    .map(|(n, d)| (n.to_string(), d))
    .collect();
    TableWriter::create(
        tables,
        HYDROGRAPHS,
        "talus hydrographs of the depth-averaged model at each [[station]], at every output time",
        &[],
        &columns,
    )
}

/// Writes the particles of `model` to `path` (CSV), with the chainage and elevation of each
/// one's bed point.
pub fn write_column(path: &Path, model: &DepthAveraged, density: Real) -> Result<(), OutputError> {
    let c = model.column();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# talus depth-averaged particles at t = {} s",
        model.time()
    );
    for line in [
        "# xi_m: arc length along the bed from the profile's start (m)",
        "# s_m: chainage of the particle's bed point (m)",
        "# z_m: ground elevation there (m)",
        "# speed_m_s: speed along the bed, positive downhill (m/s)",
        "# depth_m: the particle's depth sigma/rho normal to the bed, sigma its mass per area of bed (m)",
        "# mass_kg_per_m: its mass (kg per m of width; over the channel's width when depth_averaged.width sets one: kg)",
        "# smoothing_m: its smoothing length (m)",
        "xi_m,s_m,z_m,speed_m_s,depth_m,mass_kg_per_m,smoothing_m",
    ] {
        let _ = writeln!(s, "{line}");
    }
    for i in 0..c.len() {
        let (x, z) = model.bed().point(c.xi[i]);
        let _ = writeln!(
            s,
            "{},{x},{z},{},{},{},{}",
            c.xi[i],
            c.u[i],
            c.sigma[i] / density,
            c.m[i],
            c.ell[i]
        );
    }
    super::atomic::write(path, s)
}

/// The peak flow a station saw.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StationPeaks {
    /// Its name.
    pub name: String,
    /// Chainage (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub s_m: Real,
    /// First output time at which the depth reached the front depth (s); NaN (`null`) if it
    /// never did.
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub arrival_time_s: Real,
    /// Largest depth (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub peak_depth_m: Real,
    /// Largest depth-averaged speed (m/s).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub peak_speed_m_s: Real,
    /// Largest discharge per metre of width q = h u (m²/s).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub peak_discharge_m2_s: Real,
    /// Largest impact pressure ρ u² (kPa).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub peak_pressure_kpa: Real,
}

/// Machine-dependent figures of a depth-averaged run.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepthAveragedRunInfo {
    /// Wall-clock time of the step loop (s).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub wall_time_s: Real,
    /// Worker threads.
    pub threads: usize,
    /// Σ particles × steps.
    pub particle_steps: u64,
    /// particle_steps / wall_time_s.
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub particle_steps_per_s: Real,
}

/// `summary.json` of a depth-averaged run: its headline numbers, each with its definition.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepthAveragedSummary {
    /// Version of talus that made the run.
    pub talus_version: String,
    /// The model: `depth_averaged`.
    pub model: String,
    /// The scenario file.
    pub scenario: String,
    /// The keys set on the command line, in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub overrides: Vec<String>,
    /// SHA-256 of the run directory's `scenario.resolved.toml` (hex).
    pub scenario_sha256: String,
    /// The files the scenario reads, with their SHA-256.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub inputs: Vec<InputFile>,
    /// Its title.
    pub title: String,
    /// How the run ended: `completed`, `failed` or `interrupted`.
    pub status: Status,
    /// Why the run ended.
    pub stop_reason: String,
    /// The diagnosis when the run failed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Model steps.
    pub steps: u64,
    /// Simulated time at the end (s).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub end_time_s: Real,
    /// Particles on the bed at the end.
    pub particles: u64,
    /// Mass balance (kg per metre of width); nothing is injected or escapes in this model.
    pub mass_balance: MassBalance,
    /// Runout (the farthest front over the run) and travel angle, and the pressure runouts.
    pub runout: Runout,
    /// Largest particle speed seen at an output time (m/s).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub max_speed_m_s: Real,
    /// When it was seen (s).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub max_speed_time_s: Real,
    /// Particle-steps whose normal stress the bed curvature made negative (a convex bend
    /// taken fast): their friction was set to zero for that step.
    pub lift_off_particle_steps: u64,
    /// The peak flow at each station.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stations: Vec<StationPeaks>,
    /// Derived numerics at the start.
    pub derived: DepthAveragedDerived,
    /// Machine-dependent figures.
    pub run: DepthAveragedRunInfo,
    /// Where the results lie on the map, when the terrain has map coordinates.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map: Option<MapPoints>,
}

impl DepthAveragedSummary {
    /// Writes the summary as pretty JSON.
    pub fn write(&self, path: &Path) -> Result<(), OutputError> {
        let text = serde_json::to_string_pretty(self).map_err(|e| OutputError {
            path: path.to_path_buf(),
            cause: std::io::Error::other(e),
        })?;
        super::atomic::write(path, text + "\n")
    }

    /// Reads a summary written by [`DepthAveragedSummary::write`].
    pub fn from_json(text: &str) -> Result<Self, serde_json::Error> {
        serde_json::from_str(text)
    }
}

/// Whether `summary_text` is a depth-averaged run's summary (its `model` says so).
pub fn is_depth_averaged(summary_text: &str) -> bool {
    serde_json::from_str::<serde_json::Value>(summary_text)
        .ok()
        .is_some_and(|v| v.get("model").and_then(|m| m.as_str()) == Some(MODEL))
}

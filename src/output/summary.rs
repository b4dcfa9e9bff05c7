//! `summary.json`: the headline numbers of a run, each with its definition.
//!
//! Written by [`Summary::write`] and read back by [`Summary::from_json`] (`talus report`
//! reads it so): one type both ways, so that a field renamed on one side cannot blank the
//! other. Unknown fields are errors. JSON has no NaN or infinity: serde_json writes them as
//! `null`, and a number read as `null` is NaN.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::OutputError;
use crate::math::Real;
use crate::measure::cut::CutInfluence;
use crate::measure::runout::Runout;
use crate::output::resolved::InputFile;
use crate::scenario::scene::DerivedNumerics;

/// The whole summary. Everything outside `run` is physics and does not depend on the number of
/// threads or the machine.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Summary {
    /// Version of talus that made the run.
    pub talus_version: String,
    /// The scenario file.
    pub scenario: String,
    /// The keys set on the command line, in order (`--set numerics.dx=0.5`); the resolved
    /// scenario holds their values. Absent when none were.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub overrides: Vec<String>,
    /// SHA-256 of the run directory's `scenario.resolved.toml` (hex): which scenario, with every
    /// default filled in, made this result.
    pub scenario_sha256: String,
    /// The files the scenario reads, each with its key, its path from the run directory and
    /// its SHA-256. Absent when it reads none.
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
    /// Solver steps.
    pub steps: u64,
    /// Simulated time at the end (s).
    #[serde(deserialize_with = "real")]
    pub end_time_s: Real,
    /// Particle counts.
    pub particles: ParticleCounts,
    /// Mass balance (kg per metre of width).
    pub mass_balance: MassBalance,
    /// Runout and travel angle.
    pub runout: Runout,
    /// Largest particle speed seen at an output time (m/s).
    #[serde(deserialize_with = "real")]
    pub max_speed_m_s: Real,
    /// When it was seen (s).
    #[serde(deserialize_with = "real")]
    pub max_speed_time_s: Real,
    /// Every guard that acted.
    pub guards: Guards,
    /// The load on each structure and end wall (from `structures.csv`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub structures: Vec<StructureSummary>,
    /// When `terrain.keep` cut the profile: whether the cut influenced the run, with every
    /// sign found (`measure::cut`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub terrain_cut: Option<CutInfluence>,
    /// Derived numerics at the start.
    pub derived: DerivedNumerics,
    /// Machine-dependent figures of the run.
    pub run: RunInfo,
    /// Where the results lie on the map, when the terrain has map coordinates (a DEM and a
    /// path, or a profile CSV with x_m and y_m columns).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map: Option<MapPoints>,
}

/// The run's points in the map coordinates of the DEM and path: `summary.json`'s `map`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapPoints {
    /// EPSG code of the coordinates' reference system, when the files or `terrain.epsg` name
    /// one.
    pub epsg: Option<u32>,
    /// The points: the runout, the release top, each pressure runout reached and each
    /// structure's face.
    pub points: Vec<MapPoint>,
}

/// A point of the run on the map.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapPoint {
    /// What it is: `runout`, `release_top`, `pressure_runout` or `structure`.
    pub kind: String,
    /// Its name: the structure's, or the threshold of a pressure runout (`1 kPa`).
    pub name: String,
    /// Chainage (m).
    #[serde(deserialize_with = "real")]
    pub s_m: Real,
    /// Map x (easting), in the map's units (m).
    #[serde(deserialize_with = "real")]
    pub x_m: Real,
    /// Map y (northing) (m).
    #[serde(deserialize_with = "real")]
    pub y_m: Real,
    /// Ground elevation of the profile there (m).
    #[serde(deserialize_with = "real")]
    pub z_m: Real,
}

/// How a run ended: `summary.json`'s `status`. Every status has a complete run directory
/// behind it: the tables, the envelopes and the summary are written at any of these ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// It ended as the scenario's `[end]` says (end time, flow at rest, steady), or when no
    /// material was left in the domain.
    Completed,
    /// A guard of the solver stopped it with a diagnosis (`error` says which).
    Failed,
    /// It was asked to stop (`talus run` on SIGINT or SIGTERM) and stopped after the step in
    /// progress.
    Interrupted,
}

impl Status {
    /// The word `summary.json` holds.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Completed => "completed",
            Self::Failed => "failed",
            Self::Interrupted => "interrupted",
        }
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Particle counts.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleCounts {
    /// At the start.
    pub initial: u64,
    /// In the domain at the end.
    #[serde(rename = "final")]
    pub final_: u64,
    /// Left through the downstream end of the profile.
    pub outflow_downstream: u64,
    /// Left through the upstream end of the profile.
    pub outflow_upstream: u64,
    /// Left through the top or bottom of the domain (numerical escapes).
    pub escaped: u64,
}

/// Mass balance, kg per metre of width.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassBalance {
    /// Released mass.
    #[serde(deserialize_with = "real")]
    pub initial_kg_per_m: Real,
    /// Entered through the inflow, its initial buffer included.
    #[serde(deserialize_with = "real")]
    pub injected_kg_per_m: Real,
    /// In the domain at the end.
    #[serde(deserialize_with = "real")]
    pub in_domain_kg_per_m: Real,
    /// Left through an open end.
    #[serde(deserialize_with = "real")]
    pub outflow_kg_per_m: Real,
    /// Escaped.
    #[serde(deserialize_with = "real")]
    pub escaped_kg_per_m: Real,
    /// (in domain + outflow + escaped − initial − injected) / (initial + injected).
    #[serde(deserialize_with = "real")]
    pub relative_error: Real,
}

/// The load history of one structure, per metre of width.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StructureSummary {
    /// Its name.
    pub name: String,
    /// Largest normal force over the output times (N/m).
    #[serde(deserialize_with = "real")]
    pub peak_normal_force_n_per_m: Real,
    /// When it occurred (s).
    #[serde(deserialize_with = "real")]
    pub peak_time_s: Real,
    /// Normal force at the last output time (N/m).
    #[serde(deserialize_with = "real")]
    pub final_normal_force_n_per_m: Real,
    /// ∫ normal force dt over the run, trapezoidal between output times (N·s/m).
    #[serde(deserialize_with = "real")]
    pub impulse_n_s_per_m: Real,
    /// Largest face pressure over the output times (Pa), over bands one particle spacing high.
    #[serde(deserialize_with = "real")]
    pub peak_pressure_pa: Real,
    /// When it occurred (s).
    #[serde(deserialize_with = "real")]
    pub peak_pressure_time_s: Real,
    /// For a structure of the scenario (not an end wall): the approaching flow, k and the dead
    /// zone.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub assessment: Option<Assessment>,
}

/// What an engineer reads off a structure's load: the approaching flow at the probe, k beside
/// the engineering range and the momentum balance, the loading's duration, the dead zone.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Assessment {
    /// Chainage of the foot of the upstream face (m).
    #[serde(deserialize_with = "real")]
    pub s_m: Real,
    /// Height (m).
    #[serde(deserialize_with = "real")]
    pub height_m: Real,
    /// Chainage of the probe of the approaching flow (m).
    #[serde(deserialize_with = "real")]
    pub probe_s_m: Real,
    /// Pressure above which the structure counts as loaded (Pa).
    #[serde(deserialize_with = "real")]
    pub load_threshold_pa: Real,
    /// How the threshold was chosen.
    pub load_threshold_definition: String,
    /// Total time with the maximum face pressure at or above the threshold (s), counted between
    /// output times.
    #[serde(deserialize_with = "real")]
    pub loaded_duration_s: Real,
    /// Output times at which it was loaded.
    pub loaded_samples: usize,
    /// Approaching flow at the probe, averaged over the loaded output times: depth normal to
    /// the bed (m).
    #[serde(deserialize_with = "real")]
    pub approach_depth_m: Real,
    /// … mass-weighted density (kg/m³).
    #[serde(deserialize_with = "real")]
    pub approach_density_kg_m3: Real,
    /// … depth-averaged velocity along the bed (m/s).
    #[serde(deserialize_with = "real")]
    pub approach_velocity_m_s: Real,
    /// … Froude number v/√(g h cos θ), from the averaged depth and velocity.
    #[serde(deserialize_with = "real")]
    pub approach_froude: Real,
    /// ρv² of the approaching flow (Pa).
    #[serde(deserialize_with = "real")]
    pub rho_v2_pa: Real,
    /// k = P_max/(ρv²): the peak face pressure over the approaching flow's ρv². This and the
    /// other k are null for an approaching flow at rest (Fr < 0.1, ρv² below 1 % of the
    /// hydrostatic pressure).
    #[serde(deserialize_with = "real")]
    pub k_peak: Real,
    /// k of the mean pressure: (mean normal force over the loaded times / approach depth)/(ρv²).
    #[serde(deserialize_with = "real")]
    pub k_mean_pressure: Real,
    /// The momentum balance of a flow turned fully by a wall: 1 + 1/(2 Fr²).
    #[serde(deserialize_with = "real")]
    pub k_momentum_balance: Real,
    /// The range of k used in engineering practice (1 to 4; the founding paper finds 1–2).
    pub k_engineering_range: [Real; 2],
    /// Whether the probe stood inside the dead zone at some output time (then it did not see
    /// the undisturbed approaching flow: set `probe_distance` farther upstream).
    pub probe_in_dead_zone: bool,
    /// Longest dead zone over the run, along the bed (m).
    #[serde(deserialize_with = "real")]
    pub dead_zone_max_length_m: Real,
    /// When it was longest (s).
    #[serde(deserialize_with = "real")]
    pub dead_zone_max_length_time_s: Real,
    /// Highest dead zone over the run, normal to the bed (m).
    #[serde(deserialize_with = "real")]
    pub dead_zone_max_height_m: Real,
    /// Dead zone at the last output time: length along the bed (m).
    #[serde(deserialize_with = "real")]
    pub dead_zone_final_length_m: Real,
    /// … and height normal to the bed (m).
    #[serde(deserialize_with = "real")]
    pub dead_zone_final_height_m: Real,
    /// Near-rest speed of the dead-zone definition (m/s).
    #[serde(deserialize_with = "real")]
    pub rest_speed_m_s: Real,
    /// The approaching flow's regime: `supercritical` (Fr > 1), `subcritical` (Fr < 1) or
    /// `unknown` (no approaching flow measured).
    pub regime: String,
    /// The hydrostatic pressure of the approaching flow at the bed, ρ g h cos θ (Pa).
    #[serde(deserialize_with = "real")]
    pub hydrostatic_pa: Real,
    /// k of the dynamic part alone: (P_band − ρ g h cos θ)/(ρv²), P_band the design band's
    /// peak ([`Design::peak_band_pressure_pa`]). At low Froude numbers the hydrostatic part
    /// dominates (its ratio to ρv² is 1/Fr²) and k_peak, which divides all of P by ρv², grows
    /// without meaning; this is the k that stays comparable.
    #[serde(deserialize_with = "real")]
    pub k_dynamic: Real,
    /// The design values.
    pub design: Design,
}

/// A structure's design values: the robust peak load, the stated rule and factor, run-up and
/// overtopping.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// Height of the face band the pressure is averaged over (m).
    #[serde(deserialize_with = "real")]
    pub band_m: Real,
    /// Length of the time window the pressure and force are averaged over (s).
    #[serde(deserialize_with = "real")]
    pub window_s: Real,
    /// Output times in the window that gave the peak (1 when the output interval is longer
    /// than the window: then the peak is an instant's).
    pub window_samples: usize,
    /// The largest mean pressure over the band and the window (Pa): the robust peak.
    #[serde(deserialize_with = "real")]
    pub peak_band_pressure_pa: Real,
    /// Start of the window that gave it (s).
    #[serde(deserialize_with = "real")]
    pub peak_band_pressure_time_s: Real,
    /// The largest mean normal force over the window (N/m).
    #[serde(deserialize_with = "real")]
    pub peak_window_force_n_per_m: Real,
    /// The rule of the design pressure, in words.
    pub rule: String,
    /// k of the rule (–).
    #[serde(deserialize_with = "real")]
    pub k: Real,
    /// Where k came from: `run` (the run's k_dynamic) or `structure.design_k`.
    pub k_source: String,
    /// γ, the factor on the design values (–).
    #[serde(deserialize_with = "real")]
    pub factor: Real,
    /// Design pressure p_d = γ (k ρv² + ρ g h cos θ) (Pa).
    #[serde(deserialize_with = "real")]
    pub pressure_pa: Real,
    /// Design force per metre of width F_d = γ (k ρv² h_l + ½ ρ g cos θ h_l²), h_l the
    /// approaching depth up to the structure's height (N/m).
    #[serde(deserialize_with = "real")]
    pub force_n_per_m: Real,
    /// Run-up height normal to the bed above the foot of the face (`crest.csv`), the largest
    /// mean over the time window as for the pressure (m): a splash shorter than the window
    /// does not set it.
    #[serde(deserialize_with = "real")]
    pub run_up_m: Real,
    /// Start of that window (s).
    #[serde(deserialize_with = "real")]
    pub run_up_time_s: Real,
    /// The largest run-up of any one output time (m).
    #[serde(deserialize_with = "real")]
    pub run_up_instant_m: Real,
    /// The energy bound of a point mass, h + v²/(2g) (m), from the approaching flow: the run-up
    /// of a flow that loses nothing at the face.
    #[serde(deserialize_with = "real")]
    pub run_up_energy_m: Real,
    /// Height minus run-up (m); negative when the flow overtops.
    #[serde(deserialize_with = "real")]
    pub freeboard_m: Real,
    /// Mass downstream of the crest at the end of the run (kg/m), the downstream outflow
    /// included.
    #[serde(deserialize_with = "real")]
    pub mass_over_crest_kg_per_m: Real,
    /// … as a fraction of the mass released and injected.
    #[serde(deserialize_with = "real")]
    pub mass_over_crest_fraction: Real,
}

/// Guard counts.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Guards {
    /// Times the wall guard put a particle that had ended a step behind a wall (or closer than
    /// numerics.guard_distance · dx to it) back in front of it.
    pub wall_guard: u64,
    /// Particles that escaped through the top or bottom of the domain.
    pub escaped: u64,
    /// Particle-steps whose apparent viscosity was lowered to what the step carries, ζ_step =
    /// ρ C h²/Δtₐ (`numerics.viscous_step = "cap_viscosity"`; 0 otherwise).
    pub viscosity_capped_particle_steps: u64,
    /// ζ_step at ρ₀ in the last step (Pa·s); null unless `numerics.viscous_step =
    /// "cap_viscosity"`.
    pub viscosity_cap_last_pa_s: Option<Real>,
    /// When the dilation guard (`guards.dilation`, `min_fill`, `max_dilated_fraction`) first
    /// found more of the interior dilated than it admits, and the worst it saw; absent when it
    /// never did or was off.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dilation: Option<Dilation>,
}

/// What the dilation guard found (`guards.dilation`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dilation {
    /// `guards.min_fill` (–).
    pub min_fill: Real,
    /// `guards.max_dilated_fraction` (–).
    pub max_dilated_fraction: Real,
    /// The first output time at which more of the interior's mass than admitted was below
    /// `min_fill` (s).
    pub first_time_s: Real,
    /// That time's dilated share of the interior's mass (–).
    pub first_fraction: Real,
    /// That time's chainage range of the dilated interior (m).
    pub first_from_s_m: Real,
    /// See `first_from_s_m` (m).
    pub first_to_s_m: Real,
    /// That time's median interior fill (–).
    pub first_median_fill: Real,
    /// The largest dilated share over the run (–) and when (s).
    pub largest_fraction: Real,
    /// See `largest_fraction` (s).
    pub largest_time_s: Real,
}

/// Machine-dependent figures.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunInfo {
    /// Wall-clock time of the step loop (s), over every part of a resumed run.
    #[serde(deserialize_with = "real")]
    pub wall_time_s: Real,
    /// Times the run was continued from a checkpoint (`talus resume`); 0 for a run made in
    /// one go.
    #[serde(default)]
    pub resumes: u32,
    /// Worker threads.
    pub threads: usize,
    /// Σ particles × steps.
    pub particle_steps: u64,
    /// particle_steps / wall_time_s.
    #[serde(deserialize_with = "real")]
    pub particle_steps_per_s: Real,
    /// Largest heap held by the solver's particle data and neighbour structure, sampled at
    /// every output time (bytes).
    pub peak_solver_bytes: usize,
    /// peak_solver_bytes per particle at that time (bytes).
    #[serde(deserialize_with = "real")]
    pub bytes_per_particle: Real,
}

impl Summary {
    /// Writes the summary as pretty JSON.
    pub fn write(&self, path: &Path) -> Result<(), OutputError> {
        let text = serde_json::to_string_pretty(self).map_err(|e| OutputError {
            path: path.to_path_buf(),
            cause: std::io::Error::other(e),
        })?;
        super::atomic::write(path, text + "\n")
    }

    /// Reads a summary as [`Summary::write`] wrote it.
    pub fn from_json(text: &str) -> Result<Self, serde_json::Error> {
        serde_json::from_str(text)
    }
}

/// Reads a number of the summary: `null`, which serde_json writes for NaN and ±∞, reads as
/// NaN.
pub(crate) use crate::math::real_from_json as real;

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::scenario::scene::{DemProfile, InflowDerived, TerrainCut};
    use crate::sph::timestep::TimeStepLimits;

    /// A summary with every optional part present once and absent once, and numbers that
    /// are not finite.
    pub(crate) fn sample() -> Summary {
        // Long: one literal of every field of the summary.
        let assessment = Assessment {
            s_m: 1.6,
            height_m: 0.01,
            probe_s_m: 1.3,
            load_threshold_pa: 75.5,
            load_threshold_definition: "structure.load_threshold".into(),
            loaded_duration_s: 0.25,
            loaded_samples: 25,
            approach_depth_m: 0.015,
            approach_density_kg_m3: 1480.0,
            approach_velocity_m_s: 0.31,
            approach_froude: 0.9,
            rho_v2_pa: 142.2,
            k_peak: 1.7,
            k_mean_pressure: Real::NAN,
            k_momentum_balance: 1.617283950617284,
            k_engineering_range: [1.0, 4.0],
            probe_in_dead_zone: true,
            dead_zone_max_length_m: 0.05,
            dead_zone_max_length_time_s: 2.9,
            dead_zone_max_height_m: 0.011,
            dead_zone_final_length_m: 0.04,
            dead_zone_final_height_m: 0.01,
            rest_speed_m_s: 0.2,
            regime: "subcritical".into(),
            hydrostatic_pa: 217.8,
            k_dynamic: 0.16,
            design: Design {
                band_m: 0.0025,
                window_s: 0.032,
                window_samples: 4,
                peak_band_pressure_pa: 240.5,
                peak_band_pressure_time_s: 2.48,
                peak_window_force_n_per_m: 3.1,
                rule: "γ (k ρv² + ρ g h cos θ)".into(),
                k: 0.16,
                k_source: "run".into(),
                factor: 1.5,
                pressure_pa: 360.75,
                force_n_per_m: 4.2,
                run_up_m: 0.012,
                run_up_time_s: 2.6,
                run_up_instant_m: 0.013,
                run_up_energy_m: 0.0199,
                freeboard_m: -0.002,
                mass_over_crest_kg_per_m: 1.25,
                mass_over_crest_fraction: 0.05,
            },
        };
        let load = |name: &str, assessment| StructureSummary {
            name: name.into(),
            peak_normal_force_n_per_m: 3.25,
            peak_time_s: 2.5,
            final_normal_force_n_per_m: 1.0,
            impulse_n_s_per_m: 4.5,
            peak_pressure_pa: 240.0,
            peak_pressure_time_s: 2.51,
            assessment,
        };
        Summary {
            talus_version: "0.1.0".into(),
            scenario: "scenarios/flume.toml".into(),
            overrides: vec!["--set end.time=3.0".into()],
            scenario_sha256: "0".repeat(64),
            inputs: vec![InputFile {
                key: "terrain.csv".into(),
                path: "../../terrain/flume.csv".into(),
                sha256: "1".repeat(64),
            }],
            title: "A flume".into(),
            status: Status::Failed,
            stop_reason: "stopped by a guard: a particle left".into(),
            error: Some("a particle left".into()),
            steps: 12345,
            end_time_s: 3.0,
            particles: ParticleCounts {
                initial: 100,
                final_: 90,
                outflow_downstream: 7,
                outflow_upstream: 0,
                escaped: 3,
            },
            mass_balance: MassBalance {
                initial_kg_per_m: 0.0,
                injected_kg_per_m: 0.0,
                in_domain_kg_per_m: 0.0,
                outflow_kg_per_m: 0.0,
                escaped_kg_per_m: 0.0,
                relative_error: Real::NAN,
            },
            runout: Runout {
                definition: "largest chainage".into(),
                runout_s_m: Real::NEG_INFINITY,
                runout_time_s: 0.0,
                runout_z_m: Real::NAN,
                release_top_s_m: 0.1,
                release_top_z_m: 1.0,
                travel_angle_deg: Real::NAN,
                pressure_runouts: vec![crate::measure::runout::PressureRunout {
                    threshold_kpa: 30.0,
                    runout_s_m: Real::NAN,
                    runout_z_m: Real::NAN,
                    travel_angle_deg: Real::NAN,
                }],
            },
            max_speed_m_s: 1.25,
            max_speed_time_s: 0.5,
            guards: Guards {
                wall_guard: 2,
                escaped: 3,
                viscosity_capped_particle_steps: 0,
                viscosity_cap_last_pa_s: None,
                dilation: None,
            },
            structures: vec![
                load("weir", Some(assessment)),
                load("upstream end wall", None),
            ],
            terrain_cut: Some(CutInfluence {
                profile_m: [0.0, 2.0],
                kept_m: [0.5, 2.0],
                outflow_at_kept_start: 0,
                outflow_at_kept_end: 0,
                dead_zone_limit_m: 0.508,
                dead_zone_reach_m: None,
                influenced: false,
                signs: Vec::new(),
            }),
            derived: DerivedNumerics {
                h_m: 0.0026,
                support_m: 0.0052,
                particle_mass_kg_per_m: 0.006,
                particles: 100,
                initial_time_step_limits_s: TimeStepLimits {
                    acoustic: 1e-5,
                    force: 2e-4,
                    viscous: Real::INFINITY,
                },
                wall_segments: 12,
                estimated_steps: 1250,
                dem_profile: Some(DemProfile {
                    dem: "terrain/dem.asc".into(),
                    path: "terrain/path.geojson".into(),
                    path_reversed: false,
                    spacing_m: 5.0,
                    samples: 200,
                    segments: 30,
                    simplify_tolerance_m: 0.5,
                    simplify_max_error_m: 0.4,
                }),
                releases: vec![crate::scenario::scene::ReleaseDerived {
                    release: "release[1]".into(),
                    s_m: [8.4, 378.2],
                    thickness_m: 1.0,
                    thickness_from: "the polygon's thickness property".into(),
                    slice_area_m2: 470.5,
                    slice_mass_kg_per_m: 94_100.0,
                    planimetric_area_m2: Some(40_997.1),
                    inclined_area_m2: Some(52_614.6),
                    volume_m3: Some(52_614.6),
                    mass_kg: Some(1.052e7),
                    effective_width_m: Some(111.8),
                }],
                inflow: Some(InflowDerived {
                    mass_rate_kg_per_s_m: 7.0,
                    depth_m: 0.016,
                    rows: 8,
                    speed_m_s: 0.29,
                    s_m: 0.1,
                    buffer_length_m: 0.05,
                    s_end_m: 0.15,
                    hydrograph: None,
                }),
                terrain_cut: Some(TerrainCut {
                    profile_m: [0.0, 2.0],
                    kept_m: [0.5, 2.0],
                }),
                warnings: vec!["release[1]: 2 particles through the 1 m depth".into()],
                hand_over: Some(crate::scenario::scene::HandOverDerived {
                    approach_dir: "approach".into(),
                    approach_m: [0.0, 2.0],
                    slice_m: [0.5, 2.0],
                    station_s_m: 0.505,
                    slice_start_s: 1.2,
                    arrival_s: 1.3,
                    approach_status: "completed".into(),
                    approach_stop_reason: "at rest".into(),
                    approach_runout_s_m: 1.9,
                }),
                flow_scale: Some(crate::scenario::scene::FlowScaleDerived {
                    depth_m: 0.04,
                    depth_from: "release[1] thickness".into(),
                    drop_m: 0.5,
                    speed_m_s: 3.13,
                    critical_speed_m_s: Some(0.313),
                    zeta_max_rest_pa_s: Some(225.6),
                    zeta_max_flow_pa_s: Some(0.752),
                }),
            },
            run: RunInfo {
                wall_time_s: 61.5,
                resumes: 1,
                threads: 1,
                particle_steps: 1_234_500,
                particle_steps_per_s: 20_073.17,
                peak_solver_bytes: 65536,
                bytes_per_particle: 655.36,
            },
            map: Some(MapPoints {
                epsg: Some(31287),
                points: vec![MapPoint {
                    kind: "runout".into(),
                    name: "runout".into(),
                    s_m: 1.5,
                    x_m: 255_000.25,
                    y_m: 381_000.5,
                    z_m: 1200.0,
                }],
            }),
        }
    }

    /// `summary` as `Summary::write` writes it.
    pub(crate) fn written(summary: &Summary) -> String {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("summary.json");
        summary.write(&path).unwrap();
        std::fs::read_to_string(path).unwrap()
    }

    #[test]
    fn a_written_summary_reads_back_as_it_was_written() {
        let mut bare = sample();
        bare.error = None;
        bare.structures.clear();
        bare.terrain_cut = None;
        bare.derived.dem_profile = None;
        bare.derived.inflow = None;
        bare.derived.terrain_cut = None;
        bare.map = None;
        bare.overrides.clear();
        bare.inputs.clear();
        for summary in [sample(), bare] {
            let text = written(&summary);
            let read = Summary::from_json(&text).unwrap();
            assert_eq!(written(&read), text);
            assert_eq!(read.overrides, summary.overrides);
            assert_eq!(read.inputs, summary.inputs);
            assert_eq!(read.title, summary.title);
            assert_eq!(read.error, summary.error);
            assert_eq!(read.structures.len(), summary.structures.len());
            assert_eq!(read.derived.inflow, summary.derived.inflow);
            assert_eq!(read.map, summary.map);
        }
        // NaN and ±∞ are written as null and read as NaN.
        let read = Summary::from_json(&written(&sample())).unwrap();
        assert!(read.runout.runout_s_m.is_nan());
        assert!(read.derived.initial_time_step_limits_s.viscous.is_nan());
        let a = read.structures[0].assessment.as_ref().unwrap();
        assert!(a.k_mean_pressure.is_nan());
        assert_eq!(a.k_peak, 1.7);
        assert_eq!(read.guards.viscosity_cap_last_pa_s, None);
    }

    #[test]
    fn a_summary_with_a_field_renamed_or_missing_does_not_read() {
        let text = written(&sample());
        let renamed = text.replacen("\"title\":", "\"name_of_run\":", 1);
        let e = Summary::from_json(&renamed).unwrap_err();
        assert!(e.to_string().contains("name_of_run"), "{e}");
        let nested = text.replacen("\"k_peak\":", "\"k\":", 1);
        assert!(Summary::from_json(&nested).is_err());
        let missing: String = text
            .lines()
            .filter(|l| !l.contains("\"stop_reason\""))
            .collect::<Vec<_>>()
            .join("\n");
        let e = Summary::from_json(&missing).unwrap_err();
        assert!(e.to_string().contains("missing field `stop_reason`"), "{e}");
    }

    #[test]
    fn every_status_reads_back_and_an_unknown_one_does_not() {
        let text = written(&sample());
        assert!(text.contains("\"status\": \"failed\""), "{text}");
        for status in [Status::Completed, Status::Failed, Status::Interrupted] {
            let with = text.replacen("\"failed\"", &format!("\"{status}\""), 1);
            assert_eq!(Summary::from_json(&with).unwrap().status, status);
        }
        let unknown = text.replacen("\"failed\"", "\"stopped\"", 1);
        assert!(Summary::from_json(&unknown).is_err());
    }
}

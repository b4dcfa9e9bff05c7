//! `summary.json`: the headline numbers of a run, each with its definition.

use std::path::Path;

use serde::Serialize;

use super::OutputError;
use crate::math::Real;
use crate::measure::cut::CutInfluence;
use crate::measure::runout::Runout;
use crate::scenario::scene::DerivedNumerics;

/// The whole summary. Everything outside `run` is physics and does not depend on the number of
/// threads or the machine.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// Version of talus that made the run.
    pub talus_version: String,
    /// The scenario file.
    pub scenario: String,
    /// Its title.
    pub title: String,
    /// `completed` or `failed`.
    pub status: String,
    /// Why the run ended.
    pub stop_reason: String,
    /// The diagnosis when the run failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Solver steps.
    pub steps: u64,
    /// Simulated time at the end (s).
    pub end_time_s: Real,
    /// Particle counts.
    pub particles: ParticleCounts,
    /// Mass balance (kg per metre of width).
    pub mass_balance: MassBalance,
    /// Runout and travel angle.
    pub runout: Runout,
    /// Largest particle speed seen at an output time (m/s).
    pub max_speed_m_s: Real,
    /// When it was seen (s).
    pub max_speed_time_s: Real,
    /// Every guard that acted.
    pub guards: Guards,
    /// The load on each structure and end wall (from `structures.csv`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub structures: Vec<StructureSummary>,
    /// When `terrain.keep` cut the profile: whether the cut influenced the run, with every
    /// sign found (`measure::cut`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub terrain_cut: Option<CutInfluence>,
    /// Derived numerics at the start.
    pub derived: DerivedNumerics,
    /// Machine-dependent figures of the run.
    pub run: RunInfo,
}

/// Particle counts.
#[derive(Clone, Debug, Serialize)]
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
#[derive(Clone, Debug, Serialize)]
pub struct MassBalance {
    /// Released mass.
    pub initial_kg_per_m: Real,
    /// Entered through the inflow, its initial buffer included.
    pub injected_kg_per_m: Real,
    /// In the domain at the end.
    pub in_domain_kg_per_m: Real,
    /// Left through an open end.
    pub outflow_kg_per_m: Real,
    /// Escaped.
    pub escaped_kg_per_m: Real,
    /// (in domain + outflow + escaped − initial − injected) / (initial + injected).
    pub relative_error: Real,
}

/// The load history of one structure, per metre of width.
#[derive(Clone, Debug, Serialize)]
pub struct StructureSummary {
    /// Its name.
    pub name: String,
    /// Largest normal force over the output times (N/m).
    pub peak_normal_force_n_per_m: Real,
    /// When it occurred (s).
    pub peak_time_s: Real,
    /// Normal force at the last output time (N/m).
    pub final_normal_force_n_per_m: Real,
    /// ∫ normal force dt over the run, trapezoidal between output times (N·s/m).
    pub impulse_n_s_per_m: Real,
    /// Largest face pressure over the output times (Pa), over bands one particle spacing high.
    pub peak_pressure_pa: Real,
    /// When it occurred (s).
    pub peak_pressure_time_s: Real,
    /// For a structure of the scenario (not an end wall): the approaching flow, k and the dead
    /// zone.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub assessment: Option<Assessment>,
}

/// What an engineer reads off a structure's load: the approaching flow at the probe, k beside
/// the engineering range and the momentum balance, the loading's duration, the dead zone.
#[derive(Clone, Debug, Serialize)]
pub struct Assessment {
    /// Chainage of the foot of the upstream face (m).
    pub s_m: Real,
    /// Height (m).
    pub height_m: Real,
    /// Chainage of the probe of the approaching flow (m).
    pub probe_s_m: Real,
    /// Pressure above which the structure counts as loaded (Pa).
    pub load_threshold_pa: Real,
    /// How the threshold was chosen.
    pub load_threshold_definition: String,
    /// Total time with the maximum face pressure at or above the threshold (s), counted between
    /// output times.
    pub loaded_duration_s: Real,
    /// Output times at which it was loaded.
    pub loaded_samples: usize,
    /// Approaching flow at the probe, averaged over the loaded output times: depth normal to
    /// the bed (m).
    pub approach_depth_m: Real,
    /// … mass-weighted density (kg/m³).
    pub approach_density_kg_m3: Real,
    /// … depth-averaged velocity along the bed (m/s).
    pub approach_velocity_m_s: Real,
    /// … Froude number v/√(g h cos θ), from the averaged depth and velocity.
    pub approach_froude: Real,
    /// ρv² of the approaching flow (Pa).
    pub rho_v2_pa: Real,
    /// k = P_max/(ρv²): the peak face pressure over the approaching flow's ρv².
    pub k_peak: Real,
    /// k of the mean pressure: (mean normal force over the loaded times / approach depth)/(ρv²).
    pub k_mean_pressure: Real,
    /// The momentum balance of a flow turned fully by a wall: 1 + 1/(2 Fr²).
    pub k_momentum_balance: Real,
    /// The range of k used in engineering practice (1 to 4; the founding paper finds 1–2).
    pub k_engineering_range: [Real; 2],
    /// Whether the probe stood inside the dead zone at some output time (then it did not see
    /// the undisturbed approaching flow: set `probe_distance` farther upstream).
    pub probe_in_dead_zone: bool,
    /// Longest dead zone over the run, along the bed (m), and when (s).
    pub dead_zone_max_length_m: Real,
    pub dead_zone_max_length_time_s: Real,
    /// Highest dead zone over the run, normal to the bed (m).
    pub dead_zone_max_height_m: Real,
    /// Dead zone at the last output time: length (m) and height (m).
    pub dead_zone_final_length_m: Real,
    pub dead_zone_final_height_m: Real,
    /// Near-rest speed of the dead-zone definition (m/s).
    pub rest_speed_m_s: Real,
}

/// Guard counts.
#[derive(Clone, Debug, Serialize)]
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
}

/// Machine-dependent figures.
#[derive(Clone, Debug, Serialize)]
pub struct RunInfo {
    /// Wall-clock time of the step loop (s).
    pub wall_time_s: Real,
    /// Worker threads.
    pub threads: usize,
    /// Σ particles × steps.
    pub particle_steps: u64,
    /// particle_steps / wall_time_s.
    pub particle_steps_per_s: Real,
    /// Largest heap held by the solver's particle data and neighbour structure, sampled at
    /// every output time (bytes).
    pub peak_solver_bytes: usize,
    /// peak_solver_bytes per particle at that time (bytes).
    pub bytes_per_particle: Real,
}

impl Summary {
    /// Writes the summary as pretty JSON.
    pub fn write(&self, path: &Path) -> Result<(), OutputError> {
        let text = serde_json::to_string_pretty(self).map_err(|e| OutputError {
            path: path.to_path_buf(),
            cause: std::io::Error::other(e),
        })?;
        std::fs::write(path, text + "\n").map_err(OutputError::at(path))
    }
}

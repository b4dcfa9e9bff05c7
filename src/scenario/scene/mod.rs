//! From a scenario to a ready solver: profile → walls → particles.
//!
//! [`Scene::build`] runs the steps in that order, each in a file of its own: `terrain` (the
//! profile, the release polygons' chainages, the part kept), `walls` (structures and end
//! walls), `particles` (the release blocks), `inflow` (the inlet), `probes` (each structure's
//! probe), `scale` (the flow's depth and speed, which the rheology's caps may come from) and
//! `solver` (the domain and the solver with its settings).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::schema::Scenario;
use super::{Input, Override, ScenarioError};
use crate::math::Real;
use crate::sph::eos::LinearEos;
use crate::sph::solver::Solver;
use crate::sph::timestep::TimeStepLimits;
use crate::terrain::TerrainError;
use crate::terrain::map::MapPath;
use crate::terrain::profile::Profile;
use crate::terrain::walls::Walls;
use walls::Footprint;

mod admissible;
mod depth_averaged;
mod hand_over;
mod inflow;
mod particles;
mod probes;
mod scale;
mod size;
mod solver;
mod terrain;
mod walls;

pub use depth_averaged::{CURVATURE_LENGTHS, DepthAveragedDerived, DepthAveragedScene};
pub use hand_over::{
    APPROACH_DIR, HandOverDerived, approach_scenario, hand_over_s, slice_scenario,
};
pub use inflow::InflowDerived;
pub use scale::FlowScaleDerived;
pub use size::{BYTES_PER_PARTICLE, MAX_PROFILE_BINS};
pub use terrain::{DemProfile, ReleaseDerived, TerrainCut};
pub use walls::{DOWNSTREAM_END_WALL, UPSTREAM_END_WALL};

/// Derived numbers shown at the start of a run and kept in its summary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DerivedNumerics {
    /// Smoothing length h (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub h_m: Real,
    /// Kernel support 2h (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub support_m: Real,
    /// Mass of a particle, ρ₀ Δx² (kg per m of width).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub particle_mass_kg_per_m: Real,
    /// Number of particles at the start.
    pub particles: usize,
    /// Time-step limits at the start (s): acoustic at rest, force under gravity, viscous at the
    /// rheology's largest viscosity.
    pub initial_time_step_limits_s: TimeStepLimits,
    /// Wall segments after clipping.
    pub wall_segments: usize,
    /// Fewest steps the run can take: `end.time` over the first step's limit (a flow that
    /// speeds up takes more).
    #[serde(default)]
    pub estimated_steps: u64,
    /// How the profile was made from a DEM and a path, when it was.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dem_profile: Option<DemProfile>,
    /// Each release block: its cross-section and mass in the slice and, for a release
    /// polygon, its areas, volume, mass and the effective width.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub releases: Vec<ReleaseDerived>,
    /// The inlet, when an inflow feeds the scene.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inflow: Option<InflowDerived>,
    /// The profile's cut, when `terrain.keep` keeps only part of it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub terrain_cut: Option<TerrainCut>,
    /// What is admissible but named: a depth resolved by few particles, an inlet depth
    /// rounded to whole rows, an inlet speed near the sound speed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
    /// The hand-over from the depth-averaged approach, when the slice was fed by one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hand_over: Option<HandOverDerived>,
    /// The flow's depth and speed scales, and the rheology's caps derived from them
    /// (Mohr–Coulomb's `caps = "scene"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flow_scale: Option<FlowScaleDerived>,
}

/// A scene ready to run.
#[derive(Debug)]
pub struct Scene {
    /// The scenario with every default filled in.
    pub scenario: Scenario,
    /// Where the scenario came from.
    pub source: PathBuf,
    /// The keys set on the command line, in order, before the scenario was read (none for a
    /// scenario used as it is).
    pub overrides: Vec<Override>,
    /// The files the scenario reads, with their SHA-256.
    pub inputs: Vec<Input>,
    /// The solver, at t = 0.
    pub solver: Solver,
    /// Derived numerics.
    pub derived: DerivedNumerics,
    /// Highest point of the release (s, z) (m): the origin of the travel angle.
    pub release_top: (Real, Real),
    /// The path in map coordinates, when the terrain has them: results along s go back to
    /// the map through it.
    pub map: Option<MapPath>,
}

impl Scene {
    /// Builds the scene of a validated scenario. `source` names it in messages. Its
    /// [`Scene::overrides`] are none: the caller that set some says which.
    pub fn build(mut scenario: Scenario, source: &Path) -> Result<Self, ScenarioError> {
        let src = Source(source);
        // Scenario → terrain.
        let terrain = terrain::Terrain::build(&mut scenario, src)?;
        let profile = &terrain.profile;
        let numerics = scenario
            .slice_numerics()
            .map_err(|m| src.invalid(m))?
            .clone();
        let mut rheology = scenario
            .slice_rheology()
            .map_err(|m| src.invalid(m))?
            .clone();
        // The numerics defaults that depend on the material, filled into the scenario so that
        // its resolved copy says what ran.
        let mut numerics = numerics;
        numerics.resolve_for(
            rheology.is_elastic_plastic(),
            rheology.is_rate_dependent_plastic(),
        );
        scenario.numerics = Some(numerics.clone());
        let (dx, h) = (numerics.dx, numerics.h());
        let support = 2.0 * h;
        // Sizes and placements checked before anything is allocated.
        size::check_profile_bins(profile, support, dx, src)?;
        let hydrograph = inflow::read_hydrograph(&scenario, src)?;
        size::check_particles(&scenario, profile, hydrograph.as_ref(), src)?;
        let mut warnings =
            admissible::check_placement(&scenario, profile, terrain.particle_range(), src)?;
        // The elevation range, raised by every wall, particle and inlet placed.
        let z_lo = profile.z.iter().copied().fold(Real::INFINITY, Real::min);
        let mut z_hi = profile
            .z
            .iter()
            .copied()
            .fold(Real::NEG_INFINITY, Real::max);
        // → walls.
        let (walls, footprints) = walls::build(&mut scenario, profile, support, &mut z_hi, src)?;
        // → particles: the release blocks and the inlet, then the probes upstream of the
        // structures, clear of the inlet.
        let rho0 = scenario.material.density;
        let site = Site {
            profile,
            walls: &walls,
            footprints: &footprints,
            range: terrain.particle_range(),
            dx,
            support,
            eos: LinearEos {
                rho0,
                c: numerics.sound_speed,
                tension: numerics.tension(),
            },
        };
        let particles = site.release_blocks(&scenario, numerics.gravity, &mut z_hi, src)?;
        let inflow = site.inflow(&mut scenario, hydrograph, numerics.gravity, &mut z_hi, src)?;
        let probe_floor = probes::floor(site.range.0, inflow.as_ref(), support);
        probes::place(&mut scenario, probe_floor, src)?;
        let release_top = particles::release_top(&particles, inflow.as_ref());
        // The flow's scale, and the caps the rheology takes from it, filled into the
        // scenario so that its resolved copy runs the same.
        let flow_scale = scale::flow_scale(
            &terrain.releases,
            inflow.as_ref().map(InflowDerived::of).as_ref(),
            release_top.1,
            z_lo,
            numerics.gravity,
        )
        .map(|f| {
            let caps = rheology.fill_from_scale(&f.scale(rho0, numerics.gravity));
            f.with_caps(caps)
        });
        scenario.material.rheology = Some(rheology.clone());
        // → solver.
        let domain = solver::domain(site.range, z_lo, z_hi, support, h);
        let wall_segments = walls.segments.len();
        let (solver, inflow) = solver::build(
            &mut scenario,
            terrain.period,
            (numerics, &rheology),
            walls,
            domain,
            particles,
            inflow,
        )
        .map_err(|m| src.invalid(m))?;
        let limits = solver.initial_limits();
        size::check_run_length(&scenario, &limits, src)?;
        warnings.extend(admissible::check_inlet_speed(
            &scenario,
            inflow.as_ref(),
            src,
        )?);
        let derived = DerivedNumerics {
            h_m: h,
            support_m: support,
            particle_mass_kg_per_m: rho0 * dx * dx,
            particles: solver.particles().len(),
            initial_time_step_limits_s: solver.initial_limits(),
            wall_segments,
            estimated_steps: (scenario.end.time / limits.dt()).ceil() as u64,
            dem_profile: terrain.dem_profile,
            releases: terrain.releases,
            inflow,
            terrain_cut: terrain.cut,
            warnings,
            hand_over: None,
            flow_scale,
        };
        let inputs = super::inputs::hashed(&scenario, source)?;
        Ok(Self {
            scenario,
            source: source.to_path_buf(),
            overrides: Vec::new(),
            inputs,
            solver,
            derived,
            release_top,
            map: terrain.map,
        })
    }
}

/// What the particles and the inlet are placed on.
struct Site<'a> {
    /// The profile, as kept.
    profile: &'a Profile,
    /// The walls.
    walls: &'a Walls,
    /// The structures' footprints.
    footprints: &'a [Footprint],
    /// The chainage range the particles start in (m).
    range: (Real, Real),
    /// Particle spacing (m).
    dx: Real,
    /// Kernel support 2h (m).
    support: Real,
    /// The equation of state.
    eos: LinearEos,
}

/// The file a scenario came from, to name it in the errors its build finds.
#[derive(Clone, Copy)]
struct Source<'a>(&'a Path);

impl Source<'_> {
    /// A value out of range or inconsistent.
    fn invalid(self, message: String) -> ScenarioError {
        ScenarioError::Invalid {
            path: self.0.to_path_buf(),
            message,
        }
    }

    /// The terrain could not be built.
    fn terrain(self, cause: TerrainError) -> ScenarioError {
        ScenarioError::Terrain {
            path: self.0.to_path_buf(),
            cause,
        }
    }
}

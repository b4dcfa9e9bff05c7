//! From a scenario to a ready depth-averaged model: profile → bed → particles along it.
//!
//! The terrain is built as for the slice (the profile, the release polygons' chainages, the
//! part kept); the bed is the profile's polyline in arc length, and each release block becomes
//! particles of spacing `depth_averaged.dx` along it.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{DemProfile, ReleaseDerived, Source, TerrainCut};
use crate::depth_averaged::{BasalFriction, Bed, DepthAveraged, EarthPressure, Width};
use crate::math::Real;
use crate::scenario::schema::{Runs, Scenario, WidthKey};
use crate::scenario::{Input, Override, ScenarioError};
use crate::terrain::map::MapPath;
use crate::terrain::profile::Profile;
use crate::terrain::walls::BedFriction;

/// Fewest particles along a release block: below this the kernel sum cannot hold its depth
/// (the support 2ℓ spans six spacings at η = 1.5).
const MIN_PARTICLES: Real = 6.0;

/// The default curvature length, in release thicknesses (see
/// `DepthAveragedConfig::curvature_length`).
pub const CURVATURE_LENGTHS: Real = 20.0;

/// The default front depth, as a fraction of the thickest release.
const FRONT_DEPTH_FRACTION: Real = 0.01;

/// Derived numbers of a depth-averaged scene, shown at the start and kept in its summary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepthAveragedDerived {
    /// Particle spacing along the bed at release (m): `depth_averaged.dx`, rounded so that a
    /// whole number spans the release.
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub spacing_m: Real,
    /// Particles at the start.
    pub particles: usize,
    /// Smoothing length at the start, η × spacing (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub smoothing_length_m: Real,
    /// The basal friction as the model uses it.
    pub friction: String,
    /// The earth-pressure coefficient k, when it is Savage and Hutter's active/passive pair.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub earth_pressure: Option<String>,
    /// The channel's width, when `depth_averaged.width` sets one (masses are then over it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub channel_width: Option<String>,
    /// Depth below which a particle is not the front and a bin or station counts as empty
    /// (m): `depth_averaged.front_depth`.
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub front_depth_m: Real,
    /// Profile segments (the bed's polyline).
    pub bed_segments: usize,
    /// Length of the bed along its arc (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub bed_length_m: Real,
    /// How the profile was made from a DEM and a path, when it was.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dem_profile: Option<DemProfile>,
    /// Each release block: its cross-section and mass per metre of width and, for a release
    /// polygon, its areas, volume, mass and the effective width.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub releases: Vec<ReleaseDerived>,
    /// The profile's cut, when `terrain.keep` keeps only part of it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub terrain_cut: Option<TerrainCut>,
    /// What is admissible but named: a release resolved by few particles.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

/// A depth-averaged scene ready to run.
#[derive(Debug)]
pub struct DepthAveragedScene {
    /// The scenario with every default filled in.
    pub scenario: Scenario,
    /// Where the scenario came from.
    pub source: PathBuf,
    /// The keys set on the command line, in order.
    pub overrides: Vec<Override>,
    /// The files the scenario reads, with their SHA-256.
    pub inputs: Vec<Input>,
    /// The model, at t = 0.
    pub model: DepthAveraged,
    /// The profile it runs on (as kept).
    pub profile: Profile,
    /// Derived numerics.
    pub derived: DepthAveragedDerived,
    /// Highest point of the release on the ground (s, z) (m): the origin of the travel angle.
    pub release_top: (Real, Real),
    /// The path in map coordinates, when the terrain has them.
    pub map: Option<MapPath>,
}

impl DepthAveragedScene {
    /// Builds the depth-averaged scene of a validated scenario whose model is the
    /// depth-averaged one. `source` names it in messages.
    pub fn build(mut scenario: Scenario, source: &Path) -> Result<Self, ScenarioError> {
        let src = Source(source);
        if scenario.runs().map_err(|m| src.invalid(m))? != Runs::DepthAveraged {
            return Err(src.invalid(
                "the scenario runs the slice, not the depth-averaged model (see `model`)".into(),
            ));
        }
        let Some(config) = scenario.depth_averaged.clone() else {
            return Err(src.invalid("depth_averaged: the table is required".into()));
        };
        let terrain = super::terrain::Terrain::build(&mut scenario, src)?;
        let profile = terrain.profile;
        let thickest = scenario
            .releases
            .iter()
            .map(|r| r.thickness)
            .fold(0.0, Real::max);
        // Defaults derived from the scene, written back so that the resolved scenario holds
        // them.
        let (curvature_length, front_depth) =
            scenario
                .depth_averaged
                .as_mut()
                .map_or((0.0, FRONT_DEPTH_FRACTION * thickest), |d| {
                    (
                        *d.curvature_length
                            .get_or_insert(CURVATURE_LENGTHS * thickest),
                        *d.front_depth.get_or_insert(FRONT_DEPTH_FRACTION * thickest),
                    )
                });
        let bed = Bed::new(&profile).with_curvature_length(curvature_length);
        let dx = config.dx;
        // Sizes checked before anything is allocated: particles, envelope bins, output times.
        let (s0, s1) = profile.s_range();
        let bins = (s1 - s0) / dx;
        if bins > super::MAX_PROFILE_BINS as Real || !bins.is_finite() {
            return Err(src.invalid(format!(
                "depth_averaged.dx = {dx} m makes {bins:.3e} envelope bins over the profile's {:.1} m, more than {}: take depth_averaged.dx ≥ {:.3e} m",
                s1 - s0,
                super::MAX_PROFILE_BINS,
                (s1 - s0) / super::MAX_PROFILE_BINS as Real
            )));
        }
        let mut blocks = Vec::with_capacity(scenario.releases.len());
        let mut warnings = Vec::new();
        let mut particles: Real = 0.0;
        for (k, r) in scenario.releases.iter().enumerate() {
            let key = format!("release[{}]", k + 1);
            if r.s_start < s0 || r.s_end > s1 {
                return Err(src.invalid(format!(
                    "{key}: s = {} to {} m lies outside the profile, {s0} to {s1} m",
                    r.s_start, r.s_end
                )));
            }
            let (a, b) = (bed.xi_at_s(r.s_start), bed.xi_at_s(r.s_end));
            let n = (b - a) / dx;
            if n < MIN_PARTICLES {
                return Err(src.invalid(format!(
                    "{key} is {:.3} m long along the bed, {n:.1} particles at depth_averaged.dx = {dx} m; the model needs at least {MIN_PARTICLES} (depth_averaged.dx ≤ {:.4} m)",
                    b - a,
                    (b - a) / MIN_PARTICLES
                )));
            }
            if n < 20.0 {
                warnings.push(format!(
                    "{key}: {n:.0} particles along the release at depth_averaged.dx = {dx} m; the closed-form checks reach 5 % in depth at about 20"
                ));
            }
            particles += n;
            blocks.push((a, b, r.thickness));
        }
        for (k, st) in scenario.stations.iter().enumerate() {
            if !(s0..=s1).contains(&st.s) {
                return Err(src.invalid(format!(
                    "station[{}].s = {} m lies outside the profile, which runs from s = {s0} m to s = {s1} m",
                    k + 1,
                    st.s
                )));
            }
        }
        let limit = scenario.guards.max_particles;
        if particles > limit as Real {
            return Err(src.invalid(format!(
                "the releases make about {particles:.3e} particles at depth_averaged.dx = {dx} m, more than guards.max_particles = {limit}"
            )));
        }
        let outputs = scenario.end.time / scenario.output.interval;
        let most = scenario.guards.max_output_times;
        if outputs > most as Real {
            return Err(src.invalid(format!(
                "end.time / output.interval = {outputs:.3e} output times, more than guards.max_output_times = {most}; raise output.interval"
            )));
        }
        let friction = basal_friction(&scenario.bed.friction).map_err(|m| src.invalid(m))?;
        let params = config.params(scenario.material.density);
        let from = blocks.iter().map(|b| b.0).fold(Real::INFINITY, Real::min);
        let to = blocks
            .iter()
            .map(|b| b.1)
            .fold(Real::NEG_INFINITY, Real::max);
        let depth = |xi: Real| -> Real {
            blocks
                .iter()
                .filter(|(a, b, _)| xi >= *a && xi < *b)
                .map(|(_, _, h)| h)
                .sum()
        };
        let n_total = ((to - from) / dx).round().max(1.0);
        let spacing = (to - from) / n_total;
        let earth = match config.internal_friction_angle {
            None => EarthPressure::Constant(config.earth_pressure),
            Some(phi) => EarthPressure::savage_hutter(phi, friction.bed_angle())
                .map_err(|m| src.invalid(format!("depth_averaged.internal_friction_angle: {m}")))?,
        };
        let width = match &config.width {
            None => Width::default(),
            Some(WidthKey::Constant(w)) => Width::Constant(*w),
            Some(WidthKey::Profile(points)) => Width::Profile {
                xi: points.iter().map(|p| bed.xi_at_s(p[0])).collect(),
                width: points.iter().map(|p| p[1]).collect(),
            },
        };
        width
            .check()
            .map_err(|m| src.invalid(format!("depth_averaged.width: {m}")))?;
        let channel_width = config.width.as_ref().map(|w| match w {
            WidthKey::Constant(w) => format!("{w} m everywhere; masses are over the width (kg)"),
            WidthKey::Profile(p) => format!(
                "{} points from s = {} m to s = {} m, {} to {} m wide, linear along the bed between them; masses are over the width (kg)",
                p.len(),
                p[0][0],
                p[p.len() - 1][0],
                p.iter().map(|q| q[1]).fold(Real::INFINITY, Real::min),
                p.iter().map(|q| q[1]).fold(0.0, Real::max)
            ),
        });
        let earth_pressure = match earth {
            EarthPressure::SavageHutter { active, passive } => Some(format!(
                "Savage and Hutter, phi = {} deg on delta = {:.3} deg: k_act = {active:.4} where the flow stretches, k_pass = {passive:.4} where it is compressed",
                config.internal_friction_angle.unwrap_or(Real::NAN),
                friction.bed_angle()
            )),
            EarthPressure::Constant(_) => None,
        };
        let model = DepthAveraged::new(bed, friction, params, (from, to), dx, depth)
            .with_width(width)
            .with_earth_pressure(earth);
        let release_top = scenario
            .releases
            .iter()
            .map(|r| (r.s_start, profile.z_at(r.s_start).unwrap_or(Real::NAN)))
            .fold((Real::NAN, Real::NEG_INFINITY), |best, p| {
                if p.1 > best.1 { p } else { best }
            });
        let derived = DepthAveragedDerived {
            spacing_m: spacing,
            particles: model.column().len(),
            smoothing_length_m: config.h_factor * spacing,
            friction: describe(&friction),
            earth_pressure,
            channel_width,
            front_depth_m: front_depth,
            bed_segments: profile.segments(),
            bed_length_m: model.bed().length(),
            dem_profile: terrain.dem_profile,
            releases: terrain.releases,
            terrain_cut: terrain.cut,
            warnings,
        };
        let inputs = crate::scenario::inputs::hashed(&scenario, source)?;
        Ok(Self {
            scenario,
            source: source.to_path_buf(),
            overrides: Vec::new(),
            inputs,
            model,
            profile,
            derived,
            release_top,
            map: terrain.map,
        })
    }
}

/// The bed friction of the scenario as the depth-averaged model's basal friction.
fn basal_friction(f: &BedFriction) -> Result<BasalFriction, String> {
    match *f {
        BedFriction::None => Ok(BasalFriction::None),
        BedFriction::Coulomb { angle } => Ok(BasalFriction::Coulomb { angle }),
        BedFriction::Voellmy { mu, xi } => Ok(BasalFriction::Voellmy { mu, xi }),
        BedFriction::Pouliquen {
            delta1,
            delta2,
            beta,
            length,
        } => Ok(BasalFriction::Pouliquen {
            delta1,
            delta2,
            beta,
            length,
        }),
        BedFriction::NoSlip => {
            Err("bed.friction: kind = \"no_slip\" has no form in the depth-averaged model".into())
        }
    }
}

/// The basal friction in words, with its parameters.
fn describe(f: &BasalFriction) -> String {
    match f {
        BasalFriction::None => "none (frictionless bed)".into(),
        BasalFriction::Coulomb { angle } => {
            format!("Coulomb, tau = tan({angle} deg) sigma_n")
        }
        BasalFriction::Voellmy { mu, xi } => {
            format!("Voellmy, tau = {mu} sigma_n + rho g u^2 / {xi} m/s^2")
        }
        BasalFriction::Pouliquen {
            delta1,
            delta2,
            beta,
            length,
        } => format!(
            "Pouliquen & Forterre, tau = mu(h, Fr) sigma_n with delta1 = {delta1} deg, delta2 = {delta2} deg, beta = {beta}, L = {length} m"
        ),
    }
}

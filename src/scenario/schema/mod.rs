//! The scenario schema (TOML). README.md has the reference table; a test checks that it names
//! every key.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{Override, ScenarioError};
use crate::math::Real;
use crate::sph::params::{GuardLimits, Numerics};
use crate::sph::rheology::RheologyConfig;
use crate::terrain::walls::BedFriction;

mod check;
mod model;

pub use check::HAND_OVER_STATION;
pub use model::{DepthAveragedConfig, Model, Runs, WidthKey};

/// A whole scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Free text naming the scene. Default: empty.
    #[serde(default)]
    pub title: String,
    /// The model that runs the scene: `"slice"`, `"depth_averaged"`, `"hand_over"` or
    /// `"auto"` (the one the scenario configures; see [`Model::Auto`]). Default `"auto"`.
    #[serde(default)]
    pub model: Model,
    /// The terrain profile and its end walls.
    pub terrain: TerrainConfig,
    /// The flowing material.
    pub material: Material,
    /// The bed's tangential behaviour.
    #[serde(default)]
    pub bed: Bed,
    /// Numerical parameters of the vertical slice (`[numerics]`). Required by the slice.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub numerics: Option<Numerics>,
    /// The depth-averaged model (`[depth_averaged]`). Required by it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_averaged: Option<DepthAveragedConfig>,
    /// Release blocks (`[[release]]`); at least one unless an inflow feeds the scene.
    #[serde(default, rename = "release")]
    pub releases: Vec<Release>,
    /// A constant mass flow rate entering at the top (`[inflow]`). Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inflow: Option<InflowConfig>,
    /// Stations where velocity profiles normal to the bed are measured (`[[station]]`).
    #[serde(default, rename = "station", skip_serializing_if = "Vec::is_empty")]
    pub stations: Vec<Station>,
    /// Thresholds of the measurements (`[measure]`).
    #[serde(default)]
    pub measure: MeasureConfig,
    /// A channel of finite width with side-wall friction (`[channel]`). Default: none (an
    /// unbounded 2D slice).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub channel: Option<ChannelConfig>,
    /// Reference values of the headline results (`[reference]`), for `talus converge`'s
    /// error estimate. Default: none (Richardson extrapolation).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<ReferenceConfig>,
    /// A periodic strip (`[periodic]`): the flat terrain's two ends are joined, for steady
    /// uniform flows. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub periodic: Option<PeriodicConfig>,
    /// Structures standing on the terrain (`[[structure]]`).
    #[serde(default, rename = "structure", skip_serializing_if = "Vec::is_empty")]
    pub structures: Vec<Structure>,
    /// When the run ends.
    pub end: EndCondition,
    /// What is written, how often.
    #[serde(default)]
    pub output: OutputConfig,
    /// Limits beyond which the run stops with a diagnosis.
    #[serde(default)]
    pub guards: GuardLimits,
}

/// The terrain (`[terrain]`): exactly one of `points` and `csv`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TerrainConfig {
    /// Profile vertices `[[s, z], …]` (m), s strictly increasing downhill.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "pairs"
    )]
    pub points: Option<Vec<[Real; 2]>>,
    /// A profile CSV with columns `s_m` and `z_m` (other columns ignored), relative to the
    /// scenario file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub csv: Option<PathBuf>,
    /// A DEM raster (ESRI ASCII grid `.asc`), relative to the scenario file; with `path`, the
    /// profile is sampled along the path (bilinear between cell centres).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dem: Option<PathBuf>,
    /// The flow path over the DEM: a CSV of `x_m,y_m` vertices or a GeoJSON LineString,
    /// relative to the scenario file. Flipped if it was drawn uphill.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<PathBuf>,
    /// Sampling spacing along the path (m). Default: half a DEM cell.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing: Option<Real>,
    /// Tolerance of the simplification of a DEM profile into wall segments (m). Default: a
    /// tenth of `numerics.dx`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub simplify_tolerance: Option<Real>,
    /// Height (m) of a vertical wall closing the upstream end of the profile. Default: open (a
    /// particle that passes the end leaves as outflow).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub upstream_wall: Option<Real>,
    /// Height (m) of a vertical wall closing the downstream end. Default: open.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub downstream_wall: Option<Real>,
    /// Chainage range `[s_from, s_to]` (m) of the profile to keep: the terrain outside it is
    /// cut off, and the end walls (or the open ends' outflow) stand at the kept ends. Chainage
    /// keeps the whole profile's origin, so results compare with a run on the whole profile.
    /// An inflow at the kept start stands in for the flow from upstream; the summary says
    /// whether the cut influenced the result (material leaving through a cut end, a dead zone
    /// reaching the kept start). Default: the whole profile.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "pair"
    )]
    pub keep: Option<[Real; 2]>,
    /// EPSG code of the map coordinates of the DEM and path (or of a profile CSV's `x_m`,
    /// `y_m` columns), for the files that do not name one (an ESRI ASCII grid, a path CSV):
    /// the along-path GeoJSON and the summary's map points carry it. Refused when a file names
    /// another, or when the profile has no map coordinates. Default: the files' own, else none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub epsg: Option<u32>,
}

/// The material (`[material]`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Reference density ρ₀ (kg/m³). Required. Table 1: 1500.
    pub density: Real,
    /// The rheology (`[material.rheology]`, `kind = "mohr_coulomb"`, `"mu_i"`,
    /// `"herschel_bulkley"` or `"newtonian"`). Required by the slice; the depth-averaged model
    /// has the bed's friction instead.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rheology: Option<RheologyConfig>,
}

/// The bed (`[bed]`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bed {
    /// Friction of the terrain walls (`[bed.friction]`, `kind = "none"`, `"coulomb"` with
    /// `angle` in degrees, or `"no_slip"`). Default: none (the founding paper's).
    #[serde(default = "default_friction")]
    pub friction: BedFriction,
}

fn default_friction() -> BedFriction {
    BedFriction::None
}

impl Default for Bed {
    fn default() -> Self {
        Self {
            friction: default_friction(),
        }
    }
}

/// A release block (`[[release]]`): material lying on the ground between two chainages.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Release {
    /// Upper chainage of the block (m). Required unless `polygon` gives it.
    #[serde(default = "nan", skip_serializing_if = "is_nan")]
    pub s_start: Real,
    /// Lower chainage of the block (m). Required unless `polygon` gives it.
    #[serde(default = "nan", skip_serializing_if = "is_nan")]
    pub s_end: Real,
    /// A release polygon (GeoJSON: the first Polygon whose `layer` property is `REL`, else the
    /// first Polygon), relative to the scenario file, for a terrain given by `dem` and `path`:
    /// the block spans the chainages where the path lies inside it. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polygon: Option<PathBuf>,
    /// Thickness normal to the bed (m). Required, unless the release `polygon` has a
    /// `thickness` property (as AvaFrame's release files do), which it then takes.
    #[serde(default = "nan", skip_serializing_if = "is_nan")]
    pub thickness: Real,
}

fn nan() -> Real {
    Real::NAN
}

fn is_nan(v: &Real) -> bool {
    v.is_nan()
}

/// A flow entering the domain (`[inflow]`), fed through an inlet buffer on a straight stretch
/// of bed (see `sph::inflow`): a constant mass rate (`mass_rate`, or `total_mass_rate` with
/// `width`, and `thickness`), or a `hydrograph` of depth and speed over time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InflowConfig {
    /// Mass flow rate per metre of width q (kg/(s·m)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_rate: Option<Real>,
    /// Mass flow rate of the whole channel (kg/s); q = total_mass_rate / width.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub total_mass_rate: Option<Real>,
    /// Channel width for `total_mass_rate` (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<Real>,
    /// Stream depth at the inlet, normal to the bed (m), rounded to whole particle rows; the
    /// inlet speed follows as V = q/(ρ₀ depth). Required with a mass rate.
    #[serde(default = "nan", skip_serializing_if = "is_nan")]
    pub thickness: Real,
    /// A hydrograph CSV (columns `t_s`, `depth_m`, `speed_m_s`; a depth-averaged run's
    /// `hydrographs.csv` with `station`), relative to the scenario file: the depth and speed
    /// entering over time, in place of a mass rate and thickness. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hydrograph: Option<PathBuf>,
    /// The station of a hydrograph file with a `station` column whose rows feed the inlet.
    /// Default: none (the file has no such column).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub station: Option<String>,
    /// The time of the hydrograph's clock at which the run starts (s): the run's t = 0 is
    /// this time of the hydrograph, whose rows before it are not fed. A hand-over sets it to
    /// just before the flow arrives at the kept start, so that the slice does not step an
    /// empty domain while the approach travels. Default: 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hydrograph_start: Option<Real>,
    /// Chainage of the inlet's upstream edge (m). Default: one particle spacing below the
    /// first profile vertex.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub s: Option<Real>,
    /// Time after which nothing more enters (s). Default: the whole run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub until: Option<Real>,
}

impl InflowConfig {
    /// The mass flow rate per metre of width (kg/(s·m)).
    pub fn rate_per_width(&self) -> Real {
        match (self.mass_rate, self.total_mass_rate, self.width) {
            (Some(q), _, _) => q,
            (None, Some(total), Some(w)) => total / w,
            _ => Real::NAN,
        }
    }
}

/// A station (`[[station]]`): velocity profiles normal to the bed at chainage `s`, at chosen
/// times and/or averaged over a time window.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Station {
    /// Name used in outputs. Default: `station N`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Chainage (m). Required.
    pub s: Real,
    /// Output times at which an instantaneous profile is taken (s); each is taken at the first
    /// output time at or after it. Default: none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub times: Vec<Real>,
    /// A time window `[t0, t1]` (s) over which the profile is averaged at every output time.
    /// Default: none.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "pair"
    )]
    pub window: Option<[Real; 2]>,
    /// Half the width along x of the strip the station measures, |x − s| ≤ half_width (m).
    /// Default: one particle spacing Δx, the narrowest strip that holds a particle of every
    /// layer at every instant. A wider strip averages more particles (steadier depths and
    /// fills) where the flow is uniform along the bed over its width.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub half_width: Option<Real>,
}

/// Reference values (exact or experimental) of the headline results (`[reference]`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceConfig {
    /// Runout chainage (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub runout_s: Option<Real>,
    /// Peak face pressure on the first structure (Pa).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_pressure: Option<Real>,
    /// Largest dead-zone length at the first structure (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dead_zone_length: Option<Real>,
}

/// A channel (`[channel]`): side walls W apart whose friction decelerates every particle by
/// 2 μ_w P/(ρ W) against its velocity (Jop, Forterre & Pouliquen 2005), never reversing it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChannelConfig {
    /// Width W between the side walls (m). Required.
    pub width: Real,
    /// Friction angle of the side walls, arctan μ_w (degrees), in [0, 90). Default: the
    /// material's static friction (Mohr–Coulomb φ, μ(I) arctan μ_s), else 20.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_friction_angle: Option<Real>,
}

/// A periodic strip (`[periodic]`): the terrain is one flat segment whose two ends are
/// joined, and the bed is inclined by tilting gravity, g (sin θ, −cos θ): an infinitely long
/// uniform slope, for verification against steady uniform flows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PeriodicConfig {
    /// Slope θ of the strip (degrees), in [0, 90). Required.
    pub slope: Real,
}

/// Thresholds of the measurements (`[measure]`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasureConfig {
    /// Speed below which material counts as near rest, for dead zones (m/s). Default: the
    /// rheology's critical speed v_c where it has one (Mohr–Coulomb: the dead-zone switch),
    /// else 0.05 m/s (the paper's near-rest layer, Fig. 6).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rest_speed: Option<Real>,
}

/// A structure (`[[structure]]`): a weir, dam or wall standing on the terrain.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Structure {
    /// Name used in outputs. Default: `structure N`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Chainage of the foot of the upstream face (m). Required.
    pub s: Real,
    /// Height above the bed, normal to it (m). Required.
    pub height: Real,
    /// Crest width along the bed (m). Default: 4h (twice the kernel support, so that no
    /// particle pair interacts through the structure).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crest_width: Option<Real>,
    /// Inclination of the upstream face from the bed (degrees), in (0, 90]; 90 stands normal
    /// to the bed, smaller values lean downstream. Default 90.
    #[serde(default = "default_face_angle")]
    pub face_angle: Real,
    /// Friction of the structure's walls. Default: the bed's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<BedFriction>,
    /// Distance upstream of the face's foot, along s, of the probe that measures the
    /// approaching flow (m). Default: 20 × height (beyond the paper's longest dead zones,
    /// Fig. 5), kept at least a kernel support inside the profile.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub probe_distance: Option<Real>,
    /// Pressure above which the structure counts as loaded, for the load duration (Pa).
    /// Default: half the peak of the maximum face pressure (the duration at half maximum).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load_threshold: Option<Real>,
    /// k of the design rule p_d = γ (k ρv² + ρ g h cos θ), with ρ, v, h the approaching flow
    /// at the probe (–). Default: the k this run measures at the structure (the assessment's
    /// `k_dynamic`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design_k: Option<Real>,
    /// γ, the factor on the design pressure and force (–): a partial safety factor, or 1 for
    /// none. Default 1.
    #[serde(default = "default_design_factor")]
    pub design_factor: Real,
    /// Height of the band of the face over which the design pressure is averaged (m); the
    /// band slides over the face and the most loaded position counts. Default: a quarter of
    /// the loaded depth h_l (the approaching flow's depth, up to the structure's height), at
    /// least one particle spacing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design_band: Option<Real>,
    /// Time over which the design pressure, force and run-up are averaged (s): the largest
    /// mean over the output times within any window this long counts. Default √(h_l/g), the
    /// loading's time scale under Froude similarity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design_window: Option<Real>,
}

fn default_face_angle() -> Real {
    90.0
}

fn default_design_factor() -> Real {
    1.0
}

/// When the run ends (`[end]`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EndCondition {
    /// Simulated time at which the run ends (s). Required.
    pub time: Real,
    /// If set, the run also ends at the first output time after `min_time` when every
    /// particle moves slower than this (m/s): the flow is at rest. Default: unset.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rest_speed: Option<Real>,
    /// Earliest time at which the rest and steady conditions are checked (s). Default 0.
    #[serde(default)]
    pub min_time: Real,
    /// If set, the run also ends at the first output time after `min_time` when the flow has
    /// been steady over this window (s): the kinetic energy and the mass in the domain each
    /// changed by less than `steady_tolerance` (relative) since the output time this long
    /// before. Default: unset.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steady_window: Option<Real>,
    /// Relative change allowed over `steady_window`. Default 0.01.
    #[serde(default = "default_steady_tolerance")]
    pub steady_tolerance: Real,
}

fn default_steady_tolerance() -> Real {
    0.01
}

/// Outputs (`[output]`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputConfig {
    /// Interval between time-series rows (s). Default 0.01.
    #[serde(default = "default_interval")]
    pub interval: Real,
    /// Write a particle snapshot (.vtp) every this many time-series rows; 0 writes none.
    /// Default 10.
    #[serde(default = "default_snapshot_every")]
    pub snapshot_every: u32,
    /// Impact-pressure thresholds ρ ū² (kPa) at which the runout is also reported: the
    /// largest chainage where the pressure envelope reaches each. The first is the pressure
    /// runout of the report; 1 kPa is the threshold along-path analysis tools use, 3 and
    /// 30 kPa the limits of avalanche hazard zoning. Default [1, 3, 30].
    #[serde(default = "default_pressure_thresholds")]
    pub pressure_thresholds_kpa: Vec<Real>,
}

fn default_interval() -> Real {
    0.01
}
fn default_snapshot_every() -> u32 {
    10
}
fn default_pressure_thresholds() -> Vec<Real> {
    vec![1.0, 3.0, 30.0]
}

impl Default for OutputConfig {
    fn default() -> Self {
        Self {
            interval: default_interval(),
            snapshot_every: default_snapshot_every(),
            pressure_thresholds_kpa: default_pressure_thresholds(),
        }
    }
}

impl Scenario {
    /// Reads and validates a scenario file. Relative paths inside it are resolved against the
    /// file's folder.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        Self::load_with(path, &[])
    }

    /// Reads a scenario file with `overrides` set in it, in order (see
    /// [`super::overrides`]), and validates it; relative paths inside it are resolved against
    /// the file's folder.
    pub fn load_with(path: &Path, overrides: &[Override]) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|cause| ScenarioError::Io {
            path: path.to_path_buf(),
            cause,
        })?;
        let mut scenario = if overrides.is_empty() {
            Self::parse(&text, path)?
        } else {
            super::overrides::apply(&text, path, overrides)?
        };
        scenario.resolve_files(path.parent().unwrap_or(Path::new(".")));
        Ok(scenario)
    }

    /// Resolves the files the scenario names against `base` (the scenario's folder) and, when
    /// they exist, makes them absolute, so that the scene reads them from anywhere.
    pub fn resolve_files(&mut self, base: &Path) {
        for (_, file) in self.files_mut() {
            if file.is_relative() {
                *file = base.join(&*file);
            }
            if let Ok(abs) = std::fs::canonicalize(&*file) {
                *file = abs;
            }
        }
    }

    /// Every file the scenario names, with its key (`terrain.dem`, `release[1].polygon`).
    pub fn files_mut(&mut self) -> Vec<(String, &mut PathBuf)> {
        let t = &mut self.terrain;
        let mut files: Vec<(String, &mut PathBuf)> = [
            ("terrain.csv", &mut t.csv),
            ("terrain.dem", &mut t.dem),
            ("terrain.path", &mut t.path),
        ]
        .into_iter()
        .filter_map(|(key, file)| file.as_mut().map(|f| (key.to_string(), f)))
        .collect();
        if let Some(file) = self.inflow.as_mut().and_then(|f| f.hydrograph.as_mut()) {
            files.push(("inflow.hydrograph".to_string(), file));
        }
        for (k, r) in self.releases.iter_mut().enumerate() {
            if let Some(file) = &mut r.polygon {
                files.push((format!("release[{}].polygon", k + 1), file));
            }
        }
        files
    }

    /// Parses and validates scenario text; `path` names it in messages.
    pub fn parse(text: &str, path: &Path) -> Result<Self, ScenarioError> {
        let scenario: Self = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        })?;
        scenario
            .validate()
            .map_err(|message| ScenarioError::Invalid {
                path: path.to_path_buf(),
                message,
            })?;
        Ok(scenario)
    }
}

/// `[a, b]`: exactly two numbers (serde alone would drop a third).
fn pair<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<[Real; 2]>, D::Error> {
    let v: Option<Vec<Real>> = Option::deserialize(d)?;
    v.map(|v| two(&v, "")).transpose()
}

/// `[[a, b], …]`: pairs of exactly two numbers each.
fn pairs<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<Vec<[Real; 2]>>, D::Error> {
    let v: Option<Vec<Vec<Real>>> = Option::deserialize(d)?;
    v.map(|v| {
        v.iter()
            .enumerate()
            .map(|(k, p)| two(p, &format!(" (point {})", k + 1)))
            .collect()
    })
    .transpose()
}

fn two<E: serde::de::Error>(v: &[Real], at: &str) -> Result<[Real; 2], E> {
    match v {
        [a, b] => Ok([*a, *b]),
        _ => Err(E::custom(format!(
            "expected two numbers{at}, found {}",
            v.len()
        ))),
    }
}

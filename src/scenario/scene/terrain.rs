//! The profile a scene stands on: from points (or a periodic strip), a CSV, or a DEM and a
//! path; the release polygons' chainages on that path; and the part `terrain.keep` keeps.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::Source;
use crate::math::Real;
use crate::scenario::ScenarioError;
use crate::scenario::schema::{Release, Scenario, TerrainConfig};
use crate::terrain::extract::Sample;
use crate::terrain::map::MapPath;
use crate::terrain::profile::Profile;
use crate::terrain::release_area::ReleasePolygon;

/// The part of the profile kept by `terrain.keep`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TerrainCut {
    /// Chainage range of the whole profile (m).
    pub profile_m: [Real; 2],
    /// Chainage range kept (m).
    pub kept_m: [Real; 2],
}

impl TerrainCut {
    /// Whether the upstream end was cut (the kept start lies below the profile's start).
    pub fn cuts_upstream(&self) -> bool {
        self.kept_m[0] > self.profile_m[0]
    }

    /// Whether the downstream end was cut.
    pub fn cuts_downstream(&self) -> bool {
        self.kept_m[1] < self.profile_m[1]
    }
}

/// A profile made from a DEM and a path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DemProfile {
    /// The DEM file.
    pub dem: String,
    /// The path file.
    pub path: String,
    /// Whether the path was flipped to run downhill.
    pub path_reversed: bool,
    /// Sampling spacing (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub spacing_m: Real,
    /// Samples taken.
    pub samples: usize,
    /// Segments after simplification.
    pub segments: usize,
    /// Simplification tolerance (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub simplify_tolerance_m: Real,
    /// Largest elevation difference the simplification made at a sample (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub simplify_max_error_m: Real,
}

/// A release as built, with its area, volume and mass where a polygon gives them, and the
/// effective width that turns the slice's mass per metre into the release's mass and back.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReleaseDerived {
    /// The release (`release[1]`, …).
    pub release: String,
    /// Chainage range of the block (m).
    pub s_m: [Real; 2],
    /// Thickness normal to the bed (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub thickness_m: Real,
    /// Where the thickness came from: `release.thickness` or `the polygon's thickness property`.
    pub thickness_from: String,
    /// Cross-section of the block in the slice, thickness × bed length between its chainages
    /// (m², per metre of width).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub slice_area_m2: Real,
    /// Its mass per metre of width, ρ × the cross-section (kg/m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub slice_mass_kg_per_m: Real,
    /// For a polygon: its area on the map, projected on the horizontal (m²).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planimetric_area_m2: Option<Real>,
    /// For a polygon: its area on the DEM's slope, the planimetric area times the mean 1/cos θ
    /// of the DEM cells inside (m²).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inclined_area_m2: Option<Real>,
    /// For a polygon: volume, the inclined area × the thickness normal to the slope (m³), as
    /// com1DFA reckons a release's volume.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub volume_m3: Option<Real>,
    /// For a polygon: mass, ρ × the volume (kg).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<Real>,
    /// For a polygon: the effective width W = volume / slice cross-section (m): the slice's
    /// loads and masses per metre times W give the release's whole, as if every metre of it
    /// flowed as the slice does.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub effective_width_m: Option<Real>,
}

/// The terrain of a scene, with what the summary tells of how it was made.
pub(super) struct Terrain {
    /// The profile, cut to `terrain.keep`.
    pub(super) profile: Profile,
    /// A periodic strip: its start x₀ (m), length L (m) and bed elevation (m).
    pub(super) period: Option<(Real, Real, Real)>,
    /// How the profile was made from a DEM and a path, when it was.
    pub(super) dem_profile: Option<DemProfile>,
    /// The cut, when `terrain.keep` keeps only part of the profile.
    pub(super) cut: Option<TerrainCut>,
    /// The path in map coordinates, when the profile has them (a DEM and a path, or a
    /// profile CSV with map columns), over the whole profile's chainage.
    pub(super) map: Option<MapPath>,
    /// Each release with its area, volume and mass.
    pub(super) releases: Vec<ReleaseDerived>,
}

impl Terrain {
    /// The terrain of `scenario`, whose release polygons it turns into chainages.
    pub(super) fn build(scenario: &mut Scenario, src: Source) -> Result<Self, ScenarioError> {
        let t = &scenario.terrain;
        // A periodic strip's walls run a kernel support and more beyond both ends, so that a
        // particle near an end sees the bed it would see in the middle.
        let period = match (&scenario.periodic, &t.points) {
            (Some(_), Some(p)) => Some((p[0][0], p[1][0] - p[0][0], p[0][1])),
            _ => None,
        };
        let mut dem_profile = None;
        let mut path_samples: Vec<Sample> = Vec::new();
        let mut map = None;
        let mut grid = None;
        let profile = if let Some((x0, length, z)) = period {
            periodic_strip(
                scenario.slice_numerics().map_err(|m| src.invalid(m))?,
                x0,
                length,
                z,
                src,
            )?
        } else if let Some(points) = &t.points {
            let pts: Vec<(Real, Real)> = points.iter().map(|p| (p[0], p[1])).collect();
            Profile::new(&pts, "terrain.points").map_err(|e| src.terrain(e))?
        } else if let Some(csv) = &t.csv {
            let profile = Profile::from_csv(csv).map_err(|e| src.terrain(e))?;
            // Read again for its map columns: the file parsed as a profile, so it reads.
            let text = std::fs::read_to_string(csv).map_err(|cause| {
                src.terrain(crate::terrain::TerrainError::Io {
                    path: csv.clone(),
                    cause,
                })
            })?;
            map = MapPath::from_profile_csv(&text, &csv.display().to_string())
                .map_err(|e| src.terrain(e))?;
            profile
        } else if let (Some(dem), Some(path)) = (&t.dem, &t.path) {
            let made = from_dem(dem, path, t, scenario.spacing(), src)?;
            dem_profile = Some(made.dem_profile);
            path_samples = made.samples;
            map = Some(made.line);
            grid = Some(made.grid);
            made.profile
        } else {
            return Err(src.invalid("terrain: no profile given".into()));
        };
        let map = map_crs(map, scenario.terrain.epsg, src)?;
        let polygons = release_polygons(&mut scenario.releases, &path_samples, src)?;
        let releases = releases_derived(
            scenario,
            &profile,
            grid.as_ref().map(|g| (g, polygons.as_slice())),
        );
        let (profile, cut) = keep(profile, scenario.terrain.keep, src)?;
        Ok(Self {
            profile,
            period,
            dem_profile,
            cut,
            map,
            releases,
        })
    }

    /// The chainage range the particles start in and the domain spans: the periodic strip's,
    /// or the (kept) profile's.
    pub(super) fn particle_range(&self) -> (Real, Real) {
        match self.period {
            Some((x0, length, _)) => (x0, x0 + length),
            None => self.profile.s_range(),
        }
    }
}

/// The flat bed of a periodic strip from `x0`, `length` long at elevation `z`, padded by
/// three kernel supports at both ends.
fn periodic_strip(
    numerics: &crate::sph::Numerics,
    x0: Real,
    length: Real,
    z: Real,
    src: Source,
) -> Result<Profile, ScenarioError> {
    let pad = 3.0 * numerics.h() * 2.0;
    let dx = numerics.dx;
    let columns = length / dx;
    if (columns - columns.round()).abs() > 1e-6 * columns || length < 3.0 * 2.0 * numerics.h() {
        return Err(src.invalid(format!(
            "periodic: the strip's length {length} m must be a whole number of particle spacings (numerics.dx = {dx} m) and at least three kernel supports"
        )));
    }
    Profile::new(
        &[(x0 - pad, z), (x0 + length + pad, z)],
        "terrain.points (periodic strip)",
    )
    .map_err(|e| src.terrain(e))
}

/// `terrain.epsg` = `given` applied to the map path: it names the reference system of files
/// that name none, and must agree with one that does.
fn map_crs(
    map: Option<MapPath>,
    given: Option<u32>,
    src: Source,
) -> Result<Option<MapPath>, ScenarioError> {
    let Some(epsg) = given else { return Ok(map) };
    let Some(mut map) = map else {
        return Err(src.invalid(format!(
            "terrain.epsg = {epsg}: the profile has no map coordinates (a profile CSV needs x_m and y_m columns)"
        )));
    };
    match map.epsg {
        Some(own) if own != epsg => Err(src.invalid(format!(
            "terrain.epsg = {epsg} disagrees with the terrain files, which are in EPSG:{own}"
        ))),
        _ => {
            map.epsg = Some(epsg);
            Ok(Some(map))
        }
    }
}

/// The profile sampled from the DEM `dem` along the path `path` (with `terrain.spacing` and
/// `terrain.simplify_tolerance` of `t`) and simplified, what the summary tells of it, the
/// path's samples, for the release polygons, and the path in map coordinates; a tenth of `dx`
/// is the default tolerance.
fn from_dem(
    dem: &Path,
    path: &Path,
    t: &TerrainConfig,
    dx: Real,
    src: Source,
) -> Result<FromDem, ScenarioError> {
    let terrain_err = |e| src.terrain(e);
    let grid = crate::terrain::read_dem(dem).map_err(terrain_err)?;
    let line = crate::terrain::path::read(path).map_err(terrain_err)?;
    let ex = crate::terrain::extract::extract(&grid, &line, t.spacing).map_err(terrain_err)?;
    let tolerance = t.simplify_tolerance.unwrap_or(0.1 * dx);
    let simple = crate::terrain::extract::simplify(&ex.profile().map_err(terrain_err)?, tolerance)
        .map_err(terrain_err)?;
    let dem_profile = DemProfile {
        dem: dem.display().to_string(),
        path: path.display().to_string(),
        path_reversed: ex.reversed,
        spacing_m: ex.spacing,
        samples: ex.samples.len(),
        segments: simple.profile.segments(),
        simplify_tolerance_m: tolerance,
        simplify_max_error_m: simple.max_elevation_error,
    };
    let line = MapPath::along(&ex.vertices, ex.epsg);
    Ok(FromDem {
        profile: simple.profile,
        dem_profile,
        samples: ex.samples,
        line,
        grid,
    })
}

/// A release's polygon, where it has one, with whether its thickness came from the polygon.
type PolygonOfRelease = Option<(ReleasePolygon, bool)>;

/// What a profile made from a DEM and a path brings.
struct FromDem {
    /// The simplified profile.
    profile: Profile,
    /// What the summary tells of how it was made.
    dem_profile: DemProfile,
    /// The path's samples, for the release polygons.
    samples: Vec<Sample>,
    /// The path in map coordinates.
    line: MapPath,
    /// The DEM, for the release polygons' inclined areas.
    grid: crate::terrain::grid::Grid,
}

/// Each release given by a polygon gets the chainages where the path crosses it (a chainage
/// also given by hand must agree within a sample spacing) and, when it gives none, the
/// polygon's thickness. Returns each release's polygon, where it has one, with whether its
/// thickness came from the polygon.
fn release_polygons(
    releases: &mut [Release],
    path_samples: &[Sample],
    src: Source,
) -> Result<Vec<PolygonOfRelease>, ScenarioError> {
    let mut polygons = Vec::with_capacity(releases.len());
    for (k, r) in releases.iter_mut().enumerate() {
        let Some(file) = &r.polygon else {
            polygons.push(None);
            continue;
        };
        let polygon = ReleasePolygon::read(file).map_err(|e| src.terrain(e))?;
        let (a, b) = polygon.s_range(path_samples).map_err(|e| src.terrain(e))?;
        let key = format!("release[{}]", k + 1);
        let from_polygon = r.thickness.is_nan();
        if from_polygon {
            r.thickness = polygon.thickness.ok_or_else(|| {
                src.invalid(format!(
                    "{key}.thickness: required, since the release polygon {} has no `thickness` property",
                    file.display()
                ))
            })?;
        }
        let spacing = path_samples.get(1).map_or(0.0, |p| p.s - path_samples[0].s);
        for (name, given, derived) in [("s_start", r.s_start, a), ("s_end", r.s_end, b)] {
            if given.is_finite() && (given - derived).abs() > spacing {
                return Err(src.invalid(format!(
                    "{key}.{name} = {given} m disagrees with the release polygon, which gives {derived} m"
                )));
            }
        }
        r.s_start = a;
        r.s_end = b;
        polygons.push(Some((polygon, from_polygon)));
    }
    Ok(polygons)
}

/// Each release's cross-section and mass in the slice on `profile` and, with the DEM and the
/// releases' polygons, its areas, volume, mass and effective width.
fn releases_derived(
    scenario: &Scenario,
    profile: &Profile,
    dem: Option<(&crate::terrain::grid::Grid, &[PolygonOfRelease])>,
) -> Vec<ReleaseDerived> {
    let rho = scenario.material.density;
    scenario
        .releases
        .iter()
        .enumerate()
        .map(|(k, r)| {
            let bed = profile.ground_length_to(r.s_end) - profile.ground_length_to(r.s_start);
            let slice_area = r.thickness * bed;
            let polygon = dem.and_then(|(grid, p)| Some((grid, p.get(k)?.as_ref()?)));
            let planimetric = polygon.map(|(_, (p, _))| p.planimetric_area());
            let inclined = polygon.and_then(|(grid, (p, _))| p.inclined_area(grid));
            let volume = inclined.map(|a| a * r.thickness);
            let from_polygon = polygon.is_some_and(|(_, (_, from))| *from);
            ReleaseDerived {
                release: format!("release[{}]", k + 1),
                s_m: [r.s_start, r.s_end],
                thickness_m: r.thickness,
                thickness_from: if from_polygon {
                    "the polygon's thickness property".into()
                } else {
                    "release.thickness".into()
                },
                slice_area_m2: slice_area,
                slice_mass_kg_per_m: rho * slice_area,
                planimetric_area_m2: planimetric,
                inclined_area_m2: inclined,
                volume_m3: volume,
                mass_kg: volume.map(|v| rho * v),
                effective_width_m: volume.map(|v| v / slice_area),
            }
        })
        .collect()
}

/// The part of `profile` that `terrain.keep` = `keep` keeps, and the cut.
fn keep(
    profile: Profile,
    keep: Option<[Real; 2]>,
    src: Source,
) -> Result<(Profile, Option<TerrainCut>), ScenarioError> {
    let (whole_s0, whole_s1) = profile.s_range();
    match keep {
        Some([from, to]) => {
            if from < whole_s0 || to > whole_s1 {
                return Err(src.invalid(format!(
                    "terrain.keep = [{from}, {to}] m must lie within the profile's chainage, {whole_s0} m to {whole_s1} m"
                )));
            }
            let cut = TerrainCut {
                profile_m: [whole_s0, whole_s1],
                kept_m: [from, to],
            };
            Ok((profile.clipped(from, to), Some(cut)))
        }
        None => Ok((profile, None)),
    }
}

//! From a scenario to a ready solver: profile → walls → particles.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::schema::Scenario;
use super::{ScenarioError, release, structures};
use crate::math::{Real, Vec2, deg};
use crate::sph::eos::LinearEos;
use crate::sph::inflow::Inflow;
use crate::sph::particles::Particles;
use crate::sph::solver::{Domain, Solver};
use crate::sph::timestep::TimeStepLimits;
use crate::terrain::profile::Profile;
use crate::terrain::walls::{ConvexPolygon, WallOwner, Walls};

/// Name of the wall closing the profile's upstream end (`terrain.upstream_wall`).
pub const UPSTREAM_END_WALL: &str = "upstream end wall";
/// Name of the wall closing the profile's downstream end (`terrain.downstream_wall`).
pub const DOWNSTREAM_END_WALL: &str = "downstream end wall";

/// Derived numbers shown at the start of a run and kept in its summary.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DerivedNumerics {
    /// Smoothing length h (m).
    pub h_m: Real,
    /// Kernel support 2h (m).
    pub support_m: Real,
    /// Mass of a particle, ρ₀ Δx² (kg per m of width).
    pub particle_mass_kg_per_m: Real,
    /// Number of particles at the start.
    pub particles: usize,
    /// Time-step limits at the start (s): acoustic at rest, force under gravity, viscous at the
    /// rheology's largest viscosity.
    pub initial_time_step_limits_s: TimeStepLimits,
    /// Wall segments after clipping.
    pub wall_segments: usize,
    /// How the profile was made from a DEM and a path, when it was.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dem_profile: Option<DemProfile>,
    /// The inlet, when an inflow feeds the scene.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inflow: Option<InflowDerived>,
    /// The profile's cut, when `terrain.keep` keeps only part of it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub terrain_cut: Option<TerrainCut>,
}

/// The part of the profile kept by `terrain.keep`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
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

/// The inlet as built.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InflowDerived {
    /// Mass flow rate per metre of width, as built (kg/(s·m)).
    pub mass_rate_kg_per_s_m: Real,
    /// Stream depth at the inlet, normal to the bed: whole particle rows (m).
    pub depth_m: Real,
    /// Particle rows across the depth.
    pub rows: usize,
    /// Speed along the bed in the inlet buffer, q/(ρ₀ depth) (m/s).
    pub speed_m_s: Real,
    /// Chainage of the buffer's upstream edge (m).
    pub s_m: Real,
    /// Buffer length along the bed (m).
    pub buffer_length_m: Real,
    /// Chainage of the buffer's downstream edge, where injected particles become free (m).
    pub s_end_m: Real,
}

/// A profile made from a DEM and a path.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DemProfile {
    /// The DEM file.
    pub dem: String,
    /// The path file.
    pub path: String,
    /// Whether the path was flipped to run downhill.
    pub path_reversed: bool,
    /// Sampling spacing (m).
    pub spacing_m: Real,
    /// Samples taken.
    pub samples: usize,
    /// Segments after simplification.
    pub segments: usize,
    /// Simplification tolerance (m).
    pub simplify_tolerance_m: Real,
    /// Largest elevation difference the simplification made at a sample (m).
    pub simplify_max_error_m: Real,
}

/// A scene ready to run.
#[derive(Debug)]
pub struct Scene {
    /// The scenario with every default filled in.
    pub scenario: Scenario,
    /// Where the scenario came from.
    pub source: PathBuf,
    /// The solver, at t = 0.
    pub solver: Solver,
    /// Derived numerics.
    pub derived: DerivedNumerics,
    /// Highest point of the release (s, z) (m): the origin of the travel angle.
    pub release_top: (Real, Real),
}

impl Scene {
    /// Builds the scene of a validated scenario. `source` names it in messages.
    pub fn build(mut scenario: Scenario, source: &Path) -> Result<Self, ScenarioError> {
        let invalid = |message: String| ScenarioError::Invalid {
            path: source.to_path_buf(),
            message,
        };
        let terrain_err = |e| ScenarioError::Terrain {
            path: source.to_path_buf(),
            cause: e,
        };
        let t = &scenario.terrain;
        let mut dem_profile = None;
        // A periodic strip's walls run a kernel support and more beyond both ends, so that a
        // particle near an end sees the bed it would see in the middle.
        let period = match (&scenario.periodic, &t.points) {
            (Some(_), Some(p)) => Some((p[0][0], p[1][0] - p[0][0], p[0][1])),
            _ => None,
        };
        let mut path_samples: Vec<crate::terrain::extract::Sample> = Vec::new();
        let profile = if let Some((x0, length, z)) = period {
            let pad = 3.0 * scenario.numerics.h() * 2.0;
            let dx = scenario.numerics.dx;
            let columns = length / dx;
            if (columns - columns.round()).abs() > 1e-6 * columns
                || length < 3.0 * 2.0 * scenario.numerics.h()
            {
                return Err(invalid(format!(
                    "periodic: the strip's length {length} m must be a whole number of particle spacings (numerics.dx = {dx} m) and at least three kernel supports"
                )));
            }
            Profile::new(
                &[(x0 - pad, z), (x0 + length + pad, z)],
                "terrain.points (periodic strip)",
            )
            .map_err(terrain_err)?
        } else if let Some(points) = &t.points {
            let pts: Vec<(Real, Real)> = points.iter().map(|p| (p[0], p[1])).collect();
            Profile::new(&pts, "terrain.points").map_err(terrain_err)?
        } else if let Some(csv) = &t.csv {
            Profile::from_csv(csv).map_err(terrain_err)?
        } else if let (Some(dem), Some(path)) = (&t.dem, &t.path) {
            let grid = crate::terrain::read_dem(dem).map_err(terrain_err)?;
            let line = crate::terrain::path::read(path).map_err(terrain_err)?;
            let ex =
                crate::terrain::extract::extract(&grid, &line, t.spacing).map_err(terrain_err)?;
            path_samples = ex.samples.clone();
            let tolerance = t.simplify_tolerance.unwrap_or(0.1 * scenario.numerics.dx);
            let simple =
                crate::terrain::extract::simplify(&ex.profile().map_err(terrain_err)?, tolerance)
                    .map_err(terrain_err)?;
            dem_profile = Some(DemProfile {
                dem: dem.display().to_string(),
                path: path.display().to_string(),
                path_reversed: ex.reversed,
                spacing_m: ex.spacing,
                samples: ex.samples.len(),
                segments: simple.profile.segments(),
                simplify_tolerance_m: tolerance,
                simplify_max_error_m: simple.max_elevation_error,
            });
            simple.profile
        } else {
            return Err(invalid("terrain: no profile given".into()));
        };
        for (k, r) in scenario.releases.iter_mut().enumerate() {
            if let Some(file) = &r.polygon {
                let (a, b) = crate::terrain::release_area::s_range(file, &path_samples)
                    .map_err(terrain_err)?;
                let key = format!("release[{}]", k + 1);
                let spacing = path_samples.get(1).map_or(0.0, |p| p.s - path_samples[0].s);
                for (name, given, derived) in [("s_start", r.s_start, a), ("s_end", r.s_end, b)] {
                    if given.is_finite() && (given - derived).abs() > spacing {
                        return Err(invalid(format!(
                            "{key}.{name} = {given} m disagrees with the release polygon, which gives {derived} m"
                        )));
                    }
                }
                r.s_start = a;
                r.s_end = b;
            }
        }
        let (whole_s0, whole_s1) = profile.s_range();
        let (profile, cut) = match scenario.terrain.keep {
            Some([from, to]) => {
                if from < whole_s0 || to > whole_s1 {
                    return Err(invalid(format!(
                        "terrain.keep = [{from}, {to}] m must lie within the profile's chainage, {whole_s0} m to {whole_s1} m"
                    )));
                }
                let cut = TerrainCut {
                    profile_m: [whole_s0, whole_s1],
                    kept_m: [from, to],
                };
                (profile.clipped(from, to), Some(cut))
            }
            None => (profile, None),
        };
        let numerics = scenario.numerics.clone();
        let (dx, h) = (numerics.dx, numerics.h());
        let support = 2.0 * h;
        let (s0, s1) = profile.s_range();
        let z_lo = profile.z.iter().copied().fold(Real::INFINITY, Real::min);
        let mut z_hi = profile
            .z
            .iter()
            .copied()
            .fold(Real::NEG_INFINITY, Real::max);

        // Structures, then end walls.
        let mut polys: Vec<(WallOwner, ConvexPolygon)> = Vec::new();
        let mut footprints = Vec::new();
        for (k, st) in scenario.structures.iter_mut().enumerate() {
            let key = format!("structure[{}]", k + 1);
            let name = st
                .name
                .clone()
                .unwrap_or_else(|| format!("structure {}", k + 1));
            st.name = Some(name.clone());
            let crest = *st.crest_width.get_or_insert(2.0 * support);
            let friction = *st.friction.get_or_insert(scenario.bed.friction);
            let angle = deg(st.face_angle);
            let run = st.height / angle.tan();
            if st.s <= s0 || st.s + run + crest >= s1 {
                return Err(invalid(format!(
                    "{key}: a structure at s = {} m with footprint {:.4} m must stand inside the profile ({s0} m to {s1} m)",
                    st.s,
                    run + crest
                )));
            }
            let poly = structures::weir_polygon(
                &profile,
                st.s,
                st.height,
                crest,
                angle,
                st.height + 2.0 * support,
            );
            for v in &poly.vertices {
                z_hi = z_hi.max(v.y);
            }
            footprints.push((key, st.s, st.s + run + crest));
            polys.push((WallOwner { name, friction }, poly));
        }
        let end_thickness = 2.0 * support;
        let ends = [
            (true, scenario.terrain.upstream_wall, UPSTREAM_END_WALL),
            (false, scenario.terrain.downstream_wall, DOWNSTREAM_END_WALL),
        ];
        for (upstream, height, name) in ends {
            if let Some(height) = height {
                let poly = structures::end_wall_polygon(&profile, upstream, height, end_thickness);
                for v in &poly.vertices {
                    z_hi = z_hi.max(v.y);
                }
                polys.push((
                    WallOwner {
                        name: name.into(),
                        friction: scenario.bed.friction,
                    },
                    poly,
                ));
            }
        }
        let walls = Walls::build(&profile, scenario.bed.friction, &polys, support);

        // Release blocks.
        let rho0 = scenario.material.density;
        let eos = LinearEos {
            rho0,
            c: numerics.sound_speed,
            tension: numerics.tension,
        };
        let mut particles = Particles::default();
        let (s0, s1) = match period {
            Some((x0, length, _)) => (x0, x0 + length),
            None => (s0, s1),
        };
        for (k, r) in scenario.releases.iter().enumerate() {
            let key = format!("release[{}]", k + 1);
            if r.s_start < s0 || r.s_end > s1 {
                return Err(invalid(format!(
                    "{key}: the release from s = {} m to s = {} m lies outside the terrain, which runs from s = {s0} m to s = {s1} m",
                    r.s_start, r.s_end
                )));
            }
            for (skey, a, b) in &footprints {
                if r.s_start < *b && r.s_end > *a {
                    return Err(invalid(format!(
                        "{key}: the release from s = {} m to s = {} m overlaps {skey}, which occupies s = {a} m to {b:.4} m: a release cannot lie inside a wall",
                        r.s_start, r.s_end
                    )));
                }
            }
            if r.thickness < 0.5 * dx {
                return Err(invalid(format!(
                    "{key}.thickness = {} m is thinner than half a particle spacing (numerics.dx = {dx} m)",
                    r.thickness
                )));
            }
            let first = particles.len();
            release::fill_block(
                &profile,
                r.s_start,
                r.s_end,
                r.thickness,
                dx,
                &eos,
                numerics.gravity,
                &mut particles,
            );
            for i in first..particles.len() {
                let p = particles.x[i];
                if walls.inside_solid(p) || walls.signed_distance(p) < 0.25 * dx {
                    return Err(invalid(format!(
                        "{key}: the release block reaches into a wall at (s = {:.4} m, z = {:.4} m)",
                        p.x, p.y
                    )));
                }
                z_hi = z_hi.max(p.y);
            }
        }
        let inflow = scenario
            .inflow
            .as_mut()
            .map(|f| *f.s.get_or_insert(s0 + dx));
        let inflow = match (inflow, &scenario.inflow) {
            (Some(s_in), Some(f)) => {
                let rows = ((f.thickness / dx).round() as usize).max(1);
                let k = profile.segment_at(s_in);
                let (a, b) = (profile.vertex(k), profile.vertex(k + 1));
                let along = (b - a).normalize();
                let length = ((support / dx).ceil() + 1.0) * dx;
                let s_buffer_end = s_in + length * along.x;
                if s_in < s0 || s_buffer_end > b.x {
                    return Err(invalid(format!(
                        "inflow: the inlet buffer from s = {s_in} m to s = {s_buffer_end:.4} m must lie on one straight segment of the profile, which here runs from s = {} m to s = {} m",
                        a.x, b.x
                    )));
                }
                for (skey, fa, fb) in &footprints {
                    if s_in < *fb && s_buffer_end > *fa {
                        return Err(invalid(format!(
                            "inflow: the inlet buffer from s = {s_in} m to s = {s_buffer_end:.4} m overlaps {skey}, which occupies s = {fa} m to {fb:.4} m"
                        )));
                    }
                }
                let z = profile.z_at(s_in).unwrap_or(a.y);
                let inlet = Inflow::new(
                    Vec2::new(s_in, z),
                    along,
                    dx,
                    rows,
                    f.rate_per_width(),
                    support,
                    eos,
                    Vec2::new(0.0, -numerics.gravity),
                    f.until.unwrap_or(Real::INFINITY),
                );
                z_hi = z_hi.max(z + inlet.depth() + dx);
                Some(inlet)
            }
            _ => None,
        };
        // Each structure's probe: upstream of its zone of influence, clear of the inlet and of
        // the profile's start by a kernel support.
        let probe_floor = inflow
            .as_ref()
            .map_or(s0, |f| f.origin.x + f.length() * f.along.x)
            + support;
        for (k, st) in scenario.structures.iter_mut().enumerate() {
            let room = st.s - probe_floor;
            let d = match st.probe_distance {
                Some(d) if d > room => {
                    return Err(invalid(format!(
                        "structure[{}].probe_distance = {d} m puts the probe at s = {:.4} m, upstream of the first chainage a probe may use, {probe_floor:.4} m (a kernel support clear of the profile's start or the inlet)",
                        k + 1,
                        st.s - d
                    )));
                }
                Some(d) => d,
                None => (20.0 * st.height).min(room),
            };
            if d <= 0.0 {
                return Err(invalid(format!(
                    "structure[{}] at s = {} m leaves no room upstream for its probe (the first chainage a probe may use is {probe_floor:.4} m)",
                    k + 1,
                    st.s
                )));
            }
            st.probe_distance = Some(d);
        }
        let mut release_top = particles
            .x
            .iter()
            .fold((Real::NAN, Real::NEG_INFINITY), |acc, p| {
                if p.y > acc.1 { (p.x, p.y) } else { acc }
            });
        if let Some(f) = &inflow {
            let top = f.origin + f.normal * f.depth();
            if top.y > release_top.1 {
                release_top = (top.x, top.y);
            }
        }
        let relief = (z_hi - z_lo).max(support);
        let domain = Domain {
            x_min: s0,
            x_max: s1,
            z_min: z_lo - 50.0 * h,
            z_max: z_hi + relief + 50.0 * h,
        };
        let particle_mass = rho0 * dx * dx;
        let wall_segments = walls.segments.len();
        let numerics_gravity = numerics.gravity;
        let mut solver = Solver::new(
            numerics,
            scenario.guards.clone(),
            rho0,
            scenario.material.rheology.build(),
            walls,
            domain,
            particles,
        );
        if let Some(c) = scenario.channel.as_mut() {
            let angle = *c
                .wall_friction_angle
                .get_or_insert(match &scenario.material.rheology {
                    crate::sph::rheology::RheologyConfig::MohrCoulomb(m) => m.friction_angle,
                    crate::sph::rheology::RheologyConfig::MuI(m) => m.static_angle,
                    _ => 20.0,
                });
            solver.set_side_walls(c.width, deg(angle).tan());
        }
        if let (Some((x0, length, _)), Some(p)) = (period, &scenario.periodic) {
            solver.set_periodic(x0, length);
            let theta = deg(p.slope);
            solver.set_gravity(Vec2::new(theta.sin(), -theta.cos()) * numerics_gravity);
        }
        let inflow_derived = inflow.map(|f| {
            let d = InflowDerived {
                mass_rate_kg_per_s_m: f.mass_rate(),
                depth_m: f.depth(),
                rows: f.rows,
                speed_m_s: f.speed,
                s_m: f.origin.x,
                buffer_length_m: f.length(),
                s_end_m: f.origin.x + f.length() * f.along.x,
            };
            solver.set_inflow(f);
            d
        });
        let count = solver.particles().len();
        let derived = DerivedNumerics {
            h_m: h,
            support_m: support,
            particle_mass_kg_per_m: particle_mass,
            particles: count,
            initial_time_step_limits_s: solver.initial_limits(),
            wall_segments,
            dem_profile,
            inflow: inflow_derived,
            terrain_cut: cut,
        };
        Ok(Self {
            scenario,
            source: source.to_path_buf(),
            solver,
            derived,
            release_top,
        })
    }
}

//! The walls: the profile's bed, each structure and the end walls, as convex polygons on the
//! profile, clipped into wall segments.

use super::Source;
use crate::math::{Real, deg};
use crate::scenario::schema::Scenario;
use crate::scenario::{ScenarioError, structures};
use crate::terrain::profile::Profile;
use crate::terrain::walls::{ConvexPolygon, WallOwner, Walls};

/// Name of the wall closing the profile's upstream end (`terrain.upstream_wall`).
pub const UPSTREAM_END_WALL: &str = "upstream end wall";
/// Name of the wall closing the profile's downstream end (`terrain.downstream_wall`).
pub const DOWNSTREAM_END_WALL: &str = "downstream end wall";

/// The chainages a structure stands on, which no release or inlet may overlap.
pub(super) struct Footprint {
    /// The structure's key in messages (`structure[k]`).
    pub(super) key: String,
    /// Upstream end (m).
    pub(super) s_start: Real,
    /// Downstream end (m).
    pub(super) s_end: Real,
}

/// Each wall's owner and polygon.
type Polygons = Vec<(WallOwner, ConvexPolygon)>;

/// The walls of `scenario` on `profile`, with a kernel support `support` (m), and the
/// structures' footprints; raises `z_hi` to the top of every polygon. Fills in each
/// structure's name, crest width and friction when not given.
pub(super) fn build(
    scenario: &mut Scenario,
    profile: &Profile,
    support: Real,
    z_hi: &mut Real,
    src: Source,
) -> Result<(Walls, Vec<Footprint>), ScenarioError> {
    let (mut polys, footprints) = structure_polygons(scenario, profile, support, z_hi, src)?;
    end_walls(scenario, profile, support, z_hi, &mut polys);
    let walls = Walls::build(profile, scenario.bed.friction, &polys, support);
    Ok((walls, footprints))
}

/// Each structure's polygon and footprint.
fn structure_polygons(
    scenario: &mut Scenario,
    profile: &Profile,
    support: Real,
    z_hi: &mut Real,
    src: Source,
) -> Result<(Polygons, Vec<Footprint>), ScenarioError> {
    let (s0, s1) = profile.s_range();
    let mut polys = Vec::new();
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
            return Err(src.invalid(format!(
                "{key}: a structure at s = {} m with footprint {:.4} m must stand inside the profile ({s0} m to {s1} m)",
                st.s,
                run + crest
            )));
        }
        let poly = structures::weir_polygon(
            profile,
            st.s,
            st.height,
            crest,
            angle,
            st.height + 2.0 * support,
        );
        let (lo, hi) = poly
            .vertices
            .iter()
            .fold((s0, s1), |(lo, hi), v| (lo.min(v.x), hi.max(v.x)));
        super::size::check_structure_bins(&key, st.height, (lo, hi), support, src)?;
        for v in &poly.vertices {
            *z_hi = z_hi.max(v.y);
        }
        footprints.push(Footprint {
            key,
            s_start: st.s,
            s_end: st.s + run + crest,
        });
        polys.push((WallOwner { name, friction }, poly));
    }
    Ok((polys, footprints))
}

/// The end walls that `terrain.upstream_wall` and `terrain.downstream_wall` ask for, two kernel
/// supports thick, added to `polys`.
fn end_walls(
    scenario: &Scenario,
    profile: &Profile,
    support: Real,
    z_hi: &mut Real,
    polys: &mut Polygons,
) {
    let end_thickness = 2.0 * support;
    let ends = [
        (true, scenario.terrain.upstream_wall, UPSTREAM_END_WALL),
        (false, scenario.terrain.downstream_wall, DOWNSTREAM_END_WALL),
    ];
    for (upstream, height, name) in ends {
        if let Some(height) = height {
            let poly = structures::end_wall_polygon(profile, upstream, height, end_thickness);
            for v in &poly.vertices {
                *z_hi = z_hi.max(v.y);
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
}

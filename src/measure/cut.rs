//! Whether cutting the profile (`terrain.keep`) influenced a run.
//!
//! A scene keeps only the upstream length that influences its result when nothing that
//! happens at a cut end would have happened differently on the whole profile. Reading the run
//! after the fact, a cut has influenced it when:
//! - material left through a cut open end (at the kept start it would have flowed onto the
//!   terrain cut off; at the kept end the runout is cut there);
//! - an end wall standing at a cut end was loaded (the wall holds material the whole profile
//!   would have let go), except at the kept start of a scene fed by an inflow, whose inlet
//!   buffer rests against it by construction;
//! - a structure's dead zone reached within a kernel support of the kept start (of the inlet
//!   buffer's downstream end, when an inflow feeds the scene): its backwater is then held by
//!   the cut or disturbs the inlet that stands in for the flow from upstream.

use serde::{Deserialize, Serialize};

use super::dead_zone::DeadZone;
use super::impact::StructureLoad;
use crate::math::Real;
use crate::scenario::scene::{
    DOWNSTREAM_END_WALL as DOWNSTREAM_WALL, TerrainCut, UPSTREAM_END_WALL as UPSTREAM_WALL,
};

/// The check of a cut profile, for the summary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CutInfluence {
    /// Chainage range of the whole profile (m).
    pub profile_m: [Real; 2],
    /// Chainage range kept (m).
    pub kept_m: [Real; 2],
    /// Particles that left through the kept start, when the profile was cut there.
    pub outflow_at_kept_start: u64,
    /// Particles that left through the kept end, when the profile was cut there.
    pub outflow_at_kept_end: u64,
    /// Chainage a dead zone must stay downstream of (m): a kernel support below the kept
    /// start, or below the inlet buffer's downstream end when an inflow feeds the scene.
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub dead_zone_limit_m: Real,
    /// The most upstream chainage any structure's dead zone reached over the run (m); absent
    /// without a dead zone.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dead_zone_reach_m: Option<Real>,
    /// Whether any sign of influence was found.
    pub influenced: bool,
    /// Each sign found, in words; empty when the cut left no trace.
    pub signs: Vec<String>,
}

/// What the check reads off a run.
pub struct CutRun<'a> {
    /// The cut.
    pub cut: TerrainCut,
    /// Kernel support 2h (m).
    pub support: Real,
    /// Downstream end of the inlet buffer (m), when an inflow feeds the scene.
    pub inlet_end: Option<Real>,
    /// Particles that left through the upstream and the downstream end.
    pub outflow: (u64, u64),
    /// The loads at each output time (structures, then end walls by name).
    pub loads: &'a [(Real, Vec<StructureLoad>)],
    /// Each structure's dead zone at each output time.
    pub dead_zones: &'a [Vec<DeadZone>],
}

/// Checks a run on a cut profile for the signs listed in the module doc.
pub fn cut_influence(run: &CutRun) -> CutInfluence {
    let cut = run.cut;
    let [from, to] = cut.kept_m;
    let mut signs = Vec::new();
    let (up, down) = (cut.cuts_upstream(), cut.cuts_downstream());
    let outflow_at_kept_start = if up { run.outflow.0 } else { 0 };
    let outflow_at_kept_end = if down { run.outflow.1 } else { 0 };
    if outflow_at_kept_start > 0 {
        signs.push(format!(
            "{outflow_at_kept_start} particles left through the kept start s = {from} m: on the whole profile they would have flowed on upstream; keep more of the profile above it"
        ));
    }
    if outflow_at_kept_end > 0 {
        signs.push(format!(
            "{outflow_at_kept_end} particles left through the kept end s = {to} m: the runout is cut there; keep more of the profile below it"
        ));
    }
    let first_load = |name: &str| {
        run.loads.iter().find_map(|(t, loads)| {
            loads
                .iter()
                .find(|l| l.name == name && l.particles > 0)
                .map(|_| *t)
        })
    };
    if up
        && run.inlet_end.is_none()
        && let Some(t) = first_load(UPSTREAM_WALL)
    {
        signs.push(format!(
            "the upstream end wall at the kept start s = {from} m holds material from t = {t} s: on the whole profile it would have flowed on upstream"
        ));
    }
    if down && let Some(t) = first_load(DOWNSTREAM_WALL) {
        signs.push(format!(
            "the downstream end wall at the kept end s = {to} m holds material from t = {t} s: on the whole profile it would have flowed on"
        ));
    }
    let boundary = run.inlet_end.unwrap_or(from);
    let dead_zone_limit_m = boundary + run.support;
    let reach = run
        .dead_zones
        .iter()
        .flatten()
        .filter(|d| d.length > 0.0)
        .map(|d| d.s_upstream)
        .fold(None, |acc: Option<Real>, s| {
            Some(acc.map_or(s, |a| a.min(s)))
        });
    if up
        && let Some(s) = reach
        && s < dead_zone_limit_m
    {
        let what = if run.inlet_end.is_some() {
            "the inlet buffer's downstream end"
        } else {
            "the kept start"
        };
        signs.push(format!(
            "a dead zone reached s = {s:.4} m, within a kernel support of {what} (s = {boundary:.4} m): its backwater is held by the cut; keep more of the profile above the structure"
        ));
    }
    CutInfluence {
        profile_m: cut.profile_m,
        kept_m: cut.kept_m,
        outflow_at_kept_start,
        outflow_at_kept_end,
        dead_zone_limit_m,
        dead_zone_reach_m: reach,
        influenced: !signs.is_empty(),
        signs,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec2;

    fn cut(from: Real, to: Real) -> TerrainCut {
        TerrainCut {
            profile_m: [0.0, 2.0],
            kept_m: [from, to],
        }
    }

    fn zone(s_upstream: Real, length: Real) -> DeadZone {
        DeadZone {
            length,
            s_upstream,
            height: 0.01,
            mass: 1.0,
        }
    }

    fn load(name: &str, particles: usize) -> StructureLoad {
        StructureLoad {
            owner: 2,
            name: name.into(),
            force: Vec2::zeros(),
            normal_force: 0.0,
            particles,
            pressure_profile: Vec::new(),
            max_pressure: 0.0,
        }
    }

    #[test]
    fn a_dead_zone_reaching_the_inlet_is_a_sign_and_one_clear_of_it_is_not() {
        let support = 0.006;
        // The inlet buffer ends at 1.02 m: a dead zone may reach up to 1.026 m.
        let clear = [
            vec![zone(1.50, 0.0)],
            vec![zone(1.40, 0.1)],
            vec![zone(1.03, 0.47)],
        ];
        let run = |zones: &[Vec<DeadZone>]| {
            cut_influence(&CutRun {
                cut: cut(1.0, 2.0),
                support,
                inlet_end: Some(1.02),
                outflow: (0, 0),
                loads: &[],
                dead_zones: zones,
            })
        };
        let ok = run(&clear);
        assert!(!ok.influenced, "{:?}", ok.signs);
        assert_eq!(ok.dead_zone_reach_m, Some(1.03));
        assert!((ok.dead_zone_limit_m - 1.026).abs() < 1e-12);
        let reached = [vec![zone(1.40, 0.1)], vec![zone(1.025, 0.475)]];
        let bad = run(&reached);
        assert!(bad.influenced);
        assert!(bad.signs[0].contains("inlet buffer"), "{:?}", bad.signs);
        // A dead zone of length zero is no dead zone, wherever its face is.
        let none = run(&[vec![zone(1.0, 0.0)]]);
        assert!(!none.influenced && none.dead_zone_reach_m.is_none());
    }

    #[test]
    fn outflow_and_end_wall_loads_count_only_at_a_cut_end() {
        let loads = vec![(0.5, vec![load(UPSTREAM_WALL, 3), load(DOWNSTREAM_WALL, 0)])];
        let run = |cut: TerrainCut, inlet_end: Option<Real>, outflow: (u64, u64)| {
            cut_influence(&CutRun {
                cut,
                support: 0.006,
                inlet_end,
                outflow,
                loads: &loads,
                dead_zones: &[],
            })
        };
        // Cut at both ends: the upstream outflow and the loaded upstream wall are signs.
        let both = run(cut(0.5, 1.5), None, (4, 0));
        assert_eq!(both.outflow_at_kept_start, 4);
        assert_eq!(both.signs.len(), 2, "{:?}", both.signs);
        // The whole profile's own ends are no cut: nothing there is a sign.
        let whole = run(cut(0.0, 2.0), None, (4, 7));
        assert!(!whole.influenced, "{:?}", whole.signs);
        assert_eq!(
            (whole.outflow_at_kept_start, whole.outflow_at_kept_end),
            (0, 0)
        );
        // An inlet buffer rests against the upstream wall by construction.
        let fed = run(cut(0.5, 2.0), Some(0.52), (0, 0));
        assert!(!fed.influenced, "{:?}", fed.signs);
        // Outflow through a cut kept end truncates the runout.
        let short = run(cut(0.0, 1.5), None, (0, 2));
        assert!(short.influenced && short.signs[0].contains("runout"));
    }
}

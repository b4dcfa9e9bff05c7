//! What a scene must be, beyond its schema, for its results to mean what they say: each an
//! error naming the key, or a named warning kept in the derived numerics (printed at the start
//! of a run, in `summary.json` and in the report). Nothing here is silently rounded.

use super::inflow::inlet_rows;
use super::{InflowDerived, Source};
use crate::math::Real;
use crate::scenario::ScenarioError;
use crate::scenario::release::block_size;
use crate::scenario::schema::Scenario;
use crate::terrain::profile::Profile;

/// Fewest particles through a release's depth: with one, the kernel sees no depth at all and a
/// scene of one or two particles has no front to measure.
const MIN_LAYERS: Real = 2.0;

/// Below this many particles through a release's depth the run is made but named unresolved:
/// the convergence studies (docs/validation.md) resolve a depth with about ten.
const RESOLVED_LAYERS: Real = 5.0;

/// The inlet's depth is whole particle rows; a thickness carried by rows more than this
/// fraction off changes the inlet speed q/(ρ depth) by as much, and is named.
const ROW_ROUNDING: Real = 0.1;

/// Errors in the release blocks, the stations and the inlet's rows; the warnings of what is
/// admissible but unresolved.
pub(super) fn check_placement(
    scenario: &Scenario,
    profile: &Profile,
    range: (Real, Real),
    src: Source,
) -> Result<Vec<String>, ScenarioError> {
    let dx = scenario.slice_numerics().map_err(|m| src.invalid(m))?.dx;
    let mut warnings = Vec::new();
    for (k, r) in scenario.releases.iter().enumerate() {
        let key = format!("release[{}]", k + 1);
        let (_, layers) = block_size(profile, r.s_start, r.s_end, r.thickness, dx);
        if layers < MIN_LAYERS {
            return Err(src.invalid(format!(
                "{key}.thickness = {} m is one particle through the depth at numerics.dx = {dx} m; SPH needs at least {MIN_LAYERS} (numerics.dx ≤ {:.4} m)",
                r.thickness,
                r.thickness / MIN_LAYERS
            )));
        }
        if layers < RESOLVED_LAYERS {
            warnings.push(format!(
                "{key}: {layers} particles through the {} m depth at numerics.dx = {dx} m; depths, speeds and loads are unresolved below about {RESOLVED_LAYERS} (numerics.dx ≤ {:.4} m)",
                r.thickness,
                r.thickness / RESOLVED_LAYERS
            ));
        }
        for (j, q) in scenario.releases.iter().enumerate().skip(k + 1) {
            if r.s_start < q.s_end && q.s_start < r.s_end {
                return Err(src.invalid(format!(
                    "{key} (s = {} m to {} m) and release[{}] (s = {} m to {} m) overlap: their mass would be counted twice; give each part of the path to one release",
                    r.s_start,
                    r.s_end,
                    j + 1,
                    q.s_start,
                    q.s_end
                )));
            }
        }
    }
    let (s0, s1) = range;
    for (k, st) in scenario.stations.iter().enumerate() {
        if !(s0..=s1).contains(&st.s) {
            return Err(src.invalid(format!(
                "station[{}].s = {} m lies outside the terrain, which runs from s = {s0} m to s = {s1} m",
                k + 1,
                st.s
            )));
        }
    }
    if let Some(f) = scenario.inflow.as_ref().filter(|f| f.hydrograph.is_none()) {
        let rows = inlet_rows(f.thickness, dx) as Real;
        let carried = rows * dx;
        if carried > 2.0 * f.thickness {
            return Err(src.invalid(format!(
                "inflow.thickness = {} m is thinner than half a particle row (numerics.dx = {dx} m): the inlet would carry it as one row {carried} m deep and its speed would fall {:.1}-fold",
                f.thickness,
                carried / f.thickness
            )));
        }
        if (carried / f.thickness - 1.0).abs() > ROW_ROUNDING {
            warnings.push(format!(
                "inflow.thickness = {} m is carried as {rows} rows, {carried:.4} m deep, at numerics.dx = {dx} m: the inlet speed is {:.0} % of what the thickness gives",
                f.thickness,
                100.0 * f.thickness / carried
            ));
        }
    }
    Ok(warnings)
}

/// The inlet's speed against the sound speed: weakly compressible SPH holds density within
/// about (|u|/c)², so c must be well above |u| (about 10 |u| by the usual rule).
pub(super) fn check_inlet_speed(
    scenario: &Scenario,
    inflow: Option<&InflowDerived>,
    src: Source,
) -> Result<Vec<String>, ScenarioError> {
    let Some(f) = inflow else {
        return Ok(Vec::new());
    };
    let c = scenario
        .slice_numerics()
        .map_err(|m| src.invalid(m))?
        .sound_speed;
    let mach = f.speed_m_s / c;
    if mach >= 1.0 {
        return Err(src.invalid(format!(
            "the inlet speed q/(ρ depth) = {:.3} m/s is beyond numerics.sound_speed = {c} m/s; raise the sound speed to about 10 times the inlet speed ({:.1} m/s)",
            f.speed_m_s,
            10.0 * f.speed_m_s
        )));
    }
    Ok(if mach > 0.3 {
        vec![format!(
            "the inlet speed {:.3} m/s is {:.0} % of numerics.sound_speed = {c} m/s: densities err by about (|u|/c)² = {:.0} %; about 10 times the inlet speed ({:.1} m/s) is the usual rule",
            f.speed_m_s,
            100.0 * mach,
            100.0 * mach * mach,
            10.0 * f.speed_m_s
        )]
    } else {
        Vec::new()
    })
}

//! `summary.json`'s numbers, from the solver and the measurements at the end of a run.

use std::path::Path;

use super::observers::Observers;
use super::stop::StopReason;
use crate::math::Real;
use crate::measure::cut::{CutInfluence, CutRun, cut_influence};
use crate::measure::runout::{PressureRunout, Runout};
use crate::output::resolved::InputFile;
use crate::output::summary::{
    Guards, MapPoint, MapPoints, MassBalance, ParticleCounts, RunInfo, Summary,
};
use crate::scenario::scene::DerivedNumerics;
use crate::scenario::{Override, Scenario};
use crate::sph::{Solver, SolverError};
use crate::terrain::map::MapPath;

/// A finished (or stopped) run, as the summary reads it.
pub(super) struct Ending<'a> {
    pub scenario: &'a Scenario,
    pub source: &'a Path,
    /// The keys set on the command line.
    pub overrides: &'a [Override],
    /// SHA-256 of `scenario.resolved.toml` (hex).
    pub scenario_sha256: &'a str,
    /// The input files, as the resolved scenario lists them.
    pub inputs: &'a [InputFile],
    pub solver: &'a Solver,
    pub derived: DerivedNumerics,
    /// Highest point of the release (s, z) (m).
    pub release_top: (Real, Real),
    /// The path in map coordinates, when the terrain has them.
    pub map: Option<&'a MapPath>,
    pub stop_reason: StopReason,
    pub failure: Option<&'a SolverError>,
    /// Released mass (kg/m).
    pub initial_mass: Real,
    pub observers: &'a Observers,
    pub run: RunInfo,
}

/// The summary of a run.
pub(super) fn summary(end: Ending) -> Summary {
    let Ending {
        scenario, solver, ..
    } = end;
    let last = end.observers.records.last().copied().unwrap_or_default();
    let tracker = &end.observers.tracker;
    let runout = runout(&end);
    Summary {
        talus_version: env!("CARGO_PKG_VERSION").into(),
        scenario: end.source.display().to_string(),
        overrides: end.overrides.iter().map(|o| o.to_string()).collect(),
        scenario_sha256: end.scenario_sha256.to_string(),
        inputs: end.inputs.to_vec(),
        title: scenario.title.clone(),
        status: end.stop_reason.status(),
        stop_reason: end.stop_reason.to_string(),
        // A guard's stop is an error: the solver's, or the run's own dilation guard.
        error: end.failure.map(|e| e.to_string()).or_else(|| {
            (end.stop_reason.status() == crate::output::summary::Status::Failed)
                .then(|| end.stop_reason.to_string())
        }),
        steps: solver.steps(),
        end_time_s: solver.time(),
        particles: particle_counts(solver),
        mass_balance: mass_balance(solver, end.initial_mass),
        runout: runout.clone(),
        max_speed_m_s: tracker.max_speed,
        max_speed_time_s: tracker.max_speed_time,
        structures: end
            .observers
            .structures
            .summaries(end.initial_mass + solver.counts().injected_mass),
        terrain_cut: terrain_cut(solver, &end.derived, end.observers),
        guards: Guards {
            wall_guard: last.wall_guard,
            escaped: solver.counts().escaped,
            viscosity_capped_particle_steps: solver.counts().viscosity_capped,
            viscosity_cap_last_pa_s: Some(solver.viscosity_cap_last())
                .filter(|nu| nu.is_finite())
                .map(|nu| nu * scenario.material.density),
            dilation: dilation(&scenario.guards, &end.observers.records),
        },
        map: end.map.map(|m| map_points(&end, &runout, m)),
        derived: end.derived,
        run: end.run,
    }
}

/// The runout, with the pressure runout at each of `output.pressure_thresholds_kpa`.
fn runout(end: &Ending) -> Runout {
    let profile = end.solver.walls().profile();
    let envelopes = &end.observers.envelopes;
    let mut runout = end.observers.tracker.result(profile, end.release_top);
    runout.pressure_runouts = end
        .scenario
        .output
        .pressure_thresholds_kpa
        .iter()
        .map(|&p| PressureRunout::of(envelopes, p, profile, end.release_top))
        .collect();
    runout
}

/// The run's points on the map: the runout, the release top, each pressure runout reached and
/// each structure's face; a point whose chainage is off the map (no runout in a run that ended
/// at once) is left out.
fn map_points(end: &Ending, runout: &Runout, map: &MapPath) -> MapPoints {
    let profile = end.solver.walls().profile();
    let mut named: Vec<(&str, String, Real)> = vec![
        ("runout", "runout".into(), runout.runout_s_m),
        ("release_top", "release top".into(), end.release_top.0),
    ];
    for p in &runout.pressure_runouts {
        named.push((
            "pressure_runout",
            format!("{} kPa", p.threshold_kpa),
            p.runout_s_m,
        ));
    }
    for (k, st) in end.scenario.structures.iter().enumerate() {
        let name = st
            .name
            .clone()
            .unwrap_or_else(|| format!("structure {}", k + 1));
        named.push(("structure", name, st.s));
    }
    on_map(map, named, profile)
}

/// The points `named` (kind, name, chainage) on `map`, with the ground of `profile`; a point
/// off the map is left out.
pub(super) fn on_map(
    map: &MapPath,
    named: Vec<(&str, String, Real)>,
    profile: &crate::terrain::profile::Profile,
) -> MapPoints {
    let points = named
        .into_iter()
        .filter_map(|(kind, name, s)| {
            let (x, y) = map.at(s)?;
            Some(MapPoint {
                kind: kind.into(),
                name,
                s_m: s,
                x_m: x,
                y_m: y,
                z_m: profile.z_at(s).unwrap_or(Real::NAN),
            })
        })
        .collect();
    MapPoints {
        epsg: map.epsg,
        points,
    }
}

fn particle_counts(solver: &Solver) -> ParticleCounts {
    let counts = solver.counts();
    ParticleCounts {
        initial: solver.initial_count(),
        final_: solver.particles().len() as u64,
        outflow_downstream: counts.outflow_downstream,
        outflow_upstream: counts.outflow_upstream,
        escaped: counts.escaped,
    }
}

/// The mass balance against the released mass `initial` (kg/m).
fn mass_balance(solver: &Solver, initial: Real) -> MassBalance {
    let counts = solver.counts();
    let in_domain = solver.particles().total_mass();
    MassBalance {
        initial_kg_per_m: initial,
        injected_kg_per_m: counts.injected_mass,
        in_domain_kg_per_m: in_domain,
        outflow_kg_per_m: counts.outflow_mass,
        escaped_kg_per_m: counts.escaped_mass,
        relative_error: (in_domain + counts.outflow_mass + counts.escaped_mass
            - initial
            - counts.injected_mass)
            / (initial + counts.injected_mass),
    }
}

/// Whether `terrain.keep`'s cut influenced the run, when it cut the profile.
fn terrain_cut(
    solver: &Solver,
    derived: &DerivedNumerics,
    observers: &Observers,
) -> Option<CutInfluence> {
    let counts = solver.counts();
    derived.terrain_cut.map(|cut| {
        cut_influence(&CutRun {
            cut,
            support: derived.support_m,
            inlet_end: derived.inflow.as_ref().map(|f| f.s_end_m),
            outflow: (counts.outflow_upstream, counts.outflow_downstream),
            loads: &observers.structures.history.loads,
            dead_zones: &observers.structures.history.dead_zones,
        })
    })
}

/// The run's machine-dependent figures.
pub(super) fn run_info(wall_time: Real, threads: usize, tally: &super::Tally) -> RunInfo {
    let (particle_steps, peak) = (tally.particle_steps, tally.peak);
    RunInfo {
        resumes: tally.resumes,
        wall_time_s: wall_time,
        threads,
        particle_steps,
        particle_steps_per_s: particle_steps as Real / wall_time.max(1e-9),
        peak_solver_bytes: peak.bytes,
        bytes_per_particle: peak.bytes as Real / peak.particles.max(1) as Real,
    }
}

/// What the dilation guard found in `records`, by the scenario's `guards`.
fn dilation(
    guards: &crate::sph::GuardLimits,
    records: &[crate::measure::FlowRecord],
) -> Option<crate::output::summary::Dilation> {
    if guards.dilation == crate::sph::params::DilationGuard::Off {
        return None;
    }
    let over = |r: &&crate::measure::FlowRecord| r.dilated_fraction > guards.max_dilated_fraction;
    let first = records.iter().find(over)?;
    let worst = records.iter().filter(over).fold(first, |w, r| {
        if r.dilated_fraction > w.dilated_fraction {
            r
        } else {
            w
        }
    });
    Some(crate::output::summary::Dilation {
        min_fill: guards.min_fill,
        max_dilated_fraction: guards.max_dilated_fraction,
        first_time_s: first.time,
        first_fraction: first.dilated_fraction,
        first_from_s_m: first.dilated_from_s,
        first_to_s_m: first.dilated_to_s,
        first_median_fill: first.interior_fill,
        largest_fraction: worst.dilated_fraction,
        largest_time_s: worst.time,
    })
}

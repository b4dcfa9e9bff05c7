//! Runs a depth-averaged scene from release to end and writes its run directory, in the
//! slice's layout where the files mean the same:
//!
//! - `scenario.resolved.toml`: the scenario with every default filled in;
//! - `timeseries.csv`: one row per output interval (the model's own columns);
//! - `hydrographs.csv`: depth, speed, discharge and pressure at each station, per output time;
//! - `snapshots/column_NNNNN.csv`: the particles, every `output.snapshot_every` rows;
//! - `envelopes.csv` and, on a map, `along_path.geojson`: largest depth, speed and ρū² along
//!   the path, written at the end;
//! - `summary.json`: headline numbers, written at the end, also when the run stops early.
//!
//! The model knows nothing of files: the loop steps it from one output time to the next and
//! the measurements read it.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use super::{RunError, RunOptions, in_pool};
use crate::depth_averaged::DepthAveraged;
use crate::math::Real;
use crate::measure::depth_averaged::{DepthAveragedRecord, EnvelopeSampler, flow_at};
use crate::measure::envelope::Envelopes;
use crate::measure::runout::{PressureRunout, Runout};
use crate::output::depth_averaged::{
    self as files, DepthAveragedRunInfo, DepthAveragedSummary, MODEL, StationPeaks,
};
use crate::output::resolved::Origin;
use crate::output::summary::{MapPoints, MassBalance, Status};
use crate::output::table::TableWriter;
use crate::output::{OutputError, Tables, along_path, envelopes};
use crate::scenario::scene::DepthAveragedScene;
use crate::terrain::map::MapPath;
use crate::terrain::profile::Profile;

/// A finished (or stopped) depth-averaged run.
#[derive(Debug)]
pub struct DepthAveragedOutcome {
    /// What was written to `summary.json`.
    pub summary: DepthAveragedSummary,
    /// The time series, as written.
    pub records: Vec<DepthAveragedRecord>,
    /// The model at the end.
    pub model: DepthAveraged,
}

/// Runs the depth-averaged `scene` into `options.out_dir`, calling `progress(t, t_end)` now
/// and then. A checkpoint is not written: a run of this model takes seconds to minutes.
pub fn run_depth_averaged(
    scene: DepthAveragedScene,
    options: &RunOptions,
    progress: &mut (dyn FnMut(Real, Real) + Send),
) -> Result<DepthAveragedOutcome, RunError> {
    in_pool(options.threads, |threads| {
        run_in_pool(scene, options, threads, progress)
    })
}

/// A station's place and what it has seen.
struct StationTrack {
    name: String,
    s: Real,
    xi: Real,
    peaks: StationPeaks,
}

fn run_in_pool(
    scene: DepthAveragedScene,
    options: &RunOptions,
    threads: usize,
    progress: &mut (dyn FnMut(Real, Real) + Send),
) -> Result<DepthAveragedOutcome, RunError> {
    let began = Instant::now();
    let DepthAveragedScene {
        scenario,
        source,
        overrides,
        inputs,
        mut model,
        profile,
        derived,
        release_top,
        map,
    } = scene;
    let dir = options.out_dir.as_path();
    let origin = Origin {
        source: &source,
        overrides: &overrides,
        inputs: &inputs,
    };
    let resolved = super::directory::claim_resolved(dir, &scenario, origin, options.force)?;
    let Some(config) = scenario.depth_averaged.clone() else {
        return Err(RunError::Scenario(
            crate::scenario::ScenarioError::Invalid {
                path: source.clone(),
                message: "depth_averaged: the table is required".into(),
            },
        ));
    };
    let rho = scenario.material.density;
    let g = config.gravity;
    let front_depth = derived.front_depth_m;
    let tables = Tables::new(dir);
    let mut series = TableWriter::create(
        &tables,
        crate::output::timeseries::FILE,
        "talus time series of the depth-averaged model, one row per output time",
        &[],
        &files::timeseries_columns(front_depth),
    )?;
    let mut hydrographs = if scenario.stations.is_empty() {
        None
    } else {
        Some(files::hydrographs(&tables, rho)?)
    };
    let bed = model.bed().clone();
    let mut stations: Vec<StationTrack> = scenario
        .stations
        .iter()
        .enumerate()
        .map(|(k, st)| {
            let name = st
                .name
                .clone()
                .unwrap_or_else(|| format!("station {}", k + 1));
            StationTrack {
                peaks: StationPeaks {
                    name: name.clone(),
                    s_m: st.s,
                    arrival_time_s: Real::NAN,
                    peak_depth_m: 0.0,
                    peak_speed_m_s: 0.0,
                    peak_discharge_m2_s: 0.0,
                    peak_pressure_kpa: 0.0,
                },
                name,
                s: st.s,
                xi: bed.xi_at_s(st.s),
            }
        })
        .collect();
    // The flow at the stations, in ascending arc length, and back to the stations' order.
    let mut by_xi: Vec<usize> = (0..stations.len()).collect();
    by_xi.sort_by(|&a, &b| stations[a].xi.total_cmp(&stations[b].xi));
    let station_xi: Vec<Real> = by_xi.iter().map(|&k| stations[k].xi).collect();
    let mut envelopes = Envelopes::over(profile.s_range(), config.dx, rho);
    let sampler = EnvelopeSampler::new(&envelopes, &model, front_depth);
    let snapshots_dir = dir.join("snapshots");
    let snapshot_every = scenario.output.snapshot_every;
    if snapshot_every > 0 {
        std::fs::create_dir_all(&snapshots_dir).map_err(OutputError::at(&snapshots_dir))?;
    }
    let mut snapshot_count = 0u32;
    let mut write_snapshot = |model: &DepthAveraged| -> Result<(), OutputError> {
        let path = snapshots_dir.join(format!("column_{snapshot_count:05}.csv"));
        snapshot_count += 1;
        files::write_column(&path, model, rho)
    };
    let mut records = Vec::new();
    let mut observe = |model: &DepthAveraged,
                       records: &mut Vec<DepthAveragedRecord>,
                       envelopes: &mut Envelopes,
                       stations: &mut [StationTrack]|
     -> Result<(), OutputError> {
        let r = DepthAveragedRecord::of(model, rho, g, front_depth);
        series.append(&files::timeseries_row(&r))?;
        records.push(r);
        sampler.observe(envelopes, model);
        if let Some(h) = hydrographs.as_mut() {
            let flows = flow_at(model, &station_xi, rho);
            for (f, &k) in flows.iter().zip(&by_xi) {
                let st = &mut stations[k];
                let q = f.depth * f.speed;
                let p = rho * f.speed * f.speed / 1e3;
                h.append(&[
                    st.name.clone(),
                    st.s.to_string(),
                    model.time().to_string(),
                    f.depth.to_string(),
                    f.speed.to_string(),
                    q.to_string(),
                    (rho * q).to_string(),
                    p.to_string(),
                ])?;
                let pk = &mut st.peaks;
                if f.depth >= front_depth && pk.arrival_time_s.is_nan() {
                    pk.arrival_time_s = model.time();
                }
                pk.peak_depth_m = pk.peak_depth_m.max(f.depth);
                pk.peak_speed_m_s = pk.peak_speed_m_s.max(f.speed.abs());
                pk.peak_discharge_m2_s = pk.peak_discharge_m2_s.max(q.abs());
                pk.peak_pressure_kpa = pk.peak_pressure_kpa.max(p);
            }
        }
        Ok(())
    };
    let initial_mass = model.mass();
    observe(&model, &mut records, &mut envelopes, &mut stations)?;
    if snapshot_every > 0 {
        write_snapshot(&model)?;
    }
    let (t_end, interval) = (scenario.end.time, scenario.output.interval);
    let interrupt = options.interrupt.as_deref();
    let max_steps = scenario.guards.max_steps;
    let mut rows = 0u64;
    let mut particle_steps = 0u64;
    let mut lift_off = 0u64;
    let mut pending_snapshot = false;
    let (status, stop_reason, error) = loop {
        let last = records.last().copied();
        if let Some(r) = last {
            if r.time >= t_end - 1e-12 * t_end.max(1.0) {
                break (
                    Status::Completed,
                    format!("end time {t_end} s reached"),
                    None,
                );
            }
            if r.particles == 0 {
                break (
                    Status::Completed,
                    "no material left on the bed".into(),
                    None,
                );
            }
            if let Some(v) = scenario.end.rest_speed
                && rows > 0
                && r.time >= scenario.end.min_time
                && model.column().u.iter().all(|u| u.abs() < v)
            {
                break (
                    Status::Completed,
                    format!("at rest: every particle slower than {v} m/s (end.rest_speed)"),
                    None,
                );
            }
        }
        if asked(interrupt) {
            break (
                Status::Interrupted,
                "interrupted (SIGINT or SIGTERM)".into(),
                None,
            );
        }
        let target = ((rows + 1) as Real * interval).min(t_end);
        let mut since = 0u32;
        let mut failure = None;
        while model.time() < target - 1e-12 * target.max(1.0) {
            particle_steps += model.column().len() as u64;
            let step = model.step(target - model.time());
            lift_off += step.lift_off as u64;
            if let Some(why) = broken(&model) {
                failure = Some(why);
                break;
            }
            if model.steps() >= max_steps {
                failure = Some(format!(
                    "{} steps, guards.max_steps, before t = {t_end} s",
                    model.steps()
                ));
                break;
            }
            since += 1;
            if since == 64 {
                progress(model.time(), t_end);
                since = 0;
            }
            if asked(interrupt) {
                break;
            }
        }
        progress(model.time(), t_end);
        rows += 1;
        observe(&model, &mut records, &mut envelopes, &mut stations)?;
        pending_snapshot = true;
        if snapshot_every > 0 && (failure.is_some() || rows.is_multiple_of(snapshot_every as u64)) {
            write_snapshot(&model)?;
            pending_snapshot = false;
        }
        if let Some(why) = failure {
            break (Status::Failed, "a guard stopped the run".into(), Some(why));
        }
    };
    if snapshot_every > 0 && pending_snapshot {
        write_snapshot(&model)?;
    }
    let wall = began.elapsed().as_secs_f64();
    let runout = runout_of(
        &records,
        &envelopes,
        &scenario.output.pressure_thresholds_kpa,
        &profile,
        release_top,
        front_depth,
    );
    let (max_speed, max_speed_time) = records
        .iter()
        .map(|r| (r.max_speed, r.time))
        .fold((0.0, 0.0), |best, r| if r.0 > best.0 { r } else { best });
    let in_domain = model.mass();
    let outflow = model.outflow_mass();
    let map_points = map.as_ref().map(|m| map_points(m, &runout, &profile));
    let summary = DepthAveragedSummary {
        talus_version: env!("CARGO_PKG_VERSION").to_string(),
        model: MODEL.into(),
        scenario: source.display().to_string(),
        overrides: overrides.iter().map(|o| o.to_string()).collect(),
        scenario_sha256: resolved.sha256.clone(),
        inputs: resolved.inputs.clone(),
        title: scenario.title.clone(),
        status,
        stop_reason,
        error,
        steps: model.steps(),
        end_time_s: model.time(),
        particles: model.column().len() as u64,
        mass_balance: MassBalance {
            initial_kg_per_m: initial_mass,
            injected_kg_per_m: 0.0,
            in_domain_kg_per_m: in_domain,
            outflow_kg_per_m: outflow,
            escaped_kg_per_m: 0.0,
            relative_error: (in_domain + outflow - initial_mass) / initial_mass,
        },
        runout,
        max_speed_m_s: max_speed,
        max_speed_time_s: max_speed_time,
        lift_off_particle_steps: lift_off,
        stations: stations.into_iter().map(|s| s.peaks).collect(),
        derived,
        run: DepthAveragedRunInfo {
            wall_time_s: wall,
            threads,
            particle_steps,
            particle_steps_per_s: particle_steps as Real / wall.max(1e-9),
        },
        map: map_points,
    };
    let definitions = envelopes::Definitions {
        source: format!(
            "of the depth-averaged model over the whole run, at every output time, at the bin centres; a bin shallower than {front_depth} m (depth_averaged.front_depth) counts as empty"
        ),
        mean_speed: "largest depth-averaged speed seen at the bin centre, sum m_j u_j W / sum m_j W of the kernel sums (m/s); 0 where no material passed".into(),
        speed: "the same as max_mean_speed_m_s: the depth-averaged model has one speed through the depth (m/s)".into(),
        depth: "largest flow depth normal to the bed at the bin centre, the kernel sum of the particles' volumes (m); 0 where no material passed".into(),
    };
    envelopes::write_defined(
        &dir.join(envelopes::FILE),
        &envelopes,
        &profile,
        map.as_ref(),
        &definitions,
    )?;
    if let (Some(m), Some(points)) = (map.as_ref(), &summary.map) {
        along_path::write(&dir.join(along_path::FILE), &envelopes, &profile, m, points)?;
    }
    summary.write(&dir.join("summary.json"))?;
    Ok(DepthAveragedOutcome {
        summary,
        records,
        model,
    })
}

/// Whether the run was asked to stop.
fn asked(interrupt: Option<&AtomicBool>) -> bool {
    interrupt.is_some_and(|flag| flag.load(Ordering::Relaxed))
}

/// Why the model's state is broken (a position or speed not finite), naming the particle.
fn broken(model: &DepthAveraged) -> Option<String> {
    let c = model.column();
    (0..c.len())
        .find(|&i| !(c.xi[i].is_finite() && c.u[i].is_finite() && c.sigma[i].is_finite()))
        .map(|i| {
            format!(
                "particle {i} at xi = {} m has speed {} m/s and sigma {} kg/m^2 at t = {} s",
                c.xi[i],
                c.u[i],
                c.sigma[i],
                model.time()
            )
        })
}

/// The runout: the farthest front over the run, with its travel angle and the pressure
/// runouts of the envelopes.
fn runout_of(
    records: &[DepthAveragedRecord],
    envelopes: &Envelopes,
    thresholds_kpa: &[Real],
    profile: &Profile,
    release_top: (Real, Real),
    front_depth: Real,
) -> Runout {
    let (front, at) = records
        .iter()
        .filter(|r| r.front.is_finite())
        .map(|r| (r.front, r.time))
        .fold((Real::NAN, Real::NAN), |best, r| {
            if best.0.is_nan() || r.0 > best.0 {
                r
            } else {
                best
            }
        });
    let z = profile.z_at(front).unwrap_or(Real::NAN);
    let (s0, z0) = release_top;
    Runout {
        definition: format!(
            "largest chainage s reached at any output time by a particle at least {front_depth} m deep (depth_averaged.front_depth); travel angle tan α = (z_top − z_ground(runout)) / (runout − s_top) from the ground at the release's uppermost chainage"
        ),
        runout_s_m: front,
        runout_time_s: at,
        runout_z_m: z,
        release_top_s_m: s0,
        release_top_z_m: z0,
        travel_angle_deg: ((z0 - z) / (front - s0)).atan().to_degrees(),
        pressure_runouts: thresholds_kpa
            .iter()
            .map(|&p| PressureRunout::of(envelopes, p, profile, release_top))
            .collect(),
    }
}

/// The runout, the release top and the pressure runouts on the map.
fn map_points(map: &MapPath, runout: &Runout, profile: &Profile) -> MapPoints {
    let mut named: Vec<(&str, String, Real)> = vec![
        ("runout", "runout".into(), runout.runout_s_m),
        ("release_top", "release top".into(), runout.release_top_s_m),
    ];
    for p in &runout.pressure_runouts {
        named.push((
            "pressure_runout",
            format!("{} kPa", p.threshold_kpa),
            p.runout_s_m,
        ));
    }
    super::summarise::on_map(map, named, profile)
}

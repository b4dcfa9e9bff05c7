//! Runs a scene from start to end and writes the run directory:
//!
//! - `scenario.resolved.toml`: the scenario with every default filled in;
//! - `timeseries.csv`: one row per output interval;
//! - `snapshots/particles_NNNNN.vtp` and `particles.pvd`: particle snapshots;
//! - `structures.csv`: loads on structures and end walls, one row per output interval;
//! - `envelopes.csv`: largest speed and flow depth along the path, written at the end;
//! - `summary.json`: headline numbers, written at the end, also when the run fails.
//!
//! Rows and snapshots are written as the run goes, so a run that stops keeps them.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::math::Real;
use crate::measure::column::{ApproachFlow, approach_flow};
use crate::measure::cut::{CutRun, cut_influence};
use crate::measure::dead_zone::{DeadZone, dead_zone};
use crate::measure::envelope::Envelopes;
use crate::measure::impact::{StructureLoad, structure_loads};
use crate::measure::velocity_profile::{Layer, ProfileSums, profile_at};
use crate::measure::{FlowRecord, RunoutTracker};
use crate::output::structures::StructuresWriter;
use crate::output::summary::{
    Assessment, Guards, MassBalance, ParticleCounts, RunInfo, StructureSummary, Summary,
};
use crate::output::table::TableWriter;
use crate::output::timeseries::TimeseriesWriter;
use crate::output::vtk::SnapshotWriter;
use crate::output::{OutputError, resolved};
use crate::scenario::{Scenario, ScenarioError, Scene};
use crate::sph::SolverError;

/// Options of a run that are not physics.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Run directory (created if missing).
    pub out_dir: PathBuf,
    /// Worker threads; 0 lets rayon choose (all cores).
    pub threads: usize,
}

/// Why a run could not be made.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scenario is wrong.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// An output could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The thread pool could not start.
    #[error("cannot start {threads} worker threads: {message}")]
    Threads { threads: usize, message: String },
}

/// A finished (or stopped) run.
#[derive(Debug)]
pub struct RunOutcome {
    /// What was written to `summary.json`.
    pub summary: Summary,
    /// The solver's diagnosis when the run stopped early.
    pub failure: Option<SolverError>,
    /// The time series, as written.
    pub records: Vec<FlowRecord>,
    /// The particles at the end: (x, z, velocity along x) (m, m, m/s), in the solver's order.
    pub final_particles: Vec<(Real, Real, Real)>,
}

/// Loads and builds a scene from a scenario file.
pub fn prepare(path: &Path) -> Result<Scene, ScenarioError> {
    let scenario = Scenario::load(path)?;
    Scene::build(scenario, path)
}

/// Runs `scene`, calling `progress(t, t_end)` now and then.
pub fn run_scene(
    scene: Scene,
    options: &RunOptions,
    progress: &mut (dyn FnMut(Real, Real) + Send),
) -> Result<RunOutcome, RunError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
        .map_err(|e| RunError::Threads {
            threads: options.threads,
            message: e.to_string(),
        })?;
    let threads = pool.current_num_threads();
    pool.install(|| run_in_pool(scene, options, threads, progress))
}

fn run_in_pool(
    scene: Scene,
    options: &RunOptions,
    threads: usize,
    progress: &mut (dyn FnMut(Real, Real) + Send),
) -> Result<RunOutcome, RunError> {
    let Scene {
        scenario,
        source,
        mut solver,
        derived,
        release_top,
    } = scene;
    let dir = &options.out_dir;
    std::fs::create_dir_all(dir).map_err(OutputError::at(dir))?;
    resolved::write(&dir.join("scenario.resolved.toml"), &scenario, &source)?;
    let snapshot_every = scenario.output.snapshot_every;
    let mut snapshots = if snapshot_every > 0 {
        Some(SnapshotWriter::new(dir)?)
    } else {
        None
    };
    let t_end = scenario.end.time;
    let interval = scenario.output.interval;
    // Released mass: the particles that were there before the inflow filled its buffer.
    let released = solver.initial_count();
    let p0 = solver.particles();
    let initial_mass: Real = (0..p0.len())
        .filter(|&i| u64::from(p0.id[i]) < released)
        .map(|i| p0.m[i])
        .sum::<Real>()
        + 0.0; // an empty sum is −0
    let mut observers = Observers::new(&solver, &scenario, dir)?;
    let start = Instant::now();
    let mut particle_steps: u64 = 0;
    solver.evaluate();
    observers.observe(&solver)?;
    if let Some(s) = snapshots.as_mut() {
        s.write(&solver)?;
    }
    let mut rows: u64 = 0;
    let (mut peak_bytes, mut peak_bytes_particles) =
        (solver.heap_bytes(), solver.particles().len());
    let mut snapshot_pending = false;
    let mut failure = None;
    let stop_reason;
    loop {
        if solver.particles().is_empty() {
            stop_reason = "all material left the domain".to_string();
            break;
        }
        let now = solver.time();
        if now >= t_end * (1.0 - 1e-12) {
            stop_reason = format!("end time {t_end} s reached");
            break;
        }
        let target = ((rows + 1) as Real * interval).min(t_end);
        let mut since_progress = 0u32;
        while solver.time() < target - 1e-12 * target.max(1.0) {
            let n = solver.particles().len() as u64;
            match solver.step(target - solver.time()) {
                Ok(_) => particle_steps += n,
                Err(e) => {
                    failure = Some(e);
                    break;
                }
            }
            since_progress += 1;
            if since_progress == 64 {
                progress(solver.time(), t_end);
                since_progress = 0;
            }
        }
        progress(solver.time(), t_end);
        rows += 1;
        if solver.heap_bytes() > peak_bytes {
            peak_bytes = solver.heap_bytes();
            peak_bytes_particles = solver.particles().len();
        }
        let r = observers.observe(&solver)?;
        snapshot_pending = true;
        if let Some(s) = snapshots.as_mut()
            && (failure.is_some() || rows.is_multiple_of(snapshot_every as u64))
        {
            s.write(&solver)?;
            snapshot_pending = false;
        }
        if let Some(e) = &failure {
            stop_reason = format!("stopped by a guard: {e}");
            break;
        }
        if let Some(w) = scenario.end.steady_window
            && r.time >= scenario.end.min_time
            && r.time >= w
            && let Some(before) = observers
                .records
                .iter()
                .rev()
                .find(|p| p.time <= r.time - w + 1e-9)
        {
            let tol = scenario.end.steady_tolerance;
            let change = |a: Real, b: Real| (a - b).abs() / a.abs().max(b.abs()).max(1e-300);
            let (dke, dm) = (
                change(r.kinetic_energy, before.kinetic_energy),
                change(r.mass, before.mass),
            );
            if dke < tol && dm < tol && r.kinetic_energy > 0.0 {
                stop_reason = format!(
                    "steady state: over the last {w} s (end.steady_window) the kinetic energy changed by {:.3} % and the mass in the domain by {:.3} %, both below end.steady_tolerance = {} %, at t = {} s",
                    100.0 * dke,
                    100.0 * dm,
                    100.0 * tol,
                    r.time
                );
                break;
            }
        }
        if let Some(v) = scenario.end.rest_speed
            && r.time >= scenario.end.min_time
            && r.max_speed < v
        {
            stop_reason = format!(
                "flow at rest: every particle slower than end.rest_speed = {v} m/s at t = {} s",
                r.time
            );
            break;
        }
    }
    // The last state is always kept.
    if let Some(s) = snapshots.as_mut()
        && snapshot_pending
    {
        s.write(&solver)?;
    }
    let wall_time = start.elapsed().as_secs_f64();
    observers.finish()?;
    let Observers {
        records,
        tracker,
        wall_names,
        load_history,
        envelopes,
        structures,
        probe_history,
        dead_history,
        rest_speed,
        ..
    } = observers;
    let last = records.last().copied().unwrap_or_default();
    let counts = *solver.counts();
    let in_domain = solver.particles().total_mass();
    let summary = Summary {
        talus_version: env!("CARGO_PKG_VERSION").into(),
        scenario: source.display().to_string(),
        title: scenario.title.clone(),
        status: if failure.is_some() {
            "failed"
        } else {
            "completed"
        }
        .into(),
        stop_reason,
        error: failure.as_ref().map(|e| e.to_string()),
        steps: solver.steps(),
        end_time_s: solver.time(),
        particles: ParticleCounts {
            initial: solver.initial_count(),
            final_: solver.particles().len() as u64,
            outflow_downstream: counts.outflow_downstream,
            outflow_upstream: counts.outflow_upstream,
            escaped: counts.escaped,
        },
        mass_balance: MassBalance {
            initial_kg_per_m: initial_mass,
            injected_kg_per_m: counts.injected_mass,
            in_domain_kg_per_m: in_domain,
            outflow_kg_per_m: counts.outflow_mass,
            escaped_kg_per_m: counts.escaped_mass,
            relative_error: (in_domain + counts.outflow_mass + counts.escaped_mass
                - initial_mass
                - counts.injected_mass)
                / (initial_mass + counts.injected_mass),
        },
        runout: tracker.result(solver.walls().profile(), release_top),
        max_speed_m_s: tracker.max_speed,
        max_speed_time_s: tracker.max_speed_time,
        structures: summarise_loads(
            &wall_names,
            &load_history,
            &structures,
            &probe_history,
            &dead_history,
            rest_speed,
        ),
        terrain_cut: derived.terrain_cut.map(|cut| {
            cut_influence(&CutRun {
                cut,
                support: derived.support_m,
                inlet_end: derived.inflow.as_ref().map(|f| f.s_end_m),
                outflow: (counts.outflow_upstream, counts.outflow_downstream),
                loads: &load_history,
                dead_zones: &dead_history,
            })
        }),
        guards: Guards {
            wall_guard: last.wall_guard,
            escaped: counts.escaped,
            viscosity_capped_particle_steps: counts.viscosity_capped,
            viscosity_cap_last_pa_s: Some(solver.viscosity_cap_last())
                .filter(|nu| nu.is_finite())
                .map(|nu| nu * scenario.material.density),
        },
        derived,
        run: RunInfo {
            wall_time_s: wall_time,
            threads,
            particle_steps,
            particle_steps_per_s: particle_steps as Real / wall_time.max(1e-9),
            peak_solver_bytes: peak_bytes,
            bytes_per_particle: peak_bytes as Real / peak_bytes_particles.max(1) as Real,
        },
    };
    crate::output::envelopes::write(&dir.join("envelopes.csv"), &envelopes)?;
    summary.write(&dir.join("summary.json"))?;
    let p = solver.particles();
    let final_particles = (0..p.len())
        .map(|i| (p.x[i].x, p.x[i].y, p.u[i].x))
        .collect();
    Ok(RunOutcome {
        summary,
        failure,
        records,
        final_particles,
    })
}

/// A structure as the measurements see it.
#[derive(Clone, Debug)]
struct StructurePlan {
    s_face: Real,
    height: Real,
    probe_s: Real,
    load_threshold: Option<Real>,
}

/// A station and what remains to measure there.
#[derive(Clone, Debug)]
struct StationPlan {
    name: String,
    s: Real,
    times: Vec<Real>,
    next: usize,
    window: Option<[Real; 2]>,
    /// Half the strip's width along x (m).
    half_width: Real,
    sums: ProfileSums,
}

/// Everything measured at each output time, and the files it goes to.
struct Observers {
    series: TimeseriesWriter,
    records: Vec<FlowRecord>,
    tracker: RunoutTracker,
    wall_names: Vec<String>,
    loads: Option<StructuresWriter>,
    load_history: Vec<(Real, Vec<StructureLoad>)>,
    envelopes: Envelopes,
    structures: Vec<StructurePlan>,
    rest_speed: Real,
    probes: Option<TableWriter>,
    probe_history: Vec<Vec<ApproachFlow>>,
    dead_zones: Option<TableWriter>,
    dead_history: Vec<Vec<DeadZone>>,
    stations: Vec<StationPlan>,
    profiles: Option<TableWriter>,
    face_pressure: Option<TableWriter>,
}

impl Observers {
    fn new(
        solver: &crate::sph::Solver,
        scenario: &Scenario,
        dir: &Path,
    ) -> Result<Self, OutputError> {
        let wall_names: Vec<String> = solver
            .walls()
            .owners
            .iter()
            .skip(1)
            .map(|o| o.name.clone())
            .collect();
        let loads = if wall_names.is_empty() {
            None
        } else {
            Some(StructuresWriter::create(
                &dir.join("structures.csv"),
                &wall_names,
            )?)
        };
        let structures: Vec<StructurePlan> = scenario
            .structures
            .iter()
            .map(|st| StructurePlan {
                s_face: st.s,
                height: st.height,
                probe_s: st.s - st.probe_distance.unwrap_or(20.0 * st.height),
                load_threshold: st.load_threshold,
            })
            .collect();
        let rest_speed = scenario
            .measure
            .rest_speed
            .or(scenario.material.rheology.critical_speed())
            .unwrap_or(DEFAULT_REST_SPEED);
        let (mut probes, mut dead_zones, mut face_pressure) = (None, None, None);
        if !structures.is_empty() {
            face_pressure = Some(TableWriter::create(
                &dir.join("face_pressure.csv"),
                "talus pressure distribution over the height of each structure's face, per output time",
                &["the face is the structure's most loaded segment; it is cut into bands one particle spacing long from its lower end; a band's pressure is the normal force of the particles nearest to it over the band's length".to_string()],
                &[
                    ("t_s".into(), "simulated time (s)".into()),
                    ("structure".into(), "structure name".into()),
                    ("along_face_m".into(), "distance along the face from its lower end to the band's centre (m)".into()),
                    ("pressure_Pa".into(), "pressure on the band (Pa)".into()),
                ],
            )?);
            let names: Vec<&str> = wall_names.iter().map(String::as_str).collect();
            let mut cols = vec![("t_s".to_string(), "simulated time (s)".to_string())];
            let mut notes = Vec::new();
            for (k, st) in structures.iter().enumerate() {
                let w = k + 1;
                notes.push(format!(
                    "w{w} is `{}`, its probe at s = {} m, {} m upstream of its face",
                    names[k],
                    st.probe_s,
                    st.s_face - st.probe_s
                ));
                cols.extend([
                    (format!("w{w}_depth_m"), "flow depth normal to the bed at the probe: highest material particle centre plus half a spacing, material = at least 3 neighbours within 2h, particles within one spacing of the probe's chainage (m)".to_string()),
                    (format!("w{w}_density_kg_m3"), "mass-weighted mean particle density there (kg/m³)".to_string()),
                    (format!("w{w}_velocity_m_s"), "depth-averaged velocity along the bed, mass-weighted, downhill positive (m/s)".to_string()),
                    (format!("w{w}_froude"), "Froude number v/sqrt(g h cos θ)".to_string()),
                ]);
            }
            probes = Some(TableWriter::create(
                &dir.join("probes.csv"),
                "talus approaching flow at each structure's probe",
                &notes,
                &cols,
            )?);
            let mut cols = vec![("t_s".to_string(), "simulated time (s)".to_string())];
            let mut notes = vec![format!(
                "dead zone: bins one particle spacing long along s, from the face upstream; a bin is dead when it holds a near-rest material particle (speed below {rest_speed} m/s, at least 3 neighbours) within 1.5 spacings of the bed, covered when it holds no material particle within 1.5 spacings of the bed but near-rest material above, open otherwise; the zone runs from the face to the first open bin and ends on its last dead bin"
            )];
            for (k, st) in structures.iter().enumerate() {
                let w = k + 1;
                notes.push(format!(
                    "w{w} is `{}`, face at s = {} m",
                    names[k], st.s_face
                ));
                cols.extend([
                    (format!("w{w}_length_m"), "dead-zone length L along the bed from the face (m)".to_string()),
                    (format!("w{w}_s_upstream_m"), "chainage of its upstream end (m)".to_string()),
                    (format!("w{w}_height_m"), "largest height of near-rest material in it, normal to the bed, plus half a spacing (m)".to_string()),
                    (format!("w{w}_mass_kg_per_m"), "near-rest mass in it (kg per m of width)".to_string()),
                ]);
            }
            dead_zones = Some(TableWriter::create(
                &dir.join("dead_zones.csv"),
                "talus dead zones upstream of each structure",
                &notes,
                &cols,
            )?);
        }
        let stations: Vec<StationPlan> = scenario
            .stations
            .iter()
            .enumerate()
            .map(|(k, st)| StationPlan {
                name: st
                    .name
                    .clone()
                    .unwrap_or_else(|| format!("station {}", k + 1)),
                s: st.s,
                times: st.times.clone(),
                next: 0,
                window: st.window,
                half_width: st.half_width.unwrap_or(solver.numerics().dx),
                sums: ProfileSums::default(),
            })
            .collect();
        let profiles = if stations.is_empty() {
            None
        } else {
            Some(TableWriter::create(
                &dir.join("velocity_profiles.csv"),
                "talus velocity profiles normal to the bed at stations",
                &["each profile: every particle within the station's half width (default one spacing) of its chainage along x (splashes too: `fill` says how dense a layer is), in layers one spacing thick from the bed up; a layer's velocity is the mass-weighted mean of its particles' (over every output time of a window, for a window profile)".to_string()],
                &[
                    ("station".into(), "station name".into()),
                    ("s_m".into(), "station chainage (m)".into()),
                    ("t_from_s".into(), "start of the averaging window, or the instant (s)".into()),
                    ("t_to_s".into(), "end of the averaging window, or the instant (s)".into()),
                    ("eta_m".into(), "height of the layer's centre above the bed, normal to it (m)".into()),
                    ("u_along_m_s".into(), "mean velocity along the bed, downhill positive (m/s)".into()),
                    ("u_normal_m_s".into(), "mean velocity normal to the bed, away from it positive (m/s)".into()),
                    ("samples".into(), "particle samples in the layer".into()),
                    ("fill".into(), "mean mass in the layer per instant over ρ₀ times the layer's area (the strip's width along x by one spacing normal to the bed): 1 for a full layer at rest density; Σ fill × spacing is the depth at rest density".into()),
                ],
            )?)
        };
        Ok(Self {
            series: TimeseriesWriter::create(&dir.join("timeseries.csv"))?,
            records: Vec::new(),
            tracker: RunoutTracker::new(),
            wall_names,
            loads,
            load_history: Vec::new(),
            // Bins of one kernel support along s.
            envelopes: Envelopes::new(solver, 2.0 * solver.numerics().h()),
            structures,
            rest_speed,
            probes,
            probe_history: Vec::new(),
            dead_zones,
            dead_history: Vec::new(),
            stations,
            profiles,
            face_pressure,
        })
    }

    /// Measures the solver's state (reading it only) and appends the rows.
    fn observe(&mut self, solver: &crate::sph::Solver) -> Result<FlowRecord, OutputError> {
        let mut r = FlowRecord::measure(solver);
        if let Some(prev) = self.records.last()
            && r.time > prev.time
            && r.front.is_finite()
            && prev.front.is_finite()
        {
            r.front_speed = (r.front - prev.front) / (r.time - prev.time);
        }
        let t = solver.time();
        self.tracker.observe(&r);
        self.records.push(r);
        self.series.append(&r)?;
        self.envelopes.observe(solver);
        if let Some(w) = self.loads.as_mut() {
            let loads = structure_loads(solver);
            w.append(t, &loads)?;
            if let Some(fp) = self.face_pressure.as_mut() {
                for l in loads.iter().take(self.structures.len()) {
                    for (z, p) in &l.pressure_profile {
                        fp.append(&[
                            t.to_string(),
                            l.name.replace(',', ";"),
                            z.to_string(),
                            p.to_string(),
                        ])?;
                    }
                }
            }
            self.load_history.push((t, loads));
        }
        if let Some(w) = self.probes.as_mut() {
            let flows: Vec<ApproachFlow> = self
                .structures
                .iter()
                .map(|st| approach_flow(solver, st.probe_s))
                .collect();
            let mut cells = vec![t.to_string()];
            for f in &flows {
                cells.extend([f.depth, f.density, f.velocity, f.froude].map(|v| v.to_string()));
            }
            w.append(&cells)?;
            self.probe_history.push(flows);
        }
        if let Some(w) = self.dead_zones.as_mut() {
            let zones: Vec<DeadZone> = self
                .structures
                .iter()
                .map(|st| dead_zone(solver, st.s_face, self.rest_speed))
                .collect();
            let mut cells = vec![t.to_string()];
            for z in &zones {
                cells.extend([z.length, z.s_upstream, z.height, z.mass].map(|v| v.to_string()));
            }
            w.append(&cells)?;
            self.dead_history.push(zones);
        }
        for st in &mut self.stations {
            while st.next < st.times.len() && t >= st.times[st.next] - 1e-9 {
                st.next += 1;
                let layers = profile_at(solver, st.s, st.half_width);
                if let Some(w) = self.profiles.as_mut() {
                    write_profile(w, &st.name, st.s, t, t, &layers)?;
                }
            }
            if let Some([a, b]) = st.window
                && t >= a - 1e-9
                && t <= b + 1e-9
            {
                st.sums.add(solver, st.s, st.half_width);
            }
        }
        Ok(r)
    }

    /// Writes the window profiles: at the end of the run.
    fn finish(&mut self) -> Result<(), OutputError> {
        for st in &self.stations {
            if let (Some([a, b]), Some(w)) = (st.window, self.profiles.as_mut()) {
                write_profile(w, &st.name, st.s, a, b, &st.sums.layers())?;
            }
        }
        Ok(())
    }
}

/// Near-rest speed of the dead-zone definition when the rheology has no critical speed
/// (m/s): the paper's near-rest layer (Fig. 6).
const DEFAULT_REST_SPEED: Real = 0.05;

fn write_profile(
    w: &mut TableWriter,
    name: &str,
    s: Real,
    t0: Real,
    t1: Real,
    layers: &[Layer],
) -> Result<(), OutputError> {
    for l in layers {
        w.append(&[
            name.replace(',', ";"),
            s.to_string(),
            t0.to_string(),
            t1.to_string(),
            l.eta.to_string(),
            l.u_along.to_string(),
            l.u_normal.to_string(),
            l.samples.to_string(),
            l.fill.to_string(),
        ])?;
    }
    Ok(())
}

fn summarise_loads(
    names: &[String],
    history: &[(Real, Vec<StructureLoad>)],
    structures: &[StructurePlan],
    probes: &[Vec<ApproachFlow>],
    dead: &[Vec<DeadZone>],
    rest_speed: Real,
) -> Vec<StructureSummary> {
    names
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let series: Vec<(Real, Real)> = history
                .iter()
                .map(|(t, l)| (*t, l[k].normal_force))
                .collect();
            let (peak_time_s, peak) =
                series
                    .iter()
                    .copied()
                    .fold(
                        (0.0, Real::NEG_INFINITY),
                        |a, b| if b.1 > a.1 { b } else { a },
                    );
            let impulse = series
                .windows(2)
                .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
                .sum();
            let pmax: Vec<(Real, Real)> = history
                .iter()
                .map(|(t, l)| (*t, l[k].max_pressure))
                .collect();
            let (peak_pressure_time_s, peak_pressure) = pmax.iter().copied().fold(
                (0.0, Real::NEG_INFINITY),
                |a, b| if b.1 > a.1 { b } else { a },
            );
            let assessment = structures.get(k).map(|st| {
                assess(
                    st,
                    &series,
                    &pmax,
                    peak_pressure,
                    probes.iter().map(|p| p[k]).collect(),
                    dead.iter().map(|d| d[k]).collect(),
                    rest_speed,
                )
            });
            StructureSummary {
                name: name.clone(),
                peak_normal_force_n_per_m: peak,
                peak_time_s,
                final_normal_force_n_per_m: series.last().map_or(0.0, |s| s.1),
                impulse_n_s_per_m: impulse,
                peak_pressure_pa: peak_pressure,
                peak_pressure_time_s,
                assessment,
            }
        })
        .collect()
}

fn assess(
    st: &StructurePlan,
    force: &[(Real, Real)],
    pmax: &[(Real, Real)],
    peak_pressure: Real,
    probes: Vec<ApproachFlow>,
    dead: Vec<DeadZone>,
    rest_speed: Real,
) -> Assessment {
    let (threshold, definition) = match st.load_threshold {
        Some(p) => (p, "structure.load_threshold".to_string()),
        None => (
            0.5 * peak_pressure.max(0.0),
            "half the peak of the maximum face pressure (duration at half maximum)".to_string(),
        ),
    };
    // Loaded output times; each counts for the interval up to the next one.
    let loaded: Vec<usize> = (0..pmax.len())
        .filter(|&i| pmax[i].1 > 0.0 && pmax[i].1 >= threshold)
        .collect();
    let duration = loaded
        .iter()
        .map(|&i| pmax.get(i + 1).map_or(0.0, |n| n.0 - pmax[i].0))
        .sum();
    let mean = |f: &dyn Fn(usize) -> Real| {
        if loaded.is_empty() {
            Real::NAN
        } else {
            loaded.iter().map(|&i| f(i)).sum::<Real>() / loaded.len() as Real
        }
    };
    let depth = mean(&|i| probes.get(i).map_or(Real::NAN, |p| p.depth));
    let density = mean(&|i| probes.get(i).map_or(Real::NAN, |p| p.density));
    let velocity = mean(&|i| probes.get(i).map_or(Real::NAN, |p| p.velocity));
    let mean_force = mean(&|i| force.get(i).map_or(Real::NAN, |f| f.1));
    // Fr = v/√(g h cos θ) at the probe (ApproachFlow), averaged like the rest.
    let froude_mean = mean(&|i| probes.get(i).map_or(Real::NAN, |p| p.froude));
    let froude = if depth > 0.0 && froude_mean.is_finite() {
        froude_mean
    } else {
        Real::NAN
    };
    let rho_v2 = density * velocity * velocity;
    let (mut max_len, mut max_len_t, mut max_h, mut in_dead) = (0.0, 0.0, 0.0, false);
    for (i, z) in dead.iter().enumerate() {
        if z.length > max_len {
            max_len = z.length;
            max_len_t = pmax.get(i).map_or(0.0, |p| p.0);
        }
        max_h = Real::max(max_h, z.height);
        in_dead |= z.length > 0.0 && z.s_upstream <= st.probe_s;
    }
    let last = dead.last().copied().unwrap_or_default();
    Assessment {
        s_m: st.s_face,
        height_m: st.height,
        probe_s_m: st.probe_s,
        load_threshold_pa: threshold,
        load_threshold_definition: definition,
        loaded_duration_s: duration,
        loaded_samples: loaded.len(),
        approach_depth_m: depth,
        approach_density_kg_m3: density,
        approach_velocity_m_s: velocity,
        approach_froude: froude,
        rho_v2_pa: rho_v2,
        k_peak: peak_pressure / rho_v2,
        k_mean_pressure: mean_force / depth / rho_v2,
        k_momentum_balance: 1.0 + 1.0 / (2.0 * froude * froude),
        k_engineering_range: [1.0, 4.0],
        probe_in_dead_zone: in_dead,
        dead_zone_max_length_m: max_len,
        dead_zone_max_length_time_s: max_len_t,
        dead_zone_max_height_m: max_h,
        dead_zone_final_length_m: last.length,
        dead_zone_final_height_m: last.height,
        rest_speed_m_s: rest_speed,
    }
}

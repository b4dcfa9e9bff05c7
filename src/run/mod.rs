//! Runs a scene from start to end and writes the run directory:
//!
//! - `scenario.resolved.toml`: the scenario with every default filled in;
//! - `timeseries.csv`: one row per output interval;
//! - `snapshots/particles_NNNNN.vtp` and `particles.pvd`: particle snapshots;
//! - `structures.csv`: loads on structures and end walls, one row per output interval;
//! - `envelopes.csv`: largest speed and flow depth along the path, written at the end;
//! - `summary.json`: headline numbers, written at the end, also when the run fails.
//!
//! Rows and snapshots are written as the run goes, so a run that stops keeps them; every file
//! written in one go is written whole or not at all ([`crate::output::atomic`]). A run directory
//! holds one run: one that holds files is refused unless [`RunOptions::force`].
//!
//! A run can be asked to stop ([`RunOptions::interrupt`]): it stops after the step in progress
//! and ends as at any other stop, with everything written and the status `interrupted`. The
//! library installs no signal handler; the command line sets the flag on SIGINT and SIGTERM.
//!
//! The stages, one module each: `directory` makes the run directory; the loop here steps the
//! solver from one output time to the next; `observers` and `structures` measure the state at
//! each output time (reading the solver only) and write the rows; `stop` says when the run
//! ends; `summarise` makes the summary. The solver knows nothing of files.

mod directory;
mod observers;
mod stop;
mod structures;
mod summarise;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use self::directory::RunDirectory;
use self::observers::Observers;
use self::stop::{Output, Stop};
use self::summarise::{Ending, run_info, summary};
use crate::math::Real;
use crate::measure::FlowRecord;
use crate::output::OutputError;
use crate::output::summary::Summary;
use crate::scenario::{Scenario, ScenarioError, Scene};
use crate::sph::{Solver, SolverError};

/// Options of a run that are not physics.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Run directory (created if missing).
    pub out_dir: PathBuf,
    /// Worker threads; 0 lets rayon choose (all cores).
    pub threads: usize,
    /// Whether a run directory that already holds files is taken: the files a run writes there
    /// are removed first, every other file is kept. Without it such a directory is
    /// [`RunError::NotEmpty`], so that one run's files are never mixed with another's.
    pub force: bool,
    /// When set to `true` (from any thread, or a signal handler), the run stops after the step
    /// in progress and ends with the status `interrupted`, everything written. `None`: it runs
    /// to its end.
    pub interrupt: Option<Arc<AtomicBool>>,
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
    /// The run directory already holds files and [`RunOptions::force`] is not set.
    #[error(
        "the run directory {dir} is not empty ({entries} entries, the first {first:?}): a run directory holds one run's files"
    )]
    NotEmpty {
        /// The run directory.
        dir: PathBuf,
        /// How many entries it holds.
        entries: usize,
        /// The first of them by name.
        first: String,
    },
    /// The thread pool could not start.
    #[error("cannot start {threads} worker threads: {message}")]
    Threads {
        /// The threads asked for.
        threads: usize,
        /// Rayon's reason.
        message: String,
    },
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

/// Runs `scene` quietly into `dir`, a folder of the caller's own (a study's or a validation
/// case's): a run again into it replaces the earlier run's files.
pub fn run_into_own_folder(
    scene: Scene,
    dir: &Path,
    threads: usize,
) -> Result<RunOutcome, RunError> {
    let options = RunOptions {
        out_dir: dir.to_path_buf(),
        threads,
        force: true,
        interrupt: None,
    };
    run_scene(scene, &options, &mut |_, _| {})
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

/// The run loop: from one output time to the next until a stop condition holds.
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
    let mut dir = RunDirectory::create(&options.out_dir, &scenario, &source, options.force)?;
    let interrupt = options.interrupt.as_deref();
    let (t_end, interval) = (scenario.end.time, scenario.output.interval);
    let stop = Stop::new(&scenario.end);
    let initial_mass = released_mass(&solver);
    let mut observers = Observers::new(&solver, &scenario, dir.path())?;
    let start = Instant::now();
    let mut particle_steps: u64 = 0;
    solver.evaluate();
    observers.observe(&solver)?;
    dir.snapshot_start(&solver)?;
    let mut rows: u64 = 0;
    let mut peak = PeakMemory::of(&solver);
    let mut failure = None;
    let stop_reason = loop {
        let output = (rows > 0).then(|| Output {
            records: &observers.records,
            failure: failure.as_ref(),
        });
        if let Some(reason) = stop.check(&solver, output, asked_to_stop(interrupt)) {
            break reason;
        }
        let target = ((rows + 1) as Real * interval).min(t_end);
        failure = step_to(
            &mut solver,
            target,
            t_end,
            interrupt,
            &mut particle_steps,
            progress,
        );
        rows += 1;
        peak.sample(&solver);
        observers.observe(&solver)?;
        dir.snapshot_output(&solver, rows, failure.is_some())?;
    };
    dir.snapshot_last(&solver)?;
    let wall_time = start.elapsed().as_secs_f64();
    observers.finish()?;
    let summary = summary(Ending {
        scenario: &scenario,
        source: &source,
        scenario_sha256: dir.scenario_sha256(),
        solver: &solver,
        derived,
        release_top,
        stop_reason,
        failure: failure.as_ref(),
        initial_mass,
        observers: &observers,
        run: run_info(wall_time, threads, particle_steps, peak),
    });
    dir.write_end(&observers.envelopes, &summary)?;
    let p = solver.particles();
    let final_particles = (0..p.len())
        .map(|i| (p.x[i].x, p.x[i].y, p.u[i].x))
        .collect();
    Ok(RunOutcome {
        summary,
        failure,
        records: observers.records,
        final_particles,
    })
}

/// The released mass (kg/m): the particles that were there before the inflow filled its
/// buffer.
fn released_mass(solver: &Solver) -> Real {
    let released = solver.initial_count();
    let p0 = solver.particles();
    (0..p0.len())
        .filter(|&i| u64::from(p0.id[i]) < released)
        .map(|i| p0.m[i])
        .sum::<Real>()
        + 0.0 // an empty sum is −0
}

/// Whether the run was asked to stop.
fn asked_to_stop(interrupt: Option<&AtomicBool>) -> bool {
    interrupt.is_some_and(|flag| flag.load(Ordering::Relaxed))
}

/// Steps the solver up to the output time `target` (s), counting particle-steps and calling
/// `progress` every 64 steps and at the end; the guard's diagnosis when a step fails. It stops
/// early when `interrupt` is set, after a whole step: at least one, so that the row measured
/// after it is at a new time.
fn step_to(
    solver: &mut Solver,
    target: Real,
    t_end: Real,
    interrupt: Option<&AtomicBool>,
    particle_steps: &mut u64,
    progress: &mut (dyn FnMut(Real, Real) + Send),
) -> Option<SolverError> {
    let mut failure = None;
    let mut since_progress = 0u32;
    while solver.time() < target - 1e-12 * target.max(1.0) {
        let n = solver.particles().len() as u64;
        match solver.step(target - solver.time()) {
            Ok(_) => *particle_steps += n,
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
        if asked_to_stop(interrupt) {
            break;
        }
    }
    progress(solver.time(), t_end);
    failure
}

/// The largest heap the solver held at an output time, and its particles then.
#[derive(Clone, Copy, Debug)]
struct PeakMemory {
    bytes: usize,
    particles: usize,
}

impl PeakMemory {
    fn of(solver: &Solver) -> Self {
        Self {
            bytes: solver.heap_bytes(),
            particles: solver.particles().len(),
        }
    }

    fn sample(&mut self, solver: &Solver) {
        if solver.heap_bytes() > self.bytes {
            *self = Self::of(solver);
        }
    }
}

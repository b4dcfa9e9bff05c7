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

mod checkpoint;
mod depth_averaged;
mod directory;
mod hand_over;
mod observers;
mod stop;
mod structures;
mod summarise;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

pub use self::checkpoint::CheckpointError;
use self::checkpoint::{Checkpoint, Place, Schedule};
pub use self::depth_averaged::{DepthAveragedOutcome, run_depth_averaged};
use self::directory::RunDirectory;
pub use self::hand_over::{
    HandOver, HandOverOutcome, HandOverSlice, NoSlice, approach_dir, claim_hand_over, run_hand_over,
};
use self::observers::Observers;
use self::stop::{Output, Stop, StopReason};
use self::summarise::{Ending, run_info, summary};
use crate::math::Real;
use crate::measure::FlowRecord;
use crate::output::resolved::{Origin, Resolved};
use crate::output::summary::{Status, Summary};
use crate::output::{OutputError, Tables};
pub use crate::scenario::scene::APPROACH_DIR;
use crate::scenario::scene::DepthAveragedScene;
use crate::scenario::schema::Runs;
use crate::scenario::{Override, Scenario, ScenarioError, Scene};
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
    /// Simulated time between checkpoints (s): the run writes `checkpoint.bin` at the first
    /// output time at or after each multiple, from which [`resume`] continues it. `None`: a
    /// checkpoint only when the run is asked to stop. A run that completes removes its
    /// checkpoint.
    pub checkpoint_every: Option<Real>,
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
    /// The checkpoint of a run to resume is missing, damaged or does not fit.
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),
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

/// Refuses the run directory `dir` early, before a scene is built, when it holds files and
/// `force` is not set ([`RunError::NotEmpty`]); nothing is changed either way. The run
/// checks again when it starts.
pub fn check_directory(dir: &Path, force: bool) -> Result<(), RunError> {
    directory::vacant(dir, force).map(|_| ())
}

/// Loads and builds a scene from a scenario file.
pub fn prepare(path: &Path) -> Result<Scene, ScenarioError> {
    prepare_with(path, &[])
}

/// Loads a scenario file with `overrides` set in it, in order (`talus run --set`), and builds
/// its scene, which records them.
pub fn prepare_with(path: &Path, overrides: &[Override]) -> Result<Scene, ScenarioError> {
    let scenario = Scenario::load_with(path, overrides)?;
    let mut scene = Scene::build(scenario, path)?;
    scene.overrides = overrides.to_vec();
    Ok(scene)
}

/// A scene of the model the scenario runs (its `model`, `auto` decided).
#[derive(Debug)]
pub enum Prepared {
    /// The vertical slice.
    Slice(Box<Scene>),
    /// The depth-averaged model.
    DepthAveraged(Box<DepthAveragedScene>),
    /// The depth-averaged approach, then the slice at the structure.
    HandOver(Box<HandOver>),
}

/// Loads a scenario file with `overrides` set in it and builds the scene of the model it runs.
pub fn prepare_model(path: &Path, overrides: &[Override]) -> Result<Prepared, ScenarioError> {
    let scenario = Scenario::load_with(path, overrides)?;
    let runs = scenario.runs().map_err(|message| ScenarioError::Invalid {
        path: path.to_path_buf(),
        message,
    })?;
    Ok(match runs {
        Runs::Slice => {
            let mut scene = Scene::build(scenario, path)?;
            scene.overrides = overrides.to_vec();
            Prepared::Slice(Box::new(scene))
        }
        Runs::DepthAveraged => {
            let mut scene = DepthAveragedScene::build(scenario, path)?;
            scene.overrides = overrides.to_vec();
            Prepared::DepthAveraged(Box::new(scene))
        }
        Runs::HandOver => Prepared::HandOver(Box::new(HandOver::build(scenario, path, overrides)?)),
    })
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
        checkpoint_every: None,
    };
    run_scene(scene, &options, &mut |_, _| {})
}

/// The summary of a completed run in `dir` made from the same resolved scenario as `scene`
/// would be (the same scenario, overrides and input files, byte for byte); `None` when there
/// is none, it did not complete, or anything differs.
pub fn finished_run(scene: &Scene, dir: &Path) -> Option<Summary> {
    let on_disk = std::fs::read_to_string(dir.join(crate::output::resolved::FILE)).ok()?;
    let now = Resolved::new(&scene.scenario, origin(scene), dir).ok()?;
    if on_disk != now.text {
        return None;
    }
    let summary = crate::output::report::read_summary(&dir.join("summary.json")).ok()?;
    matches!(summary.status, Status::Completed).then_some(summary)
}

/// Runs `scene`, calling `progress(t, t_end)` now and then.
pub fn run_scene(
    scene: Scene,
    options: &RunOptions,
    progress: &mut (dyn FnMut(Real, Real) + Send),
) -> Result<RunOutcome, RunError> {
    in_pool(options.threads, |threads| {
        run_in_pool(scene, options, threads, progress, Start::New)
    })
}

/// Runs `work` in a pool of `threads` worker threads (0: rayon's choice), telling it how many
/// it got.
fn in_pool<T: Send>(
    threads: usize,
    work: impl FnOnce(usize) -> Result<T, RunError> + Send,
) -> Result<T, RunError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| RunError::Threads {
            threads,
            message: e.to_string(),
        })?;
    let got = pool.current_num_threads();
    pool.install(|| work(got))
}

/// The slice of the hand-over `plan` whose run directory `dir` holds its approach: built from
/// `approach/summary.json` and `approach/hydrographs.csv` as the run built it.
fn hand_over_slice_again(plan: &HandOver, dir: &Path, source: &Path) -> Result<Scene, RunError> {
    let approach = approach_dir(dir);
    let file = approach.join("summary.json");
    let invalid = |message: String| ScenarioError::Invalid {
        path: source.to_path_buf(),
        message,
    };
    let summary = std::fs::read_to_string(&file)
        .map_err(|e| e.to_string())
        .and_then(|text| {
            crate::output::depth_averaged::DepthAveragedSummary::from_json(&text)
                .map_err(|e| e.to_string())
        })
        .map_err(|e| {
            invalid(format!(
                "the hand-over's approach summary {}: {e}",
                file.display()
            ))
        })?;
    match plan.slice.scene_after(&summary, &approach)? {
        Ok(scene) => Ok(scene),
        Err(no) => Err(invalid(format!("nothing to resume: {no}")).into()),
    }
}

/// Continues the run in `options.out_dir` from its checkpoint (see [`RunOptions`]): the scene
/// is built again from the scenario file the run started from, with the keys the run set on
/// the command line set again, and it must resolve to the same scenario (its inputs'
/// SHA-256 included); the run then goes on to its end as it would have without the stop, bitwise
/// (the wall time and the figures made from it aside), at any number of threads.
/// `options.force` is not read; `options.checkpoint_every` replaces the run's own when set.
pub fn resume(
    options: &RunOptions,
    progress: &mut (dyn FnMut(Real, Real) + Send),
) -> Result<RunOutcome, RunError> {
    let dir = &options.out_dir;
    let checkpoint = Checkpoint::read(dir)?;
    let mut scene = match prepare_model(&checkpoint.source_absolute, &checkpoint.overrides)? {
        Prepared::Slice(scene) => *scene,
        // The slice of a hand-over, built again from the approach the run directory holds.
        Prepared::HandOver(plan) => hand_over_slice_again(&plan, dir, &checkpoint.source)?,
        Prepared::DepthAveraged(_) => {
            return Err(ScenarioError::Invalid {
                path: checkpoint.source_absolute.clone(),
                message: "a depth-averaged scenario: its runs take seconds and write no checkpoint; run it again".to_string(),
            }
            .into());
        }
    };
    // Named as the run named it, in the summary and the next checkpoint.
    scene.source = checkpoint.source.clone();
    let resolved = Resolved::new(&scene.scenario, origin(&scene), dir)?;
    if resolved.sha256 != checkpoint.scenario_sha256 {
        return Err(CheckpointError::ScenarioChanged {
            source_file: checkpoint.source.clone(),
            dir: dir.clone(),
            was: checkpoint.scenario_sha256.clone(),
            now: resolved.sha256,
        }
        .into());
    }
    let start = Start::Resumed(Box::new((checkpoint, resolved)));
    in_pool(options.threads, |threads| {
        run_in_pool(scene, options, threads, progress, start)
    })
}

/// The simulated time of the checkpoint in the run directory `dir` (s), and the scenario
/// file its run started from.
pub fn checkpoint_of(dir: &Path) -> Result<(Real, PathBuf), CheckpointError> {
    let c = Checkpoint::read(dir)?;
    Ok((c.solver.time(), c.source))
}

/// The run loop's own counts: what a checkpoint holds besides the solver and the measurements.
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
struct Tally {
    /// Output times measured after the start.
    rows: u64,
    /// Particle-steps taken.
    particle_steps: u64,
    /// The largest heap the solver held.
    peak: PeakMemory,
    /// The released mass (kg/m).
    initial_mass: Real,
    /// Wall time of the parts of the run before the last resume (s).
    wall_time_before: f64,
    /// Times the run was continued from a checkpoint.
    resumes: u32,
}

/// How a run starts: from the scene's initial state, or from a checkpoint of it (with the
/// resolved scenario, checked against it).
enum Start {
    New,
    Resumed(Box<(Checkpoint, Resolved)>),
}

/// Where the scenario of `scene` came from, as its resolved scenario says.
fn origin(scene: &Scene) -> Origin<'_> {
    Origin {
        source: &scene.source,
        overrides: &scene.overrides,
        inputs: &scene.inputs,
    }
}

/// A run directory opened for the run loop, and what the loop starts from.
struct Opening {
    dir: RunDirectory,
    observers: Observers,
    tally: Tally,
    /// Whether the run starts within an output interval (from the checkpoint of a stop).
    within_interval: bool,
    /// Simulated time between checkpoints (s).
    every: Option<Real>,
    /// The scenario file as an absolute path, for the checkpoints.
    source_absolute: PathBuf,
}

/// The start of a new run: the run directory claimed, the resolved scenario written, the state
/// at t = 0 measured and its snapshot written.
fn begin(scene: &mut Scene, options: &RunOptions) -> Result<Opening, RunError> {
    let mut dir = RunDirectory::create(
        &options.out_dir,
        &scene.scenario,
        origin(scene),
        options.force,
    )?;
    let solver = &mut scene.solver;
    let tally = Tally {
        rows: 0,
        particle_steps: 0,
        peak: PeakMemory::of(solver),
        initial_mass: released_mass(solver),
        wall_time_before: 0.0,
        resumes: 0,
    };
    let tables = Tables::new(dir.path());
    let mut observers = Observers::new(solver, &scene.scenario, &tables, None)?;
    solver.evaluate();
    observers.observe(solver)?;
    dir.snapshot_start(solver)?;
    // Where a checkpoint finds the scenario again, from any working directory.
    let source_absolute =
        std::path::absolute(&scene.source).unwrap_or_else(|_| scene.source.clone());
    Ok(Opening {
        dir,
        observers,
        tally,
        within_interval: false,
        every: options.checkpoint_every,
        source_absolute,
    })
}

/// A run taken up from its checkpoint `cp` (with its resolved scenario, checked against it):
/// the run directory continued, the measurements and the solver restored.
fn take_up(
    scene: &mut Scene,
    options: &RunOptions,
    (cp, resolved): (Checkpoint, Resolved),
) -> Result<Opening, RunError> {
    let dir = RunDirectory::continued(
        &options.out_dir,
        &scene.scenario,
        resolved,
        cp.snapshots.0,
        cp.snapshots.1,
    )?;
    let tables = Tables {
        dir: dir.path(),
        continued: Some(&cp.tables),
    };
    let observers = Observers::new(&scene.solver, &scene.scenario, &tables, Some(cp.observers))?;
    scene
        .solver
        .restore(cp.solver)
        .map_err(|e| CheckpointError::Misfit {
            dir: options.out_dir.clone(),
            why: e.to_string(),
        })?;
    let mut tally = cp.tally;
    tally.resumes += 1;
    Ok(Opening {
        dir,
        observers,
        tally,
        within_interval: cp.place == Place::WithinInterval,
        every: options.checkpoint_every.or(cp.every),
        source_absolute: cp.source_absolute,
    })
}

/// The run loop: from one output time to the next until a stop condition holds.
fn run_in_pool(
    scene: Scene,
    options: &RunOptions,
    threads: usize,
    progress: &mut (dyn FnMut(Real, Real) + Send),
    start: Start,
) -> Result<RunOutcome, RunError> {
    let began = Instant::now();
    let mut scene = scene;
    let Opening {
        mut dir,
        mut observers,
        mut tally,
        within_interval,
        every,
        source_absolute,
    } = match start {
        Start::New => begin(&mut scene, options)?,
        Start::Resumed(cp) => take_up(&mut scene, options, *cp)?,
    };
    let Scene {
        scenario,
        source,
        overrides,
        mut solver,
        derived,
        release_top,
        map,
        ..
    } = scene;
    let mut saver = Saver {
        schedule: Schedule::new(every, solver.time()),
        source: &source,
        source_absolute,
        overrides: &overrides,
        scenario_sha256: dir.scenario_sha256().to_string(),
        began,
        saved_rows: None,
    };
    let interrupt = options.interrupt.as_deref();
    let (t_end, interval) = (scenario.end.time, scenario.output.interval);
    let stop = Stop::new(&scenario.end, &scenario.guards);
    let mut failure = None;
    // A checkpoint within an interval goes on to the interval's end before anything is asked.
    let mut go_on = within_interval;
    let stop_reason = loop {
        if !go_on {
            let output = (tally.rows > 0).then(|| Output {
                records: &observers.records,
                failure: failure.as_ref(),
            });
            if let Some(reason) = stop.check(&solver, output, asked_to_stop(interrupt)) {
                if matches!(reason, StopReason::Interrupted { .. }) {
                    saver.at_output_time(&solver, &observers, &dir, &tally, true)?;
                }
                break reason;
            }
        }
        go_on = false;
        let target = ((tally.rows + 1) as Real * interval).min(t_end);
        failure = step_to(
            &mut solver,
            target,
            t_end,
            interrupt,
            &mut tally.particle_steps,
            progress,
        );
        // Stopped short of the output time: the checkpoint is of this state, before the rows
        // of the stop. (At the output time itself it is written after its rows, below: the
        // rows read the last step's rates, which a checkpoint does not hold, so it must be
        // followed by a step.)
        if failure.is_none() && asked_to_stop(interrupt) && !reached(solver.time(), target) {
            saver.write(&solver, &observers, &dir, &tally, Place::WithinInterval)?;
        }
        tally.rows += 1;
        tally.peak.sample(&solver);
        observers.observe(&solver)?;
        dir.snapshot_output(&solver, tally.rows, failure.is_some())?;
        if failure.is_none() {
            let stopping = asked_to_stop(interrupt);
            saver.at_output_time(&solver, &observers, &dir, &tally, stopping)?;
        }
    };
    dir.snapshot_last(&solver)?;
    let wall_time = tally.wall_time_before + began.elapsed().as_secs_f64();
    observers.finish()?;
    let status = stop_reason.status();
    let summary = summary(Ending {
        scenario: &scenario,
        source: &source,
        overrides: &overrides,
        scenario_sha256: dir.scenario_sha256(),
        inputs: dir.inputs(),
        solver: &solver,
        derived,
        release_top,
        map: map.as_ref(),
        stop_reason,
        failure: failure.as_ref(),
        initial_mass: tally.initial_mass,
        observers: &observers,
        run: run_info(wall_time, threads, &tally),
    });
    dir.write_end(
        &observers.envelopes,
        solver.walls().profile(),
        map.as_ref(),
        &summary,
    )?;
    if status == Status::Completed {
        // The run is whole: a checkpoint of it would only run its end again.
        dir.remove(checkpoint::FILE)?;
    }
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

/// Writes the checkpoints of a run.
struct Saver<'a> {
    schedule: Schedule,
    /// The scenario file, as the run named it.
    source: &'a Path,
    /// The same, absolute.
    source_absolute: PathBuf,
    /// The keys set on the command line.
    overrides: &'a [Override],
    scenario_sha256: String,
    /// When this part of the run began.
    began: Instant,
    /// The rows measured when the last checkpoint was written, counting those of the interval
    /// a checkpoint within an interval belongs to: no checkpoint at an output time follows
    /// one within its interval, which would take the rows of a stop for an output time's.
    saved_rows: Option<u64>,
}

impl Saver<'_> {
    /// At an output time: a checkpoint when one is due, or when `stopping` (the run was asked
    /// to stop) and this output time has none yet.
    fn at_output_time(
        &mut self,
        solver: &Solver,
        observers: &Observers,
        dir: &RunDirectory,
        tally: &Tally,
        stopping: bool,
    ) -> Result<(), OutputError> {
        let due = self.schedule.due(solver.time());
        if (due || stopping) && self.saved_rows != Some(tally.rows) {
            self.write(solver, observers, dir, tally, Place::OutputTime)?;
        }
        Ok(())
    }

    /// Writes the checkpoint of the run as it is now.
    fn write(
        &mut self,
        solver: &Solver,
        observers: &Observers,
        dir: &RunDirectory,
        tally: &Tally,
        place: Place,
    ) -> Result<(), OutputError> {
        let mut tally = *tally;
        tally.wall_time_before += self.began.elapsed().as_secs_f64();
        Checkpoint {
            talus_version: env!("CARGO_PKG_VERSION").to_string(),
            source: self.source.to_path_buf(),
            source_absolute: self.source_absolute.clone(),
            overrides: self.overrides.to_vec(),
            scenario_sha256: self.scenario_sha256.clone(),
            every: self.schedule.every(),
            place,
            tally,
            solver: solver.state(),
            observers: observers.state(),
            snapshots: dir.snapshot_state(),
            tables: dir.table_lengths()?,
        }
        .write(dir.path())?;
        self.saved_rows = Some(match place {
            Place::OutputTime => tally.rows,
            Place::WithinInterval => tally.rows + 1,
        });
        Ok(())
    }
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
    while !reached(solver.time(), target) {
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

/// Whether the simulated `time` (s) is at the output time `target` (s), to round-off.
fn reached(time: Real, target: Real) -> bool {
    time >= target - 1e-12 * target.max(1.0)
}

/// The largest heap the solver held at an output time, and its particles then.
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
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

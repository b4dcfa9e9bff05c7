//! `talus run`: a scenario run from start to end into a run directory, with a start-up
//! report, a progress bar and a closing summary on stderr. SIGINT and SIGTERM stop the run
//! after the step in progress, with every result and a checkpoint written (exit 130); a second
//! one exits at once. `talus resume`: a stopped run continued from its checkpoint.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::anyhow;
use indicatif::{ProgressBar, ProgressStyle};
use talus::measure::cut::CutInfluence;
use talus::output::summary::{Status, Summary};
use talus::run::{
    Prepared, RunError, RunOptions, check_directory, checkpoint_of, prepare_model, run_scene,
};
use talus::scenario::Override;
use talus::scenario::scene::DerivedNumerics;

use super::exit::{CliError, INTERRUPTED};

/// Arguments of `talus run`.
#[derive(clap::Args)]
pub struct RunArgs {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    /// Set a scenario key for this run: KEY=VALUE, a dotted key and a TOML value
    /// (repeatable, set in order).
    ///
    /// For instance
    ///
    ///     talus run scenarios/lachamp2002_flume_weir.toml --set end.time=2 \
    ///         --set 'structure[1].height=0.02' --set 'title="a 2 cm weir"' \
    ///         --set 'bed.friction={ kind = "coulomb", angle = 30 }'
    ///
    /// The keys are those of docs/scenario.md; [N] picks the N-th [[structure]], [[release]]
    /// or [[station]], from 1. A string is quoted for TOML inside the shell's quotes. A key
    /// the scenario does not have, or a value of the wrong type or out of range, is refused
    /// (exit 2). The run's scenario.resolved.toml holds the values and lists the keys set, as
    /// does summary.json (`overrides`); `talus resume` sets them again.
    #[arg(
        long = "set",
        value_name = "KEY=VALUE",
        value_parser = set_option,
        verbatim_doc_comment
    )]
    pub set: Vec<Override>,
    /// Run directory (created if missing; one that already holds files is refused, unless
    /// --force). Default: runs/<scenario file name without its extension>.
    #[arg(short, long)]
    pub out: Option<PathBuf>,
    /// Run into a directory that already holds files: the files a run writes there (the
    /// resolved scenario, the CSV tables, the snapshots, summary.json, plots/, report.html) are
    /// removed first; any other file is kept.
    #[arg(long)]
    pub force: bool,
    /// Worker threads; 0 uses all cores.
    #[arg(long, default_value_t = 0, value_parser = super::threads)]
    pub threads: usize,
    /// No start-up report, progress bar or closing summary; errors are still printed.
    #[arg(short, long)]
    pub quiet: bool,
    /// Do not draw the plots and the HTML report at the end (`talus report` makes them
    /// later).
    #[arg(long)]
    pub no_report: bool,
    /// Simulated time between checkpoints (s): `checkpoint.bin` is written at the first output
    /// time at or after each multiple, so that `talus resume` continues a run killed after it.
    /// Without it a checkpoint is written only when the run is stopped by Ctrl-C or SIGTERM.
    #[arg(long, value_parser = super::positive)]
    pub checkpoint_every: Option<f64>,
    /// When stderr is not a terminal (a batch job's log), a progress line every this many
    /// seconds of wall time, with the time left at the current rate.
    #[arg(long, default_value_t = 60.0, value_parser = super::positive)]
    pub progress_every: f64,
}

/// Runs the scenario, writes its run directory and (unless `--no-report`) its report; a run
/// that the solver stopped is [`CliError::Stopped`], after its files are written.
pub fn run(args: RunArgs) -> Result<(), CliError> {
    let out_dir = args
        .out
        .clone()
        .unwrap_or_else(|| super::default_run_dir(&args.scenario, ""));
    let what = format!("running {}", args.scenario.display());
    // A directory in use is refused before the scene is built (a DEM may take a while).
    check_directory(&out_dir, args.force).map_err(|e| refused(e, &what))?;
    let scene = match prepare_model(&args.scenario, &args.set)? {
        Prepared::Slice(scene) => *scene,
        Prepared::DepthAveraged(scene) => return run_depth_averaged_cli(&args, *scene, out_dir),
        Prepared::HandOver(plan) => return run_hand_over_cli(&args, *plan, out_dir),
    };
    if !args.quiet {
        say_start(&args.scenario, &scene.derived, &out_dir);
    }
    let part = Part {
        what,
        out_dir,
        threads: args.threads,
        force: args.force,
        checkpoint_every: args.checkpoint_every,
        quiet: args.quiet,
        no_report: args.no_report,
        progress_every: args.progress_every,
    };
    part.carry_out(|options, progress| run_scene(scene, options, progress))
}

/// `talus run` of a depth-averaged scene: the start-up lines, the run, the closing lines and
/// the report.
fn run_depth_averaged_cli(
    args: &RunArgs,
    scene: talus::scenario::scene::DepthAveragedScene,
    out_dir: PathBuf,
) -> Result<(), CliError> {
    let what = format!("running {}", args.scenario.display());
    if args.checkpoint_every.is_some() {
        return Err(CliError::Input(anyhow!(
            "--checkpoint-every: the depth-averaged model writes no checkpoints (its runs take seconds to minutes)"
        ))
        .context(what));
    }
    let outcome = depth_averaged_part(args, scene, &out_dir, args.force)?;
    depth_averaged_ending(&outcome.summary, &out_dir)
}

/// `talus run` of a hand-over: the depth-averaged approach into `approach/`, then the slice
/// of the kept part into the run directory, each with its closing lines and report.
fn run_hand_over_cli(
    args: &RunArgs,
    plan: talus::run::HandOver,
    out_dir: PathBuf,
) -> Result<(), CliError> {
    let what = format!("running {}", args.scenario.display());
    if args.checkpoint_every.is_some() {
        return Err(CliError::Input(anyhow!(
            "--checkpoint-every: a hand-over's slice starts from the approach's hydrograph; run the slice alone (model = \"slice\") to checkpoint it"
        ))
        .context(what));
    }
    talus::run::claim_hand_over(&out_dir, args.force).map_err(|e| refused(e, &what))?;
    let approach_dir = talus::run::approach_dir(&out_dir);
    if !args.quiet {
        eprintln!(
            "talus: {} (hand-over: the depth-averaged model over the whole path into {}, then the slice of the kept part)",
            args.scenario.display(),
            approach_dir.display()
        );
    }
    let talus::run::HandOver { approach, slice } = plan;
    let outcome = depth_averaged_part(args, *approach, &approach_dir, false)?;
    let scene = match slice.scene(&outcome, &approach_dir)? {
        Ok(scene) => scene,
        Err(talus::run::NoSlice::ApproachStopped(_)) => {
            return depth_averaged_ending(&outcome.summary, &approach_dir);
        }
        Err(no) => {
            if !args.quiet {
                eprintln!("talus: {no}");
                eprintln!("  the approach's results are in {}", approach_dir.display());
            }
            return Ok(());
        }
    };
    if !args.quiet {
        if let Some(h) = &scene.derived.hand_over {
            eprintln!(
                "talus: the slice of s = {} to {} m, fed at s = {} m from t = {} s of the approach (the flow arrives at t = {} s)",
                h.slice_m[0], h.slice_m[1], h.station_s_m, h.slice_start_s, h.arrival_s
            );
        }
        say_start(&args.scenario, &scene.derived, &out_dir);
    }
    let part = Part {
        what,
        out_dir,
        threads: args.threads,
        // The directory was claimed above; the approach's folder in it is the hand-over's own.
        force: true,
        checkpoint_every: None,
        quiet: args.quiet,
        no_report: args.no_report,
        progress_every: args.progress_every,
    };
    part.carry_out(|options, progress| run_scene(scene, options, progress))
}

/// A depth-averaged run into `out_dir` with its start-up lines, progress, closing lines and
/// report.
fn depth_averaged_part(
    args: &RunArgs,
    scene: talus::scenario::scene::DepthAveragedScene,
    out_dir: &Path,
    force: bool,
) -> Result<talus::run::DepthAveragedOutcome, CliError> {
    let what = format!("running {}", args.scenario.display());
    let out_dir = out_dir.to_path_buf();
    let d = &scene.derived;
    if !args.quiet {
        eprintln!("talus: {} (depth-averaged model)", args.scenario.display());
        eprintln!(
            "  particles {}   spacing {:.4e} m   smoothing length {:.4e} m   bed {} segments over {:.1} m   friction {}",
            d.particles,
            d.spacing_m,
            d.smoothing_length_m,
            d.bed_segments,
            d.bed_length_m,
            d.friction
        );
        for w in &d.warnings {
            eprintln!("  warning: {w}");
        }
        eprintln!("  output: {}", out_dir.display());
    }
    let bar = progress_bar(args.quiet);
    let bar_ref = bar.clone();
    let mut log = (bar.is_none() && !args.quiet).then(|| LogLines::new(args.progress_every));
    let mut progress = move |t: f64, t_end: f64| {
        if let Some(b) = &bar_ref {
            b.set_position((1000.0 * t / t_end) as u64);
            b.set_message(format!("t = {t:.3} / {t_end} s"));
        }
        if let Some(line) = log.as_mut().and_then(|l| l.due(t, t_end)) {
            eprintln!("{line}");
        }
    };
    let options = RunOptions {
        out_dir: out_dir.clone(),
        threads: args.threads,
        force,
        interrupt: Some(interrupt_on_signals()),
        checkpoint_every: None,
    };
    let outcome = talus::run::run_depth_averaged(scene, &options, &mut progress)
        .map_err(|e| refused(e, &what))?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let s = &outcome.summary;
    if !args.quiet {
        eprintln!(
            "  {}: {} steps to t = {:.4} s in {:.2} s ({:.2e} particle-steps/s, {} threads)",
            s.stop_reason,
            s.steps,
            s.end_time_s,
            s.run.wall_time_s,
            s.run.particle_steps_per_s,
            s.run.threads
        );
        eprintln!(
            "  runout s = {:.2} m (travel angle {:.1}°), max speed {:.2} m/s, mass balance {:.1e}",
            s.runout.runout_s_m,
            s.runout.travel_angle_deg,
            s.max_speed_m_s,
            s.mass_balance.relative_error
        );
        for p in &s.runout.pressure_runouts {
            eprintln!(
                "  pressure runout {} kPa: s = {:.2} m",
                p.threshold_kpa, p.runout_s_m
            );
        }
        eprintln!("  results in {}", out_dir.display());
    }
    if !args.no_report {
        let files = talus::output::report::write(&out_dir).map_err(|e| {
            CliError::Output(
                anyhow::Error::new(e)
                    .context(format!("drawing the report of {}", out_dir.display())),
            )
        })?;
        if !args.quiet {
            eprintln!("  report: {}", files.html.display());
        }
    }
    Ok(outcome)
}

/// How a depth-averaged run in `out_dir` ended, as `talus run` says it: a stopped or
/// interrupted run is an error after its files are written.
fn depth_averaged_ending(
    s: &talus::output::depth_averaged::DepthAveragedSummary,
    out_dir: &Path,
) -> Result<(), CliError> {
    match (&s.error, s.status) {
        (Some(e), _) => Err(CliError::Stopped(anyhow!(
            "the run stopped: {e}\n  everything written until then is kept in {}",
            out_dir.display()
        ))),
        (None, Status::Interrupted) => Err(CliError::Interrupted(anyhow!(
            "the run was interrupted at t = {:.4} s, before its end\n  everything until then is written in {} (summary.json: \"status\": \"interrupted\")",
            s.end_time_s,
            out_dir.display()
        ))),
        (None, _) => Ok(()),
    }
}

/// A clap value parser: `--set KEY=VALUE`.
fn set_option(setting: &str) -> Result<Override, String> {
    Override::parse("--set", setting)
}

/// Arguments of `talus resume`.
#[derive(clap::Args)]
pub struct ResumeArgs {
    /// The run directory of a run that was stopped (Ctrl-C, SIGTERM, or killed after a
    /// checkpoint): it goes on from its `checkpoint.bin` to its end, with the scenario file it
    /// started from.
    pub run_dir: PathBuf,
    /// Worker threads; 0 uses all cores. The results do not depend on it.
    #[arg(long, default_value_t = 0, value_parser = super::threads)]
    pub threads: usize,
    /// Simulated time between checkpoints (s); default: the run's own.
    #[arg(long, value_parser = super::positive)]
    pub checkpoint_every: Option<f64>,
    /// No start-up line, progress bar or closing summary; errors are still printed.
    #[arg(short, long)]
    /// When stderr is not a terminal (a batch job's log), a progress line every this many
    /// seconds of wall time, with the time left at the current rate.
    #[arg(long, default_value_t = 60.0, value_parser = super::positive)]
    pub progress_every: f64,
    pub quiet: bool,
    /// Do not draw the plots and the HTML report at the end.
    #[arg(long)]
    pub no_report: bool,
}

/// Continues a stopped run from its checkpoint to its end, as `talus run` would have run it.
pub fn resume(args: ResumeArgs) -> Result<(), CliError> {
    let (time, source) = checkpoint_of(&args.run_dir).map_err(|e| CliError::Input(e.into()))?;
    if !args.quiet {
        eprintln!(
            "talus: resuming {} ({}) from its checkpoint at t = {time:.4} s",
            args.run_dir.display(),
            source.display()
        );
    }
    let part = Part {
        what: format!("resuming {}", args.run_dir.display()),
        out_dir: args.run_dir.clone(),
        threads: args.threads,
        force: false,
        checkpoint_every: args.checkpoint_every,
        quiet: args.quiet,
        no_report: args.no_report,
        progress_every: args.progress_every,
    };
    part.carry_out(talus::run::resume)
}

/// What `talus run` and `talus resume` share: a part of a run, from a start or a checkpoint
/// to the end, with the progress bar, the signals, the closing summary and the report.
struct Part {
    /// What is done, for the error's context.
    what: String,
    out_dir: PathBuf,
    threads: usize,
    force: bool,
    checkpoint_every: Option<f64>,
    quiet: bool,
    no_report: bool,
    /// Wall seconds between the progress lines of a log (stderr not a terminal).
    progress_every: f64,
}

impl Part {
    fn carry_out(
        self,
        body: impl FnOnce(
            &RunOptions,
            &mut (dyn FnMut(f64, f64) + Send),
        ) -> Result<talus::run::RunOutcome, RunError>,
    ) -> Result<(), CliError> {
        let Self {
            what,
            out_dir,
            threads,
            force,
            checkpoint_every,
            quiet,
            no_report,
            progress_every,
        } = self;
        let bar = progress_bar(quiet);
        let bar_ref = bar.clone();
        let mut log = (bar.is_none() && !quiet).then(|| LogLines::new(progress_every));
        let interrupt = interrupt_on_signals();
        let heard = Arc::clone(&interrupt);
        let mut told = false;
        let mut rate = RateNote::new();
        let mut progress = move |t: f64, t_end: f64| {
            if let Some(b) = &bar_ref {
                b.set_position((1000.0 * t / t_end) as u64);
                b.set_message(format!("t = {t:.3} / {t_end} s"));
            }
            if let Some(line) = log.as_mut().and_then(|l| l.due(t, t_end)) {
                eprintln!("{line}");
            }
            if let Some(note) = rate.due(t, t_end) {
                match &bar_ref {
                    Some(b) => b.println(note),
                    None if !quiet => eprintln!("{note}"),
                    None => {}
                }
            }
            if !told && heard.load(Ordering::Relaxed) {
                told = true;
                let note = format!(
                    "  interrupted at t = {t:.4} s: writing the results (a second Ctrl-C quits at once)"
                );
                match &bar_ref {
                    Some(b) => b.println(note),
                    None if !quiet => eprintln!("{note}"),
                    None => {}
                }
            }
        };
        let options = RunOptions {
            out_dir: out_dir.clone(),
            threads,
            force,
            interrupt: Some(interrupt),
            checkpoint_every,
        };
        let outcome = body(&options, &mut progress).map_err(|e| refused(e, &what))?;
        if let Some(b) = bar {
            b.finish_and_clear();
        }
        if !quiet {
            say_end(&outcome.summary, &out_dir);
        }
        if !no_report {
            // Also after a failed run: the report says why it stopped. Whatever goes wrong
            // here, it is with the files the run has just written, so it is an output failure.
            let files = talus::output::report::write(&out_dir).map_err(|e| {
                CliError::Output(
                    anyhow::Error::new(e)
                        .context(format!("drawing the report of {}", out_dir.display())),
                )
            })?;
            if !quiet {
                eprintln!("  report: {}", files.html.display());
            }
        }
        match (&outcome.failure, outcome.summary.status) {
            (Some(e), _) => Err(CliError::Stopped(anyhow!(
                "the run stopped: {e}\n  everything written until then is kept in {}",
                out_dir.display()
            ))),
            (None, Status::Interrupted) => Err(CliError::Interrupted(anyhow!(
                "the run was interrupted at t = {:.4} s, before its end\n  everything until then is written in {} (summary.json: \"status\": \"interrupted\"); `talus resume {}` continues it",
                outcome.summary.end_time_s,
                out_dir.display(),
                out_dir.display()
            ))),
            // A stop of the run's own, not the solver's: the dilation guard.
            (None, Status::Failed) => Err(CliError::Stopped(anyhow!(
                "the run stopped: {}\n  everything written until then is kept in {}",
                outcome.summary.stop_reason,
                out_dir.display()
            ))),
            (None, _) => Ok(()),
        }
    }
}

/// The cost of a run at the rate measured over its first seconds, said once: the wall time to
/// its end time if the step stays as it is (a run may end sooner, at rest or steady).
struct RateNote {
    began: std::time::Instant,
    /// Simulated time when this part of the run began (s); `None` until the first call.
    t0: Option<f64>,
    said: bool,
}

impl RateNote {
    /// Wall time measured before the rate is said (s): long enough to cover the start-up
    /// steps, short enough to be read before a coffee.
    const AFTER_S: f64 = 5.0;

    fn new() -> Self {
        Self {
            began: std::time::Instant::now(),
            t0: None,
            said: false,
        }
    }

    /// The note, once, at the first call after [`RateNote::AFTER_S`] of wall time.
    fn due(&mut self, t: f64, t_end: f64) -> Option<String> {
        let t0 = *self.t0.get_or_insert(t);
        let wall = self.began.elapsed().as_secs_f64();
        if self.said || wall < Self::AFTER_S || t <= t0 || t >= t_end {
            return None;
        }
        self.said = true;
        let rest = wall * (t_end - t) / (t - t0);
        Some(format!(
            "  rate: {:.3e} s simulated per wall second; at this rate the end time is {} away (sooner if the flow comes to rest or to a steady state, later if the step shrinks)",
            (t - t0) / wall,
            wall_time(rest)
        ))
    }
}

/// The progress lines of a run whose stderr is a log, not a terminal: one every `every`
/// seconds of wall time, with the simulated time, the fraction done and the time left to the
/// end time at the rate of the last interval. A run that ends at rest or at a steady state
/// (`end.rest_speed`, `end.steady`) may stop well before its end time, and the line says so
/// rather than promise the end time.
struct LogLines {
    every: f64,
    began: std::time::Instant,
    /// Wall and simulated time of the last line (s).
    last: Option<(f64, f64)>,
}

impl LogLines {
    fn new(every: f64) -> Self {
        Self {
            every,
            began: std::time::Instant::now(),
            last: None,
        }
    }

    fn due(&mut self, t: f64, t_end: f64) -> Option<String> {
        let wall = self.began.elapsed().as_secs_f64();
        let (w0, t0) = *self.last.get_or_insert((0.0, t));
        if wall - w0 < self.every {
            return None;
        }
        self.last = Some((wall, t));
        let left = if t > t0 {
            format!(
                "{} to the end time at the last {:.0} s's rate (the run ends sooner if the flow comes to rest or to a steady state, where the scenario's end asks for it)",
                wall_time((wall - w0) * (t_end - t) / (t - t0)),
                wall - w0
            )
        } else {
            "no simulated time passed since the last line".into()
        };
        Some(format!(
            "  t = {t:.4} / {t_end} s ({:.1} %), {} of wall time; {left}",
            100.0 * t / t_end,
            wall_time(wall)
        ))
    }
}

/// A wall time in words: seconds, minutes or hours.
fn wall_time(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

/// The exit of a run that could not be made, in the context of `what` it was doing.
fn refused(e: RunError, what: &str) -> CliError {
    match e {
        RunError::NotEmpty { .. } => CliError::Input(anyhow!(
            "{e}; pass --force to remove what a run wrote there (other files are kept), or choose another -o"
        )),
        e => CliError::from(e),
    }
    .context(what.to_string())
}

/// A flag that SIGINT and SIGTERM set, for the run to stop after the step in progress and
/// write its results; while it is set, a second signal exits at once with [`INTERRUPTED`]
/// (what is written by then is whole: every file is written complete or not at all).
pub(super) fn interrupt_on_signals() -> Arc<AtomicBool> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    use signal_hook::flag;
    let stop = Arc::new(AtomicBool::new(false));
    for (signal, name) in [(SIGINT, "SIGINT"), (SIGTERM, "SIGTERM")] {
        // The shutdown is registered first, so that it reads the flag before this signal sets
        // it: set already, this is the second signal.
        let installed =
            flag::register_conditional_shutdown(signal, i32::from(INTERRUPTED), Arc::clone(&stop))
                .and_then(|_| flag::register(signal, Arc::clone(&stop)));
        if let Err(e) = installed {
            // The run goes on: it cannot be stopped cleanly by this signal, that is all.
            eprintln!(
                "warning: cannot handle {name} ({e}); it may end the run without its summary"
            );
        }
    }
    stop
}

/// A progress bar on stderr, only when it is a terminal and the run is not quiet.
fn progress_bar(quiet: bool) -> Option<ProgressBar> {
    if quiet || !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = ProgressBar::new(1000);
    bar.set_style(
        ProgressStyle::with_template("  [{elapsed_precise}] {bar:40} {msg} (eta {eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    Some(bar)
}

/// The start-up report: the derived numerics, the terrain extracted from a DEM, the run
/// directory.
fn say_start(scenario: &Path, d: &DerivedNumerics, out_dir: &Path) {
    let l = &d.initial_time_step_limits_s;
    eprintln!("talus: {}", scenario.display());
    eprintln!(
        "  particles {}   h = {:.4e} m   support 2h = {:.4e} m   particle mass = {:.4e} kg/m   wall segments {}",
        d.particles, d.h_m, d.support_m, d.particle_mass_kg_per_m, d.wall_segments
    );
    eprintln!(
        "  time-step limits at start: acoustic {:.3e} s, force {:.3e} s, viscous {:.3e} s",
        l.acoustic, l.force, l.viscous
    );
    eprintln!(
        "  cost: at least {} steps (end time over the first step), {:.2e} particle-steps",
        d.estimated_steps,
        d.estimated_steps as f64 * d.particles as f64
    );
    if let Some(f) = &d.flow_scale
        && let (Some(v_c), Some(zeta0), Some(zeta1)) = (
            f.critical_speed_m_s,
            f.zeta_max_rest_pa_s,
            f.zeta_max_flow_pa_s,
        )
    {
        eprintln!(
            "  Mohr–Coulomb caps as run: v_c = {v_c:.4} m/s, ζ⁰_max = {zeta0:.4e} Pa·s, ζ¹_max = {zeta1:.4e} Pa·s; flow scale d = {:.4} m ({}), V = {:.4} m/s (drop {:.4} m)",
            f.depth_m, f.depth_from, f.speed_m_s, f.drop_m
        );
    }
    for w in &d.warnings {
        eprintln!("  warning: {w}");
    }
    if let Some(p) = &d.dem_profile {
        eprintln!(
            "  terrain: {} along {}{}: {} samples every {} m, simplified to {} segments (tolerance {} m, largest elevation error {:.4} m)",
            p.dem,
            p.path,
            if p.path_reversed {
                " (path flipped to run downhill)"
            } else {
                ""
            },
            p.samples,
            p.spacing_m,
            p.segments,
            p.simplify_tolerance_m,
            p.simplify_max_error_m
        );
    }
    eprintln!("  output: {}", out_dir.display());
}

/// The closing summary: how the run ended, its headline results, the guards that acted and
/// whether a cut terrain influenced it.
fn say_end(s: &Summary, out_dir: &Path) {
    eprintln!(
        "  {}: {} steps to t = {:.4} s in {:.1} s ({:.2e} particle-steps/s, {} threads)",
        s.stop_reason,
        s.steps,
        s.end_time_s,
        s.run.wall_time_s,
        s.run.particle_steps_per_s,
        s.run.threads
    );
    eprintln!(
        "  runout s = {:.3} m (travel angle {:.1}°), max speed {:.3} m/s, wall guard {} times, outflow {} particles, escaped {}",
        s.runout.runout_s_m,
        s.runout.travel_angle_deg,
        s.max_speed_m_s,
        s.guards.wall_guard,
        s.particles.outflow_downstream + s.particles.outflow_upstream,
        s.particles.escaped
    );
    if let Some(zeta) = s.guards.viscosity_cap_last_pa_s {
        eprintln!(
            "  viscous_step = cap_viscosity: apparent viscosity lowered in {} particle-steps, to {:.3} Pa·s (at ρ₀) in the last step",
            s.guards.viscosity_capped_particle_steps, zeta
        );
    }
    if let Some(d) = &s.guards.dilation {
        eprintln!(
            "  warning: the material dilated: at t = {} s {:.1} % of its interior's mass, between s = {:.3} and {:.3} m, had a fill below guards.min_fill = {} (median fill {:.3}); the most was {:.1} % at t = {} s. numerics.tension = true keeps a granular layer dense; guards.dilation = \"stop\" stops such a run",
            d.first_time_s,
            100.0 * d.first_fraction,
            d.first_from_s_m,
            d.first_to_s_m,
            d.min_fill,
            d.first_median_fill,
            100.0 * d.largest_fraction,
            d.largest_time_s
        );
    }
    if let Some(c) = &s.terrain_cut {
        say_cut(c);
    }
    eprintln!("  results in {}", out_dir.display());
}

/// Whether the terrain cut to `terrain.keep` influenced the run, and by what signs.
fn say_cut(c: &CutInfluence) {
    let [a, b] = c.kept_m;
    if c.influenced {
        eprintln!("  terrain.keep = [{a}, {b}] m influenced the run:");
        for sign in &c.signs {
            eprintln!("    {sign}");
        }
    } else {
        eprintln!(
            "  terrain.keep = [{a}, {b}] m: no sign that the cut influenced the run (no outflow through a cut end, no end wall at a cut end loaded, every dead zone downstream of s = {:.4} m)",
            c.dead_zone_limit_m
        );
    }
}

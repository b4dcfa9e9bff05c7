//! The `talus` command line: a thin layer over the library.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Parser, Subcommand};
use talus::run::{RunError, RunOptions, prepare, run_scene};

/// SPH simulation of dry granular flows on terrain profiles and their load on defence
/// structures.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// A `talus bench` case.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
#[value(rename_all = "snake_case")]
enum BenchCase {
    /// A water column a × 2a (a = 0.1 m) in a closed tank.
    DamBreak,
    /// A block of glass beads on the paper's 30° flume, Table 1 rheology.
    Granular,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario and write its results to a run directory.
    Run {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Run directory. Default: runs/<scenario name>.
        #[arg(short, long)]
        out: Option<PathBuf>,
        /// Worker threads (default: all cores).
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// No progress bar, no start-up report.
        #[arg(short, long)]
        quiet: bool,
        /// Do not draw the plots and the HTML report at the end (`talus report` makes them
        /// later).
        #[arg(long)]
        no_report: bool,
    },
    /// Measure solver throughput (particle-steps per second, wall seconds per simulated second,
    /// bytes per particle) on a water dam break and a granular flume block.
    Bench {
        /// Particle counts, comma-separated.
        #[arg(long, value_delimiter = ',', default_value = "10000,100000,1000000")]
        sizes: Vec<usize>,
        /// Thread counts, comma-separated.
        #[arg(long, value_delimiter = ',', default_value = "1,2")]
        threads: Vec<usize>,
        /// Steps per timed batch.
        #[arg(long, default_value_t = 20)]
        steps: usize,
        /// Timed batches (the figures are their medians).
        #[arg(long, default_value_t = 5)]
        repeats: usize,
        /// Simulated time (s) to run before timing, so that the flow is under way: 0 times the
        /// first steps from the initial lattice; 0.1 has the dam-break column half collapsed
        /// (T = t √(2g/a) = 1.4) and the granular block sliding.
        #[arg(long, default_value_t = 0.0)]
        flow_time: f64,
        /// Cases, comma-separated: `dam_break`, `granular`.
        #[arg(long, value_delimiter = ',', default_value = "dam_break,granular")]
        cases: Vec<BenchCase>,
    },
    /// Run a scenario at successive particle spacings: each run's cost, its headline results
    /// and their estimated error, and the chart of error against wall time.
    Converge {
        /// The scenario file (TOML); its `numerics.dx` is the finest spacing unless `--dx`.
        scenario: PathBuf,
        /// Spacings to run (m), comma-separated.
        #[arg(long, value_delimiter = ',')]
        dx: Option<Vec<f64>>,
        /// Number of spacings: the scenario's dx and dx × 2, × 4, … (ignored with --dx).
        #[arg(long, default_value_t = 3)]
        levels: u32,
        /// Relative error (%) a result must be within; names the coarsest spacing that is.
        #[arg(long)]
        tolerance: Option<f64>,
        /// Also run each level with this TOML override (`key=value`), repeatable, e.g.
        /// `--compare numerics.gradient_correction=true`.
        #[arg(long)]
        compare: Vec<String>,
        /// An earlier study to draw on the same axes, dashed: `LABEL=PATH` of its
        /// convergence.csv (repeatable), e.g. `--before "before 0d33ebe=old/convergence.csv"`.
        #[arg(long)]
        before: Vec<String>,
        /// Output directory. Default: runs/<scenario name>-converge.
        #[arg(short, long)]
        out: Option<PathBuf>,
        /// Worker threads (default: all cores).
        #[arg(long, default_value_t = 0)]
        threads: usize,
    },
    /// Run the verification and validation cases against their references and write a
    /// validation report; exit 1 when a result leaves its band.
    Validate {
        /// The CI-sized subset (a few minutes) instead of the whole set.
        #[arg(long)]
        quick: bool,
        /// Report directory. Default: validation/quick or validation/full.
        #[arg(short, long)]
        out: Option<PathBuf>,
        /// Worker threads (default: all cores).
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Only this case of the set (repeat for several), e.g. `flume_weirs`.
        #[arg(long = "case")]
        cases: Vec<String>,
        /// Runs of one case at once, sharing the threads (a sweep of small scenes goes
        /// faster as one-thread runs side by side; results do not change).
        #[arg(long, default_value_t = 1)]
        jobs: usize,
        /// Particle spacing of the flume cases (m). Default 0.0015 (Table 1).
        #[arg(long)]
        flume_dx: Option<f64>,
        /// Speed of sound of the flume cases (m/s). Default 20 (Table 1); the frictionless bed's
        /// run raises it to ten times its stream's free-fall speed at the weir.
        #[arg(long)]
        flume_sound_speed: Option<f64>,
        /// numerics.viscous_step of the flume cases: cap_viscosity (default) or limit_step.
        #[arg(long)]
        flume_viscous_step: Option<String>,
    },
    /// Rebuild the plots (PNG and SVG) and `report.html` of a finished run from its files,
    /// without re-running.
    Report {
        /// The run directory.
        run_dir: PathBuf,
    },
    /// Sample a DEM along a flow path: the profile z(s) as CSV, and optionally a plot.
    Profile {
        /// DEM raster (ESRI ASCII grid, .asc).
        #[arg(long)]
        dem: PathBuf,
        /// Flow path: CSV of x_m,y_m vertices or GeoJSON LineString.
        #[arg(long)]
        path: PathBuf,
        /// Sampling spacing along the path (m). Default: half a DEM cell.
        #[arg(long)]
        spacing: Option<f64>,
        /// Output CSV.
        #[arg(short, long, default_value = "profile.csv")]
        out: PathBuf,
        /// Also write an SVG plot of the profile.
        #[arg(long)]
        plot: Option<PathBuf>,
    },
}

/// Exit codes: 0 success, 1 the run stopped with a diagnosis, 2 bad input, 3 an output could
/// not be written.
fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Profile {
            dem,
            path,
            spacing,
            out,
            plot,
        } => match profile(&dem, &path, spacing, &out, plot.as_deref()) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: {e:#}");
                let input = e.downcast_ref::<talus::terrain::TerrainError>().is_some();
                ExitCode::from(if input { 2 } else { 3 })
            }
        },
        Command::Bench {
            sizes,
            threads,
            steps,
            repeats,
            flow_time,
            cases,
        } => {
            println!(
                "case,particles,threads,flow_time_s,particle_steps_per_s,wall_s_per_simulated_s,bytes_per_particle,dt_s"
            );
            for case in cases.iter().map(|c| match c {
                BenchCase::DamBreak => "dam break",
                BenchCase::Granular => "granular flume",
            }) {
                for &n in &sizes {
                    let toml = if case == "dam break" {
                        talus::bench::dam_break_scenario(n)
                    } else {
                        talus::bench::granular_scenario(n)
                    };
                    for &t in &threads {
                        match talus::bench::measure(case, &toml, t, steps, repeats, flow_time) {
                            Ok(r) => println!(
                                "{},{},{},{},{:.4e},{:.4e},{:.1},{:.3e}",
                                r.case,
                                r.particles,
                                r.threads,
                                flow_time,
                                r.particle_steps_per_s,
                                r.wall_per_simulated_s,
                                r.bytes_per_particle,
                                r.dt
                            ),
                            Err(e) => {
                                eprintln!("error: {e}");
                                return ExitCode::from(1);
                            }
                        }
                    }
                }
            }
            ExitCode::SUCCESS
        }
        Command::Converge {
            scenario,
            dx,
            levels,
            tolerance,
            compare,
            before,
            out,
            threads,
        } => {
            let mut earlier = Vec::new();
            for b in &before {
                let Some((label, path)) = b.split_once('=') else {
                    eprintln!("error: --before {b:?}: expected LABEL=PATH of a convergence.csv");
                    return ExitCode::from(2);
                };
                earlier.push(talus::converge::Before {
                    label: label.to_string(),
                    csv: PathBuf::from(path),
                });
            }
            let spacings = match dx {
                Some(v) => v,
                None => match talus::scenario::Scenario::load(&scenario) {
                    Ok(s) => (0..levels.max(1))
                        .map(|k| s.numerics.dx * 2f64.powi(k as i32))
                        .collect(),
                    Err(e) => {
                        eprintln!("error: {e}");
                        return ExitCode::from(2);
                    }
                },
            };
            if let Some(bad) = spacings.iter().find(|d| !(d.is_finite() && **d > 0.0)) {
                eprintln!("error: --dx: expected positive spacings in m, got {bad}");
                return ExitCode::from(2);
            }
            let dir = out.unwrap_or_else(|| {
                let stem = scenario
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "run".into());
                PathBuf::from("runs").join(format!("{stem}-converge"))
            });
            let mut progress = |option: &str, dx: f64| eprintln!("  run: Δx = {dx} m ({option}) …");
            match talus::converge::converge(
                &scenario,
                &spacings,
                &compare,
                tolerance.map(|t| t / 100.0),
                &earlier,
                &dir,
                threads,
                &mut progress,
            ) {
                Ok(c) => {
                    for l in &c.levels {
                        eprintln!(
                            "  {} Δx = {} m: {} particles, {:.1} s, {:.2e} particle-steps, {} bytes; {}",
                            l.option,
                            l.dx,
                            l.particles,
                            l.wall_time_s,
                            l.particle_steps as f64,
                            l.peak_bytes,
                            l.results
                                .iter()
                                .zip(&l.errors)
                                .filter(|(r, _)| r.1.is_finite())
                                .map(|(r, e)| format!(
                                    "{} = {:.4} (error {:.2} %)",
                                    r.0,
                                    r.1,
                                    100.0 * e
                                ))
                                .collect::<Vec<_>>()
                                .join(", ")
                        );
                    }
                    for m in &c.chosen {
                        eprintln!("  {m}");
                    }
                    eprintln!("results: {}", dir.join("convergence.md").display());
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    let input = matches!(
                        e,
                        talus::converge::ConvergeError::Scenario { .. }
                            | talus::converge::ConvergeError::Option { .. }
                            | talus::converge::ConvergeError::Before { .. }
                    );
                    ExitCode::from(if input { 2 } else { 1 })
                }
            }
        }
        Command::Validate {
            quick,
            out,
            threads,
            cases,
            jobs,
            flume_dx,
            flume_sound_speed,
            flume_viscous_step,
        } => {
            let dir = out.unwrap_or_else(|| {
                PathBuf::from("validation").join(if quick { "quick" } else { "full" })
            });
            let mut flume = talus::validate::FlumeNumerics::default();
            for (flag, value) in [
                ("--flume-dx", flume_dx),
                ("--flume-sound-speed", flume_sound_speed),
            ] {
                if let Some(v) = value
                    && !(v > 0.0 && v.is_finite())
                {
                    eprintln!("error: {flag} must be a positive number, got {v}");
                    return ExitCode::from(2);
                }
            }
            flume.dx = flume_dx.unwrap_or(flume.dx);
            flume.sound_speed = flume_sound_speed.unwrap_or(flume.sound_speed);
            if let Some(key) = flume_viscous_step {
                flume.viscous_step = match key.as_str() {
                    "limit_step" => talus::sph::params::ViscousStep::LimitStep,
                    "cap_viscosity" => talus::sph::params::ViscousStep::CapViscosity,
                    other => {
                        eprintln!(
                            "error: --flume-viscous-step must be limit_step or cap_viscosity, got {other:?}"
                        );
                        return ExitCode::from(2);
                    }
                };
            }
            let options = talus::validate::ValidateOptions {
                full: !quick,
                cases,
                threads,
                jobs,
                flume,
            };
            let mut progress = |case: &str| eprintln!("  case {case} …");
            match talus::validate::validate(&dir, &options, &mut progress) {
                Ok(v) => {
                    for c in &v.checks {
                        let mark = match c.pass {
                            Some(true) => "pass",
                            Some(false) => "FAIL",
                            None => "info",
                        };
                        eprintln!(
                            "  [{mark}] {}: {} — talus {} against {} ({}; band {})",
                            c.case, c.quantity, c.result, c.reference, c.difference, c.band
                        );
                    }
                    eprintln!("report: {}", v.report.display());
                    if v.passed() {
                        ExitCode::SUCCESS
                    } else {
                        eprintln!("error: a result left its band");
                        ExitCode::from(1)
                    }
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(3)
                }
            }
        }
        Command::Report { run_dir } => match talus::output::report::write(&run_dir) {
            Ok(files) => {
                eprintln!(
                    "report: {} ({} plots in {})",
                    files.html.display(),
                    files.plots.len(),
                    run_dir.join("plots").display()
                );
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: report of {}: {e}", run_dir.display());
                let input = !matches!(e, talus::output::report::ReportError::Output(_));
                ExitCode::from(if input { 2 } else { 3 })
            }
        },
        Command::Run {
            scenario,
            out,
            threads,
            quiet,
            no_report,
        } => match run(scenario, out, threads, quiet, no_report) {
            Ok(code) => code,
            Err(e) => {
                eprintln!("error: {e:#}");
                let input = e.downcast_ref::<talus::scenario::ScenarioError>().is_some()
                    || matches!(e.downcast_ref::<RunError>(), Some(RunError::Scenario(_)));
                ExitCode::from(if input { 2 } else { 3 })
            }
        },
    }
}

fn profile(
    dem: &std::path::Path,
    path: &std::path::Path,
    spacing: Option<f64>,
    out: &std::path::Path,
    plot: Option<&std::path::Path>,
) -> anyhow::Result<()> {
    if let Some(s) = spacing
        && !(s.is_finite() && s > 0.0)
    {
        return Err(talus::terrain::TerrainError::Csv {
            origin: "--spacing".into(),
            line: 0,
            message: format!("expected a positive spacing in m, got {s}"),
        }
        .into());
    }
    let grid = talus::terrain::read_dem(dem)?;
    let line = talus::terrain::path::read(path)?;
    let ex = talus::terrain::extract::extract(&grid, &line, spacing)?;
    if ex.reversed {
        eprintln!(
            "note: {} runs uphill; it was flipped so that s grows downhill",
            path.display()
        );
    }
    talus::output::profile::write_csv(
        out,
        &ex,
        &dem.display().to_string(),
        &path.display().to_string(),
    )?;
    let last = ex.samples.last().map_or(0.0, |p| p.s);
    eprintln!(
        "{} samples every {} m over {:.1} m of path, z {:.1} m to {:.1} m: {}",
        ex.samples.len(),
        ex.spacing,
        last,
        ex.samples[0].z,
        ex.samples[ex.samples.len() - 1].z,
        out.display()
    );
    if let Some(p) = plot {
        let title = format!("{} along {}", dem.display(), path.display());
        talus::output::profile::write_svg(p, &ex, &title)?;
        eprintln!("plot: {}", p.display());
    }
    Ok(())
}

fn run(
    scenario: PathBuf,
    out: Option<PathBuf>,
    threads: usize,
    quiet: bool,
    no_report: bool,
) -> anyhow::Result<ExitCode> {
    let scene = prepare(&scenario)?;
    let out_dir = out.unwrap_or_else(|| {
        let stem = scenario
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "run".into());
        PathBuf::from("runs").join(stem)
    });
    if !quiet {
        let d = &scene.derived;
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
    let bar = if !quiet && std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(1000);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "  [{elapsed_precise}] {bar:40} {msg} (eta {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(bar)
    } else {
        None
    };
    let bar_ref = bar.clone();
    let mut progress = move |t: f64, t_end: f64| {
        if let Some(b) = &bar_ref {
            b.set_position((1000.0 * t / t_end) as u64);
            b.set_message(format!("t = {t:.3} / {t_end} s"));
        }
    };
    let outcome = run_scene(
        scene,
        &RunOptions {
            out_dir: out_dir.clone(),
            threads,
        },
        &mut progress,
    )
    .with_context(|| format!("running {}", scenario.display()))?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let s = &outcome.summary;
    if !quiet {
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
        if let Some(c) = &s.terrain_cut {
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
        eprintln!("  results in {}", out_dir.display());
    }
    if !no_report {
        // Also after a failed run: the report says why it stopped.
        let files = talus::output::report::write(&out_dir)
            .with_context(|| format!("drawing the report of {}", out_dir.display()))?;
        if !quiet {
            eprintln!("  report: {}", files.html.display());
        }
    }
    if let Some(e) = &outcome.failure {
        eprintln!("error: the run stopped: {e}");
        eprintln!(
            "  everything written until then is kept in {}",
            out_dir.display()
        );
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

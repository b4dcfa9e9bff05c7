//! `talus converge`: one scenario at successive particle spacings (and optional TOML
//! overrides), each run's cost and headline results with their estimated error, and the
//! chart of error against wall time.

use std::path::PathBuf;

use talus::converge::{Before, Convergence, Level};

use super::exit::CliError;

/// Arguments of `talus converge`.
#[derive(clap::Args)]
pub struct ConvergeArgs {
    /// The scenario file (TOML); its `numerics.dx` is the finest spacing unless `--dx`.
    pub scenario: PathBuf,
    /// Spacings to run (m), comma-separated, in any order (run coarse to fine); the
    /// scenario's `numerics.dx` and `--levels` are then ignored.
    #[arg(long, value_delimiter = ',', value_parser = super::positive)]
    pub dx: Option<Vec<f64>>,
    /// Number of spacings: the scenario's dx and dx × 2, × 4, … (ignored with --dx).
    #[arg(long, default_value_t = 3, value_parser = super::at_least_one)]
    pub levels: usize,
    /// Relative error (%) a result must be within; names, per option and result, the
    /// coarsest spacing that is.
    #[arg(long)]
    pub tolerance: Option<f64>,
    /// Also run every spacing with this TOML override (`key=value`, read as `talus run --set`
    /// reads it), e.g. `--compare numerics.gradient_correction=true`. Repeatable: each
    /// override is a series of its own, beside the scenario as given.
    #[arg(long)]
    pub compare: Vec<String>,
    /// An earlier study to draw on the same axes, dashed: `LABEL=PATH` of its
    /// convergence.csv (repeatable), e.g. `--before "before=old/convergence.csv"`.
    #[arg(long, value_parser = parse_before)]
    pub before: Vec<Before>,
    /// Output directory. Default: runs/<scenario file name without its extension>-converge.
    #[arg(short, long)]
    pub out: Option<PathBuf>,
    /// Read each run whose folder already holds a completed run of the same resolved
    /// scenario (same options, spacing and input files) instead of running it again: a study
    /// that stopped goes on where it was, and one already made is tabulated and drawn anew.
    #[arg(long)]
    pub reuse: bool,
    /// Worker threads of each run; 0 uses all cores.
    #[arg(long, default_value_t = 0, value_parser = super::threads)]
    pub threads: usize,
}

/// A clap value parser: `LABEL=PATH` of an earlier study's convergence.csv.
fn parse_before(value: &str) -> Result<Before, String> {
    let (label, path) = value
        .split_once('=')
        .ok_or("expected LABEL=PATH of a convergence.csv")?;
    Ok(Before {
        label: label.to_string(),
        csv: PathBuf::from(path),
    })
}

/// Runs the study into its directory and prints each run and, with a tolerance, the
/// coarsest spacing within it.
pub fn converge(args: ConvergeArgs) -> Result<(), CliError> {
    let spacings = match args.dx {
        Some(v) => v,
        None => {
            let dx = talus::scenario::Scenario::load(&args.scenario)?.spacing();
            (0..args.levels).map(|k| dx * 2f64.powi(k as i32)).collect()
        }
    };
    let dir = args
        .out
        .unwrap_or_else(|| super::default_run_dir(&args.scenario, "-converge"));
    let mut progress = |option: &str, dx: f64| eprintln!("  run: Δx = {dx} m ({option}) …");
    let c = talus::converge::converge(
        &args.scenario,
        &spacings,
        &args.compare,
        args.tolerance.map(|t| t / 100.0),
        &args.before,
        &dir,
        args.threads,
        args.reuse,
        &mut progress,
    )?;
    say_study(&c);
    eprintln!("results: {}", dir.join("convergence.md").display());
    Ok(())
}

/// One line per run, then the spacings chosen by the tolerance.
fn say_study(c: &Convergence) {
    for l in &c.levels {
        eprintln!(
            "  {} Δx = {} m: {} particles, {:.1} s, {:.2e} particle-steps, {} bytes; {}",
            l.option,
            l.dx,
            l.particles,
            l.wall_time_s,
            l.particle_steps as f64,
            l.peak_bytes,
            results(l)
        );
    }
    for m in &c.chosen {
        eprintln!("  {m}");
    }
}

/// A run's headline results that it has, each with its estimated error.
fn results(l: &Level) -> String {
    l.results
        .iter()
        .zip(&l.errors)
        .filter(|(r, _)| r.1.is_finite())
        .map(|(r, e)| {
            if e.is_finite() {
                format!("{} = {:.4} (error {:.2} %)", r.0, r.1, 100.0 * e)
            } else {
                format!("{} = {:.4} (no error estimate)", r.0, r.1)
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

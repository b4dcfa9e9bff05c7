//! `talus size`: the least value of a key for which a result stays within a limit.

use std::path::PathBuf;

use anyhow::anyhow;
use talus::size::{Criterion, SizeError, Sizing, size};

use super::exit::CliError;

/// Arguments of `talus size`.
#[derive(clap::Args)]
pub struct SizeArgs {
    /// The scenario file (TOML). With --ensemble, the ensemble file's scenario is used and
    /// this may be the ensemble file itself.
    pub scenario: PathBuf,
    /// Set a scenario key in every run: KEY=VALUE as for `talus run --set` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// The key to size, dotted as for `talus run --set`.
    #[arg(long, default_value = "structure[1].height")]
    pub key: String,
    /// Lower end of the bracket (the key's unit).
    #[arg(long)]
    pub from: f64,
    /// Upper end of the bracket, where the criterion must hold.
    #[arg(long)]
    pub to: f64,
    /// Width of the bracket at which the bisection stops (the key's unit).
    #[arg(long, value_parser = super::positive)]
    pub tolerance: f64,
    /// The criterion, RESULT<=VALUE: a result of the run (a column of an ensemble's
    /// results.csv), e.g. `runout_s_m<=2850` (the runout stays above chainage 2850 m) or
    /// `structure_dam_mass_over_crest_fraction<=0.01` (at most 1 % of the mass over the crest).
    #[arg(long, value_parser = Criterion::parse)]
    pub holds: Criterion,
    /// Size over this ensemble file: a value holds when the criterion holds in at least
    /// --fraction of its members.
    #[arg(long)]
    pub ensemble: Option<PathBuf>,
    /// With --ensemble: the fraction of members in which the criterion must hold.
    #[arg(long, default_value_t = 0.9)]
    pub fraction: f64,
    /// The design load reported at the answer (a result name). Default: the first
    /// structure's design force.
    #[arg(long)]
    pub load: Option<String>,
    /// Output directory. Default: runs/<scenario file name without its extension>-size.
    #[arg(short, long)]
    pub out: Option<PathBuf>,
    /// Runs at once (an ensemble's members). Default: the machine's cores.
    #[arg(long, value_parser = super::at_least_one)]
    pub jobs: Option<usize>,
    /// Worker threads of each run; 0 uses all cores.
    #[arg(long, default_value_t = 0, value_parser = super::threads)]
    pub threads: usize,
}

/// Sizes, printing each value tried and the answer.
pub fn run(a: SizeArgs) -> Result<(), CliError> {
    let dir = a
        .out
        .clone()
        .unwrap_or_else(|| super::default_run_dir(&a.scenario, "-size"));
    let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
    let s = Sizing {
        scenario: a.scenario.clone(),
        ensemble: a.ensemble.clone(),
        set: a.set.clone(),
        key: a.key.clone(),
        from: a.from,
        to: a.to,
        tolerance: a.tolerance,
        criterion: a.holds.clone(),
        fraction: if a.ensemble.is_some() {
            a.fraction
        } else {
            1.0
        },
        load: a.load.clone(),
    };
    eprintln!(
        "talus: sizing {} in [{}, {}] to {} for {} <= {} into {}",
        s.key,
        s.from,
        s.to,
        s.tolerance,
        s.criterion.result,
        s.criterion.at_most,
        dir.display()
    );
    let stop = super::run::interrupt_on_signals();
    let say = |t: &talus::size::Trial| {
        eprintln!(
            "  {} = {}: {} of {} hold ({}), result {}",
            s.key,
            t.value,
            t.holding,
            t.members,
            if t.holds { "holds" } else { "does not hold" },
            t.result.map_or("–".into(), |v| v.to_string())
        );
    };
    let jobs = if a.ensemble.is_some() {
        a.jobs.unwrap_or(cores)
    } else {
        1
    };
    let threads = if a.ensemble.is_some() && a.threads == 0 {
        1
    } else {
        a.threads
    };
    match size(&s, &dir, jobs, threads, Some(stop), &say) {
        Ok(z) => {
            eprintln!(
                "  least {} = {} (within {}){}",
                s.key,
                z.value,
                s.tolerance,
                z.trials
                    .iter()
                    .find(|t| t.value == z.value)
                    .and_then(|t| Some(format!(
                        "; design load {} = {}",
                        z.load_name.as_deref()?,
                        t.load?
                    )))
                    .unwrap_or_default()
            );
            eprintln!("  results: {}", dir.join("size.md").display());
            Ok(())
        }
        Err(SizeError::Ensemble(e)) => Err(e.into()),
        Err(SizeError::Input(m)) => Err(CliError::Input(anyhow!(m))),
        Err(SizeError::Criterion(m)) => Err(CliError::Stopped(anyhow!(m))),
    }
}

//! `talus ensemble`: plan, run, run one member of, and reduce an ensemble; `--slurm` writes
//! the array job that runs it on a cluster.

use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::Instant;

use anyhow::anyhow;
use talus::ensemble::member::{claim, finished, read_plan, run_member};
use talus::ensemble::slurm::{SlurmOptions, write_scripts};
use talus::ensemble::{EnsembleError, EnsembleFile, Plan, Reduced, reduce, run_members};

use super::exit::CliError;

/// Arguments of `talus ensemble`.
#[derive(clap::Args)]
pub struct EnsembleArgs {
    /// What to do.
    #[command(subcommand)]
    pub action: Action,
}

/// The steps of an ensemble.
#[derive(clap::Subcommand)]
pub enum Action {
    /// Plan, run every member not yet finished (several at a time), and reduce.
    Run(RunArgs),
    /// Write the plan (plan.json, members.csv) and, with --slurm, the array job.
    Plan(PlanArgs),
    /// Run one member of a planned ensemble (what each Slurm task does).
    Member(MemberArgs),
    /// Reduce the finished members to distributions and exceedance probabilities.
    Reduce(ReduceArgs),
}

impl From<EnsembleError> for CliError {
    fn from(e: EnsembleError) -> Self {
        match e {
            EnsembleError::Spec { .. } | EnsembleError::Directory { .. } => Self::Input(e.into()),
            EnsembleError::Member { .. } => Self::Stopped(e.into()),
            EnsembleError::Output(_) => Self::Output(e.into()),
        }
    }
}

/// Arguments of `talus ensemble run`.
#[derive(clap::Args)]
pub struct RunArgs {
    /// The ensemble file (TOML; docs/ensemble.md).
    pub file: PathBuf,
    /// Ensemble directory. Default: runs/<ensemble file name without its extension>.
    #[arg(short, long)]
    pub out: Option<PathBuf>,
    /// Members run at once. Default: the machine's cores.
    #[arg(long, value_parser = super::at_least_one)]
    pub jobs: Option<usize>,
    /// Worker threads of each member.
    #[arg(long, default_value_t = 1, value_parser = super::threads)]
    pub threads: usize,
    /// No line per member.
    #[arg(short, long)]
    pub quiet: bool,
}

/// Arguments of `talus ensemble plan`.
#[derive(clap::Args)]
pub struct PlanArgs {
    /// The ensemble file (TOML).
    pub file: PathBuf,
    /// Ensemble directory. Default: runs/<ensemble file name without its extension>.
    #[arg(short, long)]
    pub out: Option<PathBuf>,
    /// Also write members.sbatch (a Slurm array job, one task a member) and reduce.sbatch.
    #[arg(long)]
    pub slurm: bool,
    /// CPUs of each task, and its member's worker threads.
    #[arg(long, default_value_t = 1, value_parser = super::at_least_one)]
    pub cpus_per_task: usize,
    /// Most tasks running at once (Slurm's --array=…%M).
    #[arg(long, value_parser = super::at_least_one)]
    pub max_running: Option<usize>,
    /// Wall-time limit of a task, in Slurm's format (e.g. 01:00:00).
    #[arg(long)]
    pub time: Option<String>,
    /// Slurm partition.
    #[arg(long)]
    pub partition: Option<String>,
    /// The talus executable the tasks run. Default: this one.
    #[arg(long)]
    pub talus: Option<PathBuf>,
}

/// Arguments of `talus ensemble member`.
#[derive(clap::Args)]
pub struct MemberArgs {
    /// The ensemble directory (with its plan.json).
    pub dir: PathBuf,
    /// The member's number, from 1 (Slurm's $SLURM_ARRAY_TASK_ID).
    #[arg(value_parser = super::at_least_one)]
    pub number: usize,
    /// Worker threads of the member.
    #[arg(long, default_value_t = 1, value_parser = super::threads)]
    pub threads: usize,
}

/// Arguments of `talus ensemble reduce`.
#[derive(clap::Args)]
pub struct ReduceArgs {
    /// The ensemble directory.
    pub dir: PathBuf,
    /// Reduce the members that have finished, even if some have not (the files say how many).
    #[arg(long)]
    pub partial: bool,
}

/// Carries out `talus ensemble …`.
pub fn ensemble(args: EnsembleArgs) -> Result<(), CliError> {
    match args.action {
        Action::Run(a) => run(a),
        Action::Plan(a) => plan(a),
        Action::Member(a) => member(a),
        Action::Reduce(a) => {
            let r = reduce(&a.dir, a.partial)?;
            say_reduced(&r, &a.dir);
            Ok(())
        }
    }
}

/// The plan of the ensemble file, written into `dir`.
fn planned(file: &Path, dir: &Path) -> Result<Plan, CliError> {
    let (spec, text) = EnsembleFile::load(file)?;
    let plan = spec.plan(file, &text)?;
    claim(&plan, dir)?;
    Ok(plan)
}

fn out_dir(file: &Path, out: Option<PathBuf>) -> PathBuf {
    out.unwrap_or_else(|| super::default_run_dir(file, ""))
}

fn run(a: RunArgs) -> Result<(), CliError> {
    let dir = out_dir(&a.file, a.out);
    let plan = planned(&a.file, &dir)?;
    let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
    let jobs = a.jobs.unwrap_or(cores);
    let already = plan
        .members
        .iter()
        .filter(|m| finished(&plan, &dir, m.number).is_some())
        .count();
    let total = plan.members.len();
    eprintln!(
        "talus: ensemble of {} members of {} into {} ({already} finished before), {jobs} at a time, {} threads each",
        total,
        plan.scenario.display(),
        dir.display(),
        a.threads
    );
    let stop = super::run::interrupt_on_signals();
    let began = Instant::now();
    let count = std::sync::atomic::AtomicUsize::new(already);
    let quiet = a.quiet;
    let done = |number: usize, r: &talus::ensemble::MemberRecord| {
        let n = count.fetch_add(1, Ordering::SeqCst) + 1;
        if !quiet {
            let runout = r
                .results
                .iter()
                .find(|x| x.name == "runout_s_m")
                .and_then(|x| x.value)
                .map_or("–".into(), |v| format!("{v:.1} m"));
            eprintln!(
                "  member {number} {}: runout {runout} ({n}/{total}, {:.0} s)",
                r.status,
                began.elapsed().as_secs_f64()
            );
        }
    };
    run_members(&plan, &dir, jobs, a.threads, Some(stop.clone()), &done)?;
    if stop.load(Ordering::SeqCst) {
        return Err(CliError::Interrupted(anyhow!(
            "the ensemble was interrupted: {} of {total} members finished; `talus ensemble run {}` again goes on from there (a member in progress runs again from its start)",
            count.load(Ordering::SeqCst),
            a.file.display()
        )));
    }
    let r = reduce(&dir, false)?;
    say_reduced(&r, &dir);
    Ok(())
}

fn plan(a: PlanArgs) -> Result<(), CliError> {
    let dir = out_dir(&a.file, a.out);
    let plan = planned(&a.file, &dir)?;
    eprintln!(
        "talus: {} members planned in {} (members.csv)",
        plan.members.len(),
        dir.display()
    );
    if a.slurm {
        let abs = std::fs::canonicalize(&dir)
            .map_err(|e| CliError::Output(anyhow!("{}: {e}", dir.display())))?;
        let talus = match a.talus {
            Some(t) => t,
            None => std::env::current_exe().map_err(|e| {
                CliError::Input(anyhow!(
                    "cannot tell this executable's path ({e}): give --talus"
                ))
            })?,
        };
        let options = SlurmOptions {
            talus,
            cpus_per_task: a.cpus_per_task,
            max_running: a.max_running,
            time: a.time,
            partition: a.partition,
        };
        let (members, reduce) = write_scripts(&plan, &abs, &options)?;
        eprintln!("  submit the members, then the reduce once they have all ended well:");
        eprintln!(
            "    job=$(sbatch --parsable {}) && sbatch --dependency=afterok:$job {}",
            members.display(),
            reduce.display()
        );
    }
    Ok(())
}

fn member(a: MemberArgs) -> Result<(), CliError> {
    let plan = read_plan(&a.dir)?;
    let stop = super::run::interrupt_on_signals();
    match run_member(&plan, &a.dir, a.number, a.threads, Some(stop))? {
        Some(r) => {
            eprintln!("talus: member {} {}", a.number, r.status);
            Ok(())
        }
        None => Err(CliError::Interrupted(anyhow!(
            "member {} was interrupted; it runs again from its start next time",
            a.number
        ))),
    }
}

fn say_reduced(r: &Reduced, dir: &Path) {
    eprintln!(
        "  reduced {} completed of {} members{}{}",
        r.completed,
        r.planned,
        if r.stopped.is_empty() {
            String::new()
        } else {
            format!(", {} stopped (left out)", r.stopped.len())
        },
        if r.missing.is_empty() {
            String::new()
        } else {
            format!(", {} not run", r.missing.len())
        }
    );
    if let Some((name, rows)) = &r.load
        && let (Some(first), Some(last)) = (rows.first(), rows.last())
    {
        eprintln!(
            "  P({name} > {:.4}) = {:.3} … P({name} > {:.4}) = {:.3} (load_exceedance.csv)",
            first.0, first.2, last.0, last.2
        );
    }
    eprintln!("  report: {}", dir.join("ensemble.md").display());
}

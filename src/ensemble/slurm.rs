//! The ensemble as a Slurm array job: `members.sbatch` runs member `$SLURM_ARRAY_TASK_ID` of
//! the plan (one task a member, numbered from 1 as the members are), `reduce.sbatch` the
//! reduce once every task has ended well. A task writes only its member's directory, so the
//! tasks need no coordination; the reduce reads what they wrote, as after a local run. A
//! member is deterministic at any thread count, so the reduce's files equal a local run's.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::EnsembleError;
use super::spec::Plan;
use crate::output::atomic;

/// How the array job is asked for.
#[derive(Clone, Debug, PartialEq)]
pub struct SlurmOptions {
    /// The talus executable the tasks run (absolute).
    pub talus: PathBuf,
    /// Worker threads of each member, and the CPUs each task asks for.
    pub cpus_per_task: usize,
    /// Most tasks running at once (`--array=…%M`); `None`: as many as the scheduler gives.
    pub max_running: Option<usize>,
    /// Wall-time limit of one task (`--time`, Slurm's format, e.g. `01:00:00`); `None`: the
    /// partition's.
    pub time: Option<String>,
    /// Partition (`--partition`); `None`: the cluster's default.
    pub partition: Option<String>,
}

/// A shell word: single-quoted unless it is plain.
fn word(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "/._-+=:,".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// Writes `members.sbatch` and `reduce.sbatch` into the ensemble directory `dir` (absolute),
/// and returns their paths.
pub fn write_scripts(
    plan: &Plan,
    dir: &Path,
    o: &SlurmOptions,
) -> Result<(PathBuf, PathBuf), EnsembleError> {
    let logs = dir.join("slurm");
    std::fs::create_dir_all(&logs).map_err(crate::output::OutputError::at(&logs))?;
    let talus = word(&o.talus.to_string_lossy());
    let d = word(&dir.to_string_lossy());
    let mut array = format!("1-{}", plan.members.len());
    if let Some(m) = o.max_running {
        let _ = write!(array, "%{m}");
    }
    let mut head = String::from("#!/bin/bash\n");
    let common = |head: &mut String| {
        if let Some(p) = &o.partition {
            let _ = writeln!(head, "#SBATCH --partition={}", word(p));
        }
        if let Some(t) = &o.time {
            let _ = writeln!(head, "#SBATCH --time={}", word(t));
        }
    };
    let _ = writeln!(
        head,
        "# talus ensemble of {}: one task a member (members.csv), each into members/NNNN/ of {}.\n# A task whose member has finished (its member.json) does nothing: resubmitting runs what is left.\n#SBATCH --job-name=talus-ensemble\n#SBATCH --array={array}\n#SBATCH --cpus-per-task={}\n#SBATCH --output={}/%A_%a.log",
        plan.scenario.display(),
        dir.display(),
        o.cpus_per_task,
        logs.display()
    );
    common(&mut head);
    let _ = writeln!(
        head,
        "set -euo pipefail\nexec {talus} ensemble member {d} \"$SLURM_ARRAY_TASK_ID\" --threads {}",
        o.cpus_per_task
    );
    let members = dir.join("members.sbatch");
    atomic::write(&members, head)?;
    let mut reduce = String::from("#!/bin/bash\n");
    let _ = writeln!(
        reduce,
        "# talus ensemble: the reduce of {}, after every member's task (submit with --dependency=afterok:<the array job's id>).\n#SBATCH --job-name=talus-reduce\n#SBATCH --cpus-per-task=1\n#SBATCH --output={}/reduce_%j.log",
        dir.display(),
        logs.display()
    );
    common(&mut reduce);
    let _ = writeln!(
        reduce,
        "set -euo pipefail\nexec {talus} ensemble reduce {d}"
    );
    let reduce_path = dir.join("reduce.sbatch");
    atomic::write(&reduce_path, reduce)?;
    Ok((members, reduce_path))
}

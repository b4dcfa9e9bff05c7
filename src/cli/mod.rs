//! The subcommands of `talus`, one module each: its arguments (a clap `Args` struct) and the
//! function that carries it out; [`exit`] turns that function's result into the exit code.

pub mod bench;
pub mod compare;
pub mod converge;
pub mod ensemble;
pub mod exit;
pub mod profile;
pub mod report;
pub mod run;
pub mod size;
pub mod validate;

use std::path::{Path, PathBuf};

/// `runs/<stem of the scenario file><suffix>`, the default output directory of `talus run`
/// and `talus converge` (`runs/run<suffix>` for a path without a file name).
pub fn default_run_dir(scenario: &Path, suffix: &str) -> PathBuf {
    let stem = scenario
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "run".into());
    PathBuf::from("runs").join(format!("{stem}{suffix}"))
}

/// A clap value parser: a positive, finite number (NaN, infinities, zero and negatives are
/// rejected).
pub fn positive(value: &str) -> Result<f64, String> {
    let v: f64 = value
        .parse()
        .map_err(|e: std::num::ParseFloatError| e.to_string())?;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err("expected a positive, finite number".into())
    }
}

/// A clap value parser: a count of at least 1 (of steps, batches, particles, spacings).
pub fn at_least_one(value: &str) -> Result<usize, String> {
    match value.parse::<usize>() {
        Ok(0) => Err("expected at least 1".into()),
        Ok(n) => Ok(n),
        Err(e) => Err(e.to_string()),
    }
}

/// Most worker threads per core: more only adds switching and, past a few thousand, a stack
/// each (2 MB of address space) until the process cannot start them.
pub const THREADS_PER_CORE: usize = 4;

/// A clap value parser: a thread count, 0 (all cores) up to [`THREADS_PER_CORE`] per core of
/// this machine.
pub fn threads(value: &str) -> Result<usize, String> {
    let n: usize = value
        .parse()
        .map_err(|e: std::num::ParseIntError| e.to_string())?;
    let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
    let most = THREADS_PER_CORE * cores;
    if n > most {
        return Err(format!(
            "{n} threads on a machine of {cores} cores: at most {most} ({THREADS_PER_CORE} a core); 0 uses all cores"
        ));
    }
    Ok(n)
}

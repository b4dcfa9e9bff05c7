//! Running a case's scenarios: one at a time, several at once sharing the threads, or one
//! with its initial state set; each writes its scenario and run directory under `runs/`.

use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::{ValidateError, Validator};
use crate::math::Real;
use crate::output::report::Table;
use crate::output::{OutputError, atomic};
use crate::run::run_into_own_folder;
use crate::scenario::{Scenario, Scene};
use crate::sph::SolverError;

/// Summary and records of one run.
pub(super) struct Ran {
    /// The run's summary.
    pub(super) summary: crate::output::summary::Summary,
    /// Its run directory (`runs/name`).
    pub(super) scene_dir: PathBuf,
    /// The final particles (x, z, u·x̂).
    pub(super) solver_particles: Vec<(Real, Real, Real)>,
}

impl Ran {
    /// The run's output `file` as a table; an unreadable file is an error of `case`.
    pub(super) fn table(&self, case: &str, file: &str) -> Result<Table, ValidateError> {
        let path = self.scene_dir.join(file);
        std::fs::read_to_string(&path)
            .map(|text| Table::read_text(&text))
            .map_err(|e| ValidateError::Case {
                case: case.into(),
                message: format!("{}: {e}", path.display()),
            })
    }
}

impl Validator {
    /// Runs `toml` as case `name`, writing the scenario and its run directory under
    /// `runs/name`; returns the summary and the final particles (x, z, u·x̂).
    pub(super) fn run(&self, name: &str, toml: &str) -> Result<Ran, ValidateError> {
        self.run_from(name, toml, self.threads, |_| {})
    }

    /// Runs every `(name, toml)` of `runs` as `run` does, `self.jobs` at a time sharing the
    /// threads; the results in the order of `runs`. A run that fails does not stop the others.
    pub(super) fn run_all(&self, runs: &[(String, String)]) -> Vec<Result<Ran, ValidateError>> {
        let jobs = self.jobs.min(runs.len()).max(1);
        if jobs == 1 {
            return runs
                .iter()
                .map(|(name, toml)| self.run(name, toml))
                .collect();
        }
        let total = if self.threads == 0 {
            std::thread::available_parallelism().map_or(1, |n| n.get())
        } else {
            self.threads
        };
        let threads = (total / jobs).max(1);
        let next = AtomicUsize::new(0);
        let results: Vec<Mutex<Option<Result<Ran, ValidateError>>>> =
            runs.iter().map(|_| Mutex::new(None)).collect();
        std::thread::scope(|scope| {
            for _ in 0..jobs {
                scope.spawn(|| {
                    loop {
                        let k = next.fetch_add(1, Ordering::Relaxed);
                        let Some((name, toml)) = runs.get(k) else {
                            break;
                        };
                        let ran = self.run_from(name, toml, threads, |_| {});
                        if let Ok(mut slot) = results[k].lock() {
                            *slot = Some(ran);
                        }
                    }
                });
            }
        });
        results
            .into_iter()
            .zip(runs)
            .map(|(slot, (name, _))| {
                slot.into_inner().ok().flatten().unwrap_or_else(|| {
                    Err(ValidateError::Case {
                        case: name.clone(),
                        message: "its worker thread stopped before the run ended".into(),
                    })
                })
            })
            .collect()
    }

    /// As `run`, with `init` setting the initial state of the built scene.
    pub(super) fn run_from(
        &self,
        name: &str,
        toml: &str,
        threads: usize,
        init: impl FnOnce(&mut crate::sph::Solver),
    ) -> Result<Ran, ValidateError> {
        let path = self.write_scenario(name, toml)?;
        let scenario = Scenario::parse(toml, &path).map_err(|e| case_error(name, e))?;
        let mut scene = Scene::build(scenario, &path).map_err(|e| case_error(name, e))?;
        init(&mut scene.solver);
        let (ran, failure) = self.run_built(name, scene, threads)?;
        match (failure, &ran.summary.error) {
            (Some(f), _) => Err(case_error(name, format!("the run stopped: {f}"))),
            // The run's own guard (the dilation guard) stopped it.
            (None, Some(e)) => Err(case_error(name, format!("the run stopped: {e}"))),
            (None, None) => Ok(ran),
        }
    }

    /// Writes `toml` as `runs/name/scenario.toml`; returns its path.
    pub(super) fn write_scenario(&self, name: &str, toml: &str) -> Result<PathBuf, ValidateError> {
        let scene_dir = self.dir.join("runs").join(name);
        std::fs::create_dir_all(&scene_dir).map_err(OutputError::at(&scene_dir))?;
        let path = scene_dir.join("scenario.toml");
        atomic::write(&path, toml)?;
        Ok(path)
    }

    /// Runs the built `scene` of case `name` into `runs/name` (beside the scenario that
    /// `write_scenario` put there): its results, and the guard's diagnosis if a guard stopped
    /// it (every output is written either way).
    pub(super) fn run_built(
        &self,
        name: &str,
        scene: Scene,
        threads: usize,
    ) -> Result<(Ran, Option<SolverError>), ValidateError> {
        let scene_dir = self.dir.join("runs").join(name);
        // The case's own folder holds the scenario just written beside the run's files.
        let outcome =
            run_into_own_folder(scene, &scene_dir, threads).map_err(|e| case_error(name, e))?;
        let ran = Ran {
            summary: outcome.summary,
            scene_dir,
            solver_particles: outcome.final_particles,
        };
        Ok((ran, outcome.failure))
    }
}

/// An error of case `name` saying `message`.
fn case_error(name: &str, message: impl ToString) -> ValidateError {
    ValidateError::Case {
        case: name.to_string(),
        message: message.to_string(),
    }
}

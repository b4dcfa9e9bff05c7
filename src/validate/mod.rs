//! `talus validate`: the verification and validation cases, each run against its reference,
//! written as a report (tables, plots, the scenarios run) with every result's band.
//!
//! Quick cases (CI-sized, a few minutes in all): the steady uniform μ(I) flow in a periodic
//! strip against Bagnold's profile at one resolution, the dam break against Martin & Moyce,
//! a steady stream turned by a tall wall against the momentum balance. The full set adds the
//! Bagnold resolution series and the founding paper's flume: steady depth against slope (the
//! paper's Fig. 3), the dead-zone length against the weir height (Fig. 5), and one table
//! comparing the model options on the 1 cm weir (Figs. 6–7), and the hand-over from the
//! depth-averaged approach against the whole slice on that flume. The stress set (`--stress`) runs
//! scenes where SPH methods fail, each expected to hold or to stop with a named cause.
//!
//! ## Where things are
//!
//! One file per case family, each an `impl Validator` block that builds its scenarios, runs
//! them and pushes its [`Check`]s and figures:
//!
//! - `bagnold.rs`, `paper_film.rs`: steady films in a periodic strip against closed forms
//!   (the strip's scene in `strip.rs`);
//! - `dam_break.rs`, `stream_on_wall.rs`: the fixed scenes under `scenes/`;
//! - `depth_averaged.rs`: the depth-averaged model against its closed forms;
//! - `hand_over.rs`: the hand-over against the whole slice (its scene under `scenes/`);
//! - `flume/`: the founding paper's flume (its scene and model options in `flume/mod.rs`;
//!   Fig. 3 in `slopes.rs`, Fig. 5 in `weirs.rs`, the options' table in `options.rs` with
//!   Figs. 6–7 in `profile_pressure.rs`; window profiles in `layers.rs`).
//! - `stress/`: the stress suite (a case's run and checks in `stress/mod.rs`, the cases and
//!   their scenes in `stress/cases.rs`).
//!
//! `jobs.rs` runs scenarios (one or several at once); `report.rs` writes the checks and
//! figures. A new case is a file with its `impl Validator` method, listed in `cases` (below).

use std::path::{Path, PathBuf};

use crate::output::OutputError;
use crate::sph::params::ViscousStep;

mod bagnold;
mod dam_break;
pub mod depth_averaged;
mod flume;
mod hand_over;
mod jobs;
mod paper_film;
mod report;
mod stream_on_wall;
mod stress;
mod strip;

pub use dam_break::{DAM_BREAK, MARTIN_MOYCE};
pub use flume::FlumeNumerics;
pub use stream_on_wall::STREAM_ON_TALL_WALL;
pub use stress::{Built, CASES as STRESS_CASES, Ended, Expect, Judged, StressCase, StressRow};
pub use strip::PeriodicStrip;

/// One compared quantity.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// The case it belongs to.
    pub case: String,
    /// What is compared.
    pub quantity: String,
    /// The reference (exact solution or experiment) and its source.
    pub reference: String,
    /// talus's result.
    pub result: String,
    /// Their difference, as stated.
    pub difference: String,
    /// The band the result must stay in.
    pub band: String,
    /// Whether it does. `None`: reported, not banded (a trend shown against the paper).
    pub pass: Option<bool>,
    /// Model options of the run.
    pub options: String,
}

/// Why validation could not be carried out (a failed band is not an error: see `Check`).
#[derive(Debug, thiserror::Error)]
pub enum ValidateError {
    /// A case could not run or read its results.
    #[error("validation case {case}: {message}")]
    Case {
        /// The case (or run) that failed.
        case: String,
        /// What went wrong.
        message: String,
    },
    /// `--case` named a case the chosen set does not have.
    #[error("no validation case {case:?} in the {set} set; its cases are: {known}")]
    UnknownCase {
        /// The name asked for.
        case: String,
        /// `full`, `quick` or `stress`.
        set: &'static str,
        /// The set's cases, comma-separated.
        known: String,
    },
    /// The report or a run's files could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// The outcome of `talus validate`.
#[derive(Clone, Debug, PartialEq)]
pub struct Validation {
    /// Every check.
    pub checks: Vec<Check>,
    /// The stress suite's table, a row per case (empty unless it ran).
    pub stress: Vec<StressRow>,
    /// The report (Markdown).
    pub report: PathBuf,
}

impl Validation {
    /// True when every banded check passed.
    pub fn passed(&self) -> bool {
        self.checks.iter().all(|c| c.pass != Some(false))
    }
}

/// The scenario spelling of a [`ViscousStep`].
pub fn viscous_step_key(v: ViscousStep) -> &'static str {
    match v {
        ViscousStep::LimitStep => "limit_step",
        ViscousStep::CapViscosity => "cap_viscosity",
    }
}

/// What `talus validate` runs, and how.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ValidateOptions {
    /// Every case (true) or the quick set.
    pub full: bool,
    /// The stress suite instead (`full` is then ignored).
    pub stress: bool,
    /// Only these cases of the set (empty: all of them).
    pub cases: Vec<String>,
    /// Worker threads in all (0: all cores).
    pub threads: usize,
    /// Runs of one case carried out at once, sharing the threads (0 or 1: one at a time).
    /// A small scene uses one thread poorly, so two one-thread runs get through a sweep
    /// faster than two two-thread runs one after the other; each run's results are the
    /// same either way.
    pub jobs: usize,
    /// Numerics of the flume cases.
    pub flume: FlumeNumerics,
}

impl ValidateOptions {
    /// The command line that makes this report in `dir`.
    pub fn command_line(&self, dir: &Path) -> String {
        let mut c = String::from("talus validate");
        if self.stress {
            c += " --stress";
        } else if !self.full {
            c += " --quick";
        }
        for case in &self.cases {
            c += &format!(" --case {case}");
        }
        let (f, d) = (self.flume, FlumeNumerics::default());
        if f.dx != d.dx {
            c += &format!(" --flume-dx {}", f.dx);
        }
        if f.sound_speed != d.sound_speed {
            c += &format!(" --flume-sound-speed {}", f.sound_speed);
        }
        if f.viscous_step != d.viscous_step {
            c += &format!(" --flume-viscous-step {}", viscous_step_key(f.viscous_step));
        }
        if self.jobs > 1 {
            c += &format!(" --jobs {}", self.jobs);
        }
        c + &format!(" -o {}", dir.display())
    }
}

/// Runs the cases `options` names into `dir`. `progress` hears each case's name as it starts.
pub fn validate(
    dir: &Path,
    options: &ValidateOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<Validation, ValidateError> {
    let mut v = Validator {
        dir: dir.to_path_buf(),
        threads: options.threads,
        jobs: options.jobs.max(1),
        flume: options.flume,
        checks: Vec::new(),
        figures: Vec::new(),
        stress_rows: Vec::new(),
    };
    let cases = selected(options)?;
    std::fs::create_dir_all(dir).map_err(OutputError::at(dir))?;
    for (name, case) in cases {
        progress(name);
        // A case that cannot run is a failed check, and the others still run.
        if let Err(e) = case(&mut v) {
            v.checks.push(Check {
                case: name.into(),
                quantity: "the case runs to its end".into(),
                reference: String::new(),
                result: e.to_string(),
                difference: String::new(),
                band: "runs".into(),
                pass: Some(false),
                options: String::new(),
            });
        }
    }
    let report = v.write_report(&options.command_line(dir))?;
    Ok(Validation {
        checks: v.checks,
        stress: v.stress_rows,
        report,
    })
}

/// A case: runs its scenarios and pushes its checks and figures.
type CaseFn = Box<dyn Fn(&mut Validator) -> Result<(), ValidateError>>;

/// The set `options` chooses: `stress`, `full` or `quick`.
fn set_name(options: &ValidateOptions) -> &'static str {
    match (options.stress, options.full) {
        (true, _) => "stress",
        (false, true) => "full",
        (false, false) => "quick",
    }
}

/// Every case of the set named `set`, in the report's order. The quick set runs the strip
/// cases at their coarsest resolution only.
fn cases(set: &str) -> Vec<(&'static str, CaseFn)> {
    let case = |name,
                f: fn(&mut Validator) -> Result<(), ValidateError>|
     -> (&'static str, CaseFn) { (name, Box::new(f)) };
    match set {
        "stress" => STRESS_CASES
            .iter()
            .map(|c| {
                (
                    c.name,
                    Box::new(move |v: &mut Validator| v.stress(c)) as CaseFn,
                )
            })
            .collect(),
        "full" => vec![
            case("bagnold", |v| v.bagnold(&[10, 20, 40])),
            case("paper_film", |v| v.paper_film(&[10, 20, 40], true)),
            case("dam_break", Validator::dam_break),
            case("depth_averaged", Validator::depth_averaged),
            case("stream_on_wall", Validator::stream_on_wall),
            case("flume_slopes", Validator::flume_slopes),
            case("flume_weirs", Validator::flume_weirs),
            case("flume_options", Validator::flume_options),
            case("hand_over", Validator::hand_over),
        ],
        _ => vec![
            case("bagnold", |v| v.bagnold(&[10])),
            case("paper_film", |v| v.paper_film(&[10], false)),
            case("dam_break", Validator::dam_break),
            case("depth_averaged", Validator::depth_averaged),
            case("stream_on_wall", Validator::stream_on_wall),
        ],
    }
}

/// The cases of the set that `options.cases` names (all of them if it names none); a name
/// the set lacks is an error before anything runs.
fn selected(options: &ValidateOptions) -> Result<Vec<(&'static str, CaseFn)>, ValidateError> {
    let set = set_name(options);
    let mut cases = cases(set);
    if !options.cases.is_empty() {
        let known: Vec<&str> = cases.iter().map(|(name, _)| *name).collect();
        if let Some(bad) = options.cases.iter().find(|c| !known.contains(&c.as_str())) {
            return Err(ValidateError::UnknownCase {
                case: bad.clone(),
                set,
                known: known.join(", "),
            });
        }
        cases.retain(|(name, _)| options.cases.iter().any(|c| c == name));
    }
    Ok(cases)
}

/// What the cases share: where and how runs go, and the checks and figures gathered so far
/// for the report.
struct Validator {
    /// The report's directory; runs go under `runs/`, plots under `plots/`.
    dir: PathBuf,
    /// Worker threads in all (0: all cores).
    threads: usize,
    /// Runs carried out at once by `run_all` (at least 1).
    jobs: usize,
    /// Numerics of the flume cases.
    flume: FlumeNumerics,
    /// Every check so far, in the report's order.
    checks: Vec<Check>,
    /// Every plot so far: (file stem under `plots/`, caption).
    figures: Vec<(String, String)>,
    /// The stress suite's rows so far.
    stress_rows: Vec<StressRow>,
}

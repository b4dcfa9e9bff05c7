//! `talus size`: the least value of a scenario key (a structure's height, or its position)
//! for which a result stays within a limit, by bisection, with the design load at that value;
//! optionally over an ensemble, where a value holds when the limit holds in at least a stated
//! fraction of the members.
//!
//! Bisection assumes the criterion is monotone in the key: false below some value, true above
//! it (a higher dam holds back at least as much). Every value tried is kept in `size.csv`; a
//! lower value that held while a higher one did not is a contradiction of that assumption,
//! and the sizing stops saying so. Each value tried is an ensemble of its own in
//! `trials/<value>/` (one member for a single scenario), so a sizing that stopped resumes
//! without running a value again.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use crate::ensemble::member::{MemberRecord, run_members};
use crate::ensemble::spec::{Member, Plan, ReduceConfig};
use crate::ensemble::{EnsembleError, EnsembleFile};
use crate::math::Real;
use crate::output::atomic;

/// Most bisection steps: 2⁻⁶⁰ of the bracket is below any tolerance a length can have.
const MAX_STEPS: usize = 60;

/// The criterion: a result (a `results.csv` column of an ensemble) at most a limit.
#[derive(Clone, Debug, PartialEq)]
pub struct Criterion {
    /// The result's name, e.g. `runout_s_m`, `structure_dam_mass_over_crest_fraction`.
    pub result: String,
    /// Its largest value that holds.
    pub at_most: Real,
}

impl Criterion {
    /// `RESULT<=VALUE`.
    pub fn parse(text: &str) -> Result<Self, String> {
        let (r, v) = text
            .split_once("<=")
            .ok_or("expected RESULT<=VALUE, e.g. runout_s_m<=2850 or structure_dam_mass_over_crest_fraction<=0.01")?;
        let at_most: Real = v
            .trim()
            .parse()
            .map_err(|_| format!("`{}` is not a number", v.trim()))?;
        if !at_most.is_finite() {
            return Err(format!("{at_most} is not a finite number"));
        }
        Ok(Self {
            result: r.trim().to_string(),
            at_most,
        })
    }
}

/// What to size.
#[derive(Clone, Debug)]
pub struct Sizing {
    /// The scenario.
    pub scenario: PathBuf,
    /// An ensemble file to size over (its scenario is used; `scenario` is ignored).
    pub ensemble: Option<PathBuf>,
    /// Keys set alike in every run, `KEY=VALUE` as for `talus run --set`.
    pub set: Vec<String>,
    /// The key varied, e.g. `structure[1].height`.
    pub key: String,
    /// The bracket: the criterion must hold at `to`.
    pub from: Real,
    /// Upper end of the bracket.
    pub to: Real,
    /// The bisection stops when the bracket is at most this wide (key's unit).
    pub tolerance: Real,
    /// The criterion.
    pub criterion: Criterion,
    /// With an ensemble: the fraction of members in which the criterion must hold (0–1).
    pub fraction: Real,
    /// The design load reported at the answer (a result name). Default: the first
    /// structure's design force.
    pub load: Option<String>,
}

/// One value tried.
#[derive(Clone, Debug, PartialEq)]
pub struct Trial {
    /// The key's value.
    pub value: Real,
    /// Members run.
    pub members: usize,
    /// Members in which the criterion held.
    pub holding: usize,
    /// Whether the value holds (holding/members ≥ fraction; a member without the result, or
    /// one that stopped, does not hold).
    pub holds: bool,
    /// The criterion's result: its value (one member) or its quantile at the fraction.
    pub result: Option<Real>,
    /// The design load: its value (one member) or its quantile at the fraction.
    pub load: Option<Real>,
    /// The design load's result name.
    pub load_name: Option<String>,
}

/// The sizing's outcome.
#[derive(Clone, Debug, PartialEq)]
pub struct Sized {
    /// The least value found to hold (within the tolerance).
    pub value: Real,
    /// The largest value found not to hold (`None` when `from` held).
    pub below: Option<Real>,
    /// The load's name.
    pub load_name: Option<String>,
    /// Every value tried, in order.
    pub trials: Vec<Trial>,
}

/// Why a sizing could not be made.
#[derive(Debug, thiserror::Error)]
pub enum SizeError {
    /// An argument or the scenario is wrong.
    #[error("{0}")]
    Input(String),
    /// The criterion does not hold at the bracket's top, or is not monotone.
    #[error("{0}")]
    Criterion(String),
    /// A run failed.
    #[error(transparent)]
    Ensemble(#[from] EnsembleError),
}

/// Sizes into `dir`, running each value's members `jobs` at a time with `threads` threads.
pub fn size(
    s: &Sizing,
    dir: &Path,
    jobs: usize,
    threads: usize,
    interrupt: Option<Arc<AtomicBool>>,
    progress: &dyn Fn(&Trial),
) -> Result<Sized, SizeError> {
    if !(s.from.is_finite() && s.to.is_finite() && s.to > s.from) {
        return Err(SizeError::Input(format!(
            "--from {} --to {}: expected a bracket with to > from",
            s.from, s.to
        )));
    }
    if !(s.tolerance.is_finite() && s.tolerance > 0.0) {
        return Err(SizeError::Input(format!(
            "--tolerance {}: expected a positive width",
            s.tolerance
        )));
    }
    if !(s.fraction > 0.0 && s.fraction <= 1.0) {
        return Err(SizeError::Input(format!(
            "--fraction {}: expected a fraction above 0, at most 1",
            s.fraction
        )));
    }
    let mut base = base_plan(s)?;
    for setting in &s.set {
        crate::scenario::Override::parse("--set", setting)
            .map_err(|m| SizeError::Input(format!("--set {setting}: {m}")))?;
        base.set.push(setting.clone());
    }
    if base.keys.contains(&s.key) {
        return Err(SizeError::Input(format!(
            "--key {}: the ensemble varies it too; size a key the ensemble does not vary",
            s.key
        )));
    }
    let mut trials: Vec<Trial> = Vec::new();
    let run = |value: Real, trials: &mut Vec<Trial>| -> Result<bool, SizeError> {
        let t = trial(s, &base, value, dir, jobs, threads, interrupt.clone())?;
        progress(&t);
        let holds = t.holds;
        trials.push(t);
        monotone(trials)?;
        Ok(holds)
    };
    if !run(s.to, &mut trials)? {
        write(s, dir, &trials, None)?;
        return Err(SizeError::Criterion(format!(
            "{} <= {} does not hold even at {} = {} (--to): widen the bracket",
            s.criterion.result, s.criterion.at_most, s.key, s.to
        )));
    }
    let (mut lo, mut hi) = (s.from, s.to);
    let mut below = None;
    if run(lo, &mut trials)? {
        hi = lo;
    } else {
        below = Some(lo);
        for _ in 0..MAX_STEPS {
            if hi - lo <= s.tolerance {
                break;
            }
            let mid = 0.5 * (lo + hi);
            if run(mid, &mut trials)? {
                hi = mid;
            } else {
                lo = mid;
                below = Some(mid);
            }
        }
    }
    let load_name = trials
        .iter()
        .find(|t| t.value == hi)
        .and_then(|t| t.load_name.clone());
    let sized = Sized {
        value: hi,
        below,
        load_name,
        trials,
    };
    write(s, dir, &sized.trials, Some(&sized))?;
    Ok(sized)
}

/// The plan the trials add the key to: the ensemble's, or one member of the scenario.
fn base_plan(s: &Sizing) -> Result<Plan, SizeError> {
    match &s.ensemble {
        Some(path) => {
            let (file, text) = EnsembleFile::load(path)?;
            Ok(file.plan(path, &text)?)
        }
        None => {
            let scenario = std::fs::canonicalize(&s.scenario).map_err(|e| {
                SizeError::Input(format!("{}: cannot open it: {e}", s.scenario.display()))
            })?;
            let text = std::fs::read(&scenario).map_err(|e| {
                SizeError::Input(format!("{}: cannot read it: {e}", s.scenario.display()))
            })?;
            Ok(Plan {
                ensemble_file: s.scenario.clone(),
                scenario,
                ensemble_sha256: crate::ensemble::sha256_hex(&text),
                set: Vec::new(),
                keys: Vec::new(),
                members: vec![Member {
                    number: 1,
                    values: Vec::new(),
                }],
                reduce: ReduceConfig::default(),
            })
        }
    }
}

/// The directory of the trial at `value`.
fn trial_dir(dir: &Path, value: Real) -> PathBuf {
    dir.join("trials").join(format!("{value}"))
}

/// Runs the trial at `value`: every member with the key set to it.
fn trial(
    s: &Sizing,
    base: &Plan,
    value: Real,
    dir: &Path,
    jobs: usize,
    threads: usize,
    interrupt: Option<Arc<AtomicBool>>,
) -> Result<Trial, SizeError> {
    let mut plan = base.clone();
    plan.keys.push(s.key.clone());
    for m in &mut plan.members {
        m.values.push(value);
    }
    plan.ensemble_sha256 = crate::ensemble::sha256_hex(
        format!("{} {:?} {}={value}", base.ensemble_sha256, base.set, s.key).as_bytes(),
    );
    // The key is checked against the scenario before anything runs.
    let overrides = plan.overrides(1).unwrap_or_default();
    crate::scenario::Scenario::load_with(&plan.scenario, &overrides)
        .map_err(|e| SizeError::Input(format!("--key {}: {e}", s.key)))?;
    let tdir = trial_dir(dir, value);
    let records = run_members(&plan, &tdir, jobs, threads, interrupt, &|_, _| {})?;
    if records.len() < plan.members.len() {
        return Err(SizeError::Input(format!(
            "the trial at {} = {value} was interrupted: {} of {} members finished (run talus size again to go on)",
            s.key,
            records.len(),
            plan.members.len()
        )));
    }
    let value_of = |r: &MemberRecord, name: &str| {
        r.results
            .iter()
            .find(|x| x.name == name)
            .and_then(|x| x.value)
    };
    if !records
        .iter()
        .any(|r| r.results.iter().any(|x| x.name == s.criterion.result))
    {
        let names: Vec<&str> = records
            .first()
            .map(|r| r.results.iter().map(|x| x.name.as_str()).collect())
            .unwrap_or_default();
        return Err(SizeError::Input(format!(
            "--holds: the runs have no result `{}`; they have {}",
            s.criterion.result,
            names.join(", ")
        )));
    }
    let holding = records
        .iter()
        .filter(|r| r.status == "completed")
        .filter(|r| value_of(r, &s.criterion.result).is_some_and(|v| v <= s.criterion.at_most))
        .count();
    let n = plan.members.len();
    let quantile = |name: &str| {
        let mut v: Vec<Real> = records.iter().filter_map(|r| value_of(r, name)).collect();
        v.sort_by(|a, b| a.total_cmp(b));
        let i = ((s.fraction * v.len() as Real).ceil() as usize).clamp(1, v.len().max(1));
        v.get(i - 1).copied()
    };
    let load_name = load_of(s, &records);
    let load = load_name.as_deref().and_then(quantile);
    Ok(Trial {
        value,
        members: n,
        holding,
        holds: holding as Real >= s.fraction * n as Real,
        result: quantile(&s.criterion.result),
        load,
        load_name,
    })
}

/// The load's result name among `records`' results.
fn load_of(s: &Sizing, records: &[MemberRecord]) -> Option<String> {
    if let Some(l) = &s.load {
        return Some(l.clone());
    }
    records.first()?.results.iter().find_map(|x| {
        (x.name.starts_with("structure_") && x.name.ends_with("_design_force_kn_per_m"))
            .then(|| x.name.clone())
    })
}

/// Refuses trials that contradict a monotone criterion: a value that held below one that did
/// not.
fn monotone(trials: &[Trial]) -> Result<(), SizeError> {
    for a in trials {
        for b in trials {
            if a.value < b.value && a.holds && !b.holds {
                return Err(SizeError::Criterion(format!(
                    "the criterion is not monotone in the key: it holds at {} but not at {} (bisection needs it to hold above some value and fail below it); size.csv has every value tried",
                    a.value, b.value
                )));
            }
        }
    }
    Ok(())
}

/// `size.csv` (every value tried) and `size.md` (the answer).
fn write(s: &Sizing, dir: &Path, trials: &[Trial], sized: Option<&Sized>) -> Result<(), SizeError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| EnsembleError::from(crate::output::OutputError::at(dir)(e)))?;
    let what = if s.ensemble.is_some() {
        format!(
            "over an ensemble: the criterion's result and the load are the members' quantile at the fraction {}",
            s.fraction
        )
    } else {
        "one run per value".to_string()
    };
    let mut t = format!(
        "# talus size: {} <= {} by varying {}, {what}\n# value: the key's value (its unit); members: runs at it; holding: members in which {} <= {}; holds: whether holding/members >= {}; result: {}; load: {} (empty where there is none)\n",
        s.criterion.result,
        s.criterion.at_most,
        s.key,
        s.criterion.result,
        s.criterion.at_most,
        s.fraction,
        s.criterion.result,
        s.load
            .as_deref()
            .unwrap_or("the first structure's design force (kN/m)")
    );
    t.push_str("value,members,holding,holds,result,load\n");
    for x in trials {
        let c = |v: Option<Real>| v.map(|v| v.to_string()).unwrap_or_default();
        let _ = writeln!(
            t,
            "{},{},{},{},{},{}",
            x.value,
            x.members,
            x.holding,
            x.holds,
            c(x.result),
            c(x.load)
        );
    }
    atomic::write(&dir.join("size.csv"), t).map_err(EnsembleError::from)?;
    if let Some(z) = sized {
        let mut md = format!(
            "# Sizing {} for {} <= {}\n\n",
            s.key, s.criterion.result, s.criterion.at_most
        );
        let source = s.ensemble.as_ref().unwrap_or(&s.scenario);
        let _ = writeln!(
            md,
            "Runs of `{}`{}.\n",
            source
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default(),
            if s.set.is_empty() {
                String::new()
            } else {
                format!(
                    ", every one with {}",
                    s.set
                        .iter()
                        .map(|x| format!("`{x}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            }
        );
        let at = trials.iter().find(|t| t.value == z.value);
        let _ = writeln!(
            md,
            "The least value that holds: **{} = {}**, within {} (bisection of [{}, {}]; the largest value found not to hold: {}). {} values were run ({what}); size.csv lists them.\n",
            s.key,
            z.value,
            s.tolerance,
            s.from,
            s.to,
            z.below
                .map_or("none: the bracket's lower end holds".into(), |b| b
                    .to_string()),
            trials.len()
        );
        if let (Some(t), Some(name)) = (at, &z.load_name) {
            let _ = writeln!(
                md,
                "At that value {} = {} and the design load {} = {}.",
                s.criterion.result,
                t.result.map_or("–".into(), |v| v.to_string()),
                name,
                t.load.map_or(
                    "none (the run gives no design value there: its summary.json's assessment says why)".into(),
                    |v| v.to_string()
                )
            );
        }
        md.push_str("\nBisection assumes the criterion holds above some value and fails below it; a contradiction among the values tried stops the sizing.\n");
        atomic::write(&dir.join("size.md"), md).map_err(EnsembleError::from)?;
    }
    Ok(())
}

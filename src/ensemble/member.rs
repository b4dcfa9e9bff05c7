//! One member: the scenario with the member's values set, run into `members/NNNN/` by
//! whichever model the scenario runs, and its `member.json` (the values, how the run ended,
//! and its results by name). A member with a `member.json` is finished: the local runner and
//! a Slurm task skip it, so that an ensemble stopped at any point resumes where it was.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use serde::{Deserialize, Serialize};

use super::EnsembleError;
use super::spec::Plan;
use crate::math::Real;
use crate::output::summary::{Status, Summary};
use crate::output::{OutputError, atomic};
use crate::run::{
    Prepared, RunOptions, prepare_model, run_depth_averaged, run_hand_over, run_scene,
};

/// The record's file name in a member's directory.
pub const RECORD: &str = "member.json";

/// The plan's file name in the ensemble directory.
pub const PLAN: &str = "plan.json";

/// What a finished member left: `member.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MemberRecord {
    /// Member number (from 1).
    pub number: usize,
    /// The keys set, `KEY=VALUE`.
    pub settings: Vec<String>,
    /// SHA-256 of the ensemble file of the plan it ran (a record of another plan is not
    /// taken).
    pub ensemble_sha256: String,
    /// The model that ran: `slice`, `depth_averaged` or `hand_over`.
    pub model: String,
    /// How the run ended: `completed`, or `stopped` (the solver's diagnosis in `error`).
    pub status: String,
    /// Why it stopped, if it did.
    pub error: Option<String>,
    /// Results by name (null where the run has none).
    pub results: Vec<MemberResult>,
    /// The member's along-path envelopes (`envelopes.csv`), relative to its directory.
    pub envelopes: Option<PathBuf>,
    /// Wall time of the run (s); machine-dependent, not used by the reduce.
    pub wall_time_s: Real,
}

/// One result of a member.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MemberResult {
    /// Its name (a `results.csv` column).
    pub name: String,
    /// Its value; `None` where the run has none.
    pub value: Option<Real>,
    /// What it is, with its unit and definition.
    pub definition: String,
}

/// `members/NNNN` in the ensemble directory `dir`.
pub fn member_dir(dir: &Path, number: usize) -> PathBuf {
    dir.join("members").join(format!("{number:04}"))
}

/// The finished record of member `number` of `plan` in `dir`, if there is one of this plan.
pub fn finished(plan: &Plan, dir: &Path, number: usize) -> Option<MemberRecord> {
    let text = std::fs::read_to_string(member_dir(dir, number).join(RECORD)).ok()?;
    let r: MemberRecord = serde_json::from_str(&text).ok()?;
    (r.number == number && r.ensemble_sha256 == plan.ensemble_sha256).then_some(r)
}

/// Writes `plan` into `dir` (`plan.json`, `members.csv`), or checks that the plan already
/// there is the same: a directory holds one ensemble.
pub fn claim(plan: &Plan, dir: &Path) -> Result<(), EnsembleError> {
    std::fs::create_dir_all(dir).map_err(OutputError::at(dir))?;
    let path = dir.join(PLAN);
    let text = serde_json::to_string_pretty(plan).map_err(|e| EnsembleError::Directory {
        dir: dir.to_path_buf(),
        message: format!("cannot write the plan: {e}"),
    })?;
    if let Ok(old) = std::fs::read_to_string(&path) {
        let same = serde_json::from_str::<Plan>(&old)
            .is_ok_and(|p| p.ensemble_sha256 == plan.ensemble_sha256 && p.members == plan.members);
        if !same {
            return Err(EnsembleError::Directory {
                dir: dir.to_path_buf(),
                message: format!(
                    "it holds the plan of another ensemble ({PLAN}: another file, seed or members): give another --out, or remove it"
                ),
            });
        }
    }
    atomic::write(&path, text + "\n")?;
    let mut csv = String::from(
        "# talus ensemble members: member (number, from 1, its run directory members/NNNN), then the value set for each varied scenario key (the key's unit)\n",
    );
    csv.push_str("member");
    for k in &plan.keys {
        csv.push(',');
        csv.push_str(&csv_cell(k));
    }
    csv.push('\n');
    for m in &plan.members {
        csv.push_str(&m.number.to_string());
        for v in &m.values {
            csv.push(',');
            csv.push_str(&v.to_string());
        }
        csv.push('\n');
    }
    atomic::write(&dir.join("members.csv"), csv)?;
    Ok(())
}

/// The plan in the ensemble directory `dir`.
pub fn read_plan(dir: &Path) -> Result<Plan, EnsembleError> {
    let path = dir.join(PLAN);
    let text = std::fs::read_to_string(&path).map_err(|e| EnsembleError::Directory {
        dir: dir.to_path_buf(),
        message: format!("cannot read {PLAN} ({e}): is it an ensemble directory (`talus ensemble plan` or `run` makes one)?"),
    })?;
    serde_json::from_str(&text).map_err(|e| EnsembleError::Directory {
        dir: dir.to_path_buf(),
        message: format!("{PLAN} is not a talus ensemble plan: {e}"),
    })
}

/// A CSV cell: quoted when it holds a comma or a quote.
pub(crate) fn csv_cell(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Runs member `number` of `plan` into its directory in `dir` with `threads` worker threads,
/// and writes its `member.json` unless the run was interrupted (then `Ok(None)`: the member
/// runs again from its start next time). A finished member is not run again.
pub fn run_member(
    plan: &Plan,
    dir: &Path,
    number: usize,
    threads: usize,
    interrupt: Option<Arc<AtomicBool>>,
) -> Result<Option<MemberRecord>, EnsembleError> {
    if let Some(r) = finished(plan, dir, number) {
        return Ok(Some(r));
    }
    let overrides = plan
        .overrides(number)
        .ok_or_else(|| EnsembleError::Member {
            number,
            message: format!(
                "the plan has {} members (they count from 1)",
                plan.members.len()
            ),
        })?;
    let failed = |message: String| EnsembleError::Member { number, message };
    let out = member_dir(dir, number);
    let options = RunOptions {
        out_dir: out.clone(),
        threads,
        force: true,
        interrupt,
        checkpoint_every: None,
    };
    let prepared = prepare_model(&plan.scenario, &overrides).map_err(|e| failed(e.to_string()))?;
    let (model, status, error, results, envelopes, wall) = match prepared {
        Prepared::Slice(scene) => {
            let o =
                run_scene(*scene, &options, &mut |_, _| {}).map_err(|e| failed(e.to_string()))?;
            let s = &o.summary;
            (
                "slice",
                s.status,
                s.error.clone(),
                slice_results(s),
                Some(PathBuf::from(crate::output::envelopes::FILE)),
                s.run.wall_time_s,
            )
        }
        Prepared::DepthAveraged(scene) => {
            let o = run_depth_averaged(*scene, &options, &mut |_, _| {})
                .map_err(|e| failed(e.to_string()))?;
            let s = &o.summary;
            (
                "depth_averaged",
                s.status,
                s.error.clone(),
                depth_averaged_results(s),
                Some(PathBuf::from(crate::output::envelopes::FILE)),
                s.run.wall_time_s,
            )
        }
        Prepared::HandOver(plan_of_run) => {
            let structures = plan_of_run.slice.structure_names();
            let o = run_hand_over(*plan_of_run, &options).map_err(|e| failed(e.to_string()))?;
            let a = &o.approach.summary;
            let envelopes =
                Some(PathBuf::from(crate::run::APPROACH_DIR).join(crate::output::envelopes::FILE));
            let mut approach = depth_averaged_results(a);
            for r in &mut approach {
                r.name = format!("approach_{}", r.name);
                r.definition = format!("the depth-averaged approach's {}", r.definition);
            }
            match &o.slice {
                Ok(slice) => {
                    let s = &slice.summary;
                    let mut results = slice_results(s);
                    results.extend(approach);
                    (
                        "hand_over",
                        s.status,
                        s.error.clone(),
                        results,
                        envelopes,
                        a.run.wall_time_s + s.run.wall_time_s,
                    )
                }
                Err(crate::run::NoSlice::NotReached { runout_s_m, .. }) => {
                    // Nothing reached the kept part: no load on any structure, the runout the
                    // approach's.
                    let mut results = vec![runout_result(*runout_s_m)];
                    for name in &structures {
                        results.extend(structure_results(name, None));
                    }
                    results.extend(approach);
                    (
                        "hand_over",
                        a.status,
                        None,
                        results,
                        envelopes,
                        a.run.wall_time_s,
                    )
                }
                Err(crate::run::NoSlice::ApproachStopped(_)) => (
                    "hand_over",
                    a.status,
                    a.error.clone(),
                    approach,
                    envelopes,
                    a.run.wall_time_s,
                ),
            }
        }
    };
    let status = match status {
        Status::Completed => "completed",
        Status::Interrupted => return Ok(None),
        _ => "stopped",
    };
    let record = MemberRecord {
        number,
        settings: overrides.iter().map(|o| o.setting().to_string()).collect(),
        ensemble_sha256: plan.ensemble_sha256.clone(),
        model: model.into(),
        status: status.into(),
        error,
        results,
        envelopes,
        wall_time_s: wall,
    };
    let text = serde_json::to_string_pretty(&record).map_err(|e| failed(e.to_string()))?;
    atomic::write(&out.join(RECORD), text + "\n")?;
    Ok(Some(record))
}

/// Runs every member of `plan` not yet finished into `dir`, `jobs` at a time with `threads`
/// worker threads each, in member order; `done(number, record)` is called as each one run
/// now ends (not for those finished before). When `interrupt` is set the members in progress
/// stop (and run again next time) and no more start. Returns the members that finished,
/// before or now, in any order.
pub fn run_members(
    plan: &Plan,
    dir: &Path,
    jobs: usize,
    threads: usize,
    interrupt: Option<Arc<AtomicBool>>,
    done: &(dyn Fn(usize, &MemberRecord) + Sync),
) -> Result<Vec<MemberRecord>, EnsembleError> {
    claim(plan, dir)?;
    let next = AtomicUsize::new(0);
    let stop = interrupt.clone().unwrap_or_default();
    let results = std::sync::Mutex::new(Vec::new());
    let first_error = std::sync::Mutex::new(None);
    std::thread::scope(|scope| {
        for _ in 0..jobs.max(1) {
            scope.spawn(|| {
                loop {
                    if stop.load(Ordering::SeqCst) {
                        return;
                    }
                    let k = next.fetch_add(1, Ordering::SeqCst);
                    let Some(m) = plan.members.get(k) else {
                        return;
                    };
                    // A member finished before is taken as it is, without a `done` call.
                    if let Some(r) = finished(plan, dir, m.number) {
                        if let Ok(mut v) = results.lock() {
                            v.push(r);
                        }
                        continue;
                    }
                    match run_member(plan, dir, m.number, threads, Some(stop.clone())) {
                        Ok(Some(r)) => {
                            done(m.number, &r);
                            if let Ok(mut v) = results.lock() {
                                v.push(r);
                            }
                        }
                        Ok(None) => return,
                        Err(e) => {
                            if let Ok(mut f) = first_error.lock() {
                                f.get_or_insert(e);
                            }
                            // The other workers finish the member they are on and stop.
                            stop.store(true, Ordering::SeqCst);
                            return;
                        }
                    }
                }
            });
        }
    });
    if let Some(e) = first_error.into_inner().ok().flatten() {
        return Err(e);
    }
    Ok(results.into_inner().unwrap_or_default())
}

/// A result name part from a station's or structure's name: lowercase letters, digits and
/// underscores.
fn name_part(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect()
}

fn value(v: Real) -> Option<Real> {
    v.is_finite().then_some(v)
}

fn result(name: impl Into<String>, v: Option<Real>, definition: impl Into<String>) -> MemberResult {
    MemberResult {
        name: name.into(),
        value: v,
        definition: definition.into(),
    }
}

fn runout_result(runout_s_m: Real) -> MemberResult {
    result(
        "runout_s_m",
        value(runout_s_m),
        "runout chainage (m), as the member's summary.json `runout` defines it",
    )
}

fn runout_results(r: &crate::measure::runout::Runout) -> Vec<MemberResult> {
    let mut v = vec![
        runout_result(r.runout_s_m),
        result(
            "travel_angle_deg",
            value(r.travel_angle_deg),
            "travel angle α from the release top to the runout (degrees)",
        ),
    ];
    for p in &r.pressure_runouts {
        v.push(result(
            format!("pressure_runout_{}kpa_s_m", p.threshold_kpa),
            value(p.runout_s_m),
            format!(
                "largest chainage where the impact pressure exceeded {} kPa (m); empty where it never did",
                p.threshold_kpa
            ),
        ));
    }
    v
}

/// The results of a slice run: the runout, and per structure its loads and design values.
fn slice_results(s: &Summary) -> Vec<MemberResult> {
    let mut v = runout_results(&s.runout);
    for st in &s.structures {
        v.extend(structure_results(&st.name, Some(st)));
    }
    v
}

/// A structure's results; with no summary (nothing reached it), zero loads.
fn structure_results(
    name: &str,
    st: Option<&crate::output::summary::StructureSummary>,
) -> Vec<MemberResult> {
    let n = name_part(name);
    let design = st.and_then(|s| s.assessment.as_ref()).map(|a| &a.design);
    let or0 = |x: Option<Real>| {
        if st.is_none() {
            Some(0.0)
        } else {
            x.and_then(value)
        }
    };
    vec![
        result(
            format!("structure_{n}_peak_force_kn_per_m"),
            or0(st.map(|s| s.peak_normal_force_n_per_m / 1e3)),
            format!("largest normal force on structure {name} over the run (kN per m of width)"),
        ),
        result(
            format!("structure_{n}_peak_pressure_kpa"),
            or0(st.map(|s| s.peak_pressure_pa / 1e3)),
            format!("largest face pressure on structure {name} (kPa)"),
        ),
        result(
            format!("structure_{n}_design_force_kn_per_m"),
            or0(design.map(|d| d.force_n_per_m / 1e3)),
            format!(
                "design force on structure {name}, F_d = γ (k ρv² h_l + ½ ρ g cos θ h_l²) (kN per m of width), summary.json's assessment.design"
            ),
        ),
        result(
            format!("structure_{n}_design_pressure_kpa"),
            or0(design.map(|d| d.pressure_pa / 1e3)),
            format!("design pressure on structure {name}, p_d = γ (k ρv² + ρ g h cos θ) (kPa)"),
        ),
        result(
            format!("structure_{n}_mass_over_crest_fraction"),
            or0(design.map(|d| d.mass_over_crest_fraction)),
            format!(
                "mass downstream of structure {name}'s crest at the end, as a fraction of the mass released and injected"
            ),
        ),
    ]
}

/// The results of a depth-averaged run: the runout, and per station its peaks.
fn depth_averaged_results(
    s: &crate::output::depth_averaged::DepthAveragedSummary,
) -> Vec<MemberResult> {
    let mut v = runout_results(&s.runout);
    for st in &s.stations {
        let n = name_part(&st.name);
        let reached = st.arrival_time_s.is_finite();
        let peak = |x: Real| if reached { value(x) } else { Some(0.0) };
        v.push(result(
            format!("station_{n}_peak_pressure_kpa"),
            peak(st.peak_pressure_kpa),
            format!("largest impact pressure ρu² at station {} (s = {} m) (kPa); 0 where the flow never reached it", st.name, st.s_m),
        ));
        v.push(result(
            format!("station_{n}_peak_depth_m"),
            peak(st.peak_depth_m),
            format!("largest flow depth at station {} (m)", st.name),
        ));
        v.push(result(
            format!("station_{n}_peak_speed_m_s"),
            peak(st.peak_speed_m_s),
            format!("largest depth-averaged speed at station {} (m/s)", st.name),
        ));
    }
    v
}

//! `talus converge`: the same scenario at successive particle spacings (and, optionally,
//! several model or numerics options), each run's cost and headline results, the estimated
//! discretisation error of each result, and the chart of error against wall time.
//!
//! Error estimate, per result and option, from the runs at spacings Δx₁ > Δx₂ > … (ratio r):
//! against the scenario's `[reference]` value where it names one; otherwise by Richardson
//! extrapolation f∞ = f_n + (f_n − f_{n−1})/(r^p − 1) with the observed order
//! p = ln(|f_{n−2} − f_{n−1}|/|f_{n−1} − f_n|)/ln r from the three finest runs (p = 1 assumed,
//! and said, with two runs), and error_k = |f_k − f∞|/|f∞|. No estimate is made where the three
//! finest runs oscillate or their differences do not shrink (the result is not converging), nor
//! where the observed order is outside `PLAUSIBLE_ORDER`, the orders the scheme can show.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::math::Real;
use crate::output::plot::{Figure, Mark, Panel, PanelSeries, Style};
use crate::output::report::Table;
use crate::output::summary::Summary;
use crate::output::{OutputError, atomic};
use crate::run::{
    HandOver, Prepared, RunOptions, approach_dir, finished_run, prepare_model, run_depth_averaged,
    run_into_own_folder,
};
use crate::scenario::schema::{ReferenceConfig, Runs};
use crate::scenario::{Override, Scenario, ScenarioError};

/// Why a convergence study could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ConvergeError {
    /// The scenario cannot be read, or an option does not fit it (the message names the
    /// option).
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// An option is not `key=value` with a TOML value.
    #[error("option `{option}`: {message}")]
    Option {
        /// The option as given.
        option: String,
        /// What is wrong.
        message: String,
    },
    /// One run of the study failed.
    #[error("run at Δx = {dx} m ({option}): {message}")]
    Run {
        /// Particle spacing of the run (m).
        dx: Real,
        /// Option label of the run ("as given" for the scenario itself).
        option: String,
        /// What went wrong.
        message: String,
    },
    /// An earlier study's `convergence.csv` cannot be read.
    #[error("--before {path}: {message}")]
    Before {
        /// Its `convergence.csv`.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// An output file cannot be written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// An earlier study drawn on the same axes: its label and its `convergence.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct Before {
    /// Label of its series, e.g. "before the change".
    pub label: String,
    /// Its `convergence.csv`.
    pub csv: PathBuf,
}

/// One run of the study.
#[derive(Clone, Debug, PartialEq)]
pub struct Level {
    /// Option label ("as given" for the scenario itself).
    pub option: String,
    /// Particle spacing (m).
    pub dx: Real,
    /// Particles at the start.
    pub particles: usize,
    /// Time steps taken.
    pub steps: u64,
    /// Particle-steps: the particles in each step, summed over the steps.
    pub particle_steps: u64,
    /// Wall time of the step loop (s).
    pub wall_time_s: Real,
    /// Peak heap of the solver (bytes).
    pub peak_bytes: usize,
    /// Headline results, by name (NaN where the scene has none).
    pub results: Vec<(String, Real)>,
    /// Estimated relative error of each result (NaN where it cannot be estimated).
    pub errors: Vec<Real>,
}

/// How one result's error was estimated for one option.
#[derive(Clone, Debug, PartialEq)]
pub struct Method {
    /// Option label.
    pub option: String,
    /// Result name (a `convergence.csv` column).
    pub result: String,
    /// How, in words: the reference, or the extrapolation and its observed order, or why
    /// there is no estimate.
    pub how: String,
    /// The same, short, for the chart.
    pub short: String,
}

/// The study.
#[derive(Clone, Debug, PartialEq)]
pub struct Convergence {
    /// Every run, per option from coarse to fine.
    pub levels: Vec<Level>,
    /// How each result's error was estimated, per option and result.
    pub methods: Vec<Method>,
    /// The relative error a result must be within, if one was given.
    pub tolerance: Option<Real>,
    /// With a tolerance: per option and result, the coarsest spacing within it, in words.
    pub chosen: Vec<String>,
}

/// Observed orders a Richardson estimate is made from. No part of the scheme is of higher
/// order than 2 (kernel interpolation in the interior); the time splitting, the kernel
/// gradient near a free surface or wall and the boundary force are of order 1 or less. An
/// observed order beyond half an order outside [1, 2] is therefore not the discretisation
/// error shrinking but an accident of three values (an order of 4.7 would give errors of
/// 10⁻⁸); below ½ the factor 1/(r^p − 1) blows the last difference up beyond what the runs
/// show.
pub const PLAUSIBLE_ORDER: (Real, Real) = (0.5, 2.5);

/// Headline results' panel titles and units, in the order of `RESULTS`.
const TITLES: [(&str, &str); 4] = [
    ("Runout", "m"),
    ("Largest speed", "m/s"),
    ("Peak pressure (first structure)", "Pa"),
    ("Longest dead zone (first structure)", "m"),
];

/// Headline results: names and how to read them from a summary.
const RESULTS: [&str; 4] = [
    "runout_s_m",
    "max_speed_m_s",
    "peak_pressure_pa",
    "dead_zone_max_length_m",
];

fn headline(s: &Summary) -> Vec<(String, Real)> {
    let first = s.structures.first();
    let values = [
        s.runout.runout_s_m,
        s.max_speed_m_s,
        first.map_or(Real::NAN, |st| st.peak_pressure_pa),
        first
            .and_then(|st| st.assessment.as_ref())
            .map_or(Real::NAN, |a| a.dead_zone_max_length_m),
    ];
    RESULTS
        .iter()
        .zip(values)
        .map(|(n, v)| (n.to_string(), v))
        .collect()
}

/// Runs `scenario` at `spacings` (m, any order; run coarse to fine) for each option (a list
/// of `key=value` TOML overrides, the first being the scenario as given), writing runs,
/// `convergence.csv`, `convergence.md` and the chart into `dir`. With `reuse`, a run whose
/// folder already holds a completed run of the same resolved scenario is read, not run again.
#[allow(clippy::too_many_arguments)]
pub fn converge(
    scenario_path: &Path,
    spacings: &[Real],
    options: &[String],
    tolerance: Option<Real>,
    before: &[Before],
    dir: &Path,
    threads: usize,
    reuse: bool,
    progress: &mut dyn FnMut(&str, Real),
) -> Result<Convergence, ConvergeError> {
    // Read the earlier studies and apply every option first: a bad file or option stops the
    // study before any run.
    let earlier = read_earlier(before)?;
    let scenario = Scenario::load(scenario_path)?;
    // Checked before `--dx` sets numerics.dx, which a depth-averaged scenario has no table for.
    if scenario.runs() == Ok(Runs::DepthAveraged) {
        return Err(ConvergeError::Scenario(ScenarioError::Invalid {
            path: scenario_path.to_path_buf(),
            message: DEPTH_AVERAGED.to_string(),
        }));
    }
    let reference = scenario.reference;
    let mut variants = vec![("as given".to_string(), Vec::new())];
    for label in options {
        let option =
            Override::parse("--compare", label).map_err(|message| ConvergeError::Option {
                option: label.clone(),
                message,
            })?;
        Scenario::load_with(scenario_path, std::slice::from_ref(&option))?;
        variants.push((label.clone(), vec![option]));
    }
    let mut spacings: Vec<Real> = spacings.to_vec();
    spacings.sort_by(|a, b| b.total_cmp(a));
    std::fs::create_dir_all(dir).map_err(OutputError::at(dir))?;
    let mut levels = Vec::new();
    let mut methods = Vec::new();
    let mut chosen = Vec::new();
    for (k, (label, option)) in variants.into_iter().enumerate() {
        let mut runs = Vec::new();
        for &dx in &spacings {
            progress(&label, dx);
            let mut overrides = option.clone();
            overrides.push(Override::new("--dx", "numerics.dx", toml::Value::Float(dx)));
            let run_dir = dir.join(format!("option{k}_dx{:.6}", dx));
            runs.push(run_one(
                scenario_path,
                &overrides,
                &run_dir,
                threads,
                reuse,
                (dx, &label),
            )?);
        }
        let (errors, how) = estimate(&spacings, &runs, reference.as_ref());
        for (name, e) in RESULTS.iter().zip(how) {
            methods.push(Method {
                option: label.clone(),
                result: name.to_string(),
                how: e.how,
                short: e.short,
            });
        }
        if let Some(tol) = tolerance {
            chosen.extend(coarsest_within(&label, &spacings, &errors, tol));
        }
        for ((dx, s), e) in spacings.iter().zip(runs).zip(errors) {
            levels.push(Level {
                option: label.clone(),
                dx: *dx,
                particles: s.derived.particles,
                steps: s.steps,
                particle_steps: s.run.particle_steps,
                wall_time_s: s.run.wall_time_s,
                peak_bytes: s.run.peak_solver_bytes,
                results: headline(&s),
                errors: e,
            });
        }
    }
    let c = Convergence {
        levels,
        methods,
        tolerance,
        chosen,
    };
    write(&c, &earlier, before, dir, scenario_path)?;
    Ok(c)
}

/// The earlier studies to draw beside this one, each checked to be a talus convergence.csv.
fn read_earlier(before: &[Before]) -> Result<Vec<(String, Table)>, ConvergeError> {
    let mut earlier = Vec::new();
    for b in before {
        let err = |message: String| ConvergeError::Before {
            path: b.csv.clone(),
            message,
        };
        let table = Table::read(&b.csv)
            .map_err(|e| err(e.to_string()))?
            .ok_or_else(|| err("no such file".into()))?;
        for column in ["option", "wall_time_s"] {
            if table.column(column).is_none() {
                return Err(err(format!(
                    "no `{column}` column: not a talus convergence.csv"
                )));
            }
        }
        earlier.push((b.label.clone(), table));
    }
    Ok(earlier)
}

/// The coarsest of `spacings` (coarse to fine, one error row each) whose estimated relative
/// error of result `r` is within `tol`.
fn coarsest(spacings: &[Real], errors: &[&[Real]], r: usize, tol: Real) -> Option<Real> {
    spacings
        .iter()
        .zip(errors)
        .find(|(_, e)| e[r].is_finite() && e[r] <= tol)
        .map(|(dx, _)| *dx)
}

/// For each result with an error estimate, the coarsest spacing whose estimated relative
/// error is within `tol`, in words.
fn coarsest_within(label: &str, spacings: &[Real], errors: &[Vec<Real>], tol: Real) -> Vec<String> {
    let mut chosen = Vec::new();
    let rows: Vec<&[Real]> = errors.iter().map(|e| e.as_slice()).collect();
    for (r, name) in RESULTS.iter().enumerate() {
        if errors.iter().all(|e| e[r].is_nan()) {
            continue;
        }
        chosen.push(match coarsest(spacings, &rows, r, tol) {
            Some(dx) => format!(
                "{label}: {name}: Δx = {dx} m is the coarsest spacing within {:.1} %",
                100.0 * tol
            ),
            None => format!(
                "{label}: {name}: no spacing tried is within {:.1} %",
                100.0 * tol
            ),
        });
    }
    chosen
}

/// Why a depth-averaged scenario has no study.
const DEPTH_AVERAGED: &str = "a depth-averaged scenario: `talus converge` varies numerics.dx, the slice's spacing; run the depth-averaged model at other spacings with `talus run --set depth_averaged.dx=…`";

/// One run of the study: the scenario with `overrides` set, into `dir`.
fn run_one(
    source: &Path,
    overrides: &[Override],
    dir: &Path,
    threads: usize,
    reuse: bool,
    (dx, option): (Real, &str),
) -> Result<Summary, ConvergeError> {
    let err = |message: String| ConvergeError::Run {
        dx,
        option: option.to_string(),
        message,
    };
    let scene = match prepare_model(source, overrides).map_err(|e| err(e.to_string()))? {
        Prepared::Slice(scene) => *scene,
        Prepared::HandOver(plan) => return run_hand_over_one(*plan, dir, threads, reuse, &err),
        Prepared::DepthAveraged(_) => return Err(err(DEPTH_AVERAGED.to_string())),
    };
    if reuse && let Some(done) = finished_run(&scene, dir) {
        return Ok(done);
    }
    let outcome = run_into_own_folder(scene, dir, threads).map_err(|e| err(e.to_string()))?;
    if let Some(f) = outcome.failure {
        return Err(err(format!("the run stopped: {f}")));
    }
    if let Some(e) = &outcome.summary.error {
        return Err(err(format!("the run stopped: {e}")));
    }
    Ok(outcome.summary)
}

/// One run of a hand-over study into `dir`: the approach into `dir/approach` (seconds), then
/// the slice at the spacing set, read from `dir` instead when `reuse` finds it completed from
/// the same resolved scenario (the approach, seconds long and the same at every run, runs
/// again either way). The summary is the slice's, its wall time the approach's and the
/// slice's together.
fn run_hand_over_one(
    plan: HandOver,
    dir: &Path,
    threads: usize,
    reuse: bool,
    err: &dyn Fn(String) -> ConvergeError,
) -> Result<Summary, ConvergeError> {
    let approach_dir = approach_dir(dir);
    let options = RunOptions {
        out_dir: approach_dir.clone(),
        threads,
        force: true,
        interrupt: None,
        checkpoint_every: None,
    };
    let HandOver { approach, slice } = plan;
    let approach =
        run_depth_averaged(*approach, &options, &mut |_, _| {}).map_err(|e| err(e.to_string()))?;
    let approach_wall = approach.summary.run.wall_time_s;
    let scene = match slice.scene(&approach, &approach_dir) {
        Ok(Ok(scene)) => scene,
        Ok(Err(no)) => {
            let why = approach.summary.error.as_deref().unwrap_or("");
            return Err(err(format!("no slice ran: {no} {why}")
                .trim_end()
                .to_string()));
        }
        Err(e) => return Err(err(e.to_string())),
    };
    let mut summary = match reuse.then(|| finished_run(&scene, dir)).flatten() {
        Some(done) => done,
        None => {
            let outcome =
                run_into_own_folder(scene, dir, threads).map_err(|e| err(e.to_string()))?;
            if let Some(f) = outcome.failure {
                return Err(err(format!("the run stopped: {f}")));
            }
            outcome.summary
        }
    };
    if let Some(e) = &summary.error {
        return Err(err(format!("the run stopped: {e}")));
    }
    summary.run.wall_time_s += approach_wall;
    Ok(summary)
}

/// An extrapolated limit and how it was found.
#[derive(Clone, Debug, PartialEq)]
pub struct Extrapolation {
    /// The limit (NaN: no estimate).
    pub limit: Real,
    /// How, in words, with the values where there is no estimate.
    pub how: String,
    /// The same, short.
    pub short: String,
}

impl Extrapolation {
    fn none(how: String, short: &str) -> Self {
        Self {
            limit: Real::NAN,
            how,
            short: short.to_string(),
        }
    }
}

/// The extrapolated value of `f` (one value per spacing, coarse to fine) and how it was
/// found: Richardson extrapolation from the finest runs (module docs).
pub fn richardson(spacings: &[Real], f: &[Real]) -> Extrapolation {
    let n = f.len();
    if n < 2 || !f.iter().all(|v| v.is_finite()) {
        return Extrapolation::none(
            "not estimated (a missing value or one run)".into(),
            "no estimate: a missing value or one run",
        );
    }
    let ratio = spacings[n - 2] / spacings[n - 1];
    let d1 = f[n - 1] - f[n - 2];
    let mut p = 1.0;
    let mut said = "order 1 assumed (two runs)".to_string();
    if n >= 3 {
        let d0 = f[n - 2] - f[n - 3];
        let values = format!("{:.4e}, {:.4e}, {:.4e}", f[n - 3], f[n - 2], f[n - 1]);
        if d0 * d1 < 0.0 {
            // An oscillating sequence has no observed order; extrapolating it would name a
            // limit between the runs and call the coarsest run converged.
            return Extrapolation::none(
                format!("not converging (the three finest runs oscillate: {values})"),
                "not converging: the three finest runs oscillate",
            );
        }
        if d1 == 0.0 && d0 == 0.0 {
            // The same value three times: converged to the last digit.
            return Extrapolation {
                limit: f[n - 1],
                how: "the three finest runs agree exactly".into(),
                short: "the three finest runs agree exactly".into(),
            };
        }
        if d0.abs() <= d1.abs() {
            return Extrapolation::none(
                format!("not converging (the differences do not shrink: {values})"),
                "not converging: the differences do not shrink",
            );
        }
        p = if d1 == 0.0 {
            Real::INFINITY
        } else {
            (d0.abs() / d1.abs()).ln() / ratio.ln()
        };
        if !(PLAUSIBLE_ORDER.0..=PLAUSIBLE_ORDER.1).contains(&p) {
            let (lo, hi) = PLAUSIBLE_ORDER;
            return Extrapolation::none(
                format!(
                    "not estimated (observed order {p:.2} from {values} is outside {lo}–{hi}, the orders the scheme can show)"
                ),
                &format!("no estimate: observed order {p:.2} is outside {lo}–{hi}"),
            );
        }
        said = format!("observed order {p:.2}");
    }
    Extrapolation {
        limit: f[n - 1] + d1 / (ratio.powf(p) - 1.0),
        how: format!("Richardson extrapolation, {said}"),
        short: format!("Richardson, {said}"),
    }
}

/// Per run, the relative error of each headline result, and how it was estimated.
fn estimate(
    spacings: &[Real],
    runs: &[Summary],
    reference: Option<&ReferenceConfig>,
) -> (Vec<Vec<Real>>, Vec<Extrapolation>) {
    let values: Vec<Vec<Real>> = runs
        .iter()
        .map(|s| headline(s).into_iter().map(|r| r.1).collect())
        .collect();
    let n = runs.len();
    let mut errors = vec![vec![Real::NAN; RESULTS.len()]; n];
    let mut how = Vec::new();
    for r in 0..RESULTS.len() {
        let given = reference.and_then(|f| match r {
            0 => f.runout_s,
            2 => f.peak_pressure,
            3 => f.dead_zone_length,
            _ => None,
        });
        let f: Vec<Real> = values.iter().map(|v| v[r]).collect();
        let e = if let Some(v) = given {
            Extrapolation {
                limit: v,
                how: format!("against the scenario's reference {v}"),
                short: format!("against the reference {v}"),
            }
        } else {
            richardson(spacings, &f)
        };
        for k in 0..n {
            errors[k][r] = ((f[k] - e.limit) / e.limit).abs();
        }
        how.push(e);
    }
    (errors, how)
}

/// Writes `convergence.csv`, `convergence.md` and the chart into `dir`.
fn write(
    c: &Convergence,
    earlier: &[(String, Table)],
    before: &[Before],
    dir: &Path,
    scenario: &Path,
) -> Result<(), ConvergeError> {
    write_csv(c, dir, scenario)?;
    write_md(c, before, dir, scenario)?;
    write_chart(c, earlier, dir)
}

/// `convergence.csv`: one row a run, its header saying what each column holds.
fn write_csv(c: &Convergence, dir: &Path, scenario: &Path) -> Result<(), ConvergeError> {
    let mut csv = format!(
        "# talus convergence study of {}\n# option: the TOML override of the run (`as given`: the scenario); dx_m: particle spacing (m); particles at the start (0 where an inlet feeds the slice, as in a hand-over); steps; particle_steps: sum of particles over steps; wall_time_s: the step loop's wall time (s; of a hand-over, the approach's and the slice's); peak_solver_bytes: largest heap of the solver's particle data and neighbour structure\n# result columns: runout_s_m (m), max_speed_m_s (m/s), peak_pressure_pa (first structure, Pa), dead_zone_max_length_m (first structure, m); error_<result>: estimated relative discretisation error of that result (see convergence.md for how)\n",
        scenario.display()
    );
    csv.push_str("option,dx_m,particles,steps,particle_steps,wall_time_s,peak_solver_bytes");
    for r in RESULTS {
        let _ = write!(csv, ",{r}");
    }
    for r in RESULTS {
        let _ = write!(csv, ",error_{r}");
    }
    csv.push('\n');
    for l in &c.levels {
        let _ = write!(
            csv,
            "\"{}\",{},{},{},{},{},{}",
            l.option.replace('"', "'"),
            l.dx,
            l.particles,
            l.steps,
            l.particle_steps,
            l.wall_time_s,
            l.peak_bytes
        );
        for (_, v) in &l.results {
            let _ = write!(csv, ",{v}");
        }
        for e in &l.errors {
            let _ = write!(csv, ",{e}");
        }
        csv.push('\n');
    }
    let path = dir.join("convergence.csv");
    atomic::write(&path, csv)?;
    Ok(())
}

/// `convergence.md`: how each error was estimated, the spacings chosen, the earlier studies.
fn write_md(
    c: &Convergence,
    before: &[Before],
    dir: &Path,
    scenario: &Path,
) -> Result<(), ConvergeError> {
    let mut md = format!(
        "# Convergence of {}\n\nError estimates:\n\n",
        scenario.display()
    );
    for m in &c.methods {
        let _ = writeln!(md, "- {}: {}: {}", m.option, m.result, m.how);
    }
    if !c.chosen.is_empty() {
        md.push_str("\nCoarsest spacing within the tolerance:\n\n");
        for m in &c.chosen {
            let _ = writeln!(md, "- {m}");
        }
    }
    if !before.is_empty() {
        md.push_str("\nEarlier studies on the same axes (dashed):\n\n");
        for b in before {
            let _ = writeln!(md, "- {}: `{}`", b.label, b.csv.display());
        }
    }
    md.push_str("\n![error against wall time](convergence.png)\n");
    let path = dir.join("convergence.md");
    atomic::write(&path, md)?;
    Ok(())
}

/// Δx as a point's label: in mm below 0.1 m, three significant digits.
fn dx_label(dx: Real) -> String {
    let (v, unit) = if dx < 0.1 {
        (dx * 1e3, "mm")
    } else {
        (dx, "m")
    };
    let digits = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    let t = format!("{v:.digits$}");
    let t = if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    };
    format!("{t} {unit}")
}

/// The chart: one panel per headline result that any run has, estimated error (%) against
/// wall time (s) on logarithmic axes, one series per option (the earlier studies dashed),
/// each point labelled with its Δx; the tolerance drawn and, per option, the coarsest spacing
/// within it ringed; under each panel, how each option's error was estimated or why not.
fn write_chart(
    c: &Convergence,
    earlier: &[(String, Table)],
    dir: &Path,
) -> Result<(), ConvergeError> {
    let mut figure = Figure::new("Estimated discretisation error against the cost of the run");
    if let Some(tol) = c.tolerance {
        figure.ring_label = format!("coarsest spacing within {}", percent(tol));
    }
    let mut options: Vec<&str> = c.levels.iter().map(|l| l.option.as_str()).collect();
    options.dedup();
    for (r, (name, (title, unit))) in RESULTS.iter().zip(TITLES).enumerate() {
        if c.levels.iter().all(|l| !l.results[r].1.is_finite()) {
            continue;
        }
        let mut panel = Panel::new(title, "wall time of the run (s)", "estimated error (%)");
        (panel.log_x, panel.log_y) = (true, true);
        if let Some(tol) = c.tolerance {
            panel
                .levels
                .push((100.0 * tol, format!("tolerance {}", percent(tol))));
        }
        for o in &options {
            let runs: Vec<&Level> = c.levels.iter().filter(|l| l.option == *o).collect();
            let spacings: Vec<Real> = runs.iter().map(|l| l.dx).collect();
            let rows: Vec<&[Real]> = runs.iter().map(|l| l.errors.as_slice()).collect();
            let pick = c.tolerance.and_then(|t| coarsest(&spacings, &rows, r, t));
            let points: Vec<Mark> = runs
                .iter()
                .filter(|l| l.errors[r] > 0.0 && l.errors[r].is_finite())
                .map(|l| Mark {
                    x: l.wall_time_s.max(1e-6),
                    y: 100.0 * l.errors[r],
                    label: dx_label(l.dx),
                    ringed: pick == Some(l.dx),
                })
                .collect();
            panel.series.push(PanelSeries {
                name: o.to_string(),
                style: Style::Line,
                points,
            });
            if let Some(m) = c
                .methods
                .iter()
                .find(|m| m.option == *o && m.result == *name)
            {
                panel.notes.push(format!("{o}: {}", m.short));
            }
        }
        for (label, table) in earlier {
            let (Some(k), wall) = (table.column("option"), table.numbers("wall_time_s")) else {
                continue;
            };
            let errors = table.numbers(&format!("error_{name}"));
            let dx = table.numbers("dx_m");
            let mut previous: Vec<&str> = table.rows.iter().map(|r| r[k].as_str()).collect();
            previous.dedup();
            for o in previous {
                let points: Vec<Mark> = table
                    .rows
                    .iter()
                    .enumerate()
                    .filter(|(i, row)| {
                        row[k] == o && errors.get(*i).is_some_and(|e| *e > 0.0 && e.is_finite())
                    })
                    .map(|(i, _)| Mark {
                        x: wall.get(i).copied().unwrap_or(Real::NAN).max(1e-6),
                        y: 100.0 * errors[i],
                        label: dx.get(i).map_or(String::new(), |d| dx_label(*d)),
                        ringed: false,
                    })
                    .collect();
                panel.series.push(PanelSeries {
                    name: format!("{label}: {}", o.trim_matches('"')),
                    style: Style::Dashed,
                    points,
                });
            }
        }
        if panel.series.iter().all(|s| s.points.is_empty()) {
            panel = values_panel(c, r, title, unit, panel.notes);
        }
        figure.panels.push(panel);
    }
    figure.write(&dir.join("convergence"))?;
    Ok(())
}

/// Where no option has an error estimate for result `r`: the result itself against wall time,
/// so that the reader sees how it moves (oscillates, drifts) as Δx shrinks.
fn values_panel(c: &Convergence, r: usize, title: &str, unit: &str, notes: Vec<String>) -> Panel {
    let mut panel = Panel::new(
        format!("{title}: no error estimate, the values"),
        "wall time of the run (s)",
        format!(
            "{} ({unit})",
            title.split(" (").next().unwrap_or(title).to_lowercase()
        ),
    );
    panel.log_x = true;
    panel.notes = notes;
    let mut options: Vec<&str> = c.levels.iter().map(|l| l.option.as_str()).collect();
    options.dedup();
    for o in options {
        let points = c
            .levels
            .iter()
            .filter(|l| l.option == o && l.results[r].1.is_finite())
            .map(|l| Mark {
                x: l.wall_time_s.max(1e-6),
                y: l.results[r].1,
                label: dx_label(l.dx),
                ringed: false,
            })
            .collect();
        panel.series.push(PanelSeries {
            name: o.to_string(),
            style: Style::Line,
            points,
        });
    }
    panel
}

/// A relative tolerance in percent, as few digits as it needs.
fn percent(tol: Real) -> String {
    let t = format!("{:.3}", 100.0 * tol);
    format!("{} %", t.trim_end_matches('0').trim_end_matches('.'))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn richardson_gives_no_estimate_for_an_oscillating_sequence() {
        let e = richardson(&[0.008, 0.004, 0.002], &[3449.0, 5833.0, 4616.0]);
        assert!(e.limit.is_nan(), "{e:?}");
        assert!(e.how.contains("oscillate") && e.short.starts_with("not converging"));
    }

    #[test]
    fn richardson_recovers_the_limit_and_order_of_a_power_law() {
        // f = 2 + 0.3 Δx^1.5 at Δx = 4, 2, 1 (ratio 2).
        let dx = [4.0, 2.0, 1.0];
        let f: Vec<Real> = dx.iter().map(|d: &Real| 2.0 + 0.3 * d.powf(1.5)).collect();
        let e = richardson(&dx, &f);
        assert!((e.limit - 2.0).abs() < 1e-12, "{e:?}");
        assert!(e.how.contains("observed order 1.50"), "{e:?}");
    }

    #[test]
    fn richardson_gives_no_estimate_from_an_order_the_scheme_cannot_have() {
        // Order 4.7 (the old chart's 10⁻⁸ errors came from such a fit), and differences that
        // grow: neither is the discretisation error shrinking.
        let dx = [4.0, 2.0, 1.0];
        let f: Vec<Real> = dx.iter().map(|d: &Real| 2.0 + 0.3 * d.powf(4.7)).collect();
        let e = richardson(&dx, &f);
        assert!(
            e.limit.is_nan() && e.short.contains("observed order 4.70"),
            "{e:?}"
        );
        let e = richardson(&dx, &[1.0, 1.1, 1.3]);
        assert!(
            e.limit.is_nan() && e.short.contains("do not shrink"),
            "{e:?}"
        );
        // Orders just inside PLAUSIBLE_ORDER are used, those just outside are not.
        for (p, used) in [(0.4, false), (0.6, true), (2.4, true), (2.6, false)] {
            let f: Vec<Real> = dx.iter().map(|d: &Real| 2.0 + 0.3 * d.powf(p)).collect();
            let e = richardson(&dx, &f);
            assert_eq!(e.limit.is_finite(), used, "p = {p}: {e:?}");
            if used {
                assert!((e.limit - 2.0).abs() < 1e-9, "p = {p}: {e:?}");
            }
        }
    }

    #[test]
    fn a_point_s_spacing_reads_in_millimetres() {
        assert_eq!(dx_label(0.0021213), "2.12 mm");
        assert_eq!(dx_label(0.0015), "1.5 mm");
        assert_eq!(dx_label(0.006), "6 mm");
        assert_eq!(dx_label(0.02), "20 mm");
        assert_eq!(dx_label(0.5), "0.5 m");
    }
}

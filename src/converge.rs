//! `talus converge`: the same scenario at successive particle spacings (and, optionally,
//! several model or numerics options), each run's cost and headline results, the estimated
//! discretisation error of each result, and the chart of error against wall time.
//!
//! Error estimate, per result and option, from the runs at spacings Δx₁ > Δx₂ > … (ratio r):
//! against the scenario's `[reference]` value where it names one; otherwise by Richardson
//! extrapolation f∞ = f_n + (f_n − f_{n−1})/(r^p − 1) with the observed order
//! p = ln(|f_{n−2} − f_{n−1}|/|f_{n−1} − f_n|)/ln r from the three finest runs (p = 1 assumed,
//! and said, with two runs or when the differences do not shrink), and error_k = |f_k − f∞|/|f∞|.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::math::Real;
use crate::output::plot::{Chart, Series};
use crate::output::report::Table;
use crate::output::summary::Summary;
use crate::output::{OutputError, atomic};
use crate::run::{prepare_with, run_into_own_folder};
use crate::scenario::schema::ReferenceConfig;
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

/// The study.
#[derive(Clone, Debug, PartialEq)]
pub struct Convergence {
    /// Every run, per option from coarse to fine.
    pub levels: Vec<Level>,
    /// How each result's error was estimated, per option and result.
    pub methods: Vec<String>,
    /// With a tolerance: per option and result, the coarsest spacing within it.
    pub chosen: Vec<String>,
}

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
/// `convergence.csv`, `convergence.md` and the chart into `dir`.
#[allow(clippy::too_many_arguments)]
pub fn converge(
    scenario_path: &Path,
    spacings: &[Real],
    options: &[String],
    tolerance: Option<Real>,
    before: &[Before],
    dir: &Path,
    threads: usize,
    progress: &mut dyn FnMut(&str, Real),
) -> Result<Convergence, ConvergeError> {
    // Read the earlier studies and apply every option first: a bad file or option stops the
    // study before any run.
    let earlier = read_earlier(before)?;
    let reference = Scenario::load(scenario_path)?.reference;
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
                dx,
                &label,
            )?);
        }
        let (errors, how) = estimate(&spacings, &runs, reference.as_ref());
        for (name, m) in RESULTS.iter().zip(&how) {
            methods.push(format!("{label}: {name}: {m}"));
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

/// For each result with an error estimate, the coarsest spacing whose estimated relative
/// error is within `tol`, in words.
fn coarsest_within(label: &str, spacings: &[Real], errors: &[Vec<Real>], tol: Real) -> Vec<String> {
    let mut chosen = Vec::new();
    for (r, name) in RESULTS.iter().enumerate() {
        if errors.iter().all(|e| e[r].is_nan()) {
            continue;
        }
        let pick = spacings
            .iter()
            .zip(errors)
            .find(|(_, e)| e[r].is_finite() && e[r] <= tol)
            .map(|(dx, _)| *dx);
        chosen.push(match pick {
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

/// One run of the study: the scenario with `overrides` set, into `dir`.
fn run_one(
    source: &Path,
    overrides: &[Override],
    dir: &Path,
    threads: usize,
    dx: Real,
    option: &str,
) -> Result<Summary, ConvergeError> {
    let err = |message: String| ConvergeError::Run {
        dx,
        option: option.to_string(),
        message,
    };
    let scene = prepare_with(source, overrides).map_err(|e| err(e.to_string()))?;
    let outcome = run_into_own_folder(scene, dir, threads).map_err(|e| err(e.to_string()))?;
    if let Some(f) = outcome.failure {
        return Err(err(format!("the run stopped: {f}")));
    }
    Ok(outcome.summary)
}

/// The extrapolated value of `f` (one value per spacing, coarse to fine) and how it was
/// found: Richardson extrapolation from the finest runs (module docs).
pub fn richardson(spacings: &[Real], f: &[Real]) -> (Real, String) {
    let n = f.len();
    if n < 2 || !f.iter().all(|v| v.is_finite()) {
        return (
            Real::NAN,
            "not estimated (a missing value or one run)".into(),
        );
    }
    let ratio = spacings[n - 2] / spacings[n - 1];
    let d1 = f[n - 1] - f[n - 2];
    let mut p = 1.0;
    let mut said = "order 1 assumed (two runs)".to_string();
    if n >= 3 {
        let d0 = f[n - 2] - f[n - 3];
        if d0 * d1 < 0.0 {
            // An oscillating sequence has no observed order; extrapolating it would name a
            // limit between the runs and call the coarsest run converged.
            return (
                Real::NAN,
                format!(
                    "not estimated (the three finest runs oscillate: {:.4e}, {:.4e}, {:.4e})",
                    f[n - 3],
                    f[n - 2],
                    f[n - 1]
                ),
            );
        }
        if d1.abs() > 0.0 && d0.abs() > d1.abs() {
            p = (d0.abs() / d1.abs()).ln() / ratio.ln();
            said = format!("observed order {p:.2}");
        } else {
            said = "order 1 assumed (the differences do not shrink)".into();
        }
    }
    (
        f[n - 1] + d1 / (ratio.powf(p) - 1.0),
        format!("Richardson extrapolation, {said}"),
    )
}

/// Per run, the relative error of each headline result, and how it was estimated.
fn estimate(
    spacings: &[Real],
    runs: &[Summary],
    reference: Option<&ReferenceConfig>,
) -> (Vec<Vec<Real>>, Vec<String>) {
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
        let (target, method) = if let Some(v) = given {
            (v, format!("against the scenario's reference {v}"))
        } else {
            richardson(spacings, &f)
        };
        for k in 0..n {
            errors[k][r] = ((f[k] - target) / target).abs();
        }
        how.push(method);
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
        "# talus convergence study of {}\n# option: the TOML override of the run (`as given`: the scenario); dx_m: particle spacing (m); particles at the start; steps; particle_steps: sum of particles over steps; wall_time_s: the step loop's wall time (s); peak_solver_bytes: largest heap of the solver's particle data and neighbour structure\n# result columns: runout_s_m (m), max_speed_m_s (m/s), peak_pressure_pa (first structure, Pa), dead_zone_max_length_m (first structure, m); error_<result>: estimated relative discretisation error of that result (see convergence.md for how)\n",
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
        let _ = writeln!(md, "- {m}");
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

/// The chart of estimated error against wall time, with the earlier studies dashed.
fn write_chart(
    c: &Convergence,
    earlier: &[(String, Table)],
    dir: &Path,
) -> Result<(), ConvergeError> {
    // Chart: log10 error against log10 wall time, one series per option and result.
    let mut chart = Chart::new(
        "Estimated error against cost",
        "log10 wall time of the run (s)",
        "log10 estimated relative error",
    );
    let mut options: Vec<&str> = c.levels.iter().map(|l| l.option.as_str()).collect();
    options.dedup();
    for o in options {
        for (r, name) in RESULTS.iter().enumerate() {
            let pts: Vec<(Real, Real)> = c
                .levels
                .iter()
                .filter(|l| l.option == o && l.errors[r] > 0.0 && l.errors[r].is_finite())
                .map(|l| (l.wall_time_s.max(1e-6).log10(), l.errors[r].log10()))
                .collect();
            if pts.len() >= 2 {
                chart.series.push(Series::line(format!("{o}: {name}"), pts));
            }
        }
    }
    for (label, table) in earlier {
        let (Some(k), wall) = (table.column("option"), table.numbers("wall_time_s")) else {
            continue;
        };
        let mut options: Vec<&str> = table.rows.iter().map(|r| r[k].as_str()).collect();
        options.dedup();
        for o in options {
            for name in RESULTS {
                let errors = table.numbers(&format!("error_{name}"));
                let pts: Vec<(Real, Real)> = table
                    .rows
                    .iter()
                    .zip(wall.iter().zip(&errors))
                    .filter(|(r, (_, e))| r[k] == o && **e > 0.0 && e.is_finite())
                    .map(|(_, (w, e))| (w.max(1e-6).log10(), e.log10()))
                    .collect();
                if pts.len() >= 2 {
                    let o = o.trim_matches('"');
                    chart
                        .series
                        .push(Series::dashed(format!("{label}: {o}: {name}"), pts));
                }
            }
        }
    }
    chart.write(&dir.join("convergence"))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn richardson_gives_no_estimate_for_an_oscillating_sequence() {
        let (limit, how) = richardson(&[0.008, 0.004, 0.002], &[3449.0, 5833.0, 4616.0]);
        assert!(limit.is_nan(), "{limit}: {how}");
        assert!(how.contains("oscillate"), "{how}");
    }

    #[test]
    fn richardson_recovers_the_limit_and_order_of_a_power_law() {
        // f = 2 + 0.3 Δx^1.5 at Δx = 4, 2, 1 (ratio 2).
        let dx = [4.0, 2.0, 1.0];
        let f: Vec<Real> = dx.iter().map(|d: &Real| 2.0 + 0.3 * d.powf(1.5)).collect();
        let (limit, how) = richardson(&dx, &f);
        assert!((limit - 2.0).abs() < 1e-12, "{limit}");
        assert!(how.contains("observed order 1.50"), "{how}");
    }
}

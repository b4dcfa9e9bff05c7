//! The stress suite (`talus validate --stress`): scenes where SPH methods are known to fail,
//! each run with what it is expected to do: **hold** (the mass exact to round-off, no particle
//! behind a wall at the end, the kinetic energy bounded by the energy available to it, and a
//! result in its band where a reference exists), **stop** with a named cause (a guard's
//! diagnosis naming the particle, its position and the quantity; status `failed`; every output
//! written up to the stop), or be **refused** before it runs (a scenario error naming the key;
//! `talus run` exits 2 on it). An outcome other than the expected one is a failed check.
//!
//! `cases.rs` holds the cases (what each tests and why its outcome is expected) and their
//! scenes; this file runs one case and makes its checks and its row of the stress table.

mod cases;

use std::fmt::Write as _;

use super::jobs::Ran;
use super::{Check, ValidateError, Validator};
use crate::math::Real;
use crate::output::report::Table;
use crate::output::summary::{Status, Summary};
use crate::scenario::{Scenario, Scene};
use crate::sph::{Solver, SolverError};
use crate::terrain::walls::Walls;

pub use cases::CASES;

/// What a case is expected to do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Expect {
    /// Run to its end with every check met.
    Holds,
    /// Be stopped by a guard whose diagnosis says this (e.g. `"density"`).
    Stops(&'static str),
    /// Be refused before it runs, the error naming this key.
    Refused(&'static str),
}

impl Expect {
    fn describe(self) -> String {
        match self {
            Self::Holds => "holds".into(),
            Self::Stops(what) => format!("stops ({what})"),
            Self::Refused(key) => format!("refused ({key})"),
        }
    }
}

/// A result against its reference, as a case's band judges it.
pub struct Judged {
    /// The quantity compared.
    pub quantity: String,
    /// The reference and its source.
    pub reference: String,
    /// talus's result.
    pub result: String,
    /// The band.
    pub band: String,
    /// Whether the result is in it.
    pub pass: bool,
}

/// What a finished (or stopped) run of a case leaves to judge.
pub struct Ended<'a> {
    /// The run's summary, as read back from `summary.json`.
    pub summary: &'a Summary,
    /// Its `timeseries.csv`.
    pub series: &'a Table,
    /// The particles at the end: (x, z, u·x̂).
    pub particles: &'a [(Real, Real, Real)],
    /// What the scene was built with.
    pub built: &'a Built,
}

/// What a case's scene was built with, kept for its checks.
pub struct Built {
    /// Its walls.
    pub walls: Walls,
    /// Particles the case's `init` placed behind a wall (0 for most).
    pub planted: usize,
    /// |g| (m/s²).
    pub gravity: Real,
    /// Particle spacing Δx (m).
    pub dx: Real,
}

/// One case of the stress suite.
pub struct StressCase {
    /// Its name (`--case`).
    pub name: &'static str,
    /// What it tests.
    pub tests: &'static str,
    /// What it is expected to do.
    pub expect: Expect,
    /// Why that outcome is expected.
    pub why: &'static str,
    /// Its scenario (TOML).
    pub scene: fn() -> String,
    /// Sets the initial state of the built scene (speeds, displaced particles); returns how
    /// many particles it placed behind a wall.
    pub init: fn(&mut Solver) -> usize,
    /// Judges the result against a reference, where one exists.
    pub band: Option<fn(&Ended) -> Judged>,
    /// Whether CI runs it (`tests/stress.rs`): the fastest few, one of each outcome.
    pub ci: bool,
}

/// A case's row of the stress table.
#[derive(Clone, Debug, PartialEq)]
pub struct StressRow {
    /// The case.
    pub case: String,
    /// What it tests.
    pub tests: String,
    /// The expected outcome.
    pub expected: String,
    /// The outcome: holds, stopped or refused.
    pub outcome: String,
    /// The named cause of a stop or refusal (empty when it held).
    pub cause: String,
    /// The largest mass-balance error over the output times, against its tolerance.
    pub mass: String,
    /// Particles behind a wall at the end, and the wall guard's corrections.
    pub walls: String,
    /// The energy check's figure.
    pub energy: String,
    /// The band's result.
    pub band: String,
    /// Whether every check of the case passed.
    pub pass: bool,
}

/// What a case's run came to.
enum Outcome {
    /// Refused before running: the error.
    Refused(String),
    /// Ran: its results, the guard's diagnosis if one stopped it, what it was built with.
    Ran(Box<(Ran, Option<SolverError>, Built)>),
}

impl Validator {
    /// Runs stress case `case` and pushes its checks and its row of the stress table.
    pub(super) fn stress(&mut self, case: &StressCase) -> Result<(), ValidateError> {
        let first = self.checks.len();
        let mut row = StressRow {
            case: case.name.into(),
            tests: case.tests.into(),
            expected: case.expect.describe(),
            outcome: String::new(),
            cause: String::new(),
            mass: "–".into(),
            walls: "–".into(),
            energy: "–".into(),
            band: "–".into(),
            pass: false,
        };
        match self.stress_run(case)? {
            Outcome::Refused(message) => {
                row.outcome = "refused".into();
                row.cause = message.clone();
                let pass = matches!(case.expect, Expect::Refused(key) if message.contains(key));
                self.stress_check(
                    case,
                    "outcome",
                    case.why,
                    case.expect.describe(),
                    message,
                    pass,
                );
            }
            Outcome::Ran(ran) => {
                let (ran, failure, built) = *ran;
                self.stress_ran(case, &ran, failure.as_ref(), &built, &mut row)?;
            }
        }
        row.pass = self.checks[first..].iter().all(|c| c.pass != Some(false));
        self.stress_rows.push(row);
        Ok(())
    }

    /// Writes, builds and runs the case's scene; a scene that cannot be built is refused.
    fn stress_run(&self, case: &StressCase) -> Result<Outcome, ValidateError> {
        let toml = (case.scene)();
        let path = self.write_scenario(case.name, &toml)?;
        let built = Scenario::parse(&toml, &path).and_then(|s| Scene::build(s, &path));
        let mut scene = match built {
            Ok(scene) => scene,
            Err(e) => return Ok(Outcome::Refused(e.to_string())),
        };
        let walls = scene.solver.walls().clone();
        let planted = (case.init)(&mut scene.solver);
        let built = Built {
            walls,
            planted,
            gravity: scene.solver.gravity().norm(),
            dx: scene.solver.numerics().dx,
        };
        let (ran, failure) = self.run_built(case.name, scene, self.threads)?;
        Ok(Outcome::Ran(Box::new((ran, failure, built))))
    }

    /// The checks of a case that ran: its outcome, the mass, the walls, the energy, the band.
    fn stress_ran(
        &mut self,
        case: &StressCase,
        ran: &Ran,
        failure: Option<&SolverError>,
        built: &Built,
        row: &mut StressRow,
    ) -> Result<(), ValidateError> {
        // Read back what the run wrote: a stopped run must have kept it.
        let path = ran.scene_dir.join("summary.json");
        let summary = std::fs::read_to_string(&path)
            .ok()
            .and_then(|text| Summary::from_json(&text).ok())
            .ok_or_else(|| ValidateError::Case {
                case: case.name.into(),
                message: format!("{} is missing or unreadable", path.display()),
            })?;
        let series = ran.table(case.name, "timeseries.csv")?;
        let ended = Ended {
            summary: &summary,
            series: &series,
            particles: &ran.solver_particles,
            built,
        };
        let (outcome, pass) = judge_outcome(case.expect, &ended, failure);
        row.outcome = if failure.is_some() {
            "stopped"
        } else {
            "holds"
        }
        .into();
        row.cause = failure.map(|f| f.to_string()).unwrap_or_default();
        self.stress_check(
            case,
            "outcome",
            case.why,
            case.expect.describe(),
            outcome,
            pass,
        );
        row.mass = self.stress_mass(case, &ended);
        row.walls = self.stress_walls(case, &ended);
        row.energy = self.stress_energy(case, &ended);
        // A band judges the state at the end, or at the stop.
        if let Some(band) = case.band {
            let j = band(&ended);
            row.band = format!("{} ({})", j.result, j.band);
            self.checks.push(Check {
                case: case.name.into(),
                quantity: j.quantity,
                reference: j.reference,
                result: j.result,
                difference: String::new(),
                band: j.band,
                pass: Some(j.pass),
                options: case.tests.into(),
            });
        }
        Ok(())
    }

    /// Pushes a check of case `case` with no numeric difference.
    fn stress_check(
        &mut self,
        case: &StressCase,
        quantity: &str,
        reference: &str,
        band: String,
        result: String,
        pass: bool,
    ) {
        self.checks.push(Check {
            case: case.name.into(),
            quantity: quantity.into(),
            reference: reference.into(),
            result,
            difference: String::new(),
            band,
            pass: Some(pass),
            options: case.tests.into(),
        });
    }

    /// Mass exact: at every output time, in the domain + outflow + escaped = released +
    /// injected, to the round-off of the sums that make them.
    fn stress_mass(&mut self, case: &StressCase, e: &Ended) -> String {
        let col = |name| e.series.numbers(name);
        let (m, out, esc, inj) = (
            col("mass_kg_per_m"),
            col("outflow_mass_kg_per_m"),
            col("escaped_mass_kg_per_m"),
            col("injected_mass_kg_per_m"),
        );
        let released = e.summary.mass_balance.initial_kg_per_m;
        let worst = (0..m.len())
            .map(|k| (m[k] + out[k] + esc[k] - inj[k] - released).abs())
            .fold(0.0, Real::max);
        // Each of the four masses is a sum of at most N particle masses (N: released and
        // injected particles), whose f64 rounding error is at most N ε times the total M
        // (Higham, Accuracy and Stability of Numerical Algorithms, §4.2); the balance adds
        // three of them to one: (4N + 3) ε M bounds its error. The CSV holds every number
        // exactly (shortest round-trip form).
        let p = &e.summary.particles;
        let n = (p.final_ + p.outflow_downstream + p.outflow_upstream + p.escaped) as Real;
        let total_m = released + inj.last().copied().unwrap_or(0.0);
        let tol = (4.0 * n + 3.0) * Real::EPSILON * total_m;
        let pass = !m.is_empty() && worst <= tol;
        let result = format!("{worst:.2e} kg/m (tolerance {tol:.2e})");
        self.stress_check(
            case,
            "mass in domain + outflow + escaped − released − injected, every output time",
            "0: mass is conserved",
            "(4N + 3) ε M: the round-off of N-term sums".into(),
            result.clone(),
            pass,
        );
        result
    }

    /// No particle behind a wall at the end (inside the ground or a structure); the wall
    /// guard's corrections are reported, and must be at least the particles a case planted
    /// behind a wall.
    fn stress_walls(&mut self, case: &StressCase, e: &Ended) -> String {
        let behind = e
            .particles
            .iter()
            .filter(|(x, z, _)| e.built.walls.inside_solid(crate::math::vec2(*x, *z)))
            .count();
        let guard = e.summary.guards.wall_guard;
        let pass = behind == 0 && guard >= e.built.planted as u64;
        let result = format!("{behind} behind, {guard} guard corrections");
        let band = if e.built.planted > 0 {
            format!("0 behind; ≥ {} corrections (planted)", e.built.planted)
        } else {
            "0 behind".into()
        };
        self.stress_check(
            case,
            "particles behind a wall at the end",
            "none inside the ground or a structure",
            band,
            result.clone(),
            pass,
        );
        result
    }

    /// Energy bounded: at every output time the kinetic energy is at most what the flow
    /// had to give it, KE₀ + (PE₀ − PE) + (E_el,0 − E_el), within a margin.
    fn stress_energy(&mut self, case: &StressCase, e: &Ended) -> String {
        let Some(b) = energy_bound(e) else {
            self.stress_check(
                case,
                "kinetic energy bounded",
                "KE₀ + (PE₀ − PE) + (E_el,0 − E_el)",
                "no inflow".into(),
                "the case has an inflow: its energy is not measured".into(),
                false,
            );
            return "–".into();
        };
        let pass = b.excess <= ENERGY_MARGIN;
        let result = format!(
            "KE/available {:.3} at the end; largest excess {:+.2} %",
            b.ratio_end,
            100.0 * b.excess
        );
        self.stress_check(
            case,
            "kinetic energy at every output time against the energy available to it",
            "KE₀ + (PE₀ − PE) + (E_el,0 − E_el)",
            format!(
                "excess ≤ {} % of the largest available energy",
                100.0 * ENERGY_MARGIN
            ),
            result.clone(),
            pass,
        );
        result
    }

    /// The stress table (Markdown), one row per case run.
    pub(super) fn stress_table(&self) -> String {
        let mut md = String::from(
            "| case | what it tests | expected | outcome | cause named | mass error | behind walls | energy | band | pass |\n|---|---|---|---|---|---|---|---|---|---|\n",
        );
        for r in &self.stress_rows {
            let cell = |s: &str| s.replace('|', "\\|").replace('\n', " ");
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                r.case,
                cell(&r.tests),
                r.expected,
                r.outcome,
                cell(&r.cause),
                r.mass,
                r.walls,
                r.energy,
                cell(&r.band),
                if r.pass { "yes" } else { "NO" }
            );
        }
        md
    }
}

/// Whether the run did what `expect` says, and the result as stated.
fn judge_outcome(expect: Expect, e: &Ended, failure: Option<&SolverError>) -> (String, bool) {
    let status = e.summary.status;
    match (expect, failure) {
        (Expect::Holds, None) => (
            format!("ran to its end ({status})"),
            status == Status::Completed,
        ),
        (Expect::Stops(what), Some(f)) => {
            let message = f.to_string();
            let t = e.series.numbers("t_s");
            // Every output time up to the stop is kept: the last row is the stop's time.
            let kept = t.len() >= 2
                && t.last()
                    .is_some_and(|&t| (t - e.summary.end_time_s).abs() <= 1e-9 * t.max(1.0));
            let named = names_particle(f) && message.contains(what);
            let pass = status == Status::Failed
                && e.summary.error.as_deref() == Some(message.as_str())
                && named
                && kept;
            (
                format!(
                    "{status}: {message}; {} rows kept up to t = {:.4} s",
                    t.len(),
                    e.summary.end_time_s
                ),
                pass,
            )
        }
        (_, Some(f)) => (format!("{status}: {f}"), false),
        (_, None) => (format!("ran to its end ({status})"), false),
    }
}

/// Whether a guard's diagnosis names the particle and its position.
fn names_particle(f: &SolverError) -> bool {
    let m = f.to_string();
    m.contains("particle ") && m.contains("at (s = ")
}

/// Margin of the energy check, a fraction of the largest energy available: the elastic
/// energy is read from densities that the Shepard filter re-initialises every
/// `density_filter_interval` steps (which changes it without work), and the wall guard
/// moves particles without work; both are small beside the flow's energy, and a model that
/// made energy would exceed the bound by far more as its flow accelerated.
const ENERGY_MARGIN: Real = 0.02;

/// The energy check's figures.
struct EnergyBound {
    /// max over output times after the start of (KE − available)/scale.
    excess: Real,
    /// KE/available at the last output time.
    ratio_end: Real,
}

/// Kinetic energy against KE₀ + (PE₀ − PE) + (E_el,0 − E_el) at every output time, relative to
/// the largest available energy plus M g Δx (the potential energy of the mass settling by one
/// particle spacing, the resolution below which a flow at rest has nothing to give). `None`
/// with an inflow, whose injected energy the time series does not carry.
fn energy_bound(e: &Ended) -> Option<EnergyBound> {
    let col = |name| e.series.numbers(name);
    let (ke, pe, el) = (
        col("kinetic_energy_J_per_m"),
        col("potential_energy_J_per_m"),
        col("elastic_energy_J_per_m"),
    );
    if col("injected_mass_kg_per_m").iter().any(|&m| m > 0.0) || ke.is_empty() {
        return None;
    }
    let available: Vec<Real> = (0..ke.len())
        .map(|k| ke[0] + (pe[0] - pe[k]) + (el[0] - el[k]))
        .collect();
    let settle = e.summary.mass_balance.initial_kg_per_m * e.built.gravity * e.built.dx;
    let scale = available.iter().copied().fold(0.0, Real::max) + settle;
    // From the first output time after the start (where the excess is 0 by definition).
    let excess = (1.min(ke.len() - 1)..ke.len())
        .map(|k| (ke[k] - available[k]) / scale)
        .fold(Real::NEG_INFINITY, Real::max);
    let last = ke.len() - 1;
    Some(EnergyBound {
        excess,
        ratio_end: ke[last] / available[last].max(settle),
    })
}

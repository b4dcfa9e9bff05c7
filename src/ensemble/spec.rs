//! The ensemble file: the scenario, the keys to vary and how, and what the reduce states.
//! Its plan is the list of members, each the scenario with one value set per varied key.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::EnsembleError;
use super::sample::{SplitMix64, grid, latin_hypercube, normal_quantile};
use crate::math::Real;
use crate::scenario::{Override, Scenario};

/// Most members an ensemble may plan: each gets a run directory, and the reduce holds every
/// member's envelope in memory (a few hundred kB each).
pub const MAX_MEMBERS: usize = 100_000;

/// The ensemble file (TOML).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnsembleFile {
    /// The scenario every member runs, relative to the ensemble file.
    pub scenario: PathBuf,
    /// How the members are drawn: `latin_hypercube` (default) or `grid` (every combination of
    /// the keys' points).
    #[serde(default)]
    pub sampling: Sampling,
    /// Members of a Latin hypercube (required with it; a grid has the product of its keys'
    /// point counts).
    #[serde(default)]
    pub members: Option<usize>,
    /// Seed of the random draws (an unsigned integer): the same seed, the same members.
    /// Default: 1.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Keys set alike in every member, `KEY=VALUE` as for `talus run --set` (a coarser
    /// spacing, a shorter end), before the varied keys. Default: none.
    #[serde(default)]
    pub set: Vec<String>,
    /// The keys varied, one table each.
    #[serde(default)]
    pub vary: Vec<Variation>,
    /// What the reduce states.
    #[serde(default)]
    pub reduce: ReduceConfig,
}

fn default_seed() -> u64 {
    1
}

/// How the members are drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sampling {
    /// A Latin hypercube of `members` points: each key's range cut into `members` strata of
    /// equal probability, each stratum drawn once, the strata paired at random.
    #[default]
    LatinHypercube,
    /// Every combination of the keys' points: a list's values, a range's `count` points, a
    /// distribution's `count` quantiles at the stratum midpoints (k + ½)/count.
    Grid,
}

/// One varied key: exactly one of `values`, `range`, `uniform`, `normal`, `lognormal`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variation {
    /// The scenario key, dotted as for `talus run --set` (`bed.friction.mu`,
    /// `release[1].thickness`).
    pub key: String,
    /// A list of values (numbers), each equally likely.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<Real>>,
    /// Evenly spaced points from `from` to `to`, both included (`count` of them in a grid;
    /// uniform between them in a Latin hypercube).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range: Option<RangeSpec>,
    /// A uniform distribution on [low, high].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uniform: Option<[Real; 2]>,
    /// A normal distribution.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal: Option<NormalSpec>,
    /// A lognormal distribution: ln of the value normal.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lognormal: Option<LognormalSpec>,
    /// Points of a distribution in a grid (its quantiles at (k + ½)/count). Default: none
    /// (required for a distribution in a grid).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<usize>,
}

/// Evenly spaced points.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RangeSpec {
    /// First point.
    pub from: Real,
    /// Last point.
    pub to: Real,
    /// Points in a grid (at least 2).
    pub count: usize,
}

/// A normal distribution.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NormalSpec {
    /// Mean.
    pub mean: Real,
    /// Standard deviation (> 0).
    pub sd: Real,
}

/// A lognormal distribution: ln X ~ N(ln median, sigma²).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LognormalSpec {
    /// Median (> 0), in the key's unit.
    pub median: Real,
    /// Standard deviation of ln X (> 0).
    pub sigma: Real,
}

/// What the reduce states.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReduceConfig {
    /// The thresholds of the impact pressure ρv² (kPa) whose exceedance probability is stated
    /// along the path. Default: [1.0, 30.0] (the along-path runout threshold of
    /// `depth_averaged` and a common red-zone value).
    #[serde(default = "default_thresholds")]
    pub pressure_thresholds_kpa: Vec<Real>,
    /// The result whose exceedance probability is stated for `load_values` (a column of
    /// `results.csv`). Default: the first structure's design force, else the first station's
    /// peak pressure, else the runout.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load: Option<String>,
    /// The values of `load` whose exceedance probability is stated. Default: 20 values evenly
    /// over the members' range.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load_values: Option<Vec<Real>>,
    /// Confidence of the Wilson intervals (0–1). Default: 0.95.
    #[serde(default = "default_confidence")]
    pub confidence: Real,
}

fn default_thresholds() -> Vec<Real> {
    vec![1.0, 30.0]
}

fn default_confidence() -> Real {
    0.95
}

impl Default for ReduceConfig {
    fn default() -> Self {
        Self {
            pressure_thresholds_kpa: default_thresholds(),
            load: None,
            load_values: None,
            confidence: default_confidence(),
        }
    }
}

/// How one key is drawn, checked.
#[derive(Clone, Debug, PartialEq)]
enum Draw {
    Values(Vec<Real>),
    Range { from: Real, to: Real, count: usize },
    Uniform { low: Real, high: Real },
    Normal { mean: Real, sd: Real },
    Lognormal { median: Real, sigma: Real },
}

impl Draw {
    /// The value at probability u ∈ (0, 1).
    fn quantile(&self, u: Real) -> Real {
        match self {
            Draw::Values(v) => v[((u * v.len() as Real) as usize).min(v.len() - 1)],
            Draw::Range { from, to, .. } => from + u * (to - from),
            Draw::Uniform { low, high } => low + u * (high - low),
            Draw::Normal { mean, sd } => mean + sd * normal_quantile(u),
            Draw::Lognormal { median, sigma } => median * (sigma * normal_quantile(u)).exp(),
        }
    }

    /// The grid points.
    fn points(&self, count: Option<usize>) -> Vec<Real> {
        match self {
            Draw::Values(v) => v.clone(),
            // The last point is `to` itself, not `to` give or take a rounding.
            Draw::Range { from, to, count } => (0..*count)
                .map(|k| {
                    if k + 1 == *count {
                        *to
                    } else {
                        from + (to - from) * k as Real / (*count - 1) as Real
                    }
                })
                .collect(),
            _ => {
                let n = count.unwrap_or(0);
                (0..n)
                    .map(|k| self.quantile((k as Real + 0.5) / n as Real))
                    .collect()
            }
        }
    }
}

/// One member: its number (from 1) and the value of each varied key.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Member {
    /// Member number, from 1.
    pub number: usize,
    /// The value of each varied key, in the file's order.
    pub values: Vec<Real>,
}

/// The plan: the scenario and every member, as `talus ensemble plan` writes it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// The ensemble file, as given.
    pub ensemble_file: PathBuf,
    /// The scenario, absolute.
    pub scenario: PathBuf,
    /// SHA-256 of the ensemble file's text followed by the scenario's: a member recorded
    /// under another is not taken as finished.
    pub ensemble_sha256: String,
    /// The keys set alike in every member, `KEY=VALUE`.
    #[serde(default)]
    pub set: Vec<String>,
    /// The varied keys.
    pub keys: Vec<String>,
    /// The members.
    pub members: Vec<Member>,
    /// What the reduce states.
    pub reduce: ReduceConfig,
}

impl Plan {
    /// The overrides of member `number` (from 1).
    pub fn overrides(&self, number: usize) -> Option<Vec<Override>> {
        let m = self.members.get(number.checked_sub(1)?)?;
        let mut o: Vec<Override> = self
            .set
            .iter()
            .filter_map(|s| Override::parse("set", s).ok())
            .collect();
        o.extend(
            self.keys
                .iter()
                .zip(&m.values)
                .map(|(k, &v)| Override::new("vary", k, toml::Value::Float(v))),
        );
        Some(o)
    }
}

impl EnsembleFile {
    /// Reads the ensemble file at `path`.
    pub fn load(path: &Path) -> Result<(Self, String), EnsembleError> {
        let text = std::fs::read_to_string(path).map_err(|e| EnsembleError::Spec {
            path: path.to_path_buf(),
            message: format!("cannot read it: {e}"),
        })?;
        let file: Self = toml::from_str(&text).map_err(|e| EnsembleError::Spec {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        })?;
        Ok((file, text))
    }

    /// The members this file draws, every one checked against the scenario (each member's
    /// scenario is read with its values set, so that an unknown key or a value the scenario
    /// refuses is named before anything runs).
    pub fn plan(&self, path: &Path, text: &str) -> Result<Plan, EnsembleError> {
        let err = |message: String| EnsembleError::Spec {
            path: path.to_path_buf(),
            message,
        };
        if self.vary.is_empty() {
            return Err(err(
                "no [[vary]] tables: an ensemble varies at least one key".into(),
            ));
        }
        let draws = self
            .vary
            .iter()
            .map(|v| v.draw(self.sampling).map_err(&err))
            .collect::<Result<Vec<_>, _>>()?;
        let values: Vec<Vec<Real>> = match self.sampling {
            Sampling::LatinHypercube => {
                let n = self.members.ok_or_else(|| {
                    err("`members` is required with sampling = \"latin_hypercube\" (how many members to draw)".into())
                })?;
                if n == 0 || n > MAX_MEMBERS {
                    return Err(err(format!("`members` = {n}: expected 1 to {MAX_MEMBERS}")));
                }
                let mut rng = SplitMix64::new(self.seed);
                latin_hypercube(n, draws.len(), &mut rng)
                    .into_iter()
                    .map(|u| u.iter().zip(&draws).map(|(&u, d)| d.quantile(u)).collect())
                    .collect()
            }
            Sampling::Grid => {
                if self.members.is_some() {
                    return Err(err("`members` is not used with sampling = \"grid\": a grid has every combination of its keys' points".into()));
                }
                let points: Vec<Vec<Real>> = self
                    .vary
                    .iter()
                    .zip(&draws)
                    .map(|(v, d)| d.points(v.count))
                    .collect();
                let counts: Vec<usize> = points.iter().map(Vec::len).collect();
                let total = counts
                    .iter()
                    .try_fold(1usize, |a, &c| a.checked_mul(c))
                    .filter(|&t| t <= MAX_MEMBERS)
                    .ok_or_else(|| {
                        err(format!(
                            "the grid of {counts:?} points has more than {MAX_MEMBERS} members"
                        ))
                    })?;
                debug_assert!(total > 0);
                grid(&counts)
                    .into_iter()
                    .map(|ix| ix.iter().zip(&points).map(|(&i, p)| p[i]).collect())
                    .collect()
            }
        };
        let scenario = path.parent().unwrap_or(Path::new(".")).join(&self.scenario);
        let scenario = std::fs::canonicalize(&scenario).map_err(|e| {
            err(format!(
                "`scenario` = {}: cannot open {}: {e}",
                self.scenario.display(),
                scenario.display()
            ))
        })?;
        self.reduce.check().map_err(&err)?;
        for setting in &self.set {
            Override::parse("set", setting)
                .map_err(|m| err(format!("set = \"{setting}\": {m}")))?;
        }
        // The scenario's text too: a member run from an edited scenario is not reused.
        let ensemble_sha256 = super::sha256_hex(
            format!(
                "{text}\n{}",
                std::fs::read_to_string(&scenario).unwrap_or_default()
            )
            .as_bytes(),
        );
        let plan = Plan {
            ensemble_file: path.to_path_buf(),
            scenario,
            ensemble_sha256,
            set: self.set.clone(),
            keys: self.vary.iter().map(|v| v.key.clone()).collect(),
            members: values
                .into_iter()
                .enumerate()
                .map(|(i, values)| Member {
                    number: i + 1,
                    values,
                })
                .collect(),
            reduce: self.reduce.clone(),
        };
        for m in &plan.members {
            let overrides = plan.overrides(m.number).unwrap_or_default();
            Scenario::load_with(&plan.scenario, &overrides).map_err(|e| {
                err(format!(
                    "member {} ({}): {e}",
                    m.number,
                    describe(&plan.keys, &m.values)
                ))
            })?;
        }
        Ok(plan)
    }
}

/// `key = value, …` of a member.
pub fn describe(keys: &[String], values: &[Real]) -> String {
    keys.iter()
        .zip(values)
        .map(|(k, v)| format!("{k} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Variation {
    /// The checked draw of this key; the message names the key.
    fn draw(&self, sampling: Sampling) -> Result<Draw, String> {
        let key = &self.key;
        let given = [
            self.values.is_some(),
            self.range.is_some(),
            self.uniform.is_some(),
            self.normal.is_some(),
            self.lognormal.is_some(),
        ]
        .iter()
        .filter(|&&g| g)
        .count();
        if given != 1 {
            return Err(format!(
                "[[vary]] key = \"{key}\": give exactly one of values, range, uniform, normal, lognormal ({given} given)"
            ));
        }
        let finite = |what: &str, v: Real| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(format!(
                    "[[vary]] key = \"{key}\": {what} = {v} is not a finite number"
                ))
            }
        };
        let draw = if let Some(v) = &self.values {
            if v.is_empty() {
                return Err(format!("[[vary]] key = \"{key}\": `values` is empty"));
            }
            for &x in v {
                finite("a value", x)?;
            }
            Draw::Values(v.clone())
        } else if let Some(r) = &self.range {
            finite("range.from", r.from)?;
            finite("range.to", r.to)?;
            if r.to <= r.from {
                return Err(format!(
                    "[[vary]] key = \"{key}\": the range from {} to {} is empty (expected to > from)",
                    r.from, r.to
                ));
            }
            if r.count < 2 {
                return Err(format!(
                    "[[vary]] key = \"{key}\": range.count = {}: expected at least 2 points",
                    r.count
                ));
            }
            Draw::Range {
                from: r.from,
                to: r.to,
                count: r.count,
            }
        } else if let Some([low, high]) = self.uniform {
            finite("uniform's low", low)?;
            finite("uniform's high", high)?;
            if high <= low {
                return Err(format!(
                    "[[vary]] key = \"{key}\": uniform = [{low}, {high}] is empty (expected high > low)"
                ));
            }
            Draw::Uniform { low, high }
        } else if let Some(n) = &self.normal {
            finite("normal.mean", n.mean)?;
            if !(n.sd.is_finite() && n.sd > 0.0) {
                return Err(format!(
                    "[[vary]] key = \"{key}\": normal.sd = {}: expected a positive spread",
                    n.sd
                ));
            }
            Draw::Normal {
                mean: n.mean,
                sd: n.sd,
            }
        } else if let Some(l) = &self.lognormal {
            if !(l.median.is_finite() && l.median > 0.0) {
                return Err(format!(
                    "[[vary]] key = \"{key}\": lognormal.median = {}: expected a positive number",
                    l.median
                ));
            }
            if !(l.sigma.is_finite() && l.sigma > 0.0) {
                return Err(format!(
                    "[[vary]] key = \"{key}\": lognormal.sigma = {}: expected a positive spread",
                    l.sigma
                ));
            }
            Draw::Lognormal {
                median: l.median,
                sigma: l.sigma,
            }
        } else {
            unreachable!("one of the five was counted above")
        };
        let distribution = matches!(
            draw,
            Draw::Uniform { .. } | Draw::Normal { .. } | Draw::Lognormal { .. }
        );
        match (sampling, self.count) {
            (Sampling::Grid, None) if distribution => Err(format!(
                "[[vary]] key = \"{key}\": a distribution in a grid needs `count`, the number of its quantiles to take"
            )),
            (Sampling::Grid, Some(0)) => Err(format!(
                "[[vary]] key = \"{key}\": count = 0: expected at least 1"
            )),
            (Sampling::Grid, Some(_)) if !distribution => Err(format!(
                "[[vary]] key = \"{key}\": `count` is for a distribution (a list has its values, a range its own count)"
            )),
            (Sampling::LatinHypercube, Some(_)) => Err(format!(
                "[[vary]] key = \"{key}\": `count` is for a grid (a Latin hypercube draws `members` values)"
            )),
            _ => Ok(draw),
        }
    }
}

impl ReduceConfig {
    fn check(&self) -> Result<(), String> {
        if self.pressure_thresholds_kpa.is_empty()
            || self
                .pressure_thresholds_kpa
                .iter()
                .any(|t| !(t.is_finite() && *t > 0.0))
        {
            return Err(format!(
                "reduce.pressure_thresholds_kpa = {:?}: expected one or more positive pressures (kPa)",
                self.pressure_thresholds_kpa
            ));
        }
        if !(self.confidence > 0.0 && self.confidence < 1.0) {
            return Err(format!(
                "reduce.confidence = {}: expected a number between 0 and 1",
                self.confidence
            ));
        }
        if let Some(v) = &self.load_values
            && (v.is_empty() || v.iter().any(|x| !x.is_finite()))
        {
            return Err(format!(
                "reduce.load_values = {v:?}: expected one or more finite numbers"
            ));
        }
        Ok(())
    }
}

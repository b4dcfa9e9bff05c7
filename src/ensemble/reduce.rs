//! The reduce: every finished member's results to the ensemble's statements, each with its
//! sampling uncertainty.
//!
//! - `results.csv`: one row a member, its values and results.
//! - `cdf.csv`: per result, the empirical CDF F(x₍ᵢ₎) = i/n at the sorted values, with the
//!   Wilson interval of i in n.
//! - `exceedance_along_path.csv` and `.geojson`: per chainage bin, the fraction of members
//!   whose impact pressure ρv² exceeded each threshold there, with its Wilson interval; the
//!   GeoJSON on the DEM's map.
//! - `load_exceedance.csv`: the fraction of members whose design load exceeds each value.
//! - `cdf_<result>.png`, `exceedance_along_path.png` and `ensemble.md`.
//!
//! Every file is made from the members' records and envelopes alone (no wall time, no path of
//! the machine), so that the same members give the same files byte for byte, wherever they
//! ran.
//!
//! The Wilson score interval (E. B. Wilson 1927, *Probable inference, the law of succession,
//! and statistical inference*, JASA 22, 209–212) of k successes in n trials at normal quantile
//! z:
//!
//! (p̂ + z²/2n ± z √(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n),   p̂ = k/n
//!
//! It stays inside [0, 1] and is not empty at k = 0 or k = n, where the normal interval
//! collapses: the case of a rare exceedance.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde_json::json;

use super::EnsembleError;
use super::member::{MemberRecord, csv_cell, finished, member_dir, read_plan};
use super::sample::normal_quantile;
use super::spec::{Plan, describe};
use crate::math::Real;
use crate::output::atomic;
use crate::output::plot::{Chart, Series};
use crate::output::report::Table;

/// The Wilson score interval of `k` successes in `n` trials at normal quantile `z`; (0, 1)
/// for n = 0.
pub fn wilson(k: usize, n: usize, z: Real) -> (Real, Real) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let nf = n as Real;
    let p = k as Real / nf;
    let z2 = z * z;
    let centre = p + z2 / (2.0 * nf);
    let half = z * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt();
    let d = 1.0 + z2 / nf;
    // At k = 0 and k = n the ends are 0 and 1 exactly; rounding would leave them a few ulps
    // off.
    let lo = if k == 0 { 0.0 } else { (centre - half) / d };
    let hi = if k == n { 1.0 } else { (centre + half) / d };
    (lo.max(0.0), hi.min(1.0))
}

/// What the reduce found.
#[derive(Clone, Debug, PartialEq)]
pub struct Reduced {
    /// Members planned.
    pub planned: usize,
    /// Members finished and completed: the statistics are over these.
    pub completed: usize,
    /// Members whose run stopped with a diagnosis (left out of the statistics), by number.
    pub stopped: Vec<usize>,
    /// Members not yet run, by number.
    pub missing: Vec<usize>,
    /// The load whose exceedance is stated, and its rows.
    pub load: Option<(String, LoadRows)>,
    /// The files written.
    pub files: Vec<PathBuf>,
}

/// Reduces the ensemble in `dir`. Without `partial` every member must have finished (the
/// first missing one is named); with it the statistics are over those that have.
pub fn reduce(dir: &Path, partial: bool) -> Result<Reduced, EnsembleError> {
    let plan = read_plan(dir)?;
    let mut records = Vec::new();
    let mut missing = Vec::new();
    for m in &plan.members {
        match finished(&plan, dir, m.number) {
            Some(r) => records.push(r),
            None => missing.push(m.number),
        }
    }
    if !missing.is_empty() && !partial {
        return Err(EnsembleError::Directory {
            dir: dir.to_path_buf(),
            message: format!(
                "{} of {} members have not finished (the first: member {}): run them (`talus ensemble run` resumes), or reduce with --partial",
                missing.len(),
                plan.members.len(),
                missing[0]
            ),
        });
    }
    let stopped: Vec<usize> = records
        .iter()
        .filter(|r| r.status != "completed")
        .map(|r| r.number)
        .collect();
    let completed: Vec<&MemberRecord> =
        records.iter().filter(|r| r.status == "completed").collect();
    let c = plan.reduce.confidence;
    let z = normal_quantile(1.0 - 0.5 * (1.0 - c));
    let names = result_names(&records);
    let mut files = Vec::new();
    files.push(write_results(dir, &plan, &records, &names)?);
    files.push(write_cdf(dir, &completed, &names, z, c)?);
    let along = along_path(dir, &plan, &completed, z)?;
    if let Some(a) = &along {
        files.extend(write_along_path(dir, &plan, a, c)?);
    }
    let load = load_exceedance(&plan, &completed, &names, z);
    if let Some((name, rows)) = &load {
        let counted = sorted_values(&completed, name).len();
        files.push(write_load(dir, name, rows, counted, c)?);
    }
    let load_name = load.as_ref().map(|l| l.0.as_str());
    files.extend(write_charts(
        dir,
        &completed,
        load_name,
        along.as_ref(),
        &plan,
        c,
    )?);
    let reduced = Reduced {
        planned: plan.members.len(),
        completed: completed.len(),
        stopped,
        missing,
        load,
        files,
    };
    let md = write_md(dir, &plan, &reduced, &completed, &names)?;
    let mut reduced = reduced;
    reduced.files.push(md);
    Ok(reduced)
}

/// The result names of the records with their definitions, in first-seen order.
fn result_names(records: &[MemberRecord]) -> Vec<(String, String)> {
    let mut names: Vec<(String, String)> = Vec::new();
    for r in records {
        for x in &r.results {
            if !names.iter().any(|(n, _)| n == &x.name) {
                names.push((x.name.clone(), x.definition.clone()));
            }
        }
    }
    names
}

fn value_of(r: &MemberRecord, name: &str) -> Option<Real> {
    r.results
        .iter()
        .find(|x| x.name == name)
        .and_then(|x| x.value)
}

fn cell(v: Option<Real>) -> String {
    v.map(|v| v.to_string()).unwrap_or_default()
}

fn write_results(
    dir: &Path,
    plan: &Plan,
    records: &[MemberRecord],
    names: &[(String, String)],
) -> Result<PathBuf, EnsembleError> {
    let mut t = String::from(
        "# talus ensemble results, one row a finished member\n# member: its number (from 1, run directory members/NNNN); status: completed, or stopped (the solver's diagnosis in its member.json; left out of the statistics)\n# then the value set for each varied scenario key, then each result (empty where the member has none):\n",
    );
    for (n, d) in names {
        let _ = writeln!(t, "# {n}: {d}");
    }
    t.push_str("member,status");
    for k in &plan.keys {
        let _ = write!(t, ",{}", csv_cell(k));
    }
    for (n, _) in names {
        let _ = write!(t, ",{n}");
    }
    t.push('\n');
    for r in records {
        let m = &plan.members[r.number - 1];
        let _ = write!(t, "{},{}", r.number, r.status);
        for v in &m.values {
            let _ = write!(t, ",{v}");
        }
        for (n, _) in names {
            let _ = write!(t, ",{}", cell(value_of(r, n)));
        }
        t.push('\n');
    }
    let path = dir.join("results.csv");
    atomic::write(&path, t)?;
    Ok(path)
}

/// A result's finite values over the completed members, sorted.
fn sorted_values(completed: &[&MemberRecord], name: &str) -> Vec<Real> {
    let mut v: Vec<Real> = completed.iter().filter_map(|r| value_of(r, name)).collect();
    v.sort_by(|a, b| a.total_cmp(b));
    v
}

fn write_cdf(
    dir: &Path,
    completed: &[&MemberRecord],
    names: &[(String, String)],
    z: Real,
    c: Real,
) -> Result<PathBuf, EnsembleError> {
    let mut t = format!(
        "# talus ensemble: the empirical distribution of each result over the completed members\n# result: its name (a results.csv column); rank i of the value among the n members that have it; value x_(i); cdf: F(x_(i)) = i/n, the fraction of members at or below it; cdf_low, cdf_high: the Wilson score interval of i in n at {}% confidence; members: n\n",
        100.0 * c
    );
    t.push_str("result,rank,value,cdf,cdf_low,cdf_high,members\n");
    for (name, _) in names {
        let v = sorted_values(completed, name);
        let n = v.len();
        for (i, x) in v.iter().enumerate() {
            let (lo, hi) = wilson(i + 1, n, z);
            let _ = writeln!(
                t,
                "{name},{},{x},{},{lo},{hi},{n}",
                i + 1,
                (i + 1) as Real / n as Real
            );
        }
    }
    let path = dir.join("cdf.csv");
    atomic::write(&path, t)?;
    Ok(path)
}

/// The exceedance along the path: the bins (s, x, y, z), and per threshold and bin (members
/// exceeding, p, low, high), over `members` members.
struct AlongPath {
    s: Vec<Real>,
    map: Option<MapColumn>,
    /// Per threshold, per bin: (count, p, low, high).
    p: Vec<Vec<(usize, Real, Real, Real)>>,
    members: usize,
    epsg: Option<u32>,
}

/// Reads every completed member's envelopes and counts, per bin, the members whose largest
/// impact pressure there exceeds each threshold. `None` when no member has envelopes.
fn along_path(
    dir: &Path,
    plan: &Plan,
    completed: &[&MemberRecord],
    z: Real,
) -> Result<Option<AlongPath>, EnsembleError> {
    let thresholds = &plan.reduce.pressure_thresholds_kpa;
    let mut first: Option<(Vec<String>, Option<MapColumn>)> = None;
    let mut counts = vec![Vec::<usize>::new(); thresholds.len()];
    let mut members = 0;
    let mut epsg = None;
    for r in completed {
        let Some(rel) = &r.envelopes else { continue };
        let path = member_dir(dir, r.number).join(rel);
        let bad = |message: String| EnsembleError::Directory {
            dir: dir.to_path_buf(),
            message: format!("member {}: {}: {message}", r.number, path.display()),
        };
        let text =
            std::fs::read_to_string(&path).map_err(|e| bad(format!("cannot read it: {e}")))?;
        let table = Table::read_text(&text);
        let (Some(is), Some(ip)) = (table.column("s_m"), table.column("max_pressure_kpa")) else {
            return Err(bad(
                "expected the columns s_m and max_pressure_kpa of envelopes.csv".into(),
            ));
        };
        let s: Vec<String> = table.rows.iter().map(|row| row[is].clone()).collect();
        match &first {
            None => {
                let map = match (
                    table.column("x_m"),
                    table.column("y_m"),
                    table.column("z_m"),
                ) {
                    (Some(ix), Some(iy), Some(iz)) => Some(
                        table
                            .rows
                            .iter()
                            .map(|row| {
                                let f = |k: usize| row[k].parse::<Real>().unwrap_or(Real::NAN);
                                (f(ix), f(iy), f(iz))
                            })
                            .collect(),
                    ),
                    _ => None,
                };
                epsg = table.notes.iter().find_map(|n| {
                    let at = n.find("EPSG:")?;
                    n[at + 5..]
                        .split(|c: char| !c.is_ascii_digit())
                        .next()?
                        .parse()
                        .ok()
                });
                for c in &mut counts {
                    *c = vec![0; s.len()];
                }
                first = Some((s, map));
            }
            Some((s0, _)) if *s0 != s => {
                return Err(bad(format!(
                    "its chainage bins differ from member {}'s ({} bins, not {}): the members' envelopes cannot be counted bin by bin (a varied key changes the path or the bin width)",
                    completed[0].number,
                    s.len(),
                    s0.len()
                )));
            }
            Some(_) => {}
        }
        for (k, row) in table.rows.iter().enumerate() {
            let p: Real = row[ip].parse().map_err(|_| {
                bad(format!(
                    "row {} (s = {}): max_pressure_kpa `{}` is not a number",
                    k + 1,
                    row[is],
                    row[ip]
                ))
            })?;
            for (t, &thr) in thresholds.iter().enumerate() {
                if p > thr {
                    counts[t][k] += 1;
                }
            }
        }
        members += 1;
    }
    let Some((s, map)) = first else {
        return Ok(None);
    };
    let s: Vec<Real> = s.iter().map(|x| x.parse().unwrap_or(Real::NAN)).collect();
    let p = counts
        .iter()
        .map(|c| {
            c.iter()
                .map(|&k| {
                    let (lo, hi) = wilson(k, members, z);
                    (k, k as Real / members as Real, lo, hi)
                })
                .collect()
        })
        .collect();
    Ok(Some(AlongPath {
        s,
        map,
        p,
        members,
        epsg,
    }))
}

fn threshold_label(t: Real) -> String {
    format!("{t}kpa")
}

fn write_along_path(
    dir: &Path,
    plan: &Plan,
    a: &AlongPath,
    c: Real,
) -> Result<Vec<PathBuf>, EnsembleError> {
    let thresholds = &plan.reduce.pressure_thresholds_kpa;
    let mut t = format!(
        "# talus ensemble: the probability that the impact pressure exceeds a threshold, per chainage bin of the members' envelopes.csv, over {} completed members\n# s_m: bin centre (m); x_m, y_m: its place on the map; z_m: ground elevation (m)\n# for each threshold T (kPa): members_T: members whose largest impact pressure rho*u^2 in the bin (envelopes.csv's max_pressure_kpa) exceeded T; p_T: their fraction; p_T_low, p_T_high: its Wilson score interval at {}% confidence\n",
        a.members,
        100.0 * c
    );
    t.push_str("s_m");
    if a.map.is_some() {
        t.push_str(",x_m,y_m,z_m");
    }
    for &thr in thresholds {
        let l = threshold_label(thr);
        let _ = write!(t, ",members_{l},p_{l},p_{l}_low,p_{l}_high");
    }
    t.push('\n');
    for (k, s) in a.s.iter().enumerate() {
        let _ = write!(t, "{s}");
        if let Some(m) = &a.map {
            let (x, y, zz) = m[k];
            let _ = write!(t, ",{x},{y},{zz}");
        }
        for p in &a.p {
            let (n, f, lo, hi) = p[k];
            let _ = write!(t, ",{n},{f},{lo},{hi}");
        }
        t.push('\n');
    }
    let csv = dir.join("exceedance_along_path.csv");
    atomic::write(&csv, t)?;
    let mut files = vec![csv];
    if let Some(m) = &a.map {
        // A point per bin that any member's flow reached beyond the lowest threshold.
        let mut features = Vec::new();
        for (k, s) in a.s.iter().enumerate() {
            if a.p.iter().all(|p| p[k].0 == 0) {
                continue;
            }
            let (x, y, zz) = m[k];
            let mut props = serde_json::Map::new();
            props.insert("s_m".into(), json!(s));
            for (p, &thr) in a.p.iter().zip(thresholds) {
                let l = threshold_label(thr);
                props.insert(format!("p_{l}"), json!(p[k].1));
                props.insert(format!("p_{l}_low"), json!(p[k].2));
                props.insert(format!("p_{l}_high"), json!(p[k].3));
            }
            features.push(json!({
                "type": "Feature",
                "geometry": { "type": "Point", "coordinates": [x, y, zz] },
                "properties": props,
            }));
        }
        let mut collection = json!({
            "type": "FeatureCollection",
            "name": format!("talus ensemble: probability of exceeding the impact pressure thresholds, {} members", a.members),
            "features": features,
        });
        if let Some(epsg) = a.epsg {
            collection["crs"] = json!({ "type": "name", "properties": { "name": format!("urn:ogc:def:crs:EPSG::{epsg}") } });
        }
        let path = dir.join("exceedance_along_path.geojson");
        let text =
            serde_json::to_string_pretty(&collection).map_err(|e| EnsembleError::Directory {
                dir: dir.to_path_buf(),
                message: e.to_string(),
            })?;
        atomic::write(&path, text + "\n")?;
        files.push(path);
    }
    Ok(files)
}

/// Per value of the load: (value, members exceeding it, their fraction, the Wilson
/// interval's low and high ends).
pub type LoadRows = Vec<(Real, usize, Real, Real, Real)>;

/// Per bin: its map x, y and ground z.
type MapColumn = Vec<(Real, Real, Real)>;

fn load_exceedance(
    plan: &Plan,
    completed: &[&MemberRecord],
    names: &[(String, String)],
    z: Real,
) -> Option<(String, LoadRows)> {
    let name = plan.reduce.load.clone().or_else(|| {
        let pick = |suffix: &str, prefix: &str| {
            names
                .iter()
                .find(|(n, _)| n.starts_with(prefix) && n.ends_with(suffix))
                .map(|(n, _)| n.clone())
        };
        pick("_design_force_kn_per_m", "structure_")
            .or_else(|| pick("_peak_pressure_kpa", "station_"))
            .or_else(|| pick("_peak_pressure_kpa", "approach_station_"))
            .or_else(|| Some("runout_s_m".into()))
    })?;
    let v = sorted_values(completed, &name);
    let n = v.len();
    let values = plan.reduce.load_values.clone().unwrap_or_else(|| {
        let (lo, hi) = (
            v.first().copied().unwrap_or(0.0),
            v.last().copied().unwrap_or(0.0),
        );
        (0..20).map(|k| lo + (hi - lo) * k as Real / 19.0).collect()
    });
    let rows = values
        .into_iter()
        .map(|x| {
            let k = v.iter().filter(|&&y| y > x).count();
            let (lo, hi) = wilson(k, n, z);
            (
                x,
                k,
                if n > 0 {
                    k as Real / n as Real
                } else {
                    Real::NAN
                },
                lo,
                hi,
            )
        })
        .collect();
    Some((name, rows))
}

/// `load_exceedance.csv`; `n` is the number of members that have the load, which every
/// fraction is over.
fn write_load(
    dir: &Path,
    name: &str,
    rows: &LoadRows,
    n: usize,
    c: Real,
) -> Result<PathBuf, EnsembleError> {
    let mut t = format!(
        "# talus ensemble: the probability that {name} exceeds a value, over the completed members that have it\n# value: in the result's unit; members_exceeding: members whose {name} is above it; members: the members counted; p_exceed: their fraction; p_low, p_high: its Wilson score interval at {}% confidence\n",
        100.0 * c
    );
    t.push_str("value,members_exceeding,members,p_exceed,p_low,p_high\n");
    for (x, k, p, lo, hi) in rows {
        let _ = writeln!(t, "{x},{k},{n},{p},{lo},{hi}");
    }
    let path = dir.join("load_exceedance.csv");
    atomic::write(&path, t)?;
    Ok(path)
}

/// The charts: the CDF of the runout and of the load, with their Wilson bands, and the
/// exceedance probability along the path.
fn write_charts(
    dir: &Path,
    completed: &[&MemberRecord],
    load: Option<&str>,
    along: Option<&AlongPath>,
    plan: &Plan,
    c: Real,
) -> Result<Vec<PathBuf>, EnsembleError> {
    let z = normal_quantile(1.0 - 0.5 * (1.0 - c));
    let mut files = Vec::new();
    let mut charted = vec!["runout_s_m".to_string()];
    if let Some(l) = load
        && l != "runout_s_m"
    {
        charted.push(l.to_string());
    }
    for name in charted {
        let v = sorted_values(completed, &name);
        if v.is_empty() {
            continue;
        }
        let n = v.len();
        let mut chart = Chart::new(
            format!("{name}: distribution over {n} members"),
            name.clone(),
            "fraction of members at or below (–)",
        );
        let step = |f: &dyn Fn(usize) -> Real| -> Vec<(Real, Real)> {
            v.iter().enumerate().map(|(i, &x)| (x, f(i))).collect()
        };
        chart.series.push(Series::line(
            "empirical CDF i/n",
            step(&|i| (i + 1) as Real / n as Real),
        ));
        chart.series.push(Series::dashed(
            format!("Wilson {}% interval, lower end", 100.0 * c),
            step(&|i| wilson(i + 1, n, z).0),
        ));
        chart.series.push(Series::dashed(
            format!("Wilson {}% interval, upper end", 100.0 * c),
            step(&|i| wilson(i + 1, n, z).1),
        ));
        let stem = dir.join(format!("cdf_{name}"));
        chart.write(&stem)?;
        files.push(stem.with_extension("png"));
    }
    if let Some(a) = along {
        let mut chart = Chart::new(
            format!(
                "Probability of exceeding the impact pressure, {} members",
                a.members
            ),
            "chainage s (m)",
            "probability (–)",
        );
        for (p, &thr) in a.p.iter().zip(&plan.reduce.pressure_thresholds_kpa) {
            let pts: Vec<(Real, Real)> = a.s.iter().zip(p).map(|(&s, q)| (s, q.1)).collect();
            chart
                .series
                .push(Series::line(format!("ρv² > {thr} kPa"), pts));
        }
        let stem = dir.join("exceedance_along_path");
        chart.write(&stem)?;
        files.push(stem.with_extension("png"));
    }
    Ok(files)
}

/// The empirical quantile at probability q: the smallest x₍ᵢ₎ with i/n ≥ q.
fn quantile(v: &[Real], q: Real) -> Option<Real> {
    if v.is_empty() {
        return None;
    }
    let i = ((q * v.len() as Real).ceil() as usize).clamp(1, v.len());
    Some(v[i - 1])
}

fn write_md(
    dir: &Path,
    plan: &Plan,
    r: &Reduced,
    completed: &[&MemberRecord],
    names: &[(String, String)],
) -> Result<PathBuf, EnsembleError> {
    let c = plan.reduce.confidence;
    let mut md = format!(
        "# Ensemble of {}\n\n{} members planned, {} completed",
        plan.scenario
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default(),
        r.planned,
        r.completed
    );
    if !r.stopped.is_empty() {
        let _ = write!(
            md,
            ", {} stopped with a diagnosis and left out of the statistics (members {:?}; their member.json says why)",
            r.stopped.len(),
            r.stopped
        );
    }
    if !r.missing.is_empty() {
        let _ = write!(
            md,
            ", {} not run (a partial reduce: the statistics are over the members that finished)",
            r.missing.len()
        );
    }
    md.push_str(".\n\nVaried keys (members.csv has each member's values):\n\n");
    for (k, key) in plan.keys.iter().enumerate() {
        let mut v: Vec<Real> = plan.members.iter().map(|m| m.values[k]).collect();
        v.sort_by(|a, b| a.total_cmp(b));
        let _ = writeln!(
            md,
            "- `{key}`: {} to {} (median {})",
            v[0],
            v[v.len() - 1],
            quantile(&v, 0.5).unwrap_or(Real::NAN)
        );
    }
    let _ = writeln!(
        md,
        "\nQuantiles over the completed members (the empirical quantile: the smallest value with at least that fraction of members at or below it; cdf.csv has every value with the Wilson interval of its fraction at {}% confidence):\n",
        100.0 * c
    );
    md.push_str("| result | 5 % | 50 % | 95 % | members |\n|---|---|---|---|---|\n");
    for (name, _) in names {
        let v = sorted_values(completed, name);
        if v.is_empty() {
            continue;
        }
        let q = |p| {
            quantile(&v, p)
                .map(|x| format!("{x:.4}"))
                .unwrap_or_default()
        };
        let _ = writeln!(
            md,
            "| {name} | {} | {} | {} | {} |",
            q(0.05),
            q(0.5),
            q(0.95),
            v.len()
        );
    }
    if let Some((name, rows)) = &r.load {
        let _ = writeln!(
            md,
            "\nProbability that `{name}` exceeds a value (load_exceedance.csv), with its Wilson interval at {}% confidence:\n\n| value | members above | p | interval |\n|---|---|---|---|",
            100.0 * c
        );
        for (x, k, p, lo, hi) in rows {
            let _ = writeln!(md, "| {x:.4} | {k} | {p:.4} | {lo:.4} – {hi:.4} |");
        }
    }
    md.push_str("\n![runout distribution](cdf_runout_s_m.png)\n");
    if let Some((name, _)) = &r.load
        && name != "runout_s_m"
    {
        let _ = writeln!(md, "\n![{name} distribution](cdf_{name}.png)");
    }
    if dir.join("exceedance_along_path.png").exists() {
        md.push_str("\n![exceedance along the path](exceedance_along_path.png)\n\nexceedance_along_path.csv holds each bin's counts and intervals; exceedance_along_path.geojson the same on the DEM's map, for a GIS.\n");
    }
    if let Some(m) = plan.members.first() {
        let _ = writeln!(md, "\nMember 1: {}.", describe(&plan.keys, &m.values));
    }
    let path = dir.join("ensemble.md");
    atomic::write(&path, md)?;
    Ok(path)
}

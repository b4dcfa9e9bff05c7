//! `talus compare`: several finished runs (and along-path tables of other tools) side by side.
//! Reads each run directory's files alone, as `talus report` does; writes `compare.csv` (one
//! row per run: runout, α, largest speed, the first structure's peak load, design pressure and
//! k, and each one's difference from the first run), fronts, envelopes and loads of every run
//! on the same axes, and `compare.html` with the table and the plots.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::math::Real;
use crate::output::plot::{Chart, Series};
use crate::output::report::{ReportError, Table, read_summary};
use crate::output::summary::Summary;
use crate::output::{OutputError, atomic};

/// Why runs could not be compared.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// A run directory's files cannot be read.
    #[error(transparent)]
    Run(#[from] ReportError),
    /// An along-path table cannot be read or lacks what a comparison needs.
    #[error("{path}, line {line}: {message}")]
    AlongPath {
        /// The file.
        path: PathBuf,
        /// The line (from 1; 0 for the file as a whole).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Fewer than two things to compare.
    #[error("compare needs at least two runs or tables, got {0}")]
    TooFew(usize),
    /// An output cannot be written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// An along-path table of another tool: `LABEL=PATH` of a CSV with an `s_m` column and any of
/// `max_pressure_kpa`, `max_mean_speed_m_s`, `max_speed_m_s`, `max_depth_m` (the columns of
/// talus's own `envelopes.csv`); `#` lines are skipped.
#[derive(Clone, Debug, PartialEq)]
pub struct AlongPath {
    /// Its name in the table and plots.
    pub label: String,
    /// The CSV.
    pub csv: PathBuf,
}

/// The envelope columns a comparison draws: column, plot stem, axis label.
const ENVELOPES: &[(&str, &str, &str)] = &[
    (
        "max_pressure_kpa",
        "pressure",
        "largest impact pressure ρū² (kPa)",
    ),
    ("max_depth_m", "depth", "largest flow depth (m)"),
    (
        "max_mean_speed_m_s",
        "speed",
        "largest depth-averaged speed (m/s)",
    ),
];

/// One compared result set.
struct Member {
    label: String,
    /// The run's summary; none for an along-path table.
    summary: Option<Summary>,
    envelopes: Option<Table>,
    timeseries: Option<Table>,
    structures: Option<Table>,
    /// Runout (m) and α (°).
    runout: Real,
    alpha: Real,
}

/// What `compare` wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// `compare.csv`, `compare.html` and the plots' stems.
    pub files: Vec<PathBuf>,
    /// The table's rows as written: label, then each value.
    pub rows: Vec<(String, Vec<Real>)>,
}

/// The table's columns: name and definition. The first run is the reference of every Δ.
pub const COLUMNS: &[(&str, &str)] = &[
    (
        "label",
        "the run's directory name, or the along-path table's label",
    ),
    (
        "runout_s_m",
        "runout: the run's summary (runout.runout_s_m); for an along-path table, the largest s with a depth above 0, else with ρū² ≥ 1 kPa (m)",
    ),
    (
        "travel_angle_deg",
        "travel angle α from the release top (°); none for an along-path table",
    ),
    ("max_speed_m_s", "largest particle speed of the run (m/s)"),
    (
        "peak_force_kn_per_m",
        "the first structure's largest normal force per metre of width (kN/m)",
    ),
    (
        "design_pressure_kpa",
        "the first structure's design pressure p_d (kPa)",
    ),
    (
        "k_dynamic",
        "the first structure's k of the dynamic part, (P − ρ g h cos θ)/(ρv²)",
    ),
    ("d_runout_m", "runout minus the first run's (m)"),
    (
        "d_travel_angle_deg",
        "travel angle minus the first run's (°)",
    ),
    (
        "d_peak_force_kn_per_m",
        "peak force minus the first run's (kN/m)",
    ),
    ("d_k_dynamic", "k_dynamic minus the first run's"),
];

/// Compares `runs` (run directories) and `along` (tables of other tools) into `out`.
pub fn compare(
    runs: &[PathBuf],
    along: &[AlongPath],
    out: &Path,
) -> Result<Comparison, CompareError> {
    if runs.len() + along.len() < 2 {
        return Err(CompareError::TooFew(runs.len() + along.len()));
    }
    let mut members = Vec::new();
    for dir in runs {
        members.push(read_run(dir)?);
    }
    for a in along {
        members.push(read_along(a)?);
    }
    std::fs::create_dir_all(out).map_err(OutputError::at(out))?;
    let rows = rows(&members);
    let mut files = vec![write_csv(&rows, runs, along, out)?];
    let mut figures = String::new();
    for (stem, caption, chart) in charts(&members) {
        let path = out.join(stem);
        chart.write(&path)?;
        let png = std::fs::read(path.with_extension("png")).map_err(OutputError::at(&path))?;
        figures.push_str(&crate::output::report::figure_html(stem, &caption, &png));
        files.push(path);
    }
    let html = out.join("compare.html");
    atomic::write(&html, page(&rows, &figures))?;
    files.push(html);
    Ok(Comparison { files, rows })
}

/// A run directory: its summary and tables.
fn read_run(dir: &Path) -> Result<Member, CompareError> {
    let summary = read_summary(&dir.join("summary.json"))?;
    let label = dir.file_name().map_or(dir.display().to_string(), |n| {
        n.to_string_lossy().into_owned()
    });
    Ok(Member {
        label,
        runout: summary.runout.runout_s_m,
        alpha: summary.runout.travel_angle_deg,
        envelopes: Table::read(&dir.join("envelopes.csv"))?,
        timeseries: Table::read(&dir.join("timeseries.csv"))?,
        structures: Table::read(&dir.join("structures.csv"))?,
        summary: Some(summary),
    })
}

/// An along-path table: it must have `s_m` and at least one envelope column, every cell a
/// number.
fn read_along(a: &AlongPath) -> Result<Member, CompareError> {
    let bad = |line: usize, message: String| CompareError::AlongPath {
        path: a.csv.clone(),
        line,
        message,
    };
    let text = std::fs::read_to_string(&a.csv).map_err(|e| bad(0, e.to_string()))?;
    let table = Table::read_text(&text);
    let header_line = 1 + text.lines().take_while(|l| l.starts_with('#')).count();
    if table.column("s_m").is_none() {
        return Err(bad(
            header_line,
            format!(
                "expected a column `s_m` (chainage, m); the header names {}",
                table.names.join(", ")
            ),
        ));
    }
    if !ENVELOPES.iter().any(|(c, _, _)| table.column(c).is_some()) {
        return Err(bad(
            header_line,
            format!(
                "expected at least one of the columns {}",
                ENVELOPES.iter().map(|e| e.0).collect::<Vec<_>>().join(", ")
            ),
        ));
    }
    let data_lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.starts_with('#'))
        .skip(1);
    let mut rows = 0;
    for (k, line) in data_lines {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != table.names.len() {
            return Err(bad(
                k + 1,
                format!(
                    "{} cells where the header names {} columns",
                    cells.len(),
                    table.names.len()
                ),
            ));
        }
        if let Some((c, cell)) = cells
            .iter()
            .enumerate()
            .find(|(_, c)| c.trim().parse::<Real>().is_err())
        {
            return Err(bad(
                k + 1,
                format!(
                    "column `{}`: expected a number, got {cell:?}",
                    table.names[c]
                ),
            ));
        }
        rows += 1;
    }
    if rows == 0 {
        return Err(bad(0, "no rows".into()));
    }
    let depth = table.pairs("s_m", "max_depth_m");
    let runout = if depth.is_empty() {
        table
            .pairs("s_m", "max_pressure_kpa")
            .iter()
            .filter(|p| p.1 >= 1.0)
            .map(|p| p.0)
            .fold(Real::NAN, Real::max)
    } else {
        depth
            .iter()
            .filter(|p| p.1 > 0.0)
            .map(|p| p.0)
            .fold(Real::NAN, Real::max)
    };
    Ok(Member {
        label: a.label.clone(),
        summary: None,
        envelopes: Some(table),
        timeseries: None,
        structures: None,
        runout,
        alpha: Real::NAN,
    })
}

/// The table's rows: each member's results, then its differences from the first.
fn rows(members: &[Member]) -> Vec<(String, Vec<Real>)> {
    let results: Vec<[Real; 6]> = members.iter().map(results).collect();
    let first = results[0];
    members
        .iter()
        .zip(&results)
        .map(|(m, r)| {
            let mut v = r.to_vec();
            v.extend([
                r[0] - first[0],
                r[1] - first[1],
                r[3] - first[3],
                r[5] - first[5],
            ]);
            (m.label.clone(), v)
        })
        .collect()
}

/// Runout, α, largest speed, first structure's peak force (kN/m), design pressure (kPa), k.
fn results(m: &Member) -> [Real; 6] {
    let nan = Real::NAN;
    let Some(s) = &m.summary else {
        return [m.runout, m.alpha, nan, nan, nan, nan];
    };
    let first = s.structures.first();
    let assessment = first.and_then(|st| st.assessment.as_ref());
    [
        m.runout,
        m.alpha,
        s.max_speed_m_s,
        first.map_or(nan, |st| st.peak_normal_force_n_per_m / 1000.0),
        assessment.map_or(nan, |a| a.design.pressure_pa / 1000.0),
        assessment.map_or(nan, |a| a.k_dynamic),
    ]
}

/// `compare.csv`, its columns defined in `#` lines.
fn write_csv(
    rows: &[(String, Vec<Real>)],
    runs: &[PathBuf],
    along: &[AlongPath],
    out: &Path,
) -> Result<PathBuf, OutputError> {
    let mut t = String::from(
        "# talus comparison of runs; the first is the reference of every difference\n",
    );
    for r in runs {
        let _ = writeln!(t, "# run: {}", r.display());
    }
    for a in along {
        let _ = writeln!(t, "# along-path table {}: {}", a.label, a.csv.display());
    }
    for (name, what) in COLUMNS {
        let _ = writeln!(t, "# {name}: {what}");
    }
    let _ = writeln!(
        t,
        "{}",
        COLUMNS.iter().map(|c| c.0).collect::<Vec<_>>().join(",")
    );
    for (label, values) in rows {
        let cells: Vec<String> = values
            .iter()
            .map(|v| {
                if v.is_finite() {
                    v.to_string()
                } else {
                    String::new()
                }
            })
            .collect();
        // A label is a directory name or the user's: quoted when it holds a comma or quote.
        let label = if label.contains([',', '"']) {
            format!("\"{}\"", label.replace('"', "\"\""))
        } else {
            label.clone()
        };
        let _ = writeln!(t, "{label},{}", cells.join(","));
    }
    let path = out.join("compare.csv");
    atomic::write(&path, t)?;
    Ok(path)
}

/// The charts: fronts over time, each envelope along the path, the first structure's load.
fn charts(members: &[Member]) -> Vec<(&'static str, String, Chart)> {
    let mut charts = Vec::new();
    let mut fronts = Chart::new("Front over time", "time t (s)", "front chainage s (m)");
    for m in members {
        if let Some(ts) = &m.timeseries {
            fronts
                .series
                .push(Series::line(&m.label, ts.pairs("t_s", "front_s_m")));
        }
    }
    if !fronts.series.is_empty() {
        charts.push((
            "fronts",
            "Front position over time, every run".into(),
            fronts,
        ));
    }
    for (column, stem, axis) in ENVELOPES {
        let mut c = Chart::new(format!("{axis} along the path"), "chainage s (m)", *axis);
        for m in members {
            if let Some(e) = &m.envelopes
                && e.column(column).is_some()
            {
                let points = e.pairs("s_m", column);
                c.series.push(if m.summary.is_some() {
                    Series::line(&m.label, points)
                } else {
                    Series::dashed(&m.label, points)
                });
            }
        }
        if !c.series.is_empty() {
            let stem: &'static str = match *stem {
                "pressure" => "envelope_pressure",
                "depth" => "envelope_depth",
                _ => "envelope_speed",
            };
            charts.push((stem, format!("{axis}, every run and table"), c));
        }
    }
    let mut loads = Chart::new(
        "Normal force on the first structure over time",
        "time t (s)",
        "normal force (kN per m of width)",
    );
    for m in members {
        if let Some(t) = &m.structures
            && let Some(name) = t.names.iter().find(|n| n.ends_with("_normal_N_per_m"))
        {
            let points = t
                .pairs("t_s", name)
                .into_iter()
                .map(|(t, f)| (t, f / 1000.0))
                .collect();
            loads.series.push(Series::line(&m.label, points));
        }
    }
    if !loads.series.is_empty() {
        charts.push((
            "loads",
            "Load on the first structure, every run".into(),
            loads,
        ));
    }
    charts
}

/// `compare.html`: the table and the plots.
fn page(rows: &[(String, Vec<Real>)], figures: &str) -> String {
    let esc = crate::output::report::escape;
    let num = crate::output::report::number;
    let mut h = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>talus comparison</title><style>body{font-family:sans-serif;max-width:1000px;margin:2em auto}table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:3px 8px}figure img{max-width:100%;height:auto}@media print{body{max-width:none;margin:0}table,figure{break-inside:avoid}}</style></head><body>\n<h1>talus comparison</h1>\n<p>Each difference Δ is against the first row.</p>\n<table><tr>",
    );
    for head in [
        "run",
        "runout (m)",
        "α (°)",
        "largest speed (m/s)",
        "peak force (kN/m)",
        "design pressure (kPa)",
        "k (dynamic part)",
        "Δ runout (m)",
        "Δ α (°)",
        "Δ peak force (kN/m)",
        "Δ k",
    ] {
        let _ = write!(h, "<th>{head}</th>");
    }
    h.push_str("</tr>\n");
    for (label, values) in rows {
        let _ = write!(h, "<tr><td>{}</td>", esc(label));
        for v in values {
            let _ = write!(h, "<td>{}</td>", num(*v));
        }
        h.push_str("</tr>\n");
    }
    let _ = write!(h, "</table>\n{figures}\n</body></html>\n");
    h
}

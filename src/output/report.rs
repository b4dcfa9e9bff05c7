//! The plots and the HTML report of a run, made from the files of its run directory alone,
//! so that `talus report RUN_DIR` rebuilds them without re-running.
//!
//! Reads `summary.json`, `scenario.resolved.toml`, `timeseries.csv`, `structures.csv`,
//! `probes.csv`, `dead_zones.csv`, `velocity_profiles.csv`, `envelopes.csv` and the particle
//! snapshots; writes `plots/*.svg`, `plots/*.png` and `report.html` (self-contained: the plots
//! are inlined as PNG).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde_json::Value;

use super::plot::{Chart, Series, Style};
use crate::math::Real;

/// Why a report could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file of the run is missing or unreadable.
    #[error("cannot read {path}: {message}")]
    Read { path: PathBuf, message: String },
    /// A file of the run does not hold what talus writes there.
    #[error("{path}, line {line}: {message}")]
    Malformed {
        path: PathBuf,
        line: usize,
        message: String,
    },
    /// An output could not be written.
    #[error(transparent)]
    Output(#[from] super::OutputError),
}

/// A CSV table of a run: its `#` definition lines, column names and rows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// The `#` lines, without the `# `.
    pub notes: Vec<String>,
    /// Column names.
    pub names: Vec<String>,
    /// Rows of cells.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// Parses the text of a talus CSV (rows of a different length are skipped).
    pub fn read_text(text: &str) -> Self {
        Self::parse(text, None).unwrap_or_default()
    }

    /// Reads a talus CSV; `None` when the file does not exist.
    pub fn read(path: &Path) -> Result<Option<Self>, ReportError> {
        if !path.exists() {
            return Ok(None);
        }
        let text = std::fs::read_to_string(path).map_err(|e| ReportError::Read {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Self::parse(&text, Some(path)).map(Some)
    }

    /// `#` lines, the column names, then rows; with `strict`, a row of the wrong length is an
    /// error naming the file and line, else it is skipped.
    fn parse(text: &str, strict: Option<&Path>) -> Result<Self, ReportError> {
        let mut t = Table::default();
        for (k, line) in text.lines().enumerate() {
            if let Some(note) = line.strip_prefix('#') {
                t.notes.push(note.trim().to_string());
            } else if t.names.is_empty() {
                t.names = line.split(',').map(str::to_string).collect();
            } else {
                let row: Vec<String> = line.split(',').map(str::to_string).collect();
                if row.len() == t.names.len() {
                    t.rows.push(row);
                } else if let Some(path) = strict {
                    return Err(ReportError::Malformed {
                        path: path.to_path_buf(),
                        line: k + 1,
                        message: format!(
                            "expected {} cells (as the header names), found {}",
                            t.names.len(),
                            row.len()
                        ),
                    });
                }
            }
        }
        Ok(t)
    }

    /// The index of column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Column `name` as numbers (NaN where a cell is not one).
    pub fn numbers(&self, name: &str) -> Vec<Real> {
        match self.column(name) {
            Some(k) => self
                .rows
                .iter()
                .map(|r| r[k].parse().unwrap_or(Real::NAN))
                .collect(),
            None => Vec::new(),
        }
    }

    /// Pairs of two numeric columns.
    pub fn pairs(&self, x: &str, y: &str) -> Vec<(Real, Real)> {
        self.numbers(x).into_iter().zip(self.numbers(y)).collect()
    }
}

/// What `write` made.
#[derive(Clone, Debug, PartialEq)]
pub struct ReportFiles {
    /// The HTML report.
    pub html: PathBuf,
    /// The plots, each as `.svg` and `.png` (stems).
    pub plots: Vec<PathBuf>,
}

/// Makes the plots and `report.html` of the run in `dir`.
pub fn write(dir: &Path) -> Result<ReportFiles, ReportError> {
    let summary_path = dir.join("summary.json");
    let summary_text = std::fs::read_to_string(&summary_path).map_err(|e| ReportError::Read {
        path: summary_path.clone(),
        message: e.to_string(),
    })?;
    let summary: Value =
        serde_json::from_str(&summary_text).map_err(|e| ReportError::Malformed {
            path: summary_path.clone(),
            line: e.line(),
            message: e.to_string(),
        })?;
    let resolved_path = dir.join("scenario.resolved.toml");
    let resolved = std::fs::read_to_string(&resolved_path).map_err(|e| ReportError::Read {
        path: resolved_path.clone(),
        message: e.to_string(),
    })?;
    let series = Table::read(&dir.join("timeseries.csv"))?.unwrap_or_default();
    let loads = Table::read(&dir.join("structures.csv"))?;
    let probes = Table::read(&dir.join("probes.csv"))?;
    let dead = Table::read(&dir.join("dead_zones.csv"))?;
    let profiles = Table::read(&dir.join("velocity_profiles.csv"))?;
    let envelopes = Table::read(&dir.join("envelopes.csv"))?;
    let face = Table::read(&dir.join("face_pressure.csv"))?;
    let plots_dir = dir.join("plots");
    std::fs::create_dir_all(&plots_dir).map_err(super::OutputError::at(&plots_dir))?;

    let structures = summary["structures"]
        .as_array()
        .cloned()
        .unwrap_or_default();
    let mut charts: Vec<(String, String, Chart)> = Vec::new();

    // The flow on the profile at chosen snapshot times.
    let walls = wall_lines(&resolved_path);
    let snapshots = snapshot_list(dir)?;
    for (k, (t, file)) in chosen(&snapshots, 4).into_iter().enumerate() {
        let (points, speed) = read_snapshot(&dir.join(&file))?;
        let mut c = Chart::new(
            format!("Flow at t = {t:.3} s, coloured by speed"),
            "chainage s (m)",
            "elevation z (m)",
        );
        c.colour_label = "speed (m/s)".into();
        let (lo, hi) = points
            .iter()
            .fold((Real::INFINITY, Real::NEG_INFINITY), |a, p| {
                (a.0.min(p.0), a.1.max(p.0))
            });
        let margin = 0.1 * (hi - lo).max(1e-3);
        for line in &walls {
            let clipped: Vec<(Real, Real)> = line
                .iter()
                .copied()
                .filter(|p| p.0 >= lo - margin && p.0 <= hi + margin)
                .collect();
            if clipped.len() >= 2 {
                c.series.push(Series::line("", clipped));
            }
        }
        c.series.push(Series {
            name: String::new(),
            points,
            values: speed,
            style: Style::Dots,
        });
        charts.push((
            format!("profile_{}", k + 1),
            format!("The flow at t = {t:.3} s"),
            c,
        ));
    }

    // Front and speed over time.
    let mut c = Chart::new("Front over time", "time t (s)", "front chainage s (m)");
    c.series
        .push(Series::line("front", series.pairs("t_s", "front_s_m")));
    charts.push(("front".into(), "Front position over time".into(), c));

    if let Some(loads) = &loads {
        let names = owner_names(loads);
        let mut p = Chart::new(
            "Largest pressure on each face over time",
            "time t (s)",
            "maximum face pressure (Pa)",
        );
        let mut f = Chart::new(
            "Normal force on each structure over time",
            "time t (s)",
            "normal force (N per m of width)",
        );
        for (k, name) in names.iter().enumerate() {
            let w = k + 1;
            p.series.push(Series::line(
                name.clone(),
                loads.pairs("t_s", &format!("w{w}_pmax_Pa")),
            ));
            f.series.push(Series::line(
                name.clone(),
                loads.pairs("t_s", &format!("w{w}_normal_N_per_m")),
            ));
        }
        let times = loads.numbers("t_s");
        let (t0, t1) = (
            times.first().copied().unwrap_or(0.0),
            times.last().copied().unwrap_or(1.0),
        );
        for s in &structures {
            let a = &s["assessment"];
            if let Some(rv2) = a["rho_v2_pa"].as_f64().filter(|v| v.is_finite()) {
                let name = s["name"].as_str().unwrap_or("");
                p.series.push(Series::dashed(
                    format!("{name}: k = 1 (ρv²)"),
                    vec![(t0, rv2), (t1, rv2)],
                ));
                p.series.push(Series::dashed(
                    format!("{name}: k = 4"),
                    vec![(t0, 4.0 * rv2), (t1, 4.0 * rv2)],
                ));
            }
        }
        charts.push((
            "structure_pressure".into(),
            "Maximum pressure on each structure's face against time (the paper's Fig. 7)".into(),
            p,
        ));
        charts.push((
            "structure_force".into(),
            "Normal force on each structure against time".into(),
            f,
        ));
    }

    if let Some(face) = &face {
        let mut c = Chart::new(
            "Pressure over the face's height at the peak normal force",
            "pressure (Pa)",
            "distance along the face from its foot (m)",
        );
        let (t, st) = (face.numbers("t_s"), face.column("structure"));
        let (z, p) = (face.numbers("along_face_m"), face.numbers("pressure_Pa"));
        for s in structures.iter().filter(|s| s["assessment"].is_object()) {
            let name = s["name"].as_str().unwrap_or("");
            let Some(peak) = s["peak_time_s"].as_f64() else {
                continue;
            };
            let pts: Vec<(Real, Real)> = (0..face.rows.len())
                .filter(|&k| {
                    st.is_some_and(|c| face.rows[k][c] == name) && (t[k] - peak).abs() < 1e-9
                })
                .map(|k| (p[k], z[k]))
                .collect();
            c.series
                .push(Series::line(format!("{name} at t = {peak} s"), pts));
        }
        charts.push((
            "structure_pressure_profile".into(),
            "Pressure distribution over each structure's face at its peak normal force".into(),
            c,
        ));
    }

    if let Some(dead) = &dead {
        let mut c = Chart::new(
            "Dead-zone length over time",
            "time t (s)",
            "dead-zone length L along the bed (m)",
        );
        for (k, s) in structures
            .iter()
            .filter(|s| s["assessment"].is_object())
            .enumerate()
        {
            c.series.push(Series::line(
                s["name"].as_str().unwrap_or("").to_string(),
                dead.pairs("t_s", &format!("w{}_length_m", k + 1)),
            ));
        }
        charts.push((
            "dead_zone_length".into(),
            "Dead-zone length against time".into(),
            c,
        ));
    }

    if let Some(profiles) = &profiles {
        let mut c = Chart::new(
            "Velocity profiles normal to the bed",
            "velocity along the bed (m/s)",
            "height above the bed, normal to it (m)",
        );
        let (st, a, b) = (
            profiles.column("station"),
            profiles.column("t_from_s"),
            profiles.column("t_to_s"),
        );
        let mut groups: Vec<(String, Vec<(Real, Real)>)> = Vec::new();
        if let (Some(st), Some(a), Some(b)) = (st, a, b) {
            let (u, eta) = (profiles.numbers("u_along_m_s"), profiles.numbers("eta_m"));
            for (k, row) in profiles.rows.iter().enumerate() {
                let label = if row[a] == row[b] {
                    format!("{} at t = {} s", row[st], row[a])
                } else {
                    format!("{}, mean over {}–{} s", row[st], row[a], row[b])
                };
                match groups.last_mut() {
                    Some(g) if g.0 == label => g.1.push((u[k], eta[k])),
                    _ => groups.push((label, vec![(u[k], eta[k])])),
                }
            }
        }
        for (label, pts) in groups {
            c.series.push(Series::line(label, pts));
        }
        charts.push((
            "velocity_profiles".into(),
            "Velocity profiles at the stations (the paper's Fig. 6)".into(),
            c,
        ));
    }

    if let Some(env) = &envelopes {
        let mut v = Chart::new(
            "Largest speed along the path",
            "chainage s (m)",
            "largest speed (m/s)",
        );
        v.series
            .push(Series::line("max speed", env.pairs("s_m", "max_speed_m_s")));
        let mut d = Chart::new(
            "Largest flow depth along the path",
            "chainage s (m)",
            "largest flow depth normal to the bed (m)",
        );
        d.series
            .push(Series::line("max depth", env.pairs("s_m", "max_depth_m")));
        charts.push((
            "envelope_speed".into(),
            "Envelope of the largest speed".into(),
            v,
        ));
        charts.push((
            "envelope_depth".into(),
            "Envelope of the largest flow depth".into(),
            d,
        ));
    }

    let mut plots = Vec::new();
    let mut figures = String::new();
    for (stem, caption, chart) in &charts {
        let path = plots_dir.join(stem);
        chart.write(&path)?;
        let png_path = path.with_extension("png");
        let png = std::fs::read(&png_path).map_err(|e| ReportError::Read {
            path: png_path.clone(),
            message: e.to_string(),
        })?;
        let _ = writeln!(
            figures,
            "<figure id=\"plot-{stem}\"><img alt=\"{}\" width=\"{}\" height=\"{}\" src=\"data:image/png;base64,{}\"><figcaption>{} (<code>plots/{stem}.png</code>, <code>plots/{stem}.svg</code>)</figcaption></figure>",
            esc(caption),
            super::plot::WIDTH,
            super::plot::HEIGHT,
            base64(&png),
            esc(caption)
        );
        plots.push(path);
    }

    let html = html(&summary, &resolved, &figures, probes.as_ref());
    let html_path = dir.join("report.html");
    std::fs::write(&html_path, html).map_err(super::OutputError::at(&html_path))?;
    Ok(ReportFiles {
        html: html_path,
        plots,
    })
}

/// The report's section headings, in order: the report holds each of them.
pub const SECTIONS: [&str; 8] = [
    "Inputs",
    "Derived numerics",
    "Results",
    "Structures and k",
    "Plots",
    "Guards and diagnostics",
    "Limits of the model",
    "Resolved scenario",
];

fn html(summary: &Value, resolved: &str, figures: &str, probes: Option<&Table>) -> String {
    let title = summary["title"].as_str().unwrap_or("");
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>talus report: {}</title>\n<style>body{{font-family:sans-serif;max-width:1000px;margin:2em auto;line-height:1.4}}table{{border-collapse:collapse;margin:1em 0}}td,th{{border:1px solid #bbb;padding:3px 8px;text-align:left;vertical-align:top}}figure{{margin:1.5em 0}}figure svg{{max-width:100%;height:auto}}pre{{background:#f4f4f4;padding:1em;overflow-x:auto}}.warn{{color:#a00}}</style></head><body>\n",
        esc(title)
    );
    let _ = writeln!(
        h,
        "<h1>talus report: {}</h1>\n<p>talus {} — scenario <code>{}</code>. Status: <b>{}</b> ({}).</p>",
        esc(title),
        esc(summary["talus_version"].as_str().unwrap_or("")),
        esc(summary["scenario"].as_str().unwrap_or("")),
        esc(summary["status"].as_str().unwrap_or("")),
        esc(summary["stop_reason"].as_str().unwrap_or(""))
    );

    // Inputs.
    let _ = writeln!(h, "<h2>{}</h2>", SECTIONS[0]);
    let scenario: Option<toml::Value> = toml::from_str(resolved).ok();
    let get = |path: &[&str]| -> String {
        let mut v = scenario.as_ref();
        for p in path {
            v = v.and_then(|v| v.get(*p));
        }
        v.map_or("–".to_string(), |v| v.to_string())
    };
    let _ = writeln!(h, "<table>");
    for (what, value) in [
        ("terrain: profile points", get(&["terrain", "points"])),
        ("terrain: profile CSV", get(&["terrain", "csv"])),
        ("terrain: DEM", get(&["terrain", "dem"])),
        ("terrain: flow path", get(&["terrain", "path"])),
        ("release blocks", get(&["release"])),
        ("inflow", get(&["inflow"])),
        ("material", get(&["material"])),
        ("bed", get(&["bed"])),
        ("structures", get(&["structure"])),
    ] {
        let _ = writeln!(
            h,
            "<tr><th>{what}</th><td><code>{}</code></td></tr>",
            esc(&value)
        );
    }
    let _ = writeln!(
        h,
        "</table>\n<p>Where the terrain came from: the files above; the DEMs, paths and profiles shipped with talus are listed with their origin and licence in <code>terrain/README.md</code>.</p>"
    );
    if let Some(d) = summary["derived"].get("dem_profile") {
        let _ = writeln!(h, "<p>Profile from the DEM: {}</p>", kv(d));
    }

    // Derived numerics.
    let _ = writeln!(h, "<h2>{}</h2>\n{}", SECTIONS[1], kv(&summary["derived"]));

    // Results.
    let _ = writeln!(h, "<h2>{}</h2>\n<table>", SECTIONS[2]);
    for (what, v) in [
        ("steps", &summary["steps"]),
        ("end time (s)", &summary["end_time_s"]),
        ("particles", &summary["particles"]),
        ("mass balance (kg per m of width)", &summary["mass_balance"]),
        ("runout", &summary["runout"]),
        ("largest speed (m/s)", &summary["max_speed_m_s"]),
        ("when (s)", &summary["max_speed_time_s"]),
        ("run", &summary["run"]),
    ] {
        let _ = writeln!(h, "<tr><th>{what}</th><td>{}</td></tr>", kv(v));
    }
    let _ = writeln!(h, "</table>");

    // Structures and k.
    let _ = writeln!(
        h,
        "<h2>{}</h2>\n<p>k = P_max/(ρv²), with ρ and v the density and depth-averaged velocity of the approaching flow at the structure's probe, averaged over the output times at which the structure is loaded (face pressure at or above the load threshold). Beside it: the engineering range of k (1 to 4; the founding paper finds 1–2) and the momentum balance of a flow turned fully by a wall, P/(ρv²) = 1 + 1/(2 Fr²), Fr = v/√(g h cos θ), which k_mean (the mean pressure F/h over ρv²) should meet for a steady stream.</p>",
        SECTIONS[3]
    );
    let structures = summary["structures"]
        .as_array()
        .cloned()
        .unwrap_or_default();
    if structures.is_empty() {
        let _ = writeln!(h, "<p>No structure or end wall in this scene.</p>");
    }
    for s in &structures {
        let name = s["name"].as_str().unwrap_or("");
        let _ = writeln!(h, "<h3>{}</h3>\n{}", esc(name), kv_without(s, "assessment"));
        let a = &s["assessment"];
        if a.is_object() {
            let _ = writeln!(
                h,
                "<table><tr><th>k_peak = P_max/(ρv²)</th><th>k_mean = (F/h)/(ρv²)</th><th>momentum balance 1 + 1/(2Fr²)</th><th>engineering range</th><th>ρv² (Pa)</th><th>Fr</th></tr><tr><td>{}</td><td>{}</td><td>{}</td><td>1 – 4</td><td>{}</td><td>{}</td></tr></table>",
                num(&a["k_peak"]),
                num(&a["k_mean_pressure"]),
                num(&a["k_momentum_balance"]),
                num(&a["rho_v2_pa"]),
                num(&a["approach_froude"])
            );
            if a["probe_in_dead_zone"].as_bool() == Some(true) {
                let _ = writeln!(
                    h,
                    "<p class=\"warn\">The dead zone reached the probe: it did not see the undisturbed approaching flow. Set <code>probe_distance</code> farther upstream.</p>"
                );
            }
            let _ = writeln!(h, "{}", kv(a));
        }
    }
    if let Some(p) = probes {
        let _ = writeln!(
            h,
            "<p>Probe definitions (<code>probes.csv</code>): {}</p>",
            esc(&p.notes.join("; "))
        );
    }

    // Plots.
    let _ = writeln!(h, "<h2>{}</h2>\n{figures}", SECTIONS[4]);

    // Guards.
    let _ = writeln!(
        h,
        "<h2>{}</h2>\n<table><tr><th>guards</th><td>{}</td></tr><tr><th>particles</th><td>{}</td></tr><tr><th>error</th><td>{}</td></tr></table>\n<p>Every guard that acted is counted: the wall guard puts a particle that ended a step behind a wall back in front of it; particles leaving through the top or bottom of the domain are escapes; leaving through an open end is outflow.</p>",
        SECTIONS[5],
        kv(&summary["guards"]),
        kv(&summary["particles"]),
        esc(summary["error"].as_str().unwrap_or("none"))
    );

    // Limits.
    let _ = writeln!(
        h,
        "<h2>{}</h2>\n<ul>\n<li>A 2D slice along the flow path: no lateral spreading, no channel walls unless a side-wall friction is set; loads are per metre of width.</li>\n<li>An apparent-viscosity model (Mohr–Coulomb, Lachamp et al. 2002) gives an isotropic stress at rest: a deposit at rest presses on a wall with its full hydrostatic pressure ρ g h, where Rankine's active earth pressure is K_a ρ g h with K_a = (1 − sin φ)/(1 + sin φ) (0.38 for φ = 27°). Static loads from deposits are therefore overestimated, by up to 1/K_a.</li>\n<li>Weakly compressible: the speed of sound is numerical; impact pressures carry acoustic oscillations of period about h/c, and peaks depend on the output interval and the resolution.</li>\n<li>The dead-zone cap ζ⁰_max makes material below v_c very viscous, not rigid: dead zones creep.</li>\n<li>Results depend on the particle spacing Δx; the probe, station and dead-zone definitions resolve one particle spacing.</li>\n</ul>",
        SECTIONS[6]
    );

    let _ = writeln!(
        h,
        "<h2>{}</h2>\n<pre>{}</pre>\n</body></html>",
        SECTIONS[7],
        esc(resolved)
    );
    h
}

/// A JSON object as a two-column table (nested objects inline).
fn kv(v: &Value) -> String {
    match v {
        Value::Object(m) => {
            let mut s = String::from("<table>");
            for (k, v) in m {
                let _ = write!(s, "<tr><th>{}</th><td>{}</td></tr>", esc(k), kv(v));
            }
            s.push_str("</table>");
            s
        }
        Value::Array(a) => a.iter().map(kv).collect::<Vec<_>>().join(" "),
        Value::Number(_) => num(v),
        Value::String(t) => esc(t),
        Value::Null => "–".into(),
        Value::Bool(b) => b.to_string(),
    }
}

fn kv_without(v: &Value, key: &str) -> String {
    let mut v = v.clone();
    if let Some(m) = v.as_object_mut() {
        m.remove(key);
    }
    kv(&v)
}

fn num(v: &Value) -> String {
    match v.as_f64() {
        Some(x) if x.fract() == 0.0 && x.abs() < 1e15 => format!("{x}"),
        Some(x) => format!("{x:.4}"),
        None => "–".into(),
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Standard base64 (RFC 4648, with padding), for the PNGs inlined in the report.
fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ABC[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// Owner names of `structures.csv`, from its `# wN is `name`` lines.
fn owner_names(t: &Table) -> Vec<String> {
    t.notes
        .iter()
        .filter_map(|n| {
            let rest = n.strip_prefix('w')?;
            let (_, after) = rest.split_once(" is `")?;
            Some(after.split('`').next()?.to_string())
        })
        .collect()
}

/// The walls of the run's scene as polylines (s, z), rebuilt from the resolved scenario; none
/// when it cannot be rebuilt (the report then draws the flow alone).
fn wall_lines(resolved: &Path) -> Vec<Vec<(Real, Real)>> {
    let Ok(scenario) = crate::scenario::Scenario::load(resolved) else {
        return Vec::new();
    };
    let walls = match crate::scenario::Scene::build(scenario, resolved) {
        Ok(scene) => scene.solver.walls().clone(),
        Err(_) => return Vec::new(),
    };
    walls
        .segments
        .iter()
        .map(|s| vec![(s.a.x, s.a.y), (s.b.x, s.b.y)])
        .collect()
}

/// The snapshots listed in `particles.pvd`: (time, file).
fn snapshot_list(dir: &Path) -> Result<Vec<(Real, String)>, ReportError> {
    let path = dir.join("particles.pvd");
    if !path.exists() {
        return Ok(Vec::new());
    }
    let text = std::fs::read_to_string(&path).map_err(|e| ReportError::Read {
        path: path.clone(),
        message: e.to_string(),
    })?;
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        if !line.contains("<DataSet") {
            continue;
        }
        let attr = |name: &str| {
            line.split(&format!("{name}=\""))
                .nth(1)
                .and_then(|r| r.split('"').next())
        };
        match (attr("timestep").and_then(|t| t.parse().ok()), attr("file")) {
            (Some(t), Some(f)) => out.push((t, f.to_string())),
            _ => {
                return Err(ReportError::Malformed {
                    path,
                    line: k + 1,
                    message: "expected a DataSet with `timestep` and `file`".into(),
                });
            }
        }
    }
    Ok(out)
}

/// Up to `n` snapshots spread over the run, the last included.
fn chosen(all: &[(Real, String)], n: usize) -> Vec<(Real, String)> {
    if all.len() <= n {
        return all.to_vec();
    }
    (1..=n)
        .map(|k| all[(k * (all.len() - 1)) / n].clone())
        .collect()
}

/// Particle positions (s, z) and speeds of one snapshot.
type Snapshot = (Vec<(Real, Real)>, Vec<Real>);

/// Reads a talus `.vtp` snapshot.
fn read_snapshot(path: &Path) -> Result<Snapshot, ReportError> {
    let text = std::fs::read_to_string(path).map_err(|e| ReportError::Read {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let bad = |line: usize, message: &str| ReportError::Malformed {
        path: path.to_path_buf(),
        line,
        message: message.to_string(),
    };
    let mut points = Vec::new();
    let mut speed = Vec::new();
    let mut block: Option<&str> = None;
    for (k, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.starts_with("<DataArray") {
            block = if l.contains("NumberOfComponents=\"3\"") && !l.contains("Name=") {
                Some("points")
            } else if l.contains("Name=\"speed\"") {
                Some("speed")
            } else {
                None
            };
            continue;
        }
        if l.starts_with("</DataArray") {
            block = None;
            continue;
        }
        match block {
            Some("points") => {
                let v: Vec<Real> = l
                    .split_whitespace()
                    .filter_map(|c| c.parse().ok())
                    .collect();
                if v.len() != 3 {
                    return Err(bad(k + 1, "expected a point `s 0 z`"));
                }
                points.push((v[0], v[2]));
            }
            Some("speed") => speed.push(
                l.parse()
                    .map_err(|_| bad(k + 1, "expected a speed in m/s"))?,
            ),
            _ => {}
        }
    }
    if points.len() != speed.len() {
        return Err(bad(
            0,
            "the number of speeds differs from the number of points",
        ));
    }
    Ok((points, speed))
}

#[cfg(test)]
mod tests {
    #[test]
    fn base64_matches_rfc_4648_examples() {
        for (plain, coded) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(super::base64(plain.as_bytes()), coded);
        }
    }
}

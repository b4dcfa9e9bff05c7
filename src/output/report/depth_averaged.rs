//! The report of a depth-averaged run: its answers (runout, pressure runouts, the flow at the
//! stations), the plots (front, hydrographs, envelopes), the model's limits and the resolved
//! scenario. Made from the run directory alone, as the slice's.

use std::fmt::Write as _;
use std::path::Path;

use super::html::{STYLE, esc, kv, num};
use super::plots::{Plot, envelope_plots};
use super::{ReportError, ReportFiles, Table, read_text};
use crate::math::Real;
use crate::output::depth_averaged::{DepthAveragedSummary, HYDROGRAPHS};
use crate::output::plot::{Chart, Series};
use crate::output::summary::Status;

/// Makes the plots and `report.html` of the depth-averaged run in `dir`, whose `summary.json`
/// is `text`.
pub(super) fn write(dir: &Path, text: &str) -> Result<ReportFiles, ReportError> {
    let summary_path = dir.join("summary.json");
    let summary = DepthAveragedSummary::from_json(text).map_err(|e| ReportError::Summary {
        path: summary_path.clone(),
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    })?;
    let resolved = read_text(&dir.join("scenario.resolved.toml"))?;
    let series = Table::read(&dir.join("timeseries.csv"))?.unwrap_or_default();
    let mut plots = Vec::new();
    let mut c = Chart::new("Front over time", "time t (s)", "front chainage s (m)");
    c.series
        .push(Series::line("front", series.pairs("t_s", "front_s_m")));
    plots.push(Plot::new("front", "Front position over time", c));
    if let Some(h) = Table::read(&dir.join(HYDROGRAPHS))? {
        plots.extend(hydrograph_plots(&h, &summary));
    }
    if let Some(env) = Table::read(&dir.join("envelopes.csv"))? {
        plots.extend(envelope_plots(&env));
    }
    let (files, figures) = super::write_plots(dir, plots)?;
    let html = html(&summary, &resolved, &figures);
    let html_path = dir.join("report.html");
    crate::output::atomic::write(&html_path, html)?;
    Ok(ReportFiles {
        html: html_path,
        plots: files,
    })
}

/// Depth and discharge over time at each station.
fn hydrograph_plots(h: &Table, s: &DepthAveragedSummary) -> Vec<Plot> {
    let (Some(name), Some(t), Some(depth), Some(q)) = (
        h.column("station"),
        h.column("t_s"),
        h.column("depth_m"),
        h.column("discharge_m2_s"),
    ) else {
        return Vec::new();
    };
    let mut d = Chart::new(
        "Flow depth at the stations",
        "time t (s)",
        "flow depth h (m)",
    );
    let mut f = Chart::new(
        "Discharge at the stations",
        "time t (s)",
        "discharge per metre of width q = h u (m²/s)",
    );
    for st in &s.stations {
        let pick = |col: usize| -> Vec<(Real, Real)> {
            h.rows
                .iter()
                .filter(|r| r.get(name) == Some(&st.name))
                .filter_map(|r| Some((r.get(t)?.parse().ok()?, r.get(col)?.parse().ok()?)))
                .collect()
        };
        let label = format!("{} (s = {} m)", st.name, st.s_m);
        d.series.push(Series::line(label.clone(), pick(depth)));
        f.series.push(Series::line(label, pick(q)));
    }
    vec![
        Plot::new("hydrograph_depth", "Flow depth h(t) at each station", d),
        Plot::new(
            "hydrograph_discharge",
            "Discharge q(t) = h u at each station, per metre of width",
            f,
        ),
    ]
}

/// The whole page.
fn html(s: &DepthAveragedSummary, resolved: &str, figures: &str) -> String {
    let mut h = String::new();
    let title = s.title.as_str();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>talus report: {}</title>\n<style>{STYLE}</style></head><body>\n",
        esc(title)
    );
    let _ = writeln!(
        h,
        "<h1>talus report: {}</h1>\n<p>talus {} — the depth-averaged model — scenario <code>{}</code> (SHA-256 of its resolved form <code>{}</code>). Status: <b>{}</b> ({}).</p>",
        esc(title),
        esc(&s.talus_version),
        esc(&s.scenario),
        esc(&s.scenario_sha256),
        s.status,
        esc(&s.stop_reason)
    );
    if s.status == Status::Interrupted {
        let _ = writeln!(
            h,
            "<p class=\"warn\">The run was interrupted at t = {:.4} s, before its end condition: every result below covers the time simulated until then only.</p>",
            s.end_time_s
        );
    }
    if let Some(e) = &s.error {
        let _ = writeln!(h, "<p class=\"warn\">The run stopped: {}</p>", esc(e));
    }
    for w in &s.derived.warnings {
        let _ = writeln!(h, "<p class=\"warn\">Warning: {}</p>", esc(w));
    }
    let r = &s.runout;
    let _ = writeln!(h, "<h2>Answers</h2>\n<ul class=\"answers\">");
    let _ = writeln!(
        h,
        "<li><b>Runout</b>: s = {} m (ground at {} m), reached at t = {} s; travel angle α = {}° from the release top at s = {} m.</li>",
        num(r.runout_s_m),
        num(r.runout_z_m),
        num(r.runout_time_s),
        num(r.travel_angle_deg),
        num(r.release_top_s_m)
    );
    for p in &r.pressure_runouts {
        let _ = writeln!(
            h,
            "<li><b>Pressure runout {} kPa</b>: the flow hit with ρ ū² ≥ {} kPa as far as s = {} m (α = {}°).</li>",
            num(p.threshold_kpa),
            num(p.threshold_kpa),
            num(p.runout_s_m),
            num(p.travel_angle_deg)
        );
    }
    let _ = writeln!(
        h,
        "<li><b>Largest speed</b>: {} m/s at t = {} s.</li>",
        num(s.max_speed_m_s),
        num(s.max_speed_time_s)
    );
    for st in &s.stations {
        let _ = writeln!(
            h,
            "<li><b>Station {}</b> (s = {} m): arrival at t = {} s; peak depth {} m, speed {} m/s, discharge {} m²/s, pressure ρu² {} kPa.</li>",
            esc(&st.name),
            num(st.s_m),
            num(st.arrival_time_s),
            num(st.peak_depth_m),
            num(st.peak_speed_m_s),
            num(st.peak_discharge_m2_s),
            num(st.peak_pressure_kpa)
        );
    }
    let _ = writeln!(
        h,
        "<li><b>Mass balance</b>: relative error {} (outflow {} of {} released; kg per m of width, or kg over the channel's width when depth_averaged.width sets one).</li>\n</ul>",
        num(s.mass_balance.relative_error),
        num(s.mass_balance.outflow_kg_per_m),
        num(s.mass_balance.initial_kg_per_m)
    );
    let _ = writeln!(
        h,
        "<h2>Derived numerics</h2>\n{}",
        kv(&serde_json::to_value(&s.derived).unwrap_or_default())
    );
    let _ = writeln!(
        h,
        "<h2>Run</h2>\n{}",
        kv(&serde_json::to_value(&s.run).unwrap_or_default())
    );
    let _ = writeln!(h, "<h2>Plots</h2>\n{figures}");
    let _ = writeln!(
        h,
        "<h2>Limits of the model</h2>\n<ul>\n<li>Depth-averaged along a 2D path: no lateral spreading; the channel's width is depth_averaged.width (1 m, per metre of width, unless set), its banks without friction.</li>\n<li>One speed through the depth, a hydrostatic pressure scaled by the earth-pressure coefficient k (a constant, or Savage and Hutter's active/passive pair), and the basal friction (Coulomb, Voellmy or Pouliquen's, with the optional cohesion) alone: no velocity profile, no dead zone, and nothing of what a structure sees; run the slice for that.</li>\n<li>The front is the farthest particle at least depth_averaged.front_depth deep; on avaAlr it moves by 0.2 % from a spacing of 1.5 m to 0.5 m, and by 5–20 % with how the bed's curvature is read (depth_averaged.curvature_length; docs/validation.md).</li>\n<li>The bed curvature enters the normal stress; where it would make it negative (a convex bend taken fast) the friction is set to zero for that step and counted ({} particle-steps here).</li>\n</ul>",
        s.lift_off_particle_steps
    );
    let _ = writeln!(
        h,
        "<h2>Resolved scenario</h2>\n<pre>{}</pre>\n</body></html>",
        esc(resolved)
    );
    h
}

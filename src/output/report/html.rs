//! `report.html`: the summary's numbers, the plots inlined as PNG, the model's limits and the
//! resolved scenario, in one self-contained file.

use std::fmt::Write as _;

use serde::Serialize;
use serde_json::Value;

use super::Table;
use crate::math::Real;
use crate::output::summary::{Assessment, Status, StructureSummary, Summary};

/// The report's section headings, in order: the report holds each of them.
pub const SECTIONS: [&str; 9] = [
    "Answers",
    "Inputs",
    "Derived numerics",
    "Results",
    "Structures and k",
    "Plots",
    "Guards and diagnostics",
    "Limits of the model",
    "Resolved scenario",
];

/// The whole page.
pub(super) fn html(
    summary: &Summary,
    resolved: &str,
    figures: &str,
    probes: Option<&Table>,
) -> String {
    let mut h = head(summary);
    answers(&mut h, summary);
    hand_over(&mut h, summary);
    inputs(&mut h, summary, resolved);
    let _ = writeln!(
        h,
        "<h2>{}</h2>\n{}",
        SECTIONS[2],
        kv(&json(&summary.derived))
    );
    results(&mut h, summary);
    structures(&mut h, &summary.structures, probes);
    let _ = writeln!(h, "<h2>{}</h2>\n{figures}", SECTIONS[5]);
    let _ = writeln!(
        h,
        "<h2>{}</h2>\n<table><tr><th>guards</th><td>{}</td></tr><tr><th>particles</th><td>{}</td></tr><tr><th>error</th><td>{}</td></tr></table>\n<p>Every guard that acted is counted: the wall guard puts a particle that ended a step behind a wall back in front of it; particles leaving through the top or bottom of the domain are escapes; leaving through an open end is outflow.</p>",
        SECTIONS[6],
        kv(&json(&summary.guards)),
        kv(&json(&summary.particles)),
        esc(summary.error.as_deref().unwrap_or("none"))
    );
    let _ = writeln!(
        h,
        "<h2>{}</h2>\n<ul>\n<li>A 2D slice along the flow path: no lateral spreading, no channel walls unless a side-wall friction is set; loads are per metre of width.</li>\n<li>An apparent-viscosity model (Mohr–Coulomb, Lachamp et al. 2002) gives an isotropic stress at rest: a deposit at rest presses on a wall with its full hydrostatic pressure ρ g h, where Rankine's active earth pressure is K_a ρ g h with K_a = (1 − sin φ)/(1 + sin φ) (0.38 for φ = 27°). Static loads from deposits are therefore overestimated, by up to 1/K_a.</li>\n<li>Weakly compressible: the speed of sound is numerical; impact pressures carry acoustic oscillations of period about h/c, and peaks depend on the output interval and the resolution.</li>\n<li>The dead-zone cap ζ⁰_max makes material below v_c very viscous, not rigid: dead zones creep.</li>\n<li>Results depend on the particle spacing Δx; the probe, station and dead-zone definitions resolve one particle spacing.</li>\n</ul>",
        SECTIONS[7]
    );
    let _ = writeln!(
        h,
        "<h2>{}</h2>\n<pre>{}</pre>\n</body></html>",
        SECTIONS[8],
        esc(resolved)
    );
    h
}

/// The page's style, on screen and in print ("print to PDF" gives an A4 report: no page
/// breaks inside a table, figure or list, the resolved scenario wrapped rather than cut).
pub(super) const STYLE: &str = "body{font-family:sans-serif;max-width:1000px;margin:2em auto;line-height:1.4}\
table{border-collapse:collapse;margin:1em 0}\
td,th{border:1px solid #bbb;padding:3px 8px;text-align:left;vertical-align:top}\
figure{margin:1.5em 0}figure img{max-width:100%;height:auto}\
pre{background:#f4f4f4;padding:1em;overflow-x:auto}.warn{color:#a00}\
.answers{border:2px solid #333;padding:0.5em 1.2em;margin:1em 0}.answers li{margin:0.3em 0}\
@page{size:A4;margin:15mm}\
@media print{body{max-width:none;margin:0;font-size:10pt}\
h2{break-after:avoid}h3{break-after:avoid}\
table,figure,ul,.answers{break-inside:avoid}\
pre{white-space:pre-wrap;overflow:visible;background:none;border:1px solid #bbb}\
figure img{max-height:120mm;width:auto}}";

/// The document's head, title and status line.
fn head(summary: &Summary) -> String {
    let title = summary.title.as_str();
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>talus report: {}</title>\n<style>{STYLE}</style></head><body>\n",
        esc(title)
    );
    let _ = writeln!(
        h,
        "<h1>talus report: {}</h1>\n<p>talus {} — scenario <code>{}</code> (SHA-256 of its resolved form <code>{}</code>). Status: <b>{}</b> ({}).</p>",
        esc(title),
        esc(&summary.talus_version),
        esc(&summary.scenario),
        esc(&summary.scenario_sha256),
        summary.status,
        esc(&summary.stop_reason)
    );
    if summary.status == Status::Interrupted {
        // The numbers read as those of a finished run otherwise.
        let _ = writeln!(
            h,
            "<p class=\"warn\">The run was interrupted at t = {:.4} s, before its end condition: every result below covers the time simulated until then only.</p>",
            summary.end_time_s
        );
    }
    if !summary.derived.warnings.is_empty() {
        let _ = writeln!(
            h,
            "<p class=\"warn\">Warnings of the scene (admissible, but named):</p>\n<ul class=\"warn\">"
        );
        for w in &summary.derived.warnings {
            let _ = writeln!(h, "<li>{}</li>", esc(w));
        }
        let _ = writeln!(h, "</ul>");
    }
    h
}

/// The first section: what an engineer decides from, in words and units. No field name of
/// `summary.json` appears here; the sections after it give the details.
fn answers(h: &mut String, s: &Summary) {
    let _ = writeln!(h, "<h2>{}</h2>\n<div class=\"answers\"><ul>", SECTIONS[0]);
    let r = &s.runout;
    if r.runout_s_m.is_finite() {
        let mut line = format!(
            "<li><b>Runout</b>: the flow reached chainage s = {} m (elevation {} m) at t = {} s; travel angle α = {}° from the top of the release.",
            num(r.runout_s_m),
            num(r.runout_z_m),
            num(r.runout_time_s),
            num(r.travel_angle_deg)
        );
        if let Some(p) = s
            .map
            .as_ref()
            .and_then(|m| m.points.iter().find(|p| p.kind == "runout").map(|p| (m, p)))
        {
            let _ = write!(
                line,
                " On the map: x = {} m, y = {} m{}.",
                num(p.1.x_m),
                num(p.1.y_m),
                p.0.epsg.map_or(String::new(), |e| format!(" (EPSG:{e})"))
            );
        }
        line.push_str("</li>");
        let _ = writeln!(h, "{line}");
    } else {
        let _ = writeln!(
            h,
            "<li><b>Runout</b>: no material was tracked, so no runout is given.</li>"
        );
    }
    let reached: Vec<String> = r
        .pressure_runouts
        .iter()
        .map(|p| {
            if p.runout_s_m.is_finite() {
                format!(
                    "{} kPa to s = {} m",
                    num(p.threshold_kpa),
                    num(p.runout_s_m)
                )
            } else {
                format!("{} kPa nowhere", num(p.threshold_kpa))
            }
        })
        .collect();
    if !reached.is_empty() {
        let _ = writeln!(
            h,
            "<li><b>Pressure runout</b> (ρ ū², ū the depth-averaged speed): {}.</li>",
            reached.join("; ")
        );
    }
    let _ = writeln!(
        h,
        "<li><b>Largest speed</b> of any particle: {} m/s, at t = {} s.</li>",
        num(s.max_speed_m_s),
        num(s.max_speed_time_s)
    );
    for st in &s.structures {
        if let Some(a) = &st.assessment {
            structure_answer(h, st, a);
        }
    }
    guards_answer(h, s);
    let _ = writeln!(h, "</ul></div>");
}

/// Where each model of a hand-over was used, and how its clocks meet; nothing for a run of
/// one model.
fn hand_over(h: &mut String, s: &Summary) {
    let Some(o) = &s.derived.hand_over else {
        return;
    };
    let fed = s
        .derived
        .inflow
        .as_ref()
        .and_then(|f| f.hydrograph.as_ref())
        .map_or(String::new(), |g| {
            format!(
                " The hydrograph fed: peak depth {} m, peak speed {} m/s, {} m³ per m of width, of which a share {} came while the depth was under half a particle row and entered as no row.",
                num(g.peak_depth_m),
                num(g.peak_speed_m_s),
                num(g.volume_m3_per_m),
                num(g.unfed_fraction)
            )
        });
    let _ = writeln!(
        h,
        "<h3>Two models, each where it is used</h3>\n<table><tr><th>part</th><th>model</th><th>chainage (m)</th><th>what it gives</th></tr>\n<tr><td>approach</td><td>depth-averaged SPH along the bed (Savage–Hutter), without the structures</td><td>{} to {}</td><td>the hydrograph at the hand-over, s = {} m; the runout with nothing in the flow's way, s = {} m; its own report in <code>{}/report.html</code> (it ended {}: {})</td></tr>\n<tr><td>structure</td><td>the vertical slice</td><td>{} to {}</td><td>everything else on this page</td></tr></table>\n<p>The slice's clock starts at t = {} s of the approach's, the last output time before the flow reached the hand-over (it arrived at t = {} s): add {} s to a time on this page to read it on the approach's clock.{fed}</p>",
        num(o.approach_m[0]),
        num(o.approach_m[1]),
        num(o.station_s_m),
        num(o.approach_runout_s_m),
        esc(&o.approach_dir),
        esc(&o.approach_status),
        esc(&o.approach_stop_reason),
        num(o.slice_m[0]),
        num(o.slice_m[1]),
        num(o.slice_start_s),
        num(o.arrival_s),
        num(o.slice_start_s)
    );
}

/// A structure's answer: design pressure and force, robust and instant peaks, run-up and
/// overtopping, the approaching flow and k.
fn structure_answer(h: &mut String, st: &StructureSummary, a: &Assessment) {
    let d = &a.design;
    let kpa = |p: Real| num(p / 1000.0);
    if st.peak_pressure_pa.is_nan() || st.peak_pressure_pa <= 0.0 {
        let _ = writeln!(
            h,
            "<li><b>{}</b> ({} m high at s = {} m): the flow did not load it in this run, so it has no design values.</li>",
            esc(&st.name),
            num(a.height_m),
            num(a.s_m)
        );
        return;
    }
    let k_from = if d.k_source == "run" {
        "measured in this run".to_string()
    } else if d.k_source.starts_with("run") {
        "0: the approaching flow is at rest, the load hydrostatic".to_string()
    } else {
        "chosen in the scenario".to_string()
    };
    let _ = writeln!(
        h,
        "<li><b>{}</b> ({} m high at s = {} m): <b>design pressure {} kPa</b> and <b>design force {} kN per metre of width</b>, from p = γ (k ρv² + ρ g h cos θ) with k = {} ({k_from}) and the factor γ = {}.",
        esc(&st.name),
        num(a.height_m),
        num(a.s_m),
        kpa(d.pressure_pa),
        kpa(d.force_n_per_m),
        num(d.k),
        num(d.factor)
    );
    let _ = writeln!(
        h,
        "<br>Peak pressure over a {} m band of the face and a {} s window{}: {} kPa from t = {} s; the largest pressure over one particle spacing at one instant: {} kPa. Largest force over the window: {} kN/m.",
        num(d.band_m),
        num(d.window_s),
        if d.window_samples == 1 {
            " (one output time: the output interval is longer than the window)"
        } else {
            ""
        },
        kpa(d.peak_band_pressure_pa),
        num(d.peak_band_pressure_time_s),
        kpa(st.peak_pressure_pa),
        kpa(d.peak_window_force_n_per_m)
    );
    let overtopped = if d.freeboard_m < 0.0 {
        format!(
            "<span class=\"warn\">the flow overtops it by {} m</span>",
            num(-d.freeboard_m)
        )
    } else {
        format!("{} m below its crest", num(d.freeboard_m))
    };
    let _ = writeln!(
        h,
        "<br>Run-up: {} m, {overtopped} (one instant's highest: {} m; a flow losing no energy would reach h + v²/(2g) = {} m). Mass over the crest by the end: {} kg per metre of width ({} % of the mass released and injected).",
        num(d.run_up_m),
        num(d.run_up_instant_m),
        num(d.run_up_energy_m),
        num(d.mass_over_crest_kg_per_m),
        num(100.0 * d.mass_over_crest_fraction)
    );
    let regime = match a.regime.as_str() {
        "supercritical" => "supercritical",
        "subcritical" => "subcritical",
        _ => "of unknown regime",
    };
    let _ = writeln!(
        h,
        "<br>Approaching flow (probe at s = {} m, over the loaded times): {} m deep at {} m/s, Froude number {} ({regime}); ρv² = {} kPa, hydrostatic ρ g h cos θ = {} kPa.",
        num(a.probe_s_m),
        num(a.approach_depth_m),
        num(a.approach_velocity_m_s),
        num(a.approach_froude),
        kpa(a.rho_v2_pa),
        kpa(a.hydrostatic_pa)
    );
    if a.k_dynamic.is_finite() {
        let _ = write!(
            h,
            "<br>k of the dynamic part (P − ρ g h cos θ)/(ρv²) = {}; of the whole peak P/(ρv²) = {}; the momentum balance of a fully turned flow gives 1 + 1/(2 Fr²) = {}; engineering practice uses 1 to 4.",
            num(a.k_dynamic),
            num(a.k_peak),
            num(a.k_momentum_balance)
        );
        if a.approach_froude < 1.0 {
            let _ = write!(
                h,
                " <span class=\"warn\">The flow is subcritical: the hydrostatic part exceeds ρv² (by 1/Fr² = {}), so P/(ρv²) mostly measures depth, not impact; read the dynamic k.</span>",
                num(1.0 / (a.approach_froude * a.approach_froude))
            );
        }
    } else {
        let _ = write!(
            h,
            "<br>No k is given: the approaching flow is at rest (Froude number below 0.1), its load hydrostatic."
        );
    }
    if a.probe_in_dead_zone {
        let _ = write!(
            h,
            " <span class=\"warn\">The dead zone reached the probe, which then did not see the undisturbed flow.</span>"
        );
    }
    let _ = writeln!(h, "</li>");
}

/// What the guards did, in words.
fn guards_answer(h: &mut String, s: &Summary) {
    let g = &s.guards;
    let mut fired = Vec::new();
    if g.wall_guard > 0 {
        fired.push(format!(
            "the wall guard put particles back in front of a wall {} times",
            g.wall_guard
        ));
    }
    if g.escaped > 0 {
        fired.push(format!(
            "{} particles left through the top or bottom of the domain",
            g.escaped
        ));
    }
    if let Some(d) = &g.dilation {
        fired.push(format!(
            "the material dilated: at t = {} s {:.1} % of its interior's mass, between s = {:.3} and {:.3} m, had a fill below guards.min_fill = {} (the most, {:.1} %, at t = {} s)",
            d.first_time_s,
            100.0 * d.first_fraction,
            d.first_from_s_m,
            d.first_to_s_m,
            d.min_fill,
            100.0 * d.largest_fraction,
            d.largest_time_s
        ));
    }
    if g.viscosity_capped_particle_steps > 0 {
        fired.push(format!(
            "the apparent viscosity was lowered to what the step carries in {} particle-steps",
            g.viscosity_capped_particle_steps
        ));
    }
    let status = match s.status {
        Status::Completed => "The run reached its end condition".to_string(),
        _ => format!(
            "<span class=\"warn\">The run did not reach its end condition ({})</span>",
            esc(&s.stop_reason)
        ),
    };
    let guards = if fired.is_empty() {
        "no guard acted".to_string()
    } else {
        format!("<span class=\"warn\">{}</span>", fired.join("; "))
    };
    let _ = writeln!(
        h,
        "<li><b>Checks</b>: {status}; {guards}; mass is conserved to a relative error of {}; {} warning{} of the scene.</li>",
        num(s.mass_balance.relative_error),
        s.derived.warnings.len(),
        if s.derived.warnings.len() == 1 {
            ""
        } else {
            "s"
        }
    );
}

/// Where the terrain, release, inflow, material and structures came from.
fn inputs(h: &mut String, summary: &Summary, resolved: &str) {
    let _ = writeln!(h, "<h2>{}</h2>", SECTIONS[1]);
    let scenario: Option<toml::Value> = toml::from_str(resolved).ok();
    let get = |path: &[&str]| -> String {
        let mut v = scenario.as_ref();
        for p in path {
            v = v.and_then(|v| v.get(*p));
        }
        v.map_or("–".to_string(), toml_text)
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
    if let Some(d) = &summary.derived.dem_profile {
        let _ = writeln!(h, "<p>Profile from the DEM: {}</p>", kv(&json(d)));
    }
}

/// The headline results.
fn results(h: &mut String, s: &Summary) {
    let _ = writeln!(h, "<h2>{}</h2>\n<table>", SECTIONS[3]);
    for (what, v) in [
        ("steps", json(&s.steps)),
        ("end time (s)", json(&s.end_time_s)),
        ("particles", json(&s.particles)),
        ("mass balance (kg per m of width)", json(&s.mass_balance)),
        ("runout", json(&s.runout)),
        ("largest speed (m/s)", json(&s.max_speed_m_s)),
        ("when (s)", json(&s.max_speed_time_s)),
        ("run", json(&s.run)),
    ] {
        let _ = writeln!(h, "<tr><th>{what}</th><td>{}</td></tr>", kv(&v));
    }
    let _ = writeln!(h, "</table>");
}

/// Each structure's loads, its k beside the engineering range and the momentum balance, and
/// the probes' definitions.
fn structures(h: &mut String, structures: &[StructureSummary], probes: Option<&Table>) {
    let _ = writeln!(
        h,
        "<h2>{}</h2>\n<p>k = P_max/(ρv²), with ρ and v the density and depth-averaged velocity of the approaching flow at the structure's probe, averaged over the output times at which the structure is loaded (face pressure at or above the load threshold). Beside it: the engineering range of k (1 to 4; the founding paper finds 1–2) and the momentum balance of a flow turned fully by a wall, P/(ρv²) = 1 + 1/(2 Fr²), Fr = v/√(g h cos θ), which k_mean (the mean pressure F/h over ρv²) should meet for a steady stream.</p>",
        SECTIONS[4]
    );
    if structures.is_empty() {
        let _ = writeln!(h, "<p>No structure or end wall in this scene.</p>");
    }
    for s in structures {
        let mut loads = json(s);
        if let Some(m) = loads.as_object_mut() {
            m.remove("assessment");
        }
        let _ = writeln!(h, "<h3>{}</h3>\n{}", esc(&s.name), kv(&loads));
        if let Some(a) = &s.assessment {
            let _ = writeln!(
                h,
                "<table><tr><th>k_peak = P_max/(ρv²)</th><th>k_mean = (F/h)/(ρv²)</th><th>momentum balance 1 + 1/(2Fr²)</th><th>engineering range</th><th>ρv² (Pa)</th><th>Fr</th></tr><tr><td>{}</td><td>{}</td><td>{}</td><td>1 – 4</td><td>{}</td><td>{}</td></tr></table>",
                num(a.k_peak),
                num(a.k_mean_pressure),
                num(a.k_momentum_balance),
                num(a.rho_v2_pa),
                num(a.approach_froude)
            );
            if a.probe_in_dead_zone {
                let _ = writeln!(
                    h,
                    "<p class=\"warn\">The dead zone reached the probe: it did not see the undisturbed approaching flow. Set <code>probe_distance</code> farther upstream.</p>"
                );
            }
            let _ = writeln!(h, "{}", kv(&json(a)));
        }
    }
    if let Some(p) = probes {
        let _ = writeln!(
            h,
            "<p>Probe definitions (<code>probes.csv</code>): {}</p>",
            esc(&p.notes.join("; "))
        );
    }
}

/// A part of the summary as JSON, as `summary.json` holds it (NaN and ±∞ as `null`).
fn json(v: &impl Serialize) -> Value {
    serde_json::to_value(v).unwrap_or(Value::Null)
}

/// A JSON value as HTML: an object as a two-column table (nested objects inline).
pub(super) fn kv(v: &Value) -> String {
    match v {
        Value::Object(m) => {
            let mut s = String::from("<table>");
            for (k, v) in m {
                let _ = write!(s, "<tr><th>{}</th><td>{}</td></tr>", esc(&label(k)), kv(v));
            }
            s.push_str("</table>");
            s
        }
        Value::Array(a) => a.iter().map(kv).collect::<Vec<_>>().join(" "),
        Value::Number(n) => n.as_f64().map_or("–".into(), num),
        Value::String(t) => esc(t),
        Value::Null => "–".into(),
        Value::Bool(b) => b.to_string(),
    }
}

/// A field name of `summary.json` as a table label: words, and the unit its suffix names in
/// brackets (`peak_normal_force_n_per_m` reads "peak normal force (N/m)").
fn label(key: &str) -> String {
    // Names whose words do not follow from the key.
    const NAMED: &[(&str, &str)] = &[
        ("particle_steps", "particle-steps"),
        ("particle_steps_per_s", "particle-steps per second"),
        ("final_", "final"),
        ("h_m", "smoothing length h (m)"),
        ("dx_m", "particle spacing Δx (m)"),
        ("k_peak", "k of the peak, P/(ρv²)"),
        ("k_mean_pressure", "k of the mean pressure, (F/h)/(ρv²)"),
        (
            "k_dynamic",
            "k of the dynamic part, (P − ρ g h cos θ)/(ρv²)",
        ),
        ("k_momentum_balance", "momentum balance 1 + 1/(2 Fr²)"),
        ("rho_v2_pa", "ρv² (Pa)"),
        ("approach_froude", "approach Froude number"),
        ("k", "k"),
        ("epsg", "EPSG code"),
        ("sha256", "SHA-256"),
        ("scenario_sha256", "SHA-256 of the resolved scenario"),
        ("peak_solver_bytes", "peak solver memory (bytes)"),
        ("bytes_per_particle", "bytes per particle"),
        (
            "mass_over_crest_fraction",
            "mass over the crest (fraction of the mass)",
        ),
    ];
    if let Some((_, l)) = NAMED.iter().find(|(k, _)| *k == key) {
        return (*l).to_string();
    }
    // Longest suffix first.
    const UNITS: &[(&str, &str)] = &[
        ("_kg_per_s_m", "kg/(s·m)"),
        ("_n_s_per_m", "N·s/m"),
        ("_kg_per_m", "kg/m"),
        ("_n_per_m", "N/m"),
        ("_kg_m3", "kg/m³"),
        ("_pa_s", "Pa·s"),
        ("_m_s", "m/s"),
        ("_kpa", "kPa"),
        ("_deg", "°"),
        ("_m2", "m²"),
        ("_m3", "m³"),
        ("_pa", "Pa"),
        ("_kg", "kg"),
        ("_s", "s"),
        ("_m", "m"),
    ];
    for (suffix, unit) in UNITS {
        if let Some(stem) = key.strip_suffix(suffix)
            && !stem.is_empty()
        {
            return format!("{} ({unit})", stem.replace('_', " "));
        }
    }
    key.replace('_', " ")
}

/// A number in engineering form: whole numbers as they are; others to four significant
/// figures, trailing zeros dropped, in scientific notation below 10⁻³ and from 10⁶ (so that
/// 3.75 × 10⁻⁵ does not print as 0.0000, nor 3.82 as 3.8200000000000003); "–" where not
/// finite.
pub(crate) fn num(x: Real) -> String {
    if !x.is_finite() {
        return "–".into();
    }
    if x.fract() == 0.0 && x.abs() < 1e15 {
        return format!("{x}");
    }
    let trim = |t: String| {
        if t.contains('.') {
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            t
        }
    };
    let magnitude = x.abs();
    if (1e-3..1e6).contains(&magnitude) {
        let decimals = (3 - magnitude.log10().floor() as i32).max(0) as usize;
        trim(format!("{x:.decimals$}"))
    } else {
        let t = format!("{x:.3e}");
        match t.split_once('e') {
            Some((mantissa, exponent)) => format!("{}e{exponent}", trim(mantissa.to_string())),
            None => t,
        }
    }
}

/// A scenario value as TOML text with its reals in engineering form (`num`): the report
/// shows 1.732, the resolved scenario beside it keeps every digit.
fn toml_text(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(x) => num(*x),
        toml::Value::Array(a) => {
            let items: Vec<String> = a.iter().map(toml_text).collect();
            format!("[{}]", items.join(", "))
        }
        toml::Value::Table(t) => {
            let items: Vec<String> = t
                .iter()
                .map(|(k, v)| format!("{k} = {}", toml_text(v)))
                .collect();
            format!("{{ {} }}", items.join(", "))
        }
        other => other.to_string(),
    }
}

/// Text escaped for HTML.
pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A plot as a figure, its PNG inlined.
pub(crate) fn figure(stem: &str, caption: &str, png: &[u8]) -> String {
    format!(
        "<figure id=\"plot-{stem}\"><img alt=\"{}\" width=\"{}\" height=\"{}\" src=\"data:image/png;base64,{}\"><figcaption>{} (<code>plots/{stem}.png</code>, <code>plots/{stem}.svg</code>)</figcaption></figure>",
        esc(caption),
        crate::output::plot::WIDTH,
        crate::output::plot::HEIGHT,
        base64(png),
        esc(caption)
    )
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

#[cfg(test)]
mod tests {
    #[test]
    fn numbers_are_in_engineering_form() {
        for (x, shown) in [
            (3.75e-5, "3.75e-5"),
            (3.8200000000000003, "3.82"),
            (0.31, "0.31"),
            (1.617283950617284, "1.617"),
            (142.2, "142.2"),
            (20_073.17, "20073"),
            (-0.0015, "-0.0015"),
            (2.5e7 + 0.5, "2.5e7"),
            (12345.0, "12345"),
            (f64::NAN, "–"),
        ] {
            assert_eq!(super::num(x), shown, "{x}");
        }
    }

    #[test]
    fn scenario_values_show_their_reals_in_engineering_form() {
        let v: toml::Value = toml::from_str(
            "points = [[0.0, 0.9999999999999999], [1.7320508075688774, 0.0]]\nbed = { kind = \"coulomb\", angle = 27.0, n = 3 }",
        )
        .unwrap();
        assert_eq!(super::toml_text(&v["points"]), "[[0, 1], [1.732, 0]]");
        assert_eq!(
            super::toml_text(&v["bed"]),
            "{ angle = 27, kind = \"coulomb\", n = 3 }"
        );
    }

    #[test]
    fn field_names_read_as_words_with_their_units() {
        for (key, shown) in [
            ("peak_normal_force_n_per_m", "peak normal force (N/m)"),
            ("approach_velocity_m_s", "approach velocity (m/s)"),
            ("impulse_n_s_per_m", "impulse (N·s/m)"),
            ("particle_steps_per_s", "particle-steps per second"),
            ("travel_angle_deg", "travel angle (°)"),
            ("loaded_samples", "loaded samples"),
            ("h_m", "smoothing length h (m)"),
        ] {
            assert_eq!(super::label(key), shown);
        }
    }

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

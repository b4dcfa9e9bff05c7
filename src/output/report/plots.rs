//! The report's plots, each from the files of the run directory.

use std::path::Path;

use super::snapshots::{chosen, read_snapshot, snapshot_list, wall_lines};
use super::{ReportError, Table};
use crate::math::Real;
use crate::output::plot::{Chart, Series, Style};
use crate::output::summary::StructureSummary;

/// One plot: the stem of its files in `plots/`, its caption in the report, the chart.
pub(super) struct Plot {
    pub stem: String,
    pub caption: String,
    pub chart: Chart,
}

impl Plot {
    pub(super) fn new(stem: impl Into<String>, caption: impl Into<String>, chart: Chart) -> Self {
        Self {
            stem: stem.into(),
            caption: caption.into(),
            chart,
        }
    }
}

/// The tables of a run the plots are drawn from; `None` for a file the run did not write.
pub(super) struct Tables {
    pub series: Table,
    pub loads: Option<Table>,
    pub probes: Option<Table>,
    pub dead: Option<Table>,
    pub profiles: Option<Table>,
    pub envelopes: Option<Table>,
    pub face: Option<Table>,
    pub crest: Option<Table>,
}

impl Tables {
    /// Reads them from `dir`.
    pub fn read(dir: &Path) -> Result<Self, ReportError> {
        let read = |name: &str| Table::read(&dir.join(name));
        Ok(Self {
            series: read("timeseries.csv")?.unwrap_or_default(),
            loads: read("structures.csv")?,
            probes: read("probes.csv")?,
            dead: read("dead_zones.csv")?,
            profiles: read("velocity_profiles.csv")?,
            envelopes: read("envelopes.csv")?,
            face: read("face_pressure.csv")?,
            crest: read("crest.csv")?,
        })
    }
}

/// Every plot of the run in `dir`, in the report's order.
pub(super) fn plots(
    dir: &Path,
    resolved: &Path,
    tables: &Tables,
    structures: &[StructureSummary],
) -> Result<Vec<Plot>, ReportError> {
    let mut plots = flow_plots(dir, resolved)?;
    let mut c = Chart::new("Front over time", "time t (s)", "front chainage s (m)");
    c.series.push(Series::line(
        "front",
        tables.series.pairs("t_s", "front_s_m"),
    ));
    plots.push(Plot::new("front", "Front position over time", c));
    if let Some(loads) = &tables.loads {
        plots.extend(load_plots(loads, structures));
    }
    if let Some(face) = &tables.face {
        plots.push(face_plot(face, structures));
    }
    if let Some(crest) = &tables.crest {
        plots.extend(crest_plots(crest, structures));
    }
    if let Some(dead) = &tables.dead {
        plots.push(dead_zone_plot(dead, structures));
    }
    if let Some(profiles) = &tables.profiles {
        plots.push(profile_plot(profiles));
    }
    if let Some(env) = &tables.envelopes {
        plots.extend(envelope_plots(env));
    }
    Ok(plots)
}

/// The structures of the scenario (not the end walls): those with an assessment.
fn assessed(structures: &[StructureSummary]) -> impl Iterator<Item = &StructureSummary> {
    structures.iter().filter(|s| s.assessment.is_some())
}

/// The flow on the profile at chosen snapshot times.
fn flow_plots(dir: &Path, resolved: &Path) -> Result<Vec<Plot>, ReportError> {
    let walls = wall_lines(resolved);
    let snapshots = snapshot_list(dir)?;
    let mut plots = Vec::new();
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
        let caption = format!("The flow at t = {t:.3} s");
        plots.push(Plot::new(format!("profile_{}", k + 1), caption, c));
    }
    Ok(plots)
}

/// The largest face pressure (with k = 1 and k = 4 of each structure's approaching flow) and
/// the normal force on each wall over time.
fn load_plots(loads: &Table, structures: &[StructureSummary]) -> [Plot; 2] {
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
    for s in structures {
        if let Some(rv2) = s
            .assessment
            .as_ref()
            .map(|a| a.rho_v2_pa)
            .filter(|v| v.is_finite())
        {
            let name = &s.name;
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
    [
        Plot::new(
            "structure_pressure",
            "Maximum pressure on each structure's face against time (the paper's Fig. 7)",
            p,
        ),
        Plot::new(
            "structure_force",
            "Normal force on each structure against time",
            f,
        ),
    ]
}

/// The pressure over each structure's face at the time of its peak normal force.
fn face_plot(face: &Table, structures: &[StructureSummary]) -> Plot {
    let mut c = Chart::new(
        "Pressure over the face's height at the peak normal force",
        "pressure (Pa)",
        "distance along the face from its foot (m)",
    );
    let (t, st) = (face.numbers("t_s"), face.column("structure"));
    let (z, p) = (face.numbers("along_face_m"), face.numbers("pressure_Pa"));
    for s in assessed(structures) {
        let name = s.name.as_str();
        let peak = s.peak_time_s;
        // A time written as `null` (not finite) matches no row: no series for it.
        if !peak.is_finite() {
            continue;
        }
        let pts: Vec<(Real, Real)> = (0..face.rows.len())
            .filter(|&k| st.is_some_and(|c| face.rows[k][c] == name) && (t[k] - peak).abs() < 1e-9)
            .map(|k| (p[k], z[k]))
            .collect();
        c.series
            .push(Series::line(format!("{name} at t = {peak} s"), pts));
    }
    Plot::new(
        "structure_pressure_profile",
        "Pressure distribution over each structure's face at its peak normal force",
        c,
    )
}

/// Each structure's run-up against its height, and the mass past its crest, over time.
fn crest_plots(crest: &Table, structures: &[StructureSummary]) -> [Plot; 2] {
    let mut r = Chart::new(
        "Run-up at each structure over time",
        "time t (s)",
        "run-up above the foot of the face (m)",
    );
    let mut m = Chart::new(
        "Mass past each structure's crest over time",
        "time t (s)",
        "mass past the crest (kg per m of width)",
    );
    let times = crest.numbers("t_s");
    let (t0, t1) = (
        times.first().copied().unwrap_or(0.0),
        times.last().copied().unwrap_or(1.0),
    );
    for (k, name) in owner_names(crest).iter().enumerate() {
        let w = k + 1;
        r.series.push(Series::line(
            name.clone(),
            crest.pairs("t_s", &format!("w{w}_run_up_m")),
        ));
        m.series.push(Series::line(
            name.clone(),
            crest.pairs("t_s", &format!("w{w}_mass_beyond_crest_kg_per_m")),
        ));
        let height = structures
            .iter()
            .find(|s| s.name == *name)
            .and_then(|s| s.assessment.as_ref())
            .map(|a| a.height_m);
        if let Some(h) = height {
            r.series.push(Series::dashed(
                format!("{name}: crest, {h} m"),
                vec![(t0, h), (t1, h)],
            ));
        }
    }
    [
        Plot::new(
            "crest_run_up",
            "Run-up at each structure against time, its crest dashed (crest.csv)",
            r,
        ),
        Plot::new(
            "crest_mass",
            "Mass past each structure's crest against time (crest.csv)",
            m,
        ),
    ]
}

/// Each structure's dead-zone length over time.
fn dead_zone_plot(dead: &Table, structures: &[StructureSummary]) -> Plot {
    let mut c = Chart::new(
        "Dead-zone length over time",
        "time t (s)",
        "dead-zone length L along the bed (m)",
    );
    for (k, s) in assessed(structures).enumerate() {
        c.series.push(Series::line(
            s.name.clone(),
            dead.pairs("t_s", &format!("w{}_length_m", k + 1)),
        ));
    }
    Plot::new("dead_zone_length", "Dead-zone length against time", c)
}

/// The velocity profiles at the stations, one line per station and time or window.
fn profile_plot(profiles: &Table) -> Plot {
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
    Plot::new(
        "velocity_profiles",
        "Velocity profiles at the stations (the paper's Fig. 6)",
        c,
    )
}

/// The largest speed and flow depth along the path.
pub(super) fn envelope_plots(env: &Table) -> Vec<Plot> {
    let mut v = Chart::new(
        "Largest speed along the path",
        "chainage s (m)",
        "largest speed (m/s)",
    );
    v.series.push(Series::line(
        "largest particle speed",
        env.pairs("s_m", "max_speed_m_s"),
    ));
    let mean = env.pairs("s_m", "max_mean_speed_m_s");
    // A run directory written before the depth-averaged speed was measured has no column.
    if !mean.is_empty() {
        v.series
            .push(Series::dashed("largest depth-averaged speed", mean));
    }
    let pressure = env.pairs("s_m", "max_pressure_kpa");
    let mut d = Chart::new(
        "Largest flow depth along the path",
        "chainage s (m)",
        "largest flow depth normal to the bed (m)",
    );
    d.series
        .push(Series::line("max depth", env.pairs("s_m", "max_depth_m")));
    let mut plots = vec![
        Plot::new("envelope_speed", "Envelope of the largest speed", v),
        Plot::new("envelope_depth", "Envelope of the largest flow depth", d),
    ];
    if !pressure.is_empty() {
        let mut p = Chart::new(
            "Largest impact pressure along the path",
            "chainage s (m)",
            "largest ρ ū² (kPa)",
        );
        p.series.push(Series::line("ρ ū²", pressure));
        plots.push(Plot::new(
            "envelope_pressure",
            "Envelope of the impact pressure ρ ū² (ū the depth-averaged speed, ρ the material's density)",
            p,
        ));
    }
    plots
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

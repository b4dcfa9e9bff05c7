//! The slice fed by a hydrograph: a time-varying depth and speed at the inlet, from a CSV, and
//! a depth-averaged run's `hydrographs.csv` read as one.

mod common;

use std::path::Path;

use talus::run::{RunOptions, run_scene};
use talus::scenario::{Scenario, Scene};

/// A 0.8 m channel on 5°, water fed by `csv` at the top.
fn channel(csv: &str, station: Option<&str>) -> String {
    let station = station.map_or(String::new(), |s| format!("station = {s:?}\n"));
    format!(
        r#"
title = "a hydrograph fed channel"
[terrain]
points = [[0.0, 0.07], [0.8, 0.0]]
[material]
density = 1000.0
rheology = {{ kind = "newtonian" }}
[numerics]
dx = 0.005
sound_speed = 20.0
[inflow]
hydrograph = {csv:?}
{station}
[end]
time = 1.2
[output]
interval = 0.02
snapshot_every = 0
"#
    )
}

/// A triangle: depth 0 → 3 cm → 0 over 1 s at 1 m/s.
const TRIANGLE: &str = "# a triangle\nt_s,depth_m,speed_m_s\n0,0,1\n0.5,0.03,1\n1.0,0,1\n";

/// ∫₀ᵗ h u dt of `TRIANGLE`, and the part of it carried while h < half a particle row.
fn triangle_volume(t: f64, dx: f64) -> (f64, f64) {
    let q = |s: f64| 0.06 * if s < 0.5 { s } else { 1.0 - s };
    let (n, mut v, mut thin) = (100_000, 0.0, 0.0);
    let ds = t.min(1.0) / n as f64;
    for k in 0..n {
        let s = (k as f64 + 0.5) * ds;
        v += q(s) * ds;
        if q(s) < 0.5 * dx {
            thin += q(s) * ds;
        }
    }
    (v, thin)
}

fn run(dir: &Path, text: &str) -> talus::run::RunOutcome {
    let path = dir.join("scene.toml");
    std::fs::write(&path, text).unwrap();
    let scenario = Scenario::load(&path).unwrap();
    let scene = Scene::build(scenario, &path).unwrap();
    let options = RunOptions {
        out_dir: dir.join("out"),
        threads: 2,
        force: false,
        interrupt: None,
        checkpoint_every: None,
    };
    run_scene(scene, &options, &mut |_, _| {}).unwrap()
}

#[test]
fn the_inlet_feeds_the_hydrographs_volume_as_it_comes() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.csv"), TRIANGLE).unwrap();
    let out = run(dir.path(), &channel("in.csv", None));
    assert!(out.failure.is_none(), "{:?}", out.failure);
    let (rho, dx) = (1000.0, 0.005);
    // The inlet places whole columns of at most 6 rows (3 cm at 5 mm), each once the newest
    // has moved a spacing: what it placed by any time is the hydrograph's mass to within one
    // column, less what came while the depth was under half a row (no row carries it).
    let column = 6.0 * rho * dx * dx;
    let series =
        std::fs::read_to_string(dir.path().join("out/timeseries.csv")).expect("timeseries");
    let rows = common::data_rows(&series);
    let head: Vec<&str> = series
        .lines()
        .find(|l| l.starts_with("t_s"))
        .unwrap()
        .split(',')
        .collect();
    let kt = head.iter().position(|h| *h == "t_s").unwrap();
    let km = head
        .iter()
        .position(|h| *h == "injected_mass_kg_per_m")
        .unwrap();
    let mut checked = 0;
    for r in &rows {
        let (v, thin) = triangle_volume(r[kt], dx);
        let placed = r[km];
        // The buffer filled at t = 0 is empty: the depth is 0 then.
        assert!(
            placed <= rho * v + column + 1e-9 && placed >= rho * (v - thin) - column - 1e-9,
            "t = {} s: placed {placed} kg/m, hydrograph {} kg/m",
            r[kt],
            rho * v
        );
        checked += 1;
    }
    assert!(checked > 50);
    let derived = out.summary.derived.inflow.as_ref().unwrap();
    let h = derived
        .hydrograph
        .as_ref()
        .expect("the hydrograph's figures");
    assert!((h.peak_depth_m - 0.03).abs() < 1e-12);
    assert!((h.volume_m3_per_m - triangle_volume(1.0, dx).0).abs() < 1e-6);
}

#[test]
fn a_depth_averaged_runs_hydrographs_feed_the_slice() {
    let dir = tempfile::tempdir().unwrap();
    // The file a depth-averaged run writes, with two stations; the slice takes one.
    let text = "# talus hydrographs\nstation,s_m,t_s,depth_m,speed_m_s,discharge_m2_s,mass_flux_kg_per_m_s,pressure_kpa\n\
        up,10,0,0,0,0,0,0\nfoot,20,0,0,0,0,0,0\n\
        up,10,0.5,0.03,1,0.03,30,1\nfoot,20,0.5,0,0,0,0,0\n\
        up,10,1,0,1,0,0,0\nfoot,20,1,0.01,1,0.01,10,1\n";
    std::fs::write(dir.path().join("hydrographs.csv"), text).unwrap();
    let out = run(dir.path(), &channel("hydrographs.csv", Some("up")));
    let h = out.summary.derived.inflow.as_ref().unwrap();
    let h = h.hydrograph.as_ref().unwrap();
    assert_eq!(h.samples, 3);
    assert!((h.peak_depth_m - 0.03).abs() < 1e-12);
    // A station the file does not hold, and a file without the columns, are named.
    for (csv, station, says) in [
        ("hydrographs.csv", Some("nowhere"), "station `nowhere`"),
        ("bad.csv", None, "depth_m"),
    ] {
        std::fs::write(dir.path().join("bad.csv"), "t_s,h\n0,1\n1,2\n").unwrap();
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, channel(csv, station)).unwrap();
        let scenario = Scenario::load(&path).unwrap();
        let e = Scene::build(scenario, &path).unwrap_err().to_string();
        assert!(e.contains(says), "{e}");
    }
}

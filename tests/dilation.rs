//! The dilation guard: a granular block released down a 35° slope onto a flat runout and a
//! wall (the Froude-similarity scene of `tests/similarity.rs` at L = 1 m, the scene's caps).
//! Without tension in the equation of state its interior opens up to fills of 0.3–0.6 as it
//! shears, and the guard stops the run, naming when and where; with tension it stays dense and
//! the guard says nothing.

mod common;

use common::{data_rows, talus, write};

const SCENE: &str = r#"
[terrain]
points = [[0.0, 2.800830152838839], [4.0, 0.0], [10.0, 0.0]]
[material]
density = 1500.0
rheology = { kind = "mohr_coulomb", friction_angle = 27.0, caps = "scene" }
[bed]
friction = { kind = "coulomb", angle = 27.0 }
[numerics]
dx = 0.03333333333333333
sound_speed = 50.0
viscous_step = "cap_viscosity"
[[release]]
s_start = 0.5
s_end = 2.0
thickness = 0.3
[[structure]]
name = "wall"
s = 5.883098355045824
height = 0.6
probe_distance = 0.5
[output]
interval = 0.05
[end]
time = 2.5
"#;

/// The index of column `name` of a talus table's header line.
fn column(text: &str, name: &str) -> usize {
    let head = text.lines().find(|l| !l.starts_with('#')).unwrap();
    head.split(',').position(|h| h == name).unwrap()
}

#[test]
fn without_tension_the_dilation_guard_stops_the_run_naming_when_and_where() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!("{SCENE}[guards]\ndilation = \"stop\"\n");
    write(dir.path(), "open.toml", &text);
    let out = talus(
        &["run", "open.toml", "-o", "open", "--no-report"],
        dir.path(),
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    // A stop with a diagnosis exits 1 and keeps what it wrote.
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("dilation guard"), "{stderr}");
    let summary = std::fs::read_to_string(dir.path().join("open/summary.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&summary).unwrap();
    assert_eq!(json["status"], "failed");
    let reason = json["stop_reason"].as_str().unwrap();
    assert!(
        reason.contains("guards.min_fill = 0.8") && reason.contains("between s = "),
        "{reason}"
    );
    // The rows up to the stop are kept; the last one is dilated beyond the admitted quarter.
    let series = std::fs::read_to_string(dir.path().join("open/timeseries.csv")).unwrap();
    let rows = data_rows(&series);
    let (t, dilated) = (column(&series, "t_s"), column(&series, "dilated_fraction"));
    let last = rows.last().unwrap();
    assert!(last[dilated] > 0.25, "{last:?}");
    assert!(last[t] < 2.5, "the run went to its end: {last:?}");
    // Every row before it was within the guard's bound.
    assert!(rows[..rows.len() - 1].iter().all(|r| r[dilated] <= 0.25));
}

#[test]
fn with_tension_the_material_stays_dense_and_the_guard_says_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let text = SCENE.replace(
        "viscous_step = \"cap_viscosity\"",
        "viscous_step = \"cap_viscosity\"\ntension = true",
    );
    write(dir.path(), "dense.toml", &text);
    let out = talus(
        &["run", "dense.toml", "-o", "dense", "--no-report"],
        dir.path(),
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(!stderr.contains("dilated"), "{stderr}");
    let summary = std::fs::read_to_string(dir.path().join("dense/summary.json")).unwrap();
    assert!(!summary.contains("\"dilation\""), "{summary}");
    let series = std::fs::read_to_string(dir.path().join("dense/timeseries.csv")).unwrap();
    let fill = column(&series, "interior_fill");
    // Measured here: the interior's median fill stays within 0.97–1.01 through the slide, the
    // impact and the deposit; without tension it falls to 0.58 by 2.1 s. 0.95 tells them apart
    // with room for the flow's own few per cent (a dense granular flow dilates by about that,
    // GDR MiDi 2004).
    for r in data_rows(&series) {
        assert!(r[fill] > 0.95, "{r:?}");
    }
}

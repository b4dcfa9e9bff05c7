//! `talus compare`: two runs of the tiny scene and an along-path table of another tool, side by
//! side; bad along-path tables are input errors naming the file and line.

mod common;

use std::path::Path;

use common::{talus, talus_ok};

/// The rows of `compare.csv` as (label, cells).
fn rows(dir: &Path) -> Vec<(String, Vec<f64>)> {
    common::data_rows_mixed(&std::fs::read_to_string(dir.join("compare.csv")).unwrap())
        .into_iter()
        .map(|r| {
            let cells = r[1..]
                .iter()
                .map(|c| c.parse().unwrap_or(f64::NAN))
                .collect();
            (r[0].clone(), cells)
        })
        .collect()
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn two_runs_and_a_table_of_another_tool_are_tabulated_against_the_first() {
    let dir = tempfile::tempdir().unwrap();
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/tiny.toml");
    let scene = scene.to_str().unwrap();
    // The tiny block as shipped, and on a bed of less friction: it runs farther.
    talus_ok(&["run", scene, "-o", "a", "--no-report"], dir.path());
    talus_ok(
        &[
            "run",
            scene,
            "-o",
            "b",
            "--no-report",
            "--set",
            "bed.friction={ kind = \"coulomb\", angle = 10.0 }",
            "--set",
            "end.time=0.1",
        ],
        dir.path(),
    );
    // Another tool's along-path table: material down to s = 0.55 m.
    common::write(
        dir.path(),
        "other.csv",
        "# another tool\ns_m,max_depth_m,max_pressure_kpa\n0.1,0.04,0.2\n0.3,0.03,0.1\n0.55,0.01,0.0\n0.6,0.0,0.0\n",
    );
    talus_ok(
        &[
            "compare",
            "a",
            "b",
            "--along-path",
            "other=other.csv",
            "-o",
            "cmp",
        ],
        dir.path(),
    );
    let out = dir.path().join("cmp");
    let rows = rows(&out);
    assert_eq!(
        rows.iter().map(|r| r.0.as_str()).collect::<Vec<_>>(),
        ["a", "b", "other"]
    );
    let (a, b) = (
        summary(&dir.path().join("a")),
        summary(&dir.path().join("b")),
    );
    let runout = |s: &serde_json::Value| s["runout"]["runout_s_m"].as_f64().unwrap();
    let alpha = |s: &serde_json::Value| s["runout"]["travel_angle_deg"].as_f64().unwrap();
    // Columns: runout, α, speed, force, design pressure, k, Δrunout, Δα, Δforce, Δk.
    assert_eq!(rows[0].1[0], runout(&a));
    assert_eq!(rows[1].1[0], runout(&b));
    assert_eq!(rows[0].1[6], 0.0);
    assert_eq!(rows[1].1[6], runout(&b) - runout(&a));
    assert_eq!(rows[1].1[7], alpha(&b) - alpha(&a));
    assert!(runout(&b) > runout(&a), "less friction, longer run");
    // The table's runout is where its depth last exceeds 0; it has no α.
    assert_eq!(rows[2].1[0], 0.55);
    assert_eq!(rows[2].1[6], 0.55 - runout(&a));
    assert!(rows[2].1[1].is_nan());
    for stem in [
        "fronts",
        "envelope_pressure",
        "envelope_depth",
        "envelope_speed",
        "loads",
    ] {
        for ext in ["png", "svg"] {
            let f = out.join(format!("{stem}.{ext}"));
            assert!(f.exists(), "{} is missing", f.display());
        }
    }
    let html = std::fs::read_to_string(out.join("compare.html")).unwrap();
    assert!(html.contains("<td>other</td>") && html.contains("Δ runout (m)"));
    assert_eq!(html.matches("<img").count(), 5);
}

#[test]
fn a_bad_along_path_table_is_an_input_error_naming_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/tiny.toml");
    talus_ok(
        &["run", scene.to_str().unwrap(), "-o", "a", "--no-report"],
        dir.path(),
    );
    for (text, expected) in [
        (
            "# x\nchainage,max_depth_m\n0.1,0.2\n",
            "bad.csv, line 2: expected a column `s_m`",
        ),
        (
            "s_m,elevation\n0.1,0.2\n",
            "bad.csv, line 1: expected at least one of the columns max_pressure_kpa",
        ),
        (
            "s_m,max_depth_m\n0.1,0.2\n0.2,deep\n",
            "bad.csv, line 3: column `max_depth_m`: expected a number, got \"deep\"",
        ),
        (
            "s_m,max_depth_m\n0.1,0.2,0.3\n",
            "bad.csv, line 2: 3 cells where the header names 2 columns",
        ),
    ] {
        common::write(dir.path(), "bad.csv", text);
        let out = talus(
            &["compare", "a", "--along-path", "x=bad.csv", "-o", "cmp"],
            dir.path(),
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(expected), "{stderr}");
    }
    let out = talus(&["compare", "a", "-o", "cmp"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("at least two"));
}

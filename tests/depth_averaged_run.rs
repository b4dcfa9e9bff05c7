//! `talus run` of a depth-averaged scenario: the model chosen by `model`, the run directory in
//! the slice's layout with the model's own tables, answers that agree with those tables, the
//! same files at any number of threads, and every input the model has no form for refused.

mod common;

use std::path::Path;

use common::{talus, write};
use talus::output::depth_averaged::DepthAveragedSummary;
use talus::run::{Prepared, RunOptions, prepare_model, run_depth_averaged};

/// A 26.6° slope 600 m long onto a flat runout, a 100 m release 2 m deep on a Coulomb bed of
/// 20°, two stations: about 100 particles, a second of wall time.
const SLOPE: &str = r#"
title = "slope onto a flat"
[terrain]
points = [[0.0, 300.0], [600.0, 0.0], [1400.0, 0.0]]
[material]
density = 300.0
[bed]
friction = { kind = "coulomb", angle = 20.0 }
[depth_averaged]
dx = 1.0
[[release]]
s_start = 20.0
s_end = 120.0
thickness = 2.0
[[station]]
name = "upper"
s = 300.0
[[station]]
name = "foot"
s = 620.0
[end]
time = 200.0
rest_speed = 0.01
[output]
interval = 0.5
snapshot_every = 20
"#;

fn run_in(dir: &Path, text: &str, threads: usize) -> DepthAveragedSummary {
    let file = write(dir, "scene.toml", text);
    let Prepared::DepthAveraged(scene) = prepare_model(&file, &[]).unwrap() else {
        panic!("the scene runs the depth-averaged model");
    };
    let options = RunOptions {
        out_dir: dir.join("out"),
        threads,
        force: false,
        interrupt: None,
        checkpoint_every: None,
    };
    run_depth_averaged(*scene, &options, &mut |_, _| {})
        .unwrap()
        .summary
}

/// The numeric cells of column `name` of a talus CSV table (`#` lines skipped); an empty cell
/// reads as NaN.
fn column(text: &str, name: &str) -> Vec<f64> {
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = head.iter().position(|h| *h == name).unwrap();
    lines
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap_or(f64::NAN))
        .collect()
}

#[test]
fn a_depth_averaged_run_writes_its_tables_and_its_answers_agree_with_them() {
    let dir = tempfile::tempdir().unwrap();
    let s = run_in(dir.path(), SLOPE, 2);
    let out = dir.path().join("out");
    assert_eq!(s.model, "depth_averaged");
    assert!(s.stop_reason.starts_with("at rest"), "{}", s.stop_reason);
    // Nothing enters or leaves: the mass is each particle's own, summed (round-off only).
    assert!(
        s.mass_balance.relative_error.abs() < 1e-12,
        "{:?}",
        s.mass_balance
    );
    let series = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let fronts = column(&series, "front_s_m");
    let farthest = fronts.iter().copied().fold(f64::NAN, f64::max);
    assert_eq!(s.runout.runout_s_m, farthest, "runout = the farthest front");
    // A Coulomb mass with tan δ = 0.364 < tan 26.6° = 0.5 leaves the slope and stops on the
    // flat, where its friction is the only force along the bed.
    assert!(s.runout.runout_s_m > 600.0 && s.runout.runout_s_m < 1400.0);
    // The stations: the upper one is reached first, and its peaks are its table's largest.
    let hydro = std::fs::read_to_string(out.join("hydrographs.csv")).unwrap();
    let depth = column(&hydro, "depth_m");
    let speed = column(&hydro, "speed_m_s");
    let (upper, foot) = (&s.stations[0], &s.stations[1]);
    assert!(
        upper.arrival_time_s < foot.arrival_time_s,
        "{upper:?} {foot:?}"
    );
    let upper_depth = depth.iter().step_by(2).copied().fold(0.0, f64::max);
    let foot_speed = speed.iter().skip(1).step_by(2).copied().fold(0.0, f64::max);
    assert_eq!(upper.peak_depth_m, upper_depth);
    assert_eq!(foot.peak_speed_m_s, foot_speed);
    // The released mass passes the upper station: its peak discharge is positive.
    assert!(upper.peak_discharge_m2_s > 0.0);
    // The envelopes: nothing deeper than the front depth beyond the front's reach, and the
    // 1 kPa pressure runout within a kernel support (2ℓ ≤ 2 × 50 × 1.5 Δx) of the runout.
    let env = std::fs::read_to_string(out.join("envelopes.csv")).unwrap();
    let env_s = column(&env, "s_m");
    let env_h = column(&env, "max_depth_m");
    let reach = 2.0 * 50.0 * 1.5 * 1.0;
    for (x, h) in env_s.iter().zip(&env_h) {
        if *x > s.runout.runout_s_m + reach {
            assert_eq!(*h, 0.0, "depth {h} m at s = {x} m beyond the runout");
        }
    }
    let p1 = s.runout.pressure_runouts[0].runout_s_m;
    assert!(p1 <= s.runout.runout_s_m + reach, "{p1}");
    // Snapshots, and the report from the files alone.
    assert!(out.join("snapshots/column_00000.csv").exists());
    talus::output::report::write(&out).unwrap();
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("depth-averaged model") && html.contains("Station upper"));
}

#[test]
fn a_depth_averaged_run_writes_the_same_files_at_one_and_two_threads() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    run_in(a.path(), SLOPE, 1);
    run_in(b.path(), SLOPE, 2);
    for file in ["timeseries.csv", "hydrographs.csv", "envelopes.csv"] {
        let read = |d: &Path| std::fs::read(d.join("out").join(file)).unwrap();
        assert!(read(a.path()) == read(b.path()), "{file} differs");
    }
}

/// A channel of 40 m, narrowing to 20 m on the runout, with Savage and Hutter's earth
/// pressure and a cohesion: the masses are over the width, the depths are not, and the
/// summary says both.
#[test]
fn a_run_in_a_channel_with_savage_hutter_pressure_and_cohesion_keeps_its_mass_over_the_width() {
    let dir = tempfile::tempdir().unwrap();
    let text = SLOPE.replace(
        "dx = 1.0",
        "dx = 1.0\nwidth = [[0.0, 40.0], [600.0, 40.0], [800.0, 20.0]]\ninternal_friction_angle = 30.0\ncohesion = 50.0",
    );
    let s = run_in(dir.path(), &text, 2);
    // 100 m of chainage on the 1:2 slope is 100 √1.25 m of bed, 2 m deep, 40 m wide, at
    // 300 kg/m³.
    let released = 100.0 * 1.25f64.sqrt() * 2.0 * 40.0 * 300.0;
    let initial = s.mass_balance.initial_kg_per_m;
    assert!((initial / released - 1.0).abs() < 1e-9, "{initial}");
    assert!(s.mass_balance.relative_error.abs() < 1e-12);
    let json = std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap();
    assert!(json.contains("masses are over the width"), "{json}");
    assert!(
        json.contains("k_act = 0.") && json.contains("k_pass = "),
        "{json}"
    );
    // The depth at the upper station is the flow's, not the mass per metre: a 2 m release
    // thins as it spreads, so it passes shallower than 2 m.
    let upper = &s.stations[0];
    assert!(
        upper.peak_depth_m > 0.1 && upper.peak_depth_m < 2.0,
        "{upper:?}"
    );
}

/// Savage and Hutter's k on the slope onto a flat: the deposit comes to rest, because a
/// particle keeps its active or passive state while its stretching is within the threshold;
/// with a threshold of nothing it flips on the deposit's noise and is still moving at 200 s.
#[test]
fn a_savage_hutter_deposit_comes_to_rest_only_with_its_stretching_threshold() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let sh = SLOPE.replace("dx = 1.0", "dx = 1.0\ninternal_friction_angle = 30.0");
    let s = run_in(a.path(), &sh, 2);
    assert!(s.stop_reason.starts_with("at rest"), "{}", s.stop_reason);
    let none = sh.replace(
        "internal_friction_angle = 30.0",
        "internal_friction_angle = 30.0\nstretching_threshold = 1e-9",
    );
    let s = run_in(b.path(), &none, 2);
    assert!(s.stop_reason.starts_with("end time"), "{}", s.stop_reason);
}

#[test]
fn talus_run_picks_the_model_the_scenario_configures() {
    let dir = tempfile::tempdir().unwrap();
    // Both tables and no structure: the cheaper model answers runout.
    let both = SLOPE.replace(
        "[depth_averaged]",
        "[numerics]\ndx = 1.0\nsound_speed = 400.0\n[depth_averaged]",
    );
    write(dir.path(), "both.toml", &both);
    let out = talus(
        &["run", "both.toml", "-o", "both", "--no-report"],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary = std::fs::read_to_string(dir.path().join("both/summary.json")).unwrap();
    assert!(summary.contains("\"model\": \"depth_averaged\""));
}

#[test]
fn what_the_depth_averaged_model_has_no_form_for_is_refused_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let cases: Vec<(String, &str)> = vec![
        (
            SLOPE.replace("[end]", "[[structure]]\ns = 800.0\nheight = 5.0\n[end]"),
            "structure",
        ),
        (
            SLOPE.replace("s = 620.0", "s = 620.0\ntimes = [10.0]"),
            "station[2].times",
        ),
        (
            SLOPE.replace(
                r#"{ kind = "coulomb", angle = 20.0 }"#,
                r#"{ kind = "no_slip" }"#,
            ),
            "no_slip",
        ),
        (
            SLOPE.replace(
                "[end]",
                "[inflow]\nmass_rate = 100.0\nthickness = 1.0\n[end]",
            ),
            "inflow",
        ),
        (
            SLOPE.replace("title =", "model = \"slice\"\ntitle ="),
            "[numerics]",
        ),
        (
            SLOPE.replace("[depth_averaged]\ndx = 1.0", ""),
            "[depth_averaged]",
        ),
        (SLOPE.replace("dx = 1.0", "dx = 20.0"), "release[1]"),
        (SLOPE.replace("dx = 1.0", "dx = 1e-9"), "depth_averaged.dx"),
        (SLOPE.replace("s = 620.0", "s = 2000.0"), "station[2].s"),
        (
            SLOPE.replace("[end]", "[measure]\nrest_speed = 0.1\n[end]"),
            "measure.rest_speed",
        ),
        (
            SLOPE.replace("dx = 1.0", "dx = 1.0\ncourant = 2.0"),
            "depth_averaged.courant",
        ),
        (
            SLOPE.replace(
                "rest_speed = 0.01",
                "rest_speed = 0.01\nsteady_window = 5.0",
            ),
            "end.steady_window",
        ),
        (
            SLOPE.replace("dx = 1.0", "dx = 1.0\ninternal_friction_angle = 15.0"),
            "depth_averaged.internal_friction_angle",
        ),
        (
            SLOPE.replace(
                "dx = 1.0",
                "dx = 1.0\ninternal_friction_angle = 30.0\nearth_pressure = 0.8",
            ),
            "earth_pressure",
        ),
        (
            SLOPE.replace("dx = 1.0", "dx = 1.0\ncohesion = -5.0"),
            "depth_averaged.cohesion",
        ),
        (
            SLOPE.replace("dx = 1.0", "dx = 1.0\nwidth = [[0.0, 20.0], [0.0, 30.0]]"),
            "depth_averaged.width[2]",
        ),
        (
            SLOPE.replace("dx = 1.0", "dx = 1.0\nwidth = [[0.0, 20.0], [500.0, 0.0]]"),
            "depth_averaged.width[2]",
        ),
        (
            SLOPE.replace("dx = 1.0", "dx = 1.0\nwidth = 0.0"),
            "depth_averaged.width",
        ),
        (
            format!("{SLOPE}[guards]\ndilation = \"stop\"\n"),
            "guards.dilation",
        ),
    ];
    for (k, (text, key)) in cases.iter().enumerate() {
        let name = format!("bad{k}.toml");
        write(dir.path(), &name, text);
        let out = talus(&["run", &name, "-o", &format!("bad{k}")], dir.path());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{key}: {stderr}");
        assert!(stderr.contains(key), "{key} not named: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

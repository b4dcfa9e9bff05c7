//! The stress suite's CI cases (`talus validate --stress`, docs/stress.md): each ends as its
//! case says (holds with every check met, stops with a guard's diagnosis naming the particle,
//! or is refused naming the key); a stopped run exits 1 from `talus run` with its outputs kept,
//! a refused one exits 2. Each run is bounded in time by its scene's `guards.max_steps` (four
//! times the steps its limits need) and in memory by its release (at most a few hundred
//! particles).

mod common;

use std::path::Path;
use std::process::Command;

use talus::math::vec2;
use talus::output::summary::Status;
use talus::run::run_into_own_folder;
use talus::validate::{Expect, STRESS_CASES, StressCase, ValidateOptions, validate};

fn case(name: &str) -> &'static StressCase {
    STRESS_CASES
        .iter()
        .find(|c| c.name == name)
        .expect("a stress case of that name")
}

#[test]
fn the_ci_cases_end_as_expected_with_every_check_met() {
    let dir = tempfile::tempdir().unwrap();
    let ci: Vec<String> = STRESS_CASES
        .iter()
        .filter(|c| c.ci)
        .map(|c| c.name.to_string())
        .collect();
    assert!((3..=6).contains(&ci.len()), "3 to 6 CI cases, got {ci:?}");
    let options = ValidateOptions {
        stress: true,
        cases: ci.clone(),
        ..Default::default()
    };
    let v = validate(dir.path(), &options, &mut |_| {}).unwrap();
    for c in &v.checks {
        assert_ne!(c.pass, Some(false), "{c:?}");
    }
    assert_eq!(v.stress.len(), ci.len());
    for row in &v.stress {
        let expect = case(&row.case).expect;
        match expect {
            Expect::Holds => assert_eq!(row.outcome, "holds", "{row:?}"),
            Expect::Stops(what) => {
                assert_eq!(row.outcome, "stopped", "{row:?}");
                assert!(row.cause.contains(what) && row.cause.contains("particle "));
            }
            Expect::Refused(key) => {
                assert_eq!(row.outcome, "refused", "{row:?}");
                assert!(row.cause.contains(key), "{row:?}");
            }
        }
        assert!(row.pass, "{row:?}");
    }
    // One of each outcome among them.
    for outcome in ["holds", "stopped", "refused"] {
        assert!(v.stress.iter().any(|r| r.outcome == outcome), "{outcome}");
    }
    let report = std::fs::read_to_string(&v.report).unwrap();
    assert!(report.contains("## Stress suite"));
    assert!(ci.iter().all(|c| report.contains(&format!("| {c} |"))));
}

fn talus_run(scenario: &str, dir: &Path) -> std::process::Output {
    std::fs::write(dir.join("scene.toml"), scenario).unwrap();
    Command::new(env!("CARGO_BIN_EXE_talus"))
        .args(["run", "scene.toml", "-o", "out", "-q", "--no-report"])
        .current_dir(dir)
        .output()
        .expect("talus runs")
}

#[test]
fn a_stress_run_stopped_by_a_guard_exits_1_and_keeps_its_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let out = talus_run(&(case("mach_0_6").scene)(), dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("density") && stderr.contains("particle "),
        "{stderr}"
    );
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(summary["status"], "failed");
    assert!(summary["error"].as_str().unwrap().contains("particle "));
    let rows = std::fs::read_to_string(dir.path().join("out/timeseries.csv")).unwrap();
    let t_last: f64 = rows
        .lines()
        .last()
        .and_then(|l| l.split(',').next())
        .and_then(|t| t.parse().ok())
        .unwrap();
    assert_eq!(t_last, summary["end_time_s"].as_f64().unwrap());
}

#[test]
fn a_refused_stress_scene_exits_2_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let out = talus_run(&(case("thin_1").scene)(), dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("release[1].thickness"), "{stderr}");
}

/// A step that breaks a particle stops before anything is counted as leaving: a column
/// leaving through the open upstream end in the same step stays in the domain, and the mass
/// balance holds at the stop. (Counting the leavers before the broken particle, and returning
/// before removing them, counted their mass twice.)
#[test]
fn a_broken_particle_stops_the_step_before_anything_is_counted_as_leaving() {
    let dir = tempfile::tempdir().unwrap();
    let text = r#"
[terrain]
points = [[0.0, 0.0], [1.0, 0.0]]
[material]
density = 1000.0
rheology = { kind = "newtonian" }
[numerics]
dx = 0.01
sound_speed = 20.0
[[release]]
s_start = 0.0
s_end = 0.5
thickness = 0.1
[end]
time = 0.1
[output]
snapshot_every = 0
"#;
    let mut scene = common::scene(text);
    let p = scene.solver.particles_mut();
    let mut leaving = 0;
    for i in 0..p.len() {
        if p.x[i].x < 0.01 {
            // The first column, a hair from the open end and moving out of it.
            p.x[i].x = 1e-6;
            p.u[i] = vec2(-1.0, 0.0);
            leaving += 1;
        }
    }
    // One particle in the middle crushed to twice ρ₀, beyond the 20 % band.
    let mid = (0..p.len())
        .min_by(|&a, &b| (p.x[a].x - 0.25).abs().total_cmp(&(p.x[b].x - 0.25).abs()))
        .unwrap();
    p.rho[mid] = 2000.0;
    assert!(leaving > 0);
    let outcome = run_into_own_folder(scene, &dir.path().join("out"), 1).unwrap();
    assert!(outcome.failure.is_some());
    assert_eq!(outcome.summary.status, Status::Failed);
    assert_eq!(outcome.summary.steps, 1);
    let m = &outcome.summary.mass_balance;
    assert_eq!(m.outflow_kg_per_m, 0.0);
    assert_eq!(m.relative_error, 0.0, "{m:?}");
}

//! The hand-over: the depth-averaged approach over the whole path, its hydrograph at the kept
//! start feeding the slice of the kept part from when the flow arrives there.

use std::path::Path;

use talus::run::{HandOver, NoSlice, Prepared, RunOptions, prepare_model, run_hand_over};
use talus::scenario::schema::{HAND_OVER_STATION, Runs};
use talus::scenario::{Scenario, ScenarioError};

/// A 2 m flume on 30° onto a 1 m flat, a release block at its top and a 1 cm weir, granular
/// on a Coulomb bed; `keep` is added to `[terrain]`, the release runs from s = `release.0`
/// to `release.1` (m), the run ends at `end` (s).
fn flume(keep: &str, release: (f64, f64), end: f64) -> String {
    format!(
        r#"
title = "a hand-over flume"
[terrain]
points = [[0.0, 1.0], [1.7320508075688772, 0.0], [2.7320508075688772, 0.0]]
upstream_wall = 0.05
{keep}
[material]
density = 1500.0
rheology = {{ kind = "mohr_coulomb", friction_angle = 27.0, cohesion = 0.0, critical_speed = 0.2, zeta_max_rest = 150.0, zeta_max_flow = 0.5 }}
[bed]
friction = {{ kind = "coulomb", angle = 27.0 }}
[numerics]
dx = 0.005
sound_speed = 20.0
[depth_averaged]
dx = 0.0025
[[release]]
s_start = {}
s_end = {}
thickness = 0.03
[[structure]]
name = "weir"
s = 1.385640646055102
height = 0.01
probe_distance = 0.2
[end]
time = {end}
[output]
interval = 0.02
snapshot_every = 0
"#,
        release.0, release.1
    )
}

fn load(dir: &Path, text: &str) -> (std::path::PathBuf, Result<Prepared, ScenarioError>) {
    let path = dir.join("scene.toml");
    std::fs::write(&path, text).unwrap();
    let prepared = prepare_model(&path, &[]);
    (path, prepared)
}

fn plan(dir: &Path, text: &str) -> HandOver {
    match load(dir, text).1.unwrap() {
        Prepared::HandOver(plan) => *plan,
        other => panic!("not a hand-over: {other:?}"),
    }
}

fn options(dir: &Path, force: bool) -> RunOptions {
    RunOptions {
        out_dir: dir.join("out"),
        threads: 2,
        force,
        interrupt: None,
        checkpoint_every: None,
    }
}

#[test]
fn auto_hands_over_a_scene_with_both_models_a_structure_and_a_cut() {
    let dir = tempfile::tempdir().unwrap();
    let text = flume("keep = [0.7, 2.7320508075688772]", (0.1, 0.4), 1.0);
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, &text).unwrap();
    assert_eq!(Scenario::load(&path).unwrap().runs(), Ok(Runs::HandOver));
    let plan = plan(dir.path(), &text);
    // The approach runs the whole profile, without the structure, with the hand-over station
    // a slice spacing below the kept start.
    let a = &plan.approach;
    assert_eq!(a.profile.s_range(), (0.0, 1.0 + 3.0_f64.sqrt()));
    assert!(a.scenario.structures.is_empty());
    let station = a.scenario.stations.last().unwrap();
    assert_eq!(station.name.as_deref(), Some(HAND_OVER_STATION));
    assert!((station.s - 0.705).abs() < 1e-12, "{}", station.s);
    // Without the cut, or with an inflow given, a scene with a structure runs the slice.
    let slice = flume("", (0.1, 0.4), 1.0);
    std::fs::write(&path, &slice).unwrap();
    assert_eq!(Scenario::load(&path).unwrap().runs(), Ok(Runs::Slice));
}

#[test]
fn the_slice_is_fed_the_approachs_hydrograph_on_its_own_clock() {
    let dir = tempfile::tempdir().unwrap();
    let text = flume("keep = [0.7, 2.7320508075688772]", (0.1, 0.4), 1.2);
    let out = run_hand_over(plan(dir.path(), &text), &options(dir.path(), false)).unwrap();
    let approach = out.approach;
    let slice = out.slice.expect("the flow reaches the kept part");
    assert!(slice.failure.is_none(), "{:?}", slice.failure);
    let o = slice.summary.derived.hand_over.as_ref().expect("hand-over");
    assert_eq!(o.approach_status, "completed");
    assert!(
        o.slice_start_s > 0.0 && o.arrival_s > o.slice_start_s,
        "{o:?}"
    );
    // The slice ends at the scenario's end on the approach's clock.
    assert!((slice.summary.end_time_s + o.slice_start_s - 1.2).abs() < 1e-9);
    assert_eq!(approach.summary.end_time_s, 1.2);
    // The approach's run directory, with the hydrograph the slice names as its input.
    let ap = dir.path().join("out/approach");
    for f in ["summary.json", "hydrographs.csv", "scenario.resolved.toml"] {
        assert!(ap.join(f).is_file(), "approach/{f}");
    }
    let resolved = std::fs::read_to_string(dir.path().join("out/scenario.resolved.toml")).unwrap();
    assert!(
        resolved.contains("hydrograph = \"approach/hydrographs.csv\""),
        "{resolved}"
    );
    // What the inlet placed by each output time is the mass the approach carried past the
    // hand-over between the slice's start and that time (its clock less slice_start_s), to
    // within one inlet column (whole columns are placed), less what passed while the depth was
    // under half a particle row: the bound of the hydrograph inflow's own test. A slice on
    // the approach's clock (or started twice) would be off by the mass of the first
    // interval or more.
    let text = std::fs::read_to_string(ap.join("hydrographs.csv")).unwrap();
    let (mut t, mut q, mut h) = (Vec::new(), Vec::new(), Vec::new());
    let head: Vec<&str> = text
        .lines()
        .find(|l| l.starts_with("station"))
        .unwrap()
        .split(',')
        .collect();
    let col = |name: &str| head.iter().position(|c| *c == name).unwrap();
    let (kt, kh, kq) = (col("t_s"), col("depth_m"), col("discharge_m2_s"));
    for line in text.lines().filter(|l| l.starts_with(HAND_OVER_STATION)) {
        let v: Vec<&str> = line.split(',').collect();
        t.push(v[kt].parse::<f64>().unwrap());
        h.push(v[kh].parse::<f64>().unwrap());
        q.push(v[kq].parse::<f64>().unwrap());
    }
    let (rho, dx) = (1500.0, 0.005);
    let peak = h.iter().copied().fold(0.0, f64::max);
    let column = (peak / dx).round() * rho * dx * dx;
    // ∫ q dt from the slice's start to `until` on the approach's clock, by the trapezoidal
    // rule between the rows (the inlet interpolates linearly between them), and the part of
    // it carried while h < dx/2.
    let carried = |until: f64| {
        let (mut all, mut thin) = (0.0, 0.0);
        for k in 1..t.len() {
            let (a, b) = (t[k - 1].max(o.slice_start_s), t[k].min(until));
            if b <= a {
                continue;
            }
            let v = 0.5 * (q[k - 1] + q[k]) * (b - a);
            all += v;
            if h[k - 1] < 0.5 * dx || h[k] < 0.5 * dx {
                thin += v;
            }
        }
        (rho * all, rho * thin)
    };
    let mut checked = 0;
    for r in &slice.records {
        let (all, thin) = carried(r.time + o.slice_start_s);
        let placed = r.injected_mass;
        assert!(
            placed <= all + column + 1e-9 && placed >= all - thin - column - 1e-9,
            "slice t = {} s: placed {placed} kg/m, the approach carried {all} kg/m ({thin} thin, a column {column})",
            r.time
        );
        checked += 1;
    }
    assert!(checked > 20, "{checked}");
    // Mass: the slice holds what it was fed, to round-off; the approach its release.
    assert!(slice.summary.mass_balance.relative_error.abs() < 1e-12);
    assert!(approach.summary.mass_balance.relative_error.abs() < 1e-12);
    // The weir is loaded, and the cut's checks ran.
    assert!(slice.summary.structures[0].peak_normal_force_n_per_m > 0.0);
    assert!(slice.summary.terrain_cut.is_some());
    // A second run into the same directory is refused; with force it replaces both parts.
    let again = run_hand_over(
        plan(
            dir.path(),
            &flume("keep = [0.7, 2.7320508075688772]", (0.1, 0.4), 0.6),
        ),
        &options(dir.path(), false),
    );
    assert!(again.is_err());
    let forced = run_hand_over(
        plan(
            dir.path(),
            &flume("keep = [0.7, 2.7320508075688772]", (0.1, 0.4), 0.6),
        ),
        &options(dir.path(), true),
    )
    .unwrap();
    assert_eq!(forced.approach.summary.end_time_s, 0.6);
    let summary = std::fs::read_to_string(ap.join("summary.json")).unwrap();
    assert!(
        summary.contains("\"end_time_s\": 0.6"),
        "the approach was replaced"
    );
}

#[test]
fn a_flow_that_stops_before_the_kept_part_hands_over_nothing() {
    // Kept from the flat, 0.9 m past the foot: a 30° Coulomb flume at δ = 27° carries the
    // block onto the flat, where tan δ > 0 stops it within about v²/(2 g tan δ) ≈ 0.1 m at
    // the ≈ 1.5 m/s it reaches (docs/validation.md: the block's centre of mass).
    let dir = tempfile::tempdir().unwrap();
    let mut text = flume("keep = [2.6, 2.7320508075688772]", (0.1, 0.4), 3.0);
    text = text.replace("s = 1.385640646055102", "s = 2.7");
    let out = run_hand_over(plan(dir.path(), &text), &options(dir.path(), false)).unwrap();
    match out.slice {
        Err(NoSlice::NotReached { station_s_m, .. }) => {
            assert!((station_s_m - 2.605).abs() < 1e-12)
        }
        other => panic!("{other:?}"),
    }
    assert!(!dir.path().join("out/summary.json").exists());
}

#[test]
fn what_a_hand_over_cannot_do_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let keep = "keep = [0.7, 2.7320508075688772]";
    for (text, says) in [
        // A release reaching into the kept part would not pass through the hand-over.
        (
            flume(keep, (0.5, 0.9), 1.0),
            "release[1] reaches s = 0.90 m",
        ),
        (
            format!("model = \"hand_over\"\n{}", flume("", (0.1, 0.4), 1.0)),
            "terrain.keep",
        ),
        (
            flume(keep, (0.1, 0.4), 1.0) + "[[station]]\nname = \"hand-over\"\ns = 1.0\n",
            "station[1].name = \"hand-over\"",
        ),
        (
            flume(keep, (0.1, 0.4), 1.0).replace("[end]", "[channel]\nwidth = 0.1\n[end]"),
            "channel: not available in a hand-over",
        ),
    ] {
        let e = load(dir.path(), &text).1.unwrap_err().to_string();
        assert!(e.contains(says), "expected {says:?} in: {e}");
    }
}

#[test]
fn a_hand_over_is_the_same_at_1_2_and_4_threads() {
    let text = flume("keep = [0.7, 2.7320508075688772]", (0.1, 0.4), 0.8);
    let mut outputs = Vec::new();
    for threads in [1, 2, 4] {
        let dir = tempfile::tempdir().unwrap();
        let mut o = options(dir.path(), false);
        o.threads = threads;
        run_hand_over(plan(dir.path(), &text), &o).unwrap();
        let mut files = Vec::new();
        for sub in ["out", "out/approach"] {
            for entry in std::fs::read_dir(dir.path().join(sub)).unwrap() {
                let p = entry.unwrap().path();
                if p.extension().is_some_and(|e| e == "csv") {
                    let rel = p.strip_prefix(dir.path()).unwrap().to_path_buf();
                    files.push((rel, std::fs::read(&p).unwrap()));
                }
            }
        }
        files.sort();
        outputs.push(files);
    }
    // Both parts' tables: the approach's time series, hydrographs and envelopes, the slice's
    // time series, loads and envelopes.
    assert!(outputs[0].len() >= 7, "{:?}", outputs[0].len());
    assert!(outputs[1] == outputs[0] && outputs[2] == outputs[0]);
}

#[test]
fn talus_run_writes_both_parts_with_their_reports_and_says_where_each_model_ran() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.toml");
    std::fs::write(
        &path,
        flume("keep = [0.7, 2.7320508075688772]", (0.1, 0.4), 0.8),
    )
    .unwrap();
    let out = dir.path().join("run");
    let talus = |force: bool| {
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_talus"));
        c.arg("run").arg(&path).arg("-o").arg(&out).arg("-q");
        if force {
            c.arg("--force");
        }
        c.output().unwrap()
    };
    let first = talus(false);
    assert!(first.status.success(), "{first:?}");
    for f in [
        "report.html",
        "approach/report.html",
        "approach/hydrographs.csv",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let report = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(report.contains("Two models, each where it is used"));
    assert!(report.contains("approach/report.html"));
    // A second run into the folder is refused; with --force it runs again.
    assert_eq!(talus(false).status.code(), Some(2));
    assert!(talus(true).status.success());
    // The report rebuilds from the files alone.
    let rebuilt = std::process::Command::new(env!("CARGO_BIN_EXE_talus"))
        .arg("report")
        .arg(&out)
        .output()
        .unwrap();
    assert!(rebuilt.status.success(), "{rebuilt:?}");
}

/// `talus converge` of a hand-over runs the hand-over at each spacing (the approach into each
/// run's `approach/`, then the slice), not the scenario as a slice of its release (whose
/// summary has no hand-over, and whose runs would be refused at a spacing over half the
/// release's depth, a depth the hand-over's slice never has).
#[test]
fn converge_of_a_hand_over_hands_over_at_every_spacing() {
    let dir = tempfile::tempdir().unwrap();
    let text = flume("keep = [0.7, 2.7320508075688772]", (0.1, 0.4), 1.0);
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, text).unwrap();
    let out = dir.path().join("study");
    let run_study = |reuse: bool| {
        talus::converge::converge(
            &path,
            &[0.01, 0.005],
            &[],
            None,
            &[],
            &out,
            2,
            reuse,
            &mut |_, _| {},
        )
    };
    let study = run_study(false).expect("the study runs");
    assert_eq!(study.levels.len(), 2);
    for level in &study.levels {
        let run = out.join(format!("option0_dx{:.6}", level.dx));
        let approach: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(run.join("approach/summary.json")).expect("an approach"),
        )
        .unwrap();
        let slice: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap())
                .unwrap();
        assert!(slice["derived"]["hand_over"].is_object(), "{run:?}");
        // The study's wall time is the approach's and the slice's.
        let walls = approach["run"]["wall_time_s"].as_f64().unwrap()
            + slice["run"]["wall_time_s"].as_f64().unwrap();
        assert!((level.wall_time_s - walls).abs() < 1e-9, "{level:?}");
        assert!(level.particle_steps > 0, "{level:?}");
    }
    // Again with `reuse`: the slices are read, not run (their summaries, wall times and all,
    // are the same bytes), while each approach runs again.
    let summaries = |study: &Path| -> Vec<String> {
        ["option0_dx0.010000", "option0_dx0.005000"]
            .iter()
            .map(|d| std::fs::read_to_string(study.join(d).join("summary.json")).unwrap())
            .collect()
    };
    let before = summaries(&out);
    let again = run_study(true).expect("the study is read again");
    assert_eq!(summaries(&out), before);
    assert_eq!(again.levels.len(), 2);
    // A depth-averaged scenario has no slice spacing to vary: refused, by name, before any run.
    let da =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/avaAlr_depth_averaged_coulomb.toml");
    let e = talus::converge::converge(
        &da,
        &[1.0],
        &[],
        None,
        &[],
        &dir.path().join("da"),
        2,
        false,
        &mut |_, _| {},
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("depth-averaged scenario"), "{e}");
    assert!(!dir.path().join("da").exists());
}

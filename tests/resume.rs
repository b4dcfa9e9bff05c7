//! Checkpoint and resume: a run stopped (asked to, or killed after a checkpoint) and continued
//! with `talus::run::resume` ends with the same bytes as the run made in one go, in every
//! table, snapshot and collection, and in summary.json but for its machine figures (`run`:
//! wall time, threads, resumes). Shown on a granular block on a slope and on a fed flume with a
//! structure, stations and windows, each stopped within an interval, at an output time and by
//! a kill, and continued at other thread counts.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use talus::run::{
    CheckpointError, RunError, RunOptions, RunOutcome, prepare, prepare_with, resume, run_scene,
};
use talus::scenario::Override;

/// The shipped granular scene, cut to its first 0.3 s (15 output times), its terrain file named
/// by an absolute path so that the scenario can live in a temporary folder.
fn granular_scenario(dir: &Path) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("scenarios/granular_slope.toml")).unwrap();
    let csv = root.join("terrain/lab_slope_35_to_3.csv");
    let text = text
        .replace(
            "csv = \"../terrain/lab_slope_35_to_3.csv\"",
            &format!("csv = {:?}", csv.display().to_string()),
        )
        .replace("[end]\ntime = 4.0", "[end]\ntime = 0.3");
    assert!(text.contains("time = 0.3") && text.contains(&csv.display().to_string()));
    let path = dir.join("granular.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// A fed flume at 30° with a weir, a probe, a station with instants and a window, reached by
/// the stream within its 0.5 s: every kind of table grows during the run.
const FED_FLUME: &str = r#"
title = "fed flume with a weir, for the resume tests"
[terrain]
points = [[0.0, 0.3464], [0.6, 0.0]]
upstream_wall = 0.1
[material]
density = 1500.0
rheology = { kind = "mohr_coulomb", friction_angle = 27.0, cohesion = 0.0, critical_speed = 0.2, zeta_max_rest = 150.0, zeta_max_flow = 0.5 }
[bed]
friction = { kind = "coulomb", angle = 27.0 }
[numerics]
dx = 0.004
sound_speed = 30.0
[inflow]
mass_rate = 20.0
thickness = 0.016
[[structure]]
name = "weir"
s = 0.35
height = 0.012
probe_distance = 0.1
[[station]]
name = "before the weir"
s = 0.33
times = [0.3, 0.4]
window = [0.35, 0.5]
[end]
time = 0.5
[output]
interval = 0.02
snapshot_every = 5
"#;

fn flume_scenario(dir: &Path) -> PathBuf {
    let path = dir.join("flume.toml");
    std::fs::write(&path, FED_FLUME).unwrap();
    path
}

fn options(dir: &Path, threads: usize, stop: Option<Arc<AtomicBool>>) -> RunOptions {
    RunOptions {
        out_dir: dir.to_path_buf(),
        threads,
        force: false,
        interrupt: stop,
        checkpoint_every: None,
    }
}

/// The run of `scenario` in one go, at `threads`.
fn whole(scenario: &Path, out: &Path, threads: usize) -> RunOutcome {
    let scene = prepare(scenario).unwrap();
    let outcome = run_scene(scene, &options(out, threads, None), &mut |_, _| {}).unwrap();
    assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
    outcome
}

/// A progress callback that asks the run to stop once its time reaches `at` (s).
fn stop_at(at: f64) -> (Arc<AtomicBool>, impl FnMut(f64, f64) + Send) {
    let flag = Arc::new(AtomicBool::new(false));
    let set = Arc::clone(&flag);
    (flag, move |t: f64, _: f64| {
        if t >= at {
            set.store(true, Ordering::Relaxed);
        }
    })
}

/// The run of `scenario` into `out`, asked to stop at `at` (s): it ends interrupted.
fn stopped(scenario: &Path, out: &Path, threads: usize, at: f64) {
    stopped_with(scenario, &[], out, threads, at)
}

/// The same, with `overrides` set in the scenario.
fn stopped_with(scenario: &Path, overrides: &[Override], out: &Path, threads: usize, at: f64) {
    let (flag, mut progress) = stop_at(at);
    let scene = prepare_with(scenario, overrides).unwrap();
    let outcome = run_scene(scene, &options(out, threads, Some(flag)), &mut progress).unwrap();
    assert_eq!(outcome.summary.status.to_string(), "interrupted");
    assert!(out.join("checkpoint.bin").exists());
}

/// `out` continued from its checkpoint at `threads`, asked to stop again at `again` (s).
fn continued(out: &Path, threads: usize, again: Option<f64>) -> RunOutcome {
    let (flag, mut progress) = stop_at(again.unwrap_or(f64::INFINITY));
    resume(&options(out, threads, Some(flag)), &mut progress).unwrap()
}

/// Every file of a run directory but its summary, with its bytes, by path.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if path.is_dir() {
            out.extend(
                files(&path)
                    .into_iter()
                    .map(|(f, b)| (format!("{name}/{f}"), b)),
            );
        } else if name != "summary.json" {
            out.push((name, std::fs::read(&path).unwrap()));
        }
    }
    out.sort();
    out
}

/// summary.json without its machine figures.
fn summary(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v.as_object_mut().unwrap().remove("run");
    v
}

/// The two run directories hold the same bytes, summary.json's machine figures aside.
fn assert_same_run(whole: &Path, resumed: &Path) {
    let (a, b) = (files(whole), files(resumed));
    let names = |f: &[(String, Vec<u8>)]| f.iter().map(|x| x.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&a), names(&b), "the same files");
    let differ: Vec<&str> = a
        .iter()
        .zip(&b)
        .filter(|(x, y)| x.1 != y.1)
        .map(|(x, _)| x.0.as_str())
        .collect();
    // The first line that differs in the first file that does, for the diagnosis.
    if let Some(((name, x), (_, y))) = a.iter().zip(&b).find(|(x, y)| x.1 != y.1) {
        let (x, y) = (String::from_utf8_lossy(x), String::from_utf8_lossy(y));
        let first = x.lines().zip(y.lines()).position(|(p, q)| p != q);
        let line = |t: &str| {
            first
                .and_then(|k| t.lines().nth(k))
                .unwrap_or("")
                .to_string()
        };
        panic!(
            "{differ:?} differ; {name} first at line {first:?}:\n  one go: {}\n  parts:  {}",
            line(&x),
            line(&y)
        );
    }
    assert_eq!(summary(whole), summary(resumed), "summary.json differs");
    assert!(
        !resumed.join("checkpoint.bin").exists(),
        "a completed run keeps no checkpoint"
    );
}

#[test]
fn a_granular_run_stopped_twice_and_resumed_ends_as_the_run_in_one_go() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = granular_scenario(tmp.path());
    let (one_go, parts) = (tmp.path().join("one_go"), tmp.path().join("parts"));
    let reference = whole(&scenario, &one_go, 2);
    assert!(reference.summary.steps > 100, "a run of some length");
    // Within an interval (output times every 0.02 s), then again after resuming at another
    // thread count, then to the end at a third.
    stopped(&scenario, &parts, 1, 0.13);
    let second = continued(&parts, 4, Some(0.21));
    assert_eq!(second.summary.status.to_string(), "interrupted");
    assert_eq!(second.summary.run.resumes, 1);
    let last = continued(&parts, 2, None);
    assert_eq!(last.summary.status.to_string(), "completed");
    assert_eq!(last.summary.run.resumes, 2);
    assert_same_run(&one_go, &parts);
    assert_eq!(last.summary.steps, reference.summary.steps);
    assert_eq!(
        last.summary.run.particle_steps,
        reference.summary.run.particle_steps
    );
}

#[test]
fn an_elastic_plastic_run_resumes_with_its_stress_state_to_the_same_end() {
    // The Drucker–Prager material's deviatoric stress is a state of each particle: the
    // checkpoint carries it, or the resumed run would start unstressed and end elsewhere. (The
    // shipped granular slope's `mu_i_elastoplastic`, which the other tests here resume, also
    // carries its density diffusion's weights.)
    let tmp = tempfile::tempdir().unwrap();
    let granular = granular_scenario(tmp.path());
    let text = std::fs::read_to_string(&granular).unwrap().replace(
        "rheology = { kind = \"mu_i_elastoplastic\" }",
        "rheology = { kind = \"drucker_prager\", friction_angle = 27.0 }",
    );
    assert!(text.contains("drucker_prager"));
    let scenario = tmp.path().join("drucker_prager.toml");
    std::fs::write(&scenario, text).unwrap();
    let (one_go, parts) = (tmp.path().join("one_go"), tmp.path().join("parts"));
    let reference = whole(&scenario, &one_go, 2);
    assert!(reference.summary.steps > 100, "a run of some length");
    stopped(&scenario, &parts, 1, 0.13);
    let last = continued(&parts, 2, None);
    assert_eq!(last.summary.status.to_string(), "completed");
    assert_same_run(&one_go, &parts);
    assert_eq!(last.summary.steps, reference.summary.steps);
}

/// A run with keys set on the command line, its scenario named by a path relative to the
/// working directory (as `talus run scenarios/x.toml --set …` names it), stopped twice and
/// resumed twice: each resume sets the keys again and finds the scenario by the name the run
/// gave it, and the run ends as the run in one go.
#[test]
fn a_run_with_keys_set_stopped_twice_resumes_with_them_to_the_same_end() {
    let target = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let tmp = tempfile::tempdir_in(target).unwrap();
    let cwd = std::env::current_dir().unwrap();
    let scenario = granular_scenario(tmp.path());
    // Relative when the target folder is inside the package, as it is by default.
    let relative = scenario.strip_prefix(&cwd).unwrap_or(&scenario);
    let set = |s: &str| Override::parse("--set", s).unwrap();
    let overrides = [set("end.time=0.25"), set("output.snapshot_every=3")];
    let (one_go, parts) = (tmp.path().join("one_go"), tmp.path().join("parts"));
    let scene = prepare_with(relative, &overrides).unwrap();
    let reference = run_scene(scene, &options(&one_go, 1, None), &mut |_, _| {}).unwrap();
    assert_eq!(reference.summary.end_time_s, 0.25, "the end time set");
    stopped_with(relative, &overrides, &parts, 1, 0.09);
    let second = continued(&parts, 2, Some(0.17));
    assert_eq!(second.summary.status.to_string(), "interrupted");
    let last = continued(&parts, 1, None);
    assert_eq!(last.summary.status.to_string(), "completed");
    assert_eq!(last.summary.run.resumes, 2);
    assert_eq!(last.summary.scenario, relative.display().to_string());
    assert_eq!(last.summary.overrides, reference.summary.overrides);
    assert_same_run(&one_go, &parts);
}

/// An input file that changed since the stop, by a comment line only: its SHA-256 in the
/// resolved scenario no longer agrees, and the resume is refused.
#[test]
fn a_changed_input_file_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let csv = tmp.path().join("slope.csv");
    std::fs::copy(root.join("terrain/lab_slope_35_to_3.csv"), &csv).unwrap();
    let text = std::fs::read_to_string(granular_scenario(tmp.path())).unwrap();
    let scenario = tmp.path().join("local.toml");
    let local = text.replace(
        &format!(
            "csv = {:?}",
            root.join("terrain/lab_slope_35_to_3.csv")
                .display()
                .to_string()
        ),
        "csv = \"slope.csv\"",
    );
    assert!(local.contains("csv = \"slope.csv\""));
    std::fs::write(&scenario, local).unwrap();
    let out = tmp.path().join("run");
    stopped(&scenario, &out, 1, 0.05);
    let resolved = std::fs::read_to_string(out.join("scenario.resolved.toml")).unwrap();
    assert!(resolved.contains("csv = \"../slope.csv\""), "{resolved}");
    let profile = std::fs::read_to_string(&csv).unwrap();
    std::fs::write(&csv, format!("# edited\n{profile}")).unwrap();
    match resume(&options(&out, 1, None), &mut |_, _| {}) {
        Err(RunError::Checkpoint(e @ CheckpointError::ScenarioChanged { .. })) => {
            assert!(e.to_string().contains("no longer resolves"), "{e}")
        }
        other => panic!("expected a changed input, got {other:?}"),
    }
}

#[test]
fn a_fed_flume_stopped_at_an_output_time_or_killed_resumes_to_the_same_end() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = flume_scenario(tmp.path());
    let one_go = tmp.path().join("one_go");
    whole(&scenario, &one_go, 1);
    let loads = std::fs::read_to_string(one_go.join("structures.csv")).unwrap();
    let loaded = loads
        .lines()
        .filter(|l| !l.starts_with(['#', 't']))
        .any(|l| {
            l.split(',')
                .nth(3)
                .is_some_and(|f| f.parse::<f64>().unwrap() > 0.0)
        });
    assert!(loaded, "the stream reaches the weir within the run");

    // Asked to stop as the run reaches the output time 0.2 s.
    let at_output = tmp.path().join("at_output");
    stopped(&scenario, &at_output, 2, 0.2 - 1e-9);
    continued(&at_output, 1, None);
    assert_same_run(&one_go, &at_output);

    // Killed: the directory as it is at t = 0.27 s, after the checkpoint of 0.2 s (every 0.1
    // s) and with rows and a snapshot written since, is what a `kill -9` leaves.
    let (running, killed) = (tmp.path().join("running"), tmp.path().join("killed"));
    let mut copied = false;
    let mut progress = |t: f64, _: f64| {
        if t >= 0.27 && !copied {
            copy_dir(&running, &killed);
            copied = true;
        }
    };
    let mut opts = options(&running, 2, None);
    opts.checkpoint_every = Some(0.1);
    run_scene(prepare(&scenario).unwrap(), &opts, &mut progress).unwrap();
    assert!(copied);
    continued(&killed, 2, None);
    assert_same_run(&one_go, &killed);
}

#[test]
fn a_changed_scenario_or_a_damaged_checkpoint_is_refused_and_nothing_is_lost() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = flume_scenario(tmp.path());
    let out = tmp.path().join("run");
    stopped(&scenario, &out, 1, 0.05);
    let before = files(&out);

    // A byte of the state flipped: the checksum refuses it.
    let checkpoint = out.join("checkpoint.bin");
    let good = std::fs::read(&checkpoint).unwrap();
    let mut bad = good.clone();
    let k = bad.len() / 2;
    bad[k] ^= 0x10;
    std::fs::write(&checkpoint, &bad).unwrap();
    match resume(&options(&out, 1, None), &mut |_, _| {}) {
        Err(RunError::Checkpoint(CheckpointError::Unreadable { why, .. })) => {
            assert!(why.contains("checksum"), "{why}")
        }
        other => panic!("expected a damaged checkpoint, got {other:?}"),
    }
    // Cut short.
    std::fs::write(&checkpoint, &good[..good.len() / 3]).unwrap();
    assert!(matches!(
        resume(&options(&out, 1, None), &mut |_, _| {}),
        Err(RunError::Checkpoint(CheckpointError::Unreadable { .. }))
    ));
    std::fs::write(&checkpoint, &good).unwrap();

    // The scenario edited since: refused, naming both digests.
    let text = std::fs::read_to_string(&scenario).unwrap();
    std::fs::write(
        &scenario,
        text.replace("mass_rate = 20.0", "mass_rate = 21.0"),
    )
    .unwrap();
    match resume(&options(&out, 1, None), &mut |_, _| {}) {
        Err(RunError::Checkpoint(e @ CheckpointError::ScenarioChanged { .. })) => {
            assert!(e.to_string().contains("no longer resolves"), "{e}")
        }
        other => panic!("expected a changed scenario, got {other:?}"),
    }
    // Every refusal left the run as it was.
    assert_eq!(files(&out), before);

    // No checkpoint at all: said so.
    std::fs::remove_file(&checkpoint).unwrap();
    match resume(&options(&out, 1, None), &mut |_, _| {}) {
        Err(RunError::Checkpoint(e @ CheckpointError::Missing { .. })) => {
            assert!(e.to_string().contains("--checkpoint-every"), "{e}")
        }
        other => panic!("expected a missing checkpoint, got {other:?}"),
    }
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let target = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_dir(&path, &target);
        } else {
            std::fs::copy(&path, &target).unwrap();
        }
    }
}

/// The slice of a hand-over, stopped and resumed, ends as the hand-over made in one go: the
/// slice is built again from the run directory's `approach/` (its summary and hydrograph), not
/// from the scenario's release, which lies outside the kept part.
#[test]
fn a_hand_over_slice_stopped_and_resumed_ends_as_the_hand_over_in_one_go() {
    use talus::run::{Prepared, prepare_model, run_depth_averaged, run_hand_over};
    let dir = tempfile::tempdir().unwrap();
    // The validation's hand-over flume, coarser and shorter.
    let scenario = dir.path().join("hand_over.toml");
    std::fs::write(
        &scenario,
        include_str!("../src/validate/scenes/hand_over_flume.toml"),
    )
    .unwrap();
    let overrides: Vec<Override> = [
        ("numerics.dx", toml::Value::Float(0.005)),
        ("depth_averaged.dx", toml::Value::Float(0.0025)),
        ("end.time", toml::Value::Float(1.2)),
    ]
    .into_iter()
    .map(|(key, value)| Override::new("--set", key, value))
    .collect();
    let plan = || match prepare_model(&scenario, &overrides).unwrap() {
        Prepared::HandOver(plan) => *plan,
        _ => panic!("a hand-over"),
    };
    let one_go = dir.path().join("one_go");
    let whole = run_hand_over(plan(), &options(&one_go, 2, None)).unwrap();
    let slice = whole.slice.expect("the flow reaches the kept part");
    let stop = 0.5 * slice.summary.end_time_s;
    // The same hand-over, its slice asked to stop half way, then resumed on one thread.
    let parts = dir.path().join("parts");
    let talus::run::HandOver { approach, slice } = plan();
    let approach_dir = talus::run::approach_dir(&parts);
    let approach =
        run_depth_averaged(*approach, &options(&approach_dir, 2, None), &mut |_, _| {}).unwrap();
    let scene = slice.scene(&approach, &approach_dir).unwrap().unwrap();
    let (flag, mut progress) = stop_at(stop);
    let slice_options = RunOptions {
        force: true,
        ..options(&parts, 2, Some(flag))
    };
    let stopped = run_scene(scene, &slice_options, &mut progress).unwrap();
    assert_eq!(stopped.summary.status.to_string(), "interrupted");
    let resumed = continued(&parts, 1, None);
    assert_eq!(resumed.summary.status.to_string(), "completed");
    assert_same_run(&one_go, &parts);
}

//! Every scenario shipped in `scenarios/` parses and builds its scene (terrain, walls,
//! particles, structures, stations), so a user's first `talus run` of one cannot fail on the
//! file itself; and the short ones give the same bytes at 1, 2 and 4 threads.

use std::path::Path;

use talus::run::{Prepared, RunOptions, prepare, prepare_model, run_depth_averaged, run_scene};

#[test]
fn every_shipped_scenario_builds() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut built = Vec::new();
    for entry in std::fs::read_dir(&dir).expect("scenarios/ is readable") {
        let path = entry.expect("a directory entry").path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        // As `talus run` loads it: relative files resolved against the scenario's folder.
        let prepared =
            prepare_model(&path, &[]).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        // A scene with nothing in it would "run" without showing anything.
        let filled = match &prepared {
            Prepared::Slice(scene) => {
                !scene.solver.particles().x.is_empty() || scene.derived.inflow.is_some()
            }
            Prepared::DepthAveraged(scene) => !scene.model.column().is_empty(),
            Prepared::HandOver(plan) => !plan.approach.model.column().is_empty(),
        };
        assert!(filled, "{}: no particles and no inflow", path.display());
        built.push(path);
    }
    // The thirteen shipped at the time of writing; a scenario removed by mistake shows here.
    assert!(built.len() >= 13, "{built:?}");
}

/// A shipped scenario (its first `seconds`, or to its end) at 1, 2 and 4 threads: every table
/// and snapshot byte for byte the same (summary.json differs only in its wall time and thread
/// count). The passes sum over neighbours in a fixed order and reduce in fixed shares, so the
/// thread count must not show in any result; a reduction in thread order would.
fn same_at_every_thread_count(name: &str, seconds: Option<f64>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(format!("{name}.toml"));
    if name.contains("depth_averaged") {
        return depth_averaged_same_at_every_thread_count(&path);
    }
    if let Ok(Prepared::HandOver(_)) = prepare_model(&path, &[]) {
        assert!(seconds.is_none(), "{name}: a hand-over runs to its end");
        return hand_over_same_at_every_thread_count(&path);
    }
    let steps = std::cell::RefCell::new(Vec::new());
    same_files_at_every_thread_count(&path, &["csv", "vtp"], |options| {
        let mut scene = prepare(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        if let Some(seconds) = seconds {
            scene.scenario.end.time = seconds;
        }
        let outcome = run_scene(scene, options, &mut |_, _| {}).expect("runs");
        assert!(outcome.failure.is_none(), "{name}: {:?}", outcome.failure);
        steps.borrow_mut().push(outcome.summary.steps);
    });
    let steps = steps.into_inner();
    assert!(
        steps.iter().all(|s| *s == steps[0]),
        "{name}: steps {steps:?}"
    );
}

/// A shipped hand-over to its end at 1, 2 and 4 threads: the approach's and the slice's
/// tables and snapshots byte for byte the same.
fn hand_over_same_at_every_thread_count(path: &Path) {
    same_files_at_every_thread_count(path, &["csv", "vtp", "geojson"], |options| {
        let Prepared::HandOver(plan) = prepare_model(path, &[]).expect("builds") else {
            panic!("{}: not a hand-over", path.display());
        };
        let outcome = talus::run::run_hand_over(*plan, options).expect("runs");
        let slice = outcome.slice.expect("the flow reaches the slice");
        assert!(slice.failure.is_none(), "{:?}", slice.failure);
    });
}

/// Runs `run` into a fresh directory at 1, 2 and 4 threads and checks that the files below it
/// with one of the extensions `kinds` (at least four) are byte for byte the same.
fn same_files_at_every_thread_count(path: &Path, kinds: &[&str], run: impl Fn(&RunOptions)) {
    let mut outputs = Vec::new();
    for threads in [1, 2, 4] {
        let dir = tempfile::tempdir().expect("temp dir");
        let options = RunOptions {
            out_dir: dir.path().to_path_buf(),
            threads,
            force: false,
            interrupt: None,
            checkpoint_every: None,
        };
        run(&options);
        let mut files = Vec::new();
        for entry in walk(dir.path()) {
            let rel = entry.strip_prefix(dir.path()).unwrap().to_path_buf();
            if rel
                .extension()
                .is_some_and(|e| kinds.iter().any(|k| e == *k))
            {
                files.push((rel, std::fs::read(&entry).unwrap()));
            }
        }
        files.sort();
        outputs.push(files);
    }
    assert!(outputs[0].len() >= 4, "{:?}", outputs[0].len());
    for other in &outputs[1..] {
        assert!(
            other == &outputs[0],
            "{}: differs across threads",
            path.display()
        );
    }
}

/// Every file below `dir`.
fn walk(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}

#[test]
fn granular_slope_is_the_same_at_1_2_and_4_threads() {
    same_at_every_thread_count("granular_slope", Some(0.3));
}

#[test]
fn fed_flume_with_a_weir_is_the_same_at_1_2_and_4_threads() {
    same_at_every_thread_count("lachamp2002_flume_inflow", Some(0.1));
}

#[test]
fn dam_break_is_the_same_at_1_2_and_4_threads() {
    same_at_every_thread_count("dam_break_water", Some(0.05));
}

/// Every shipped scenario to its end at 1, 2 and 4 threads: an hour or more on two cores, so
/// not in CI (which runs the three above). `cargo test --release --test scenarios --
/// --ignored` runs it; docs/validation.md records the last run. `TALUS_SCENARIOS=lachamp`
/// runs only the scenarios whose names contain `lachamp`, so a long run can be taken in parts;
/// a whole scenario name runs that scenario alone.
#[test]
#[ignore]
fn every_shipped_scenario_to_its_end_is_the_same_at_1_2_and_4_threads() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let path = e.unwrap().path();
            let stem = path.file_stem()?.to_string_lossy().into_owned();
            path.extension()
                .is_some_and(|x| x == "toml")
                .then_some(stem)
        })
        .collect();
    if let Ok(part) = std::env::var("TALUS_SCENARIOS") {
        if names.contains(&part) {
            names.retain(|n| *n == part);
        } else {
            names.retain(|n| n.contains(&part));
        }
        assert!(
            !names.is_empty(),
            "TALUS_SCENARIOS={part}: no scenario's name contains it"
        );
    }
    names.sort();
    for name in &names {
        let started = std::time::Instant::now();
        same_at_every_thread_count(name, None);
        eprintln!(
            "{name}: the same at 1, 2 and 4 threads ({:.0} s for the three runs)",
            started.elapsed().as_secs_f64()
        );
    }
}

/// A shipped depth-averaged scenario to its end at 1, 2 and 4 threads: its tables and
/// snapshots byte for byte the same.
fn depth_averaged_same_at_every_thread_count(path: &Path) {
    same_files_at_every_thread_count(path, &["csv", "geojson"], |options| {
        let Prepared::DepthAveraged(scene) = prepare_model(path, &[]).expect("builds") else {
            panic!("{}: not a depth-averaged scene", path.display());
        };
        let outcome = run_depth_averaged(*scene, options, &mut |_, _| {}).expect("runs");
        assert!(
            outcome.summary.error.is_none(),
            "{:?}",
            outcome.summary.error
        );
    });
}

#[test]
fn the_shipped_depth_averaged_scenarios_are_the_same_at_1_2_and_4_threads() {
    for path in ["avaAlr", "avaWog"] {
        for bed in ["coulomb", "voellmy"] {
            let name = format!("{path}_depth_averaged_{bed}");
            let file = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("scenarios")
                .join(format!("{name}.toml"));
            depth_averaged_same_at_every_thread_count(&file);
        }
    }
}

#[test]
fn the_dam_scene_hands_the_approach_over_to_the_slice() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/avaAlr_dam.toml");
    let Prepared::HandOver(plan) = prepare_model(&file, &[]).expect("builds") else {
        panic!("avaAlr_dam runs a hand-over");
    };
    let station = plan.approach.scenario.stations.last().expect("a station");
    assert_eq!(station.name.as_deref(), Some("hand-over"));
    assert_eq!(station.s, 2450.5);
}

/// The resolved dam scene puts at least ten particles through the deepest flow its approach
/// hands over, with a sound speed at least ten times the fastest inflow (a density error of
/// about 1 %, Monaghan 1994): the two conditions on what enters its slice, read from the
/// approach's own hydrograph rather than from the scenario's comment. (Inside the slice the
/// first particles to enter reach 32.6 m/s, c/9.2: docs/validation.md.)
#[test]
fn the_resolved_dam_scene_resolves_the_flow_it_is_handed() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/avaAlr_dam_resolved.toml");
    let Prepared::HandOver(plan) = prepare_model(&file, &[]).expect("builds") else {
        panic!("avaAlr_dam_resolved runs a hand-over");
    };
    let scenario = talus::scenario::Scenario::load(&file).expect("loads");
    let numerics = scenario.numerics.expect("a [numerics] table");
    let (dx, c) = (numerics.dx, numerics.sound_speed);
    let dir = tempfile::tempdir().expect("a temporary directory");
    let options = RunOptions {
        out_dir: dir.path().join("approach"),
        threads: 2,
        force: false,
        interrupt: None,
        checkpoint_every: None,
    };
    run_depth_averaged(*plan.approach, &options, &mut |_, _| {}).expect("the approach runs");
    let text = std::fs::read_to_string(options.out_dir.join("hydrographs.csv")).expect("written");
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let (station, depth, speed) = (col("station"), col("depth_m"), col("speed_m_s"));
    let (mut h_max, mut u_max) = (0.0f64, 0.0f64);
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        if cells[station] != "hand-over" {
            continue;
        }
        h_max = h_max.max(cells[depth].parse().expect("a depth"));
        u_max = u_max.max(cells[speed].parse().expect("a speed"));
    }
    assert!(h_max / dx >= 10.0, "{h_max} m deep at Δx = {dx} m");
    assert!(c >= 10.0 * u_max, "c = {c} m/s against {u_max} m/s");
}

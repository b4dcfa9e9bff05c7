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
        };
        assert!(filled, "{}: no particles and no inflow", path.display());
        built.push(path);
    }
    // The eleven shipped at the time of writing; a scenario removed by mistake shows here.
    assert!(built.len() >= 11, "{built:?}");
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
    let mut outputs = Vec::new();
    for threads in [1, 2, 4] {
        let mut scene = prepare(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        if let Some(seconds) = seconds {
            scene.scenario.end.time = seconds;
        }
        let dir = tempfile::tempdir().expect("temp dir");
        let options = RunOptions {
            out_dir: dir.path().to_path_buf(),
            threads,
            force: false,
            interrupt: None,
            checkpoint_every: None,
        };
        let outcome = run_scene(scene, &options, &mut |_, _| {}).expect("runs");
        assert!(outcome.failure.is_none(), "{name}: {:?}", outcome.failure);
        let mut files = Vec::new();
        for entry in walk(dir.path()) {
            let rel = entry.strip_prefix(dir.path()).unwrap().to_path_buf();
            let keep = rel.extension().is_some_and(|e| e == "csv" || e == "vtp");
            if keep {
                files.push((rel, std::fs::read(&entry).unwrap()));
            }
        }
        files.sort();
        assert!(files.len() >= 3, "{name}: only {files:?} written");
        outputs.push((threads, files, outcome.summary.steps));
    }
    let (_, base, steps) = &outputs[0];
    for (threads, files, s) in &outputs[1..] {
        assert_eq!(s, steps, "{name}: steps at {threads} threads");
        assert_eq!(
            files.len(),
            base.len(),
            "{name}: files at {threads} threads"
        );
        for ((path, a), (_, b)) in base.iter().zip(files) {
            assert!(
                a == b,
                "{name}: {} differs at {threads} threads",
                path.display()
            );
        }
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
/// runs only the scenarios whose names contain `lachamp`, so a long run can be taken in parts.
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
        names.retain(|n| n.contains(&part));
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
    let mut outputs = Vec::new();
    for threads in [1, 2, 4] {
        let Prepared::DepthAveraged(scene) = prepare_model(path, &[]).expect("builds") else {
            panic!("{}: not a depth-averaged scene", path.display());
        };
        let dir = tempfile::tempdir().expect("temp dir");
        let options = RunOptions {
            out_dir: dir.path().to_path_buf(),
            threads,
            force: false,
            interrupt: None,
            checkpoint_every: None,
        };
        let outcome = run_depth_averaged(*scene, &options, &mut |_, _| {}).expect("runs");
        assert!(
            outcome.summary.error.is_none(),
            "{:?}",
            outcome.summary.error
        );
        let mut files = Vec::new();
        for entry in walk(dir.path()) {
            let rel = entry.strip_prefix(dir.path()).unwrap().to_path_buf();
            if rel
                .extension()
                .is_some_and(|e| e == "csv" || e == "geojson")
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
fn the_hand_over_approach_builds_as_a_depth_averaged_scene() {
    // Its second step reads the first's run directory, so only the first builds on a clean
    // checkout.
    let file =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/hand_over/avaAlr_approach.toml");
    let Prepared::DepthAveraged(scene) = prepare_model(&file, &[]).expect("builds") else {
        panic!("the approach runs the depth-averaged model");
    };
    assert_eq!(
        scene.scenario.stations[0].name.as_deref(),
        Some("hand-over")
    );
}

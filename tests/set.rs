//! `talus run --set KEY=VALUE` end to end: a key set takes effect and is recorded, a key that
//! does not fit is refused with the key named as given; and a run directory's resolved
//! scenario, which names its input files from the run directory with their SHA-256, runs
//! again from another working directory after its project folder was moved.

mod common;

use std::path::Path;

use common::{talus, talus_ok, write};
use talus::scenario::Scenario;

const TINY: &str = include_str!("scenes/tiny.toml");

fn summary(run: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap()
}

fn read(path: impl AsRef<Path>) -> String {
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn a_key_set_on_the_command_line_takes_effect_and_is_recorded() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "tiny.toml", TINY);
    assert!(
        TINY.contains("[end]\ntime = 0.05\n"),
        "the file's own end time"
    );
    talus_ok(
        &[
            "run",
            "tiny.toml",
            "-o",
            "out",
            "-q",
            "--no-report",
            "--set",
            "end.time=0.02",
            "--set",
            "structure[1].height = 0.05",
        ],
        dir.path(),
    );
    let run = dir.path().join("out");
    let s = summary(&run);
    assert_eq!(s["end_time_s"], 0.02);
    assert_eq!(s["stop_reason"], "end time 0.02 s reached");
    assert_eq!(
        s["overrides"],
        serde_json::json!(["--set end.time=0.02", "--set structure[1].height = 0.05"])
    );
    let rows = common::data_rows(&read(run.join("timeseries.csv")));
    assert_eq!(rows.len(), 3, "t = 0, 0.01, 0.02");
    // The resolved scenario holds the values and lists the keys set.
    let resolved = read(run.join("scenario.resolved.toml"));
    let again = Scenario::parse(&resolved, Path::new("resolved")).unwrap();
    assert_eq!(again.end.time, 0.02);
    assert_eq!(again.structures[0].height, 0.05);
    assert!(
        resolved.contains("\n#   --set end.time=0.02\n#   --set structure[1].height = 0.05\n"),
        "{resolved}"
    );
    // It runs again as it is, without the keys given again, to the same rows.
    talus_ok(
        &[
            "run",
            "out/scenario.resolved.toml",
            "-o",
            "again",
            "-q",
            "--no-report",
        ],
        dir.path(),
    );
    assert_eq!(
        read(dir.path().join("again/timeseries.csv")),
        read(run.join("timeseries.csv"))
    );
}

#[test]
fn a_key_that_does_not_fit_is_refused_naming_it_as_given() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "tiny.toml", TINY);
    let refused = |flags: &[&str]| {
        let out = talus(
            &[&["run", "tiny.toml", "-o", "out", "-q"][..], flags].concat(),
            dir.path(),
        );
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        assert_eq!(out.status.code(), Some(2), "{flags:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(!dir.path().join("out").exists(), "no run directory made");
        stderr
    };
    for (setting, expected) in [
        (
            "numerics.not_a_key=1",
            "unknown field `not_a_key`, expected one of `dx`",
        ),
        (
            "nosuch.key=1",
            "unknown field `nosuch`, expected one of `title`",
        ),
        (
            "numerics.dx=\"a\"",
            "invalid type: string \"a\", expected f64",
        ),
        (
            "numerics.dx=true",
            "invalid type: boolean `true`, expected f64",
        ),
        ("numerics.dx=-0.01", "numerics.dx must be a positive number"),
        (
            "structure[2].height=0.1",
            "the scenario has 1 [[structure]] entries",
        ),
        (
            "release.thickness=0.1",
            "`release` is a list ([[release]]): name an entry, as in release[1].thickness",
        ),
    ] {
        let stderr = refused(&["--set", setting]);
        assert!(
            stderr.contains(&format!("tiny.toml: --set {setting}: {expected}")),
            "{setting}: {stderr}"
        );
    }
    // Malformed: refused as the command line is read.
    for (setting, expected) in [
        ("numerics.dx", "expected KEY=VALUE"),
        ("numerics.dx=abc", "the value is not TOML"),
        ("numerics..dx=1", "`numerics..dx` is not a dotted key"),
    ] {
        let stderr = refused(&["--set", setting]);
        assert!(
            stderr.contains(&format!("'{setting}' for '--set <KEY=VALUE>': {expected}")),
            "{setting}: {stderr}"
        );
    }
}

/// The shipped real-path scenario and its three input files copied into a project folder, run
/// for 0.2 s (set on the command line); the project folder then moved, and the run directory's
/// resolved scenario run from another working directory: the same scenario, the same results.
#[test]
fn an_archived_run_directory_runs_again_from_elsewhere() {
    let tmp = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let project = tmp.path().join("project");
    let terrain = "terrain/avaframe/avaAlr";
    std::fs::create_dir_all(project.join("scenarios")).unwrap();
    std::fs::create_dir_all(project.join(terrain)).unwrap();
    std::fs::copy(
        root.join("scenarios/avaAlr_real_path.toml"),
        project.join("scenarios/avaAlr_real_path.toml"),
    )
    .unwrap();
    let inputs = [
        ("terrain.dem", "avaAlr_dem.asc"),
        ("terrain.path", "avaAlr_path_aimec.csv"),
        ("release[1].polygon", "avaAlr_vectors.geojson"),
    ];
    for (_, file) in inputs {
        std::fs::copy(
            root.join(terrain).join(file),
            project.join(terrain).join(file),
        )
        .unwrap();
    }
    talus_ok(
        &[
            "run",
            "scenarios/avaAlr_real_path.toml",
            "-o",
            "runs/short",
            "-q",
            "--no-report",
            "--set",
            "end.time=0.2",
            "--set",
            "output.interval=0.1",
        ],
        &project,
    );
    // Each input named from the run directory, with its SHA-256, in the resolved scenario and
    // in the summary.
    let run = project.join("runs/short");
    let resolved = read(run.join("scenario.resolved.toml"));
    let s = summary(&run);
    assert_eq!(s["end_time_s"], 0.2);
    for (k, (key, file)) in inputs.iter().enumerate() {
        let path = format!("../../{terrain}/{file}");
        let bytes = std::fs::read(project.join(terrain).join(file)).unwrap();
        let sha = talus::scenario::inputs::sha256_hex(&bytes);
        assert!(resolved.contains(&format!(" = \"{path}\"\n")), "{resolved}");
        assert!(
            resolved.contains(&format!("\n# sha256 {sha}  {path}\n")),
            "{resolved}"
        );
        assert_eq!(
            s["inputs"][k],
            serde_json::json!({"key": key, "path": path, "sha256": sha})
        );
    }
    // Moved, and run from elsewhere.
    let archive = tmp.path().join("archive");
    std::fs::create_dir(&archive).unwrap();
    std::fs::rename(&project, archive.join("project")).unwrap();
    let elsewhere = tmp.path().join("elsewhere");
    std::fs::create_dir(&elsewhere).unwrap();
    talus_ok(
        &[
            "run",
            "../archive/project/runs/short/scenario.resolved.toml",
            "-o",
            "again",
            "-q",
            "--no-report",
        ],
        &elsewhere,
    );
    let (archived, again) = (archive.join("project/runs/short"), elsewhere.join("again"));
    let scenario = |run: &Path| Scenario::load(&run.join("scenario.resolved.toml")).unwrap();
    assert_eq!(scenario(&archived), scenario(&again), "the same scenario");
    let (a, b) = (summary(&archived), summary(&again));
    assert_eq!(a["derived"]["particles"], b["derived"]["particles"]);
    assert_eq!(a["derived"]["wall_segments"], b["derived"]["wall_segments"]);
    assert_eq!(a["inputs"][0]["sha256"], b["inputs"][0]["sha256"]);
    for table in ["timeseries.csv", "envelopes.csv"] {
        assert_eq!(
            read(archived.join(table)),
            read(again.join(table)),
            "{table}"
        );
    }
}

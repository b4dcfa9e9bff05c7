//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use talus::measure::FlowRecord;
use talus::run::{RunOptions, RunOutcome, run_scene};
use talus::scenario::{Scenario, Scene};

/// Builds the scene of a scenario given as TOML text.
pub fn scene(toml: &str) -> Scene {
    let path = Path::new("inline.toml");
    let scenario = Scenario::parse(toml, path).expect("scenario parses");
    Scene::build(scenario, path).expect("scene builds")
}

/// Runs a scenario given as TOML text into a temporary directory.
pub fn run(toml: &str, threads: usize) -> (RunOutcome, tempfile::TempDir) {
    let dir = tempfile::tempdir().expect("temp dir");
    let opts = RunOptions {
        out_dir: dir.path().to_path_buf(),
        threads,
        force: false,
        interrupt: None,
        checkpoint_every: None,
    };
    let outcome = run_scene(scene(toml), &opts, &mut |_, _| {}).expect("run");
    (outcome, dir)
}

/// Front position at time `t` (s), interpolated between records.
pub fn front_at(records: &[FlowRecord], t: f64) -> f64 {
    let k = records.partition_point(|r| r.time < t);
    assert!(k > 0 && k < records.len(), "time {t} outside the records");
    let (a, b) = (&records[k - 1], &records[k]);
    a.front + (b.front - a.front) * (t - a.time) / (b.time - a.time)
}

/// The numeric rows of a talus CSV: `#` definition lines and the column-name line skipped.
pub fn data_rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect())
        .collect()
}

/// The data rows of a talus CSV as cells (for tables with text columns).
pub fn data_rows_mixed(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

/// `talus ARGS` run in `dir`, to its end.
pub fn talus(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_talus"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("talus runs")
}

/// `talus ARGS` run in `dir`, which must succeed (its stderr is the failure's message).
pub fn talus_ok(args: &[&str], dir: &Path) -> Output {
    let out = talus(args, dir);
    assert!(
        out.status.success(),
        "talus {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Writes `text` into `dir/name` and returns its path.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

//! The `talus` command line end to end: a tiny run and its files, and every bad input.

mod common;

use std::path::Path;
use std::process::Command;

use common::{talus, write};

const TINY: &str = include_str!("scenes/tiny.toml");

#[test]
fn tiny_run_writes_every_output_with_its_definitions() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "tiny.toml", TINY);
    let out = talus(
        &["run", "tiny.toml", "-o", "out", "--threads", "2"],
        dir.path(),
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    // The start-up report names the derived numerics.
    for what in [
        "particles",
        "h = ",
        "particle mass",
        "acoustic",
        "force",
        "viscous",
    ] {
        assert!(
            stderr.contains(what),
            "start-up report lacks `{what}`: {stderr}"
        );
    }
    let run = dir.path().join("out");
    // The resolved scenario parses again and has every default filled.
    let resolved = std::fs::read_to_string(run.join("scenario.resolved.toml")).unwrap();
    let again = talus::scenario::Scenario::parse(&resolved, Path::new("resolved"))
        .expect("resolved scenario parses");
    assert_eq!(again.numerics.as_ref().map(|n| n.h_factor), Some(1.2));
    assert!(
        again.structures[0].crest_width.is_some(),
        "derived default written"
    );
    assert!(resolved.contains("zeta_max_rest = 150.0"));
    // summary.json
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "completed");
    assert!(summary["steps"].as_u64().unwrap() > 10);
    assert!((summary["end_time_s"].as_f64().unwrap() - 0.05).abs() < 1e-12);
    let n = summary["particles"]["initial"].as_u64().unwrap();
    // Ground length 0.2 m · √(1 + 0.6²) = 0.233 m → 23 columns, 0.04 m → 4 layers.
    assert_eq!(n, 23 * 4);
    assert_eq!(
        summary["mass_balance"]["relative_error"].as_f64().unwrap(),
        0.0
    );
    assert!(
        summary["runout"]["definition"]
            .as_str()
            .unwrap()
            .contains("neighbours")
    );
    assert!(summary["runout"]["runout_s_m"].as_f64().unwrap() > 0.2);
    assert!(summary["guards"]["wall_guard"].is_u64());
    assert!(summary["run"]["wall_time_s"].as_f64().unwrap() > 0.0);
    for k in ["acoustic", "force", "viscous"] {
        assert!(
            summary["derived"]["initial_time_step_limits_s"]
                .get(k)
                .is_some()
        );
    }
    // timeseries.csv: defined columns, one row per interval.
    let series = std::fs::read_to_string(run.join("timeseries.csv")).unwrap();
    let header = series.lines().find(|l| !l.starts_with('#')).unwrap();
    let columns: Vec<&str> = header.split(',').collect();
    for c in &columns {
        assert!(
            series.contains(&format!("# {c}: ")),
            "column {c} has no definition"
        );
    }
    let rows = common::data_rows(&series);
    assert_eq!(rows.len(), 6, "t = 0, 0.01, …, 0.05");
    assert!(rows.iter().all(|r| r.len() == columns.len()));
    let mass = columns.iter().position(|c| *c == "mass_kg_per_m").unwrap();
    assert!(rows.iter().all(|r| r[mass] == rows[0][mass]));
    let env = std::fs::read_to_string(run.join("envelopes.csv")).unwrap();
    let header = env.lines().find(|l| !l.starts_with('#')).unwrap();
    assert_eq!(
        header,
        "s_m,z_m,max_pressure_kpa,max_mean_speed_m_s,max_speed_m_s,max_depth_m"
    );
    for c in header.split(',') {
        assert!(
            env.contains(&format!("# {c}: ")),
            "column {c} has no definition"
        );
    }
    // structures.csv: the weir, defined, one row per interval; summarised.
    let loads = std::fs::read_to_string(run.join("structures.csv")).unwrap();
    assert!(loads.contains("# w1 is `structure 1`"));
    let header = loads.lines().find(|l| !l.starts_with('#')).unwrap();
    assert_eq!(
        header,
        "t_s,w1_fx_N_per_m,w1_fz_N_per_m,w1_normal_N_per_m,w1_particles,w1_pmax_Pa"
    );
    assert_eq!(loads.lines().filter(|l| !l.starts_with('#')).count(), 1 + 6);
    assert_eq!(summary["structures"][0]["name"], "structure 1");
    assert!(summary["structures"][0]["impulse_n_s_per_m"].is_number());
    // Snapshots: t = 0, every second row and the last, listed in the collection.
    let pvd = std::fs::read_to_string(run.join("particles.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 4);
    for line in pvd.lines().filter(|l| l.contains("<DataSet")) {
        let file = line
            .split("file=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        let vtp = std::fs::read(run.join(file)).unwrap();
        let names = [
            "velocity",
            "density",
            "pressure",
            "viscosity",
            "id",
            "speed",
        ];
        let data = talus::output::vtk::read_vtp(&vtp, &names).unwrap();
        assert_eq!(data.points.len() as u64, n, "{file}");
        assert_eq!(data.arrays.len(), names.len(), "{file}");
        assert!(vtp.ends_with(b"</VTKFile>\n"));
    }
}

#[test]
fn a_run_logged_to_a_file_prints_progress_lines_with_the_time_left() {
    // stderr is a pipe here, not a terminal: no bar, a line every --progress-every seconds.
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "tiny.toml", TINY);
    let out = talus(
        &[
            "run",
            "tiny.toml",
            "-o",
            "out",
            "--no-report",
            "--progress-every",
            "0.001",
        ],
        dir.path(),
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let lines: Vec<&str> = stderr
        .lines()
        .filter(|l| l.trim_start().starts_with("t = "))
        .collect();
    assert!(!lines.is_empty(), "no progress line: {stderr}");
    assert!(
        lines.iter().all(|l| l.contains("% )") || l.contains("%)")),
        "a line without the fraction done: {lines:?}"
    );
    assert!(
        lines
            .iter()
            .any(|l| l.contains("to the end time") && l.contains("comes to rest")),
        "no line says the time left, and that a run may end at rest: {lines:?}"
    );
}

#[test]
fn one_and_two_threads_give_identical_physics() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "tiny.toml", TINY);
    let mut summaries = Vec::new();
    for threads in ["1", "2"] {
        let out_dir = format!("out{threads}");
        let out = talus(
            &[
                "run",
                "tiny.toml",
                "-o",
                &out_dir,
                "--threads",
                threads,
                "-q",
            ],
            dir.path(),
        );
        assert!(out.status.success());
        let run = dir.path().join(&out_dir);
        let mut s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(s["run"]["threads"].as_u64().unwrap().to_string(), threads);
        s.as_object_mut().unwrap().remove("run");
        summaries.push((
            s,
            std::fs::read(run.join("timeseries.csv")).unwrap(),
            std::fs::read(run.join("snapshots/particles_00003.vtp")).unwrap(),
        ));
    }
    assert_eq!(
        summaries[0].0, summaries[1].0,
        "summary.json physics fields"
    );
    assert!(summaries[0].1 == summaries[1].1, "timeseries.csv bytes");
    assert!(summaries[0].2 == summaries[1].2, "last snapshot bytes");
}

#[test]
fn a_run_that_goes_wrong_says_why_and_keeps_its_files() {
    let dir = tempfile::tempdir().unwrap();
    // A speed of sound far too low for the flow: the density leaves its band.
    let text = TINY
        .replace("sound_speed = 20.0", "sound_speed = 0.5")
        .replace("time = 0.05", "time = 1.0");
    write(dir.path(), "bad.toml", &text);
    let out = talus(&["run", "bad.toml", "-o", "out", "-q"], dir.path());
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("particle") && stderr.contains("density") && stderr.contains("t = "),
        "{stderr}"
    );
    let run = dir.path().join("out");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "failed");
    assert!(
        summary["error"]
            .as_str()
            .unwrap()
            .contains("max_density_deviation")
    );
    let rows = std::fs::read_to_string(run.join("timeseries.csv")).unwrap();
    assert!(
        rows.lines().filter(|l| !l.starts_with('#')).count() >= 2,
        "rows kept"
    );
    assert!(run.join("particles.pvd").exists() && run.join("scenario.resolved.toml").exists());
}

#[test]
fn a_run_directory_holds_one_run_and_force_keeps_the_users_files() {
    let dir = tempfile::tempdir().unwrap();
    let with_station = TINY.replace("[end]", "[[station]]\ns = 0.15\ntimes = [0.02]\n[end]");
    write(dir.path(), "station.toml", &with_station);
    write(dir.path(), "tiny.toml", TINY);
    let first = talus(&["run", "station.toml", "-o", "out", "-q"], dir.path());
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let run = dir.path().join("out");
    let summary = std::fs::read(run.join("summary.json")).unwrap();
    // A second run into it is refused, and changes nothing there.
    let again = talus(&["run", "tiny.toml", "-o", "out", "-q"], dir.path());
    let err = String::from_utf8_lossy(&again.stderr);
    assert_eq!(again.status.code(), Some(2), "{err}");
    assert!(
        err.contains("the run directory out is not empty")
            && err.contains("--force")
            && err.contains("-o"),
        "{err}"
    );
    assert_eq!(std::fs::read(run.join("summary.json")).unwrap(), summary);
    // Refused before the scene is built: a scenario whose DEM is missing is not even read.
    let missing = TINY.replace(
        "points = [[0.0, 0.5], [0.5, 0.2], [1.0, 0.15]]",
        "dem = \"missing.asc\"\npath = \"missing.csv\"",
    );
    write(dir.path(), "dem.toml", &missing);
    let early = talus(&["run", "dem.toml", "-o", "out", "-q"], dir.path());
    let err = String::from_utf8_lossy(&early.stderr);
    assert!(
        err.contains("is not empty") && !err.contains("missing.asc"),
        "{err}"
    );
    // With --force, what the first run wrote goes (the station's profiles too: the second run
    // has none), and the user's own files stay.
    write(&run, "notes.txt", "field visit 2026-03-02");
    write(&run.join("plots"), "sketch.txt", "mine");
    let forced = talus(
        &["run", "tiny.toml", "-o", "out", "-q", "--force"],
        dir.path(),
    );
    assert!(
        forced.status.success(),
        "{}",
        String::from_utf8_lossy(&forced.stderr)
    );
    assert_eq!(
        std::fs::read_to_string(run.join("notes.txt")).unwrap(),
        "field visit 2026-03-02"
    );
    assert!(run.join("plots/sketch.txt").exists());
    assert!(
        !run.join("velocity_profiles.csv").exists(),
        "the earlier run's file is removed"
    );
    assert!(run.join("report.html").exists() && run.join("summary.json").exists());
    let resolved = std::fs::read_to_string(run.join("scenario.resolved.toml")).unwrap();
    assert!(
        !resolved.contains("[[station]]"),
        "the second run's scenario"
    );
}

/// Starts `talus run SCENARIO -o OUT` (and `extra` arguments) in `dir`, sends it `signal`
/// (`-INT`, `-TERM`) once it has written three rows and waits for it to exit: its exit status
/// and stderr. No summary exists before the signal. Every wait is bounded.
#[cfg(unix)]
fn signal_a_run(
    dir: &Path,
    scenario: &str,
    out: &str,
    extra: &[&str],
    signal: &str,
) -> (std::process::ExitStatus, String) {
    use std::io::Read as _;
    use std::time::{Duration, Instant};
    let mut child = Command::new(env!("CARGO_BIN_EXE_talus"))
        .args(["run", scenario, "-o", out])
        .args(extra)
        .current_dir(dir)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("talus starts");
    let run = dir.join(out);
    let started = Instant::now();
    let rows = |run: &Path| {
        std::fs::read_to_string(run.join("timeseries.csv"))
            .map(|t| common::data_rows(&t).len())
            .unwrap_or(0)
    };
    while rows(&run) < 3 {
        if started.elapsed() > Duration::from_secs(60) || child.try_wait().unwrap().is_some() {
            let _ = child.kill();
            panic!("the run did not get going ({} rows)", rows(&run));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(
        !run.join("summary.json").exists(),
        "no summary while it runs"
    );
    let pid = child.id().to_string();
    let sent = Command::new("kill").args([signal, &pid]).status().unwrap();
    assert!(sent.success());
    let sent_at = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if sent_at.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            panic!("the run did not stop after {signal}");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let mut stderr = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut stderr)
        .unwrap();
    (status, stderr)
}

/// Sends `signal` to a run of a scene that would go on for a long time: the run stops after
/// its step, writes every result with the status `interrupted` and exits 130; `talus report`
/// then reads it.
#[cfg(unix)]
fn interrupt_a_run(signal: &str) {
    let dir = tempfile::tempdir().unwrap();
    let long = TINY
        .replace("time = 0.05", "time = 1000.0")
        .replace("snapshot_every = 2", "snapshot_every = 20");
    write(dir.path(), "long.toml", &long);
    let (status, stderr) =
        signal_a_run(dir.path(), "long.toml", "out", &["--threads", "1"], signal);
    let run = dir.path().join("out");
    assert_eq!(status.code(), Some(130), "{signal}: {stderr}");
    assert!(
        stderr.contains("the run was interrupted at t = "),
        "{stderr}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "interrupted");
    assert!(
        summary["stop_reason"]
            .as_str()
            .unwrap()
            .starts_with("interrupted at t = ")
    );
    // The last row is the state it stopped at, as the summary says; the envelopes, the last
    // snapshot and the report are written; no temporary is left.
    let end = summary["end_time_s"].as_f64().unwrap();
    assert!(end > 0.0 && end < 1000.0, "{end}");
    let series = common::data_rows(&std::fs::read_to_string(run.join("timeseries.csv")).unwrap());
    assert_eq!(series.last().unwrap()[0], end);
    let pvd = std::fs::read_to_string(run.join("particles.pvd")).unwrap();
    assert!(pvd.contains(&format!("timestep=\"{end}\"")), "{pvd}");
    assert!(run.join("envelopes.csv").exists() && run.join("report.html").exists());
    for entry in std::fs::read_dir(&run).unwrap() {
        let name = entry.unwrap().file_name();
        assert!(!name.to_string_lossy().starts_with('.'), "{name:?} left");
    }
    // `talus report` rebuilds the report of the interrupted run, saying so.
    std::fs::remove_file(run.join("report.html")).unwrap();
    let report = talus(&["report", "out"], dir.path());
    assert!(
        report.status.success(),
        "{}",
        String::from_utf8_lossy(&report.stderr)
    );
    let html = std::fs::read_to_string(run.join("report.html")).unwrap();
    assert!(
        html.contains("Status: <b>interrupted</b>") && html.contains("was interrupted at t = ")
    );
}

#[cfg(unix)]
#[test]
fn sigint_stops_a_run_that_then_writes_everything_and_exits_130() {
    interrupt_a_run("-INT");
}

#[cfg(unix)]
#[test]
fn sigterm_stops_a_run_as_sigint_does() {
    interrupt_a_run("-TERM");
}

/// A run stopped by SIGINT leaves a checkpoint; `talus resume` takes it to the end, at another
/// thread count, and every table and snapshot is byte for byte the run made in one go. The
/// run's length is set on the command line (`--set`): resume sets it again.
#[cfg(unix)]
#[test]
fn talus_resume_ends_a_run_stopped_by_sigint_as_the_run_in_one_go() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "scene.toml", TINY);
    // About 2.5 s of wall time in one go: long enough to be stopped after three rows.
    let set = ["--set", "end.time=3.0", "--set", "output.snapshot_every=20"];
    let mut one_go = vec!["run", "scene.toml", "-o", "whole", "-q", "--no-report"];
    one_go.extend(set);
    assert!(talus(&one_go, dir.path()).status.success());
    let mut extra = vec!["--threads", "1", "--checkpoint-every", "0.5", "--no-report"];
    extra.extend(set);
    let (status, stderr) = signal_a_run(dir.path(), "scene.toml", "parts", &extra, "-INT");
    assert_eq!(status.code(), Some(130), "{stderr}");
    assert!(
        stderr.contains("`talus resume parts` continues it"),
        "{stderr}"
    );
    let parts = dir.path().join("parts");
    assert!(parts.join("checkpoint.bin").exists());
    let resumed = talus(
        &["resume", "parts", "--threads", "2", "--no-report"],
        dir.path(),
    );
    let said = String::from_utf8_lossy(&resumed.stderr);
    assert!(resumed.status.success(), "{said}");
    assert!(said.contains("resuming parts (scene.toml) from its checkpoint at t = "));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(parts.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["status"], "completed");
    assert_eq!(summary["run"]["resumes"], 1);
    assert_eq!(
        summary["end_time_s"], 3.0,
        "the end time set on the command line"
    );
    assert_eq!(summary["overrides"][0], "--set end.time=3.0");
    assert!(!parts.join("checkpoint.bin").exists());
    let snapshots: Vec<String> = std::fs::read_dir(dir.path().join("whole/snapshots"))
        .unwrap()
        .map(|e| format!("snapshots/{}", e.unwrap().file_name().to_string_lossy()))
        .collect();
    assert!(snapshots.len() > 2);
    let tables = [
        "timeseries.csv",
        "structures.csv",
        "envelopes.csv",
        "particles.pvd",
        "scenario.resolved.toml",
    ];
    for file in tables.iter().map(|t| t.to_string()).chain(snapshots) {
        let a = std::fs::read(dir.path().join("whole").join(&file)).unwrap();
        let b = std::fs::read(parts.join(&file)).unwrap();
        assert!(a == b, "{file} differs");
    }
    // Nothing left to resume.
    let again = talus(&["resume", "parts"], dir.path());
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("wrote no checkpoint"));
}

/// Runs `talus run` on a scenario text and returns (exit code, stderr).
fn bad(text: &str, extra: &[(&str, &str)]) -> (Option<i32>, String) {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.toml", text);
    for (name, body) in extra {
        write(dir.path(), name, body);
    }
    let out = talus(&["run", "s.toml", "-o", "out", "-q"], dir.path());
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn assert_bad(text: &str, extra: &[(&str, &str)], needles: &[&str]) {
    let (code, stderr) = bad(text, extra);
    assert_eq!(code, Some(2), "exit code for bad input; stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for n in needles {
        assert!(stderr.contains(n), "message lacks `{n}`: {stderr}");
    }
}

#[test]
fn malformed_toml_names_the_line() {
    assert_bad(
        &TINY.replace("dx = 0.01", "dx = = 0.01"),
        &[],
        &["s.toml", "line 11"],
    );
}

#[test]
fn unknown_key_is_rejected() {
    assert_bad(
        &TINY.replace("dx = 0.01", "dx = 0.01\nsmoothing = 3"),
        &[],
        &["s.toml", "unknown field `smoothing`"],
    );
}

#[test]
fn negative_or_zero_lengths_are_rejected() {
    assert_bad(
        &TINY.replace("dx = 0.01", "dx = -0.01"),
        &[],
        &["s.toml", "numerics.dx", "positive"],
    );
    assert_bad(
        &TINY.replace("thickness = 0.04", "thickness = 0.0"),
        &[],
        &["release[1].thickness", "positive"],
    );
    assert_bad(
        &TINY.replace("height = 0.03", "height = 0.0"),
        &[],
        &["structure[1].height"],
    );
}

#[test]
fn release_outside_the_terrain_is_rejected() {
    assert_bad(
        &TINY.replace("s_end = 0.25", "s_end = 1.25"),
        &[],
        &["release[1]", "outside the terrain", "s = 1.25"],
    );
}

#[test]
fn a_kept_range_outside_the_profile_or_its_contents_is_rejected() {
    let keep = |range: &str| TINY.replace("[material]", &format!("keep = {range}\n[material]"));
    assert_bad(
        &keep("[0.5, 0.2]"),
        &[],
        &["s.toml", "terrain.keep = [0.5, 0.2]", "s_from < s_to"],
    );
    assert_bad(
        &keep("[0.0, 1.5]"),
        &[],
        &[
            "terrain.keep = [0, 1.5]",
            "within the profile's chainage, 0 m to 1 m",
        ],
    );
    // The release lies above the kept start: the terrain it stands on was cut off.
    assert_bad(
        &keep("[0.1, 1.0]"),
        &[],
        &[
            "release[1]",
            "outside the terrain, which runs from s = 0.1 m",
        ],
    );
    // The structure stands below the kept end.
    assert_bad(
        &keep("[0.0, 0.7]"),
        &[],
        &["structure[1]", "inside the profile (0 m to 0.7 m)"],
    );
}

#[test]
fn release_inside_a_wall_is_rejected() {
    assert_bad(
        &TINY.replace("s_start = 0.05\ns_end = 0.25", "s_start = 0.7\ns_end = 0.9"),
        &[],
        &["release[1]", "structure[1]", "inside a wall"],
    );
}

#[test]
fn missing_files_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let out = talus(&["run", "nowhere.toml"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("nowhere.toml"));
    let text = TINY.replace(
        "points = [[0.0, 0.5], [0.5, 0.2], [1.0, 0.15]]",
        "csv = \"profile.csv\"",
    );
    assert_bad(&text, &[], &["profile.csv", "cannot read"]);
    // The cause is said once: the terrain and scenario errors carry it in their message, not
    // also as a source that the `{:#}` chain would print again.
    let (_, stderr) = bad(&text, &[]);
    assert_eq!(stderr.matches("cannot read").count(), 1, "{stderr}");
}

#[test]
fn a_profile_that_is_not_monotonic_names_the_line() {
    let text = TINY.replace(
        "points = [[0.0, 0.5], [0.5, 0.2], [1.0, 0.15]]",
        "csv = \"profile.csv\"",
    );
    let csv = "# a comment\ns_m,z_m\n0.0,0.5\n0.5,0.2\n0.4,0.18\n1.0,0.15\n";
    assert_bad(
        &text,
        &[("profile.csv", csv)],
        &["profile.csv", "line 5", "s = 0.4 m follows s = 0.5 m"],
    );
    assert_bad(
        &TINY.replace("[0.5, 0.2], [1.0, 0.15]", "[0.5, 0.2], [0.5, 0.15]"),
        &[],
        &["terrain.points", "point 3", "grow strictly"],
    );
    let garbled = "s_m,z_m\n0.0,0.5\n0.5,abc\n";
    assert_bad(
        &text,
        &[("profile.csv", garbled)],
        &["profile.csv", "line 3", "expected a number"],
    );
}

#[test]
fn profile_command_writes_the_profile_and_its_plot() {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("terrain/avaframe/avaWog");
    let dem = root.join("avaWog_dem.asc");
    let path = root.join("avaWog_path_aimec.csv");
    let out = talus(
        &[
            "profile",
            "--dem",
            dem.to_str().unwrap(),
            "--path",
            path.to_str().unwrap(),
            "-o",
            "p.csv",
            "--plot",
            "p.svg",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.path().join("p.csv")).unwrap();
    let header = csv.lines().find(|l| !l.starts_with('#')).unwrap();
    assert_eq!(header, "s_m,x_m,y_m,z_m,slope_deg");
    for c in header.split(',') {
        assert!(
            csv.contains(&format!("# {c}")) || csv.contains(&format!(", {c}")),
            "{c} undefined"
        );
    }
    // Default spacing: half a cell of 4.997678230579 m.
    let rows = common::data_rows(&csv);
    assert!((rows[1][0] - 2.499).abs() < 1e-3);
    assert!(rows.windows(2).all(|w| w[1][0] > w[0][0]));
    let svg = std::fs::read_to_string(dir.path().join("p.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("<polyline") && svg.contains("chainage s (m)"));
    // A path off the DEM: a clear error and exit code 2.
    std::fs::write(
        dir.path().join("off.csv"),
        "x_m,y_m\n169393.3,362380.7\n180000.0,362380.7\n",
    )
    .unwrap();
    let out = talus(
        &[
            "profile",
            "--dem",
            dem.to_str().unwrap(),
            "--path",
            "off.csv",
        ],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("off.csv") && e.contains("leaves the DEM") && e.contains("chainage s ="),
        "{e}"
    );
}

/// Width and height of a PNG, from its IHDR chunk.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[1..4], b"PNG", "not a PNG");
    let be = |k: usize| u32::from_be_bytes([bytes[k], bytes[k + 1], bytes[k + 2], bytes[k + 3]]);
    (be(16), be(20))
}

#[test]
fn a_run_draws_its_plots_and_report_and_talus_report_rebuilds_them() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = TINY.replace(
        "[end]",
        "[[station]]\ns = 0.15\ntimes = [0.02]\nwindow = [0.02, 0.05]\n[end]",
    );
    write(dir.path(), "tiny.toml", &scenario);
    let out = talus(&["run", "tiny.toml", "-o", "out", "--quiet"], dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = dir.path().join("out");
    // The measurement tables carry their definitions.
    for (file, defines) in [
        ("probes.csv", "w1_velocity_m_s: depth-averaged velocity"),
        ("dead_zones.csv", "w1_length_m: dead-zone length"),
        (
            "velocity_profiles.csv",
            "eta_m: height of the layer's centre",
        ),
    ] {
        let text = std::fs::read_to_string(run.join(file)).unwrap();
        assert!(text.contains(defines), "{file} lacks `{defines}`");
        assert!(
            !common::data_rows_mixed(&text).is_empty(),
            "{file} has no rows"
        );
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
    let a = &summary["structures"][0]["assessment"];
    for key in [
        "k_peak",
        "k_momentum_balance",
        "probe_s_m",
        "dead_zone_max_length_m",
        "loaded_duration_s",
    ] {
        assert!(a.get(key).is_some(), "summary lacks assessment.{key}");
    }
    // Every plot exists as SVG (text as paths: no system font needed) and as a PNG of the
    // stated size that is not blank.
    let plots = run.join("plots");
    let mut n = 0;
    for entry in std::fs::read_dir(&plots).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "png") {
            n += 1;
            let bytes = std::fs::read(&path).unwrap();
            assert_eq!(png_size(&bytes), (960, 540), "{}", path.display());
            let img = resvg::tiny_skia::Pixmap::decode_png(&bytes).unwrap();
            let inked = img.pixels().iter().filter(|p| p.red() < 128).count();
            assert!(
                inked > 1000,
                "{} is nearly blank ({inked} dark pixels)",
                path.display()
            );
            let svg = std::fs::read_to_string(path.with_extension("svg")).unwrap();
            assert!(
                svg.contains("<path") && !svg.contains("<text"),
                "{}",
                path.display()
            );
        }
    }
    assert!(n >= 8, "{n} plots");
    let html = std::fs::read_to_string(run.join("report.html")).unwrap();
    for section in talus::output::report::SECTIONS {
        assert!(
            html.contains(&format!("<h2>{section}</h2>")),
            "report lacks {section}"
        );
    }
    assert_eq!(html.matches("data:image/png;base64,").count(), n);
    assert!(
        html.contains("Rankine"),
        "the report states the model's limits"
    );
    // `talus report` rebuilds the same report from the files alone.
    std::fs::remove_file(run.join("report.html")).unwrap();
    std::fs::remove_dir_all(&plots).unwrap();
    let summary_before = std::fs::read_to_string(run.join("summary.json")).unwrap();
    let out = talus(&["report", "out"], dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        std::fs::read_to_string(run.join("report.html")).unwrap(),
        html
    );
    assert_eq!(
        std::fs::read_to_string(run.join("summary.json")).unwrap(),
        summary_before
    );
    // A run directory without a summary is named in the error.
    let out = talus(&["report", "nowhere"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("summary.json"));
}

#[test]
fn converge_runs_each_spacing_and_option_and_charts_error_against_cost() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "tiny.toml", TINY);
    let out = talus(
        &[
            "converge",
            "tiny.toml",
            "--dx",
            "0.02,0.01",
            "--compare",
            "numerics.gradient_correction=true",
            "--tolerance",
            "50",
            "-o",
            "conv",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let conv = dir.path().join("conv");
    let csv = std::fs::read_to_string(conv.join("convergence.csv")).unwrap();
    assert!(csv.contains("# option: the TOML override") && csv.contains("error_<result>"));
    let rows = common::data_rows_mixed(&csv);
    assert_eq!(rows.len(), 4, "two spacings × (as given + one option)");
    // Coarse to fine within each option; the finer run has more particles.
    let particles = |k: usize| rows[k][2].parse::<u64>().unwrap();
    assert!(particles(1) > particles(0) && particles(3) > particles(2));
    let md = std::fs::read_to_string(conv.join("convergence.md")).unwrap();
    assert!(md.contains("Richardson extrapolation, order 1 assumed (two runs)"));
    assert!(md.contains("Coarsest spacing within the tolerance"));
    // One panel per result the scene has (runout and speed: no structure), two to a row,
    // and the legend below: the figure is as tall as it needs.
    let (width, height) = png_size(&std::fs::read(conv.join("convergence.png")).unwrap());
    assert!(width == 1200 && height > 400, "{width} × {height}");
    let svg = std::fs::read_to_string(conv.join("convergence.svg")).unwrap();
    assert!(svg.contains("<path"), "text as paths");
    // A malformed option, or one the scenario does not take (read as `talus run --set` reads
    // its keys), is named before any run.
    for (option, says) in [
        ("oops", "option `oops`: expected KEY=VALUE"),
        (
            "numerics.not_a_key=1",
            "tiny.toml: --compare numerics.not_a_key=1: unknown field `not_a_key`",
        ),
    ] {
        let args = ["converge", "tiny.toml", "--dx", "0.02", "--compare", option];
        let out = talus(&[&args[..], &["-o", "c2"]].concat(), dir.path());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(says), "{stderr}");
        assert!(!dir.path().join("c2").exists(), "no run before the check");
    }
}

/// `--before` reads an earlier convergence.csv (a missing one is named before any run), and
/// `talus validate --case` names a case that is not in the set, with the set's cases.
#[test]
fn converge_before_and_validate_case_name_their_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "tiny.toml", TINY);
    // Run twice into the same directory: a study replaces its own runs.
    for _ in 0..2 {
        let out = talus(
            &["converge", "tiny.toml", "--dx", "0.02,0.01", "-o", "first"],
            dir.path(),
        );
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let out = talus(
        &[
            "converge",
            "tiny.toml",
            "--dx",
            "0.02,0.01",
            "--before",
            "earlier=first/convergence.csv",
            "-o",
            "second",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let md = std::fs::read_to_string(dir.path().join("second/convergence.md")).unwrap();
    assert!(md.contains("- earlier: `first/convergence.csv`"), "{md}");
    // `--reuse` reads the completed runs of the same resolved scenario instead of running
    // them: their summaries (wall times included) and the study's table stay byte for byte;
    // a run of another spacing is run.
    let summary = |d: &str| std::fs::read(dir.path().join(d).join("summary.json")).unwrap();
    let before = summary("first/option0_dx0.010000");
    let table = std::fs::read(dir.path().join("first/convergence.csv")).unwrap();
    let out = talus(
        &[
            "converge",
            "tiny.toml",
            "--dx",
            "0.02,0.01",
            "--reuse",
            "-o",
            "first",
        ],
        dir.path(),
    );
    assert!(out.status.success());
    assert_eq!(summary("first/option0_dx0.010000"), before);
    assert_eq!(
        std::fs::read(dir.path().join("first/convergence.csv")).unwrap(),
        table
    );
    let out = talus(
        &[
            "converge",
            "tiny.toml",
            "--dx",
            "0.015,0.01",
            "--reuse",
            "-o",
            "first",
        ],
        dir.path(),
    );
    assert!(out.status.success());
    assert_eq!(summary("first/option0_dx0.010000"), before);
    assert!(
        dir.path()
            .join("first/option0_dx0.015000/summary.json")
            .exists()
    );
    let out = talus(
        &[
            "converge",
            "tiny.toml",
            "--dx",
            "0.02",
            "--before",
            "x=nope.csv",
            "-o",
            "third",
        ],
        dir.path(),
    );
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("--before nope.csv: no such file"));
    assert!(
        !dir.path().join("third").exists(),
        "no run before the bad file is found"
    );
    let out = talus(
        &["validate", "--quick", "--case", "flume", "-o", "v"],
        dir.path(),
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(
        err.contains(r#"no validation case "flume" in the quick set"#),
        "{err}"
    );
    assert!(
        err.contains("bagnold, paper_film, dam_break, depth_averaged, stream_on_wall"),
        "{err}"
    );
}

#[test]
fn bench_prints_one_row_per_case_size_and_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let out = talus(
        &[
            "bench",
            "--sizes",
            "1500,3000",
            "--threads",
            "1,2",
            "--steps",
            "2",
            "--repeats",
            "1",
            "--flow-time",
            "0.002",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 2 * 2 * 2, "{text}");
    for r in &rows {
        assert_eq!(r[3], "0.002", "{r:?}");
        let rate: f64 = r[4].parse().unwrap();
        let bytes: f64 = r[6].parse().unwrap();
        assert!(rate > 0.0 && bytes > 50.0, "{r:?}");
    }
}

/// The depth-averaged runout benchmark: a row per shipped path, and a runout on stderr that is
/// past the release and on the path (avaAlr's profile ends at s = 3889 m, avaWog's at 2527 m).
#[test]
fn bench_times_the_depth_averaged_runout_of_the_shipped_paths() {
    let dir = tempfile::tempdir().unwrap();
    let out = talus(
        &[
            "bench",
            "--cases",
            "depth_averaged",
            "--sizes",
            "60",
            "--threads",
            "1",
            "--repeats",
            "1",
        ],
        dir.path(),
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let text = String::from_utf8_lossy(&out.stdout);
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 2, "{text}");
    assert!(
        rows[0].starts_with("depth-averaged avaAlr,")
            && rows[1].starts_with("depth-averaged avaWog,")
    );
    let runouts: Vec<f64> = stderr
        .lines()
        .filter_map(|l| {
            l.split("runout s = ")
                .nth(1)?
                .split(' ')
                .next()?
                .parse()
                .ok()
        })
        .collect();
    assert_eq!(runouts.len(), 2, "{stderr}");
    assert!(runouts[0] > 1000.0 && runouts[0] < 3889.0, "{runouts:?}");
    assert!(runouts[1] > 1000.0 && runouts[1] < 2527.0, "{runouts:?}");
}

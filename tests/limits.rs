//! Inputs that would allocate without bound, run without end, or give a wrong answer without a
//! word: each refused with the key that drives it (exit 2), or named as a warning, before
//! anything large is allocated. Every command runs under a 4 GB address-space limit and a
//! 120 s timeout, so that an unchecked allocation or a hang fails the test instead of the
//! machine.

mod common;

use std::path::Path;
use std::process::Command;

use talus::scenario::{Scenario, Scene};
use talus::sph::SolverError;

/// `talus ARGS` in `dir` under `ulimit -v` (4 GB) and `timeout`: (exit code, stderr).
fn bounded_talus(args: &[&str], dir: &Path) -> (Option<i32>, String) {
    let out = Command::new("sh")
        .arg("-c")
        .arg(r#"ulimit -v 4000000; exec timeout 120 "$0" "$@""#)
        .arg(env!("CARGO_BIN_EXE_talus"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("sh runs");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The minimal scene at Δx = 1 cm: a 40 × 5 particle release, an inlet, a structure, a
/// station; Table 1's caps, whose fixed ζ⁰_max in Pa·s is what makes a tiny density give an
/// absurd viscous step (the scene's caps scale with ρ, and ν = ζ/ρ does not depend on it).
fn minimal() -> String {
    include_str!("scenes/minimal.toml")
        .replace("DX", "0.01")
        .replace("DENSITY", "1500.0")
        .replace(
            "RHEOLOGY",
            r#"{ kind = "mohr_coulomb", caps = "lachamp2002_table1" }"#,
        )
}

const INLET: &str = "[inflow]\nmass_rate = 7.0\nthickness = 0.04\n";

/// Runs `talus run` on `text` and checks it exits 2 naming every needle, without a panic.
fn refused(text: &str, needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), text).unwrap();
    let (code, stderr) = bounded_talus(&["run", "s.toml", "-o", "out", "-q"], dir.path());
    assert_eq!(code, Some(2), "exit code for bad input; stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for n in needles {
        assert!(stderr.contains(n), "message lacks `{n}`: {stderr}");
    }
}

fn build(text: &str) -> Result<Scene, String> {
    let path = Path::new("inline.toml");
    let s = Scenario::parse(text, path).map_err(|e| e.to_string())?;
    Scene::build(s, path).map_err(|e| e.to_string())
}

#[test]
fn the_minimal_scene_builds_without_warnings() {
    // The base every case below changes one key of: were it refused or warned about, the
    // cases would pass for the wrong reason.
    let scene = build(&minimal()).expect("builds");
    assert!(
        scene.derived.warnings.is_empty(),
        "{:?}",
        scene.derived.warnings
    );
    assert!(scene.derived.estimated_steps > 0);
}

#[test]
fn spacings_that_would_allocate_without_bound_are_refused() {
    // 1e-300: 8e299 bins along a 2 m profile; 1e-5: 2e8 particles in the release.
    refused(
        &minimal().replace("dx = 0.01", "dx = 1e-300"),
        &["numerics.dx = 1e-300", "bins", "would fit"],
    );
    refused(
        &minimal().replace("dx = 0.01", "dx = 1e-5"),
        &["guards.max_particles", "release[1]", "numerics.dx ≥"],
    );
    // A profile 1e7 m long at Δx = 1 cm: 4e8 bins.
    refused(
        &minimal().replace("[[0.0, 1.0], [2.0, 0.0]]", "[[0.0, 1e4], [1e7, 0.0]]"),
        &["numerics.dx", "terrain.keep", "bins"],
    );
    // An inlet feeding for a year at Δx = 1 cm: 2e11 particles.
    refused(
        &minimal().replace("time = 1.0", "time = 3.2e7"),
        &["guards.max_particles", "inflow"],
    );
}

#[test]
fn steps_of_1e_37_s_are_refused_before_the_run() {
    let no_inlet = minimal().replace(INLET, "");
    refused(
        &no_inlet.replace("density = 1500.0", "density = 1e-30"),
        &["guards.max_steps", "viscous", "material.density"],
    );
    refused(
        &no_inlet.replace(
            "sound_speed = 20.0",
            "sound_speed = 20.0\nviscous_factor = 1e-12",
        ),
        &["guards.max_steps", "numerics.viscous_factor"],
    );
}

#[test]
fn output_times_beyond_the_limit_are_refused() {
    refused(
        &format!("{}\n[output]\ninterval = 1e-9\n", minimal()),
        &["guards.max_output_times", "output.interval ≥ 1.000e-6"],
    );
}

#[test]
fn thread_counts_beyond_four_a_core_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), minimal()).unwrap();
    let (code, stderr) = bounded_talus(
        &["run", "s.toml", "-o", "out", "-q", "--threads", "100000"],
        dir.path(),
    );
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("100000 threads") && stderr.contains("at most"),
        "{stderr}"
    );
}

#[test]
fn a_grid_header_larger_than_its_file_is_refused_before_allocating() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("g.asc"),
        "ncols 10000\nnrows 10000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3 4\n",
    )
    .unwrap();
    std::fs::write(dir.path().join("p.csv"), "x,y\n1,1\n5,5\n").unwrap();
    let (code, stderr) = bounded_talus(
        &[
            "profile", "--dem", "g.asc", "--path", "p.csv", "-o", "out.csv",
        ],
        dir.path(),
    );
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("g.asc") && stderr.contains("10000 × 10000") && stderr.contains("at most"),
        "{stderr}"
    );
}

#[test]
fn a_sampling_spacing_of_a_nanometre_is_refused() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("terrain/avaframe/avaAlr");
    let (dem, path) = (
        root.join("avaAlr_dem.asc"),
        root.join("avaAlr_path_aimec.csv"),
    );
    let dir = tempfile::tempdir().unwrap();
    let (code, stderr) = bounded_talus(
        &[
            "profile",
            "--dem",
            dem.to_str().unwrap(),
            "--path",
            path.to_str().unwrap(),
            "--spacing",
            "1e-9",
            "-o",
            "out.csv",
        ],
        dir.path(),
    );
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("avaAlr_path_aimec.csv") && stderr.contains("terrain.spacing"),
        "{stderr}"
    );
}

#[test]
fn inputs_that_were_wrong_without_a_word_are_refused() {
    let m = minimal();
    // Two releases over the same ground: twice the mass.
    refused(
        &m.replace(
            "[[structure]]",
            "[[release]]\ns_start = 0.3\ns_end = 0.6\nthickness = 0.05\n[[structure]]",
        ),
        &["release[1]", "release[2]", "overlap"],
    );
    // A steady window shorter than the output interval.
    refused(
        &m.replace("time = 1.0", "time = 1.0\nsteady_window = 0.001"),
        &["end.steady_window", "output.interval"],
    );
    // An inlet thinner than half a row: carried as a whole row, 2.5 times slower.
    refused(
        &m.replace("thickness = 0.04", "thickness = 0.004"),
        &["inflow.thickness", "half a particle row"],
    );
    // One particle through the release's depth: a scene of a row has no depth to measure.
    refused(
        &m.replace("thickness = 0.05", "thickness = 0.012"),
        &["release[1].thickness", "one particle through the depth"],
    );
    // A station off the terrain, which wrote an empty file.
    refused(
        &m.replace("s = 1.4", "s = 5.0"),
        &["station[1].s", "outside"],
    );
    // Keys that did nothing: a third coordinate, an angle on a frictionless bed.
    refused(
        &m.replace("[[0.0, 1.0], [2.0, 0.0]]", "[[0.0, 1.0, 3.0], [2.0, 0.0]]"),
        &["two numbers (point 1), found 3"],
    );
    refused(
        &m.replace(
            "[numerics]",
            "[bed]\nfriction = { kind = \"none\", angle = 20.0 }\n[numerics]",
        ),
        &["takes no `angle`"],
    );
    // Voellmy's two coefficients, each named: missing, on another kind, out of range.
    let bed = |friction: &str| {
        m.replace(
            "[numerics]",
            &format!("[bed]\nfriction = {friction}\n[numerics]"),
        )
    };
    for (friction, says) in [
        (r#"{ kind = "voellmy", mu = 0.2 }"#, "needs `mu`"),
        (
            r#"{ kind = "voellmy", mu = 0.2, xi = 500.0, angle = 20.0 }"#,
            "not `angle`",
        ),
        (
            r#"{ kind = "coulomb", angle = 20.0, xi = 500.0 }"#,
            "takes no `mu` or `xi`",
        ),
        (
            r#"{ kind = "voellmy", mu = 0.2, xi = -1.0 }"#,
            "bed.friction.xi",
        ),
        (
            r#"{ kind = "voellmy", mu = -0.1, xi = 500.0 }"#,
            "bed.friction.mu",
        ),
    ] {
        refused(&bed(friction), &[says]);
    }
    refused(
        &m.replace("sound_speed = 20.0", "sound_speed = 20.0\nh_factor = 20.0"),
        &["numerics.h_factor"],
    );
}

#[test]
fn admissible_but_unresolved_inputs_are_named_warnings() {
    // Two particles through the release, an inlet of 1.3 rows carried as one, an inlet at
    // half the sound speed.
    let scene = build(
        &minimal()
            .replace("thickness = 0.05", "thickness = 0.02")
            .replace("thickness = 0.04", "thickness = 0.013")
            .replace("mass_rate = 7.0", "mass_rate = 150.0"),
    )
    .expect("builds");
    let w = &scene.derived.warnings;
    assert_eq!(w.len(), 3, "{w:?}");
    assert!(w[0].contains("release[1]: 2 particles through"), "{w:?}");
    assert!(
        w[1].contains("inflow.thickness = 0.013 m is carried as 1 rows"),
        "{w:?}"
    );
    // q/(ρ d) = 150/(1500 · 0.01) = 10 m/s, half of c = 20 m/s.
    assert!(w[2].contains("inlet speed 10.000 m/s is 50 %"), "{w:?}");
    // An inlet faster than sound is refused: 1500/(1500 · 0.04) = 25 m/s > 20 m/s.
    let Err(err) = build(&minimal().replace("mass_rate = 7.0", "mass_rate = 1500.0")) else {
        panic!("an inlet at 25 m/s with c = 20 m/s was accepted")
    };
    assert!(err.contains("beyond numerics.sound_speed"), "{err}");
}

#[test]
fn a_step_below_the_smallest_admissible_stops_the_run_and_keeps_its_files() {
    // At min_step_ratio = 0.99 the block's first steps hold (at rest, the first step is Δt₀),
    // and the acoustic limit C h/(c + |u|) falls below 0.99 Δt₀ once |u| > c/99 = 0.2 m/s.
    let text = minimal()
        .replace(INLET, "")
        .replace("time = 1.0", "time = 1.0\n[guards]\nmin_step_ratio = 0.99");
    let (outcome, dir) = common::run(&text, 1);
    let Some(SolverError::StepCollapsed {
        dt,
        smallest,
        binding,
        ..
    }) = &outcome.failure
    else {
        panic!("expected a collapsed step, got {:?}", outcome.failure)
    };
    assert!(
        dt < smallest && *binding == "acoustic",
        "{dt} {smallest} {binding}"
    );
    assert!(
        outcome
            .summary
            .stop_reason
            .contains("guards.min_step_ratio")
    );
    assert!(dir.path().join("timeseries.csv").exists() && dir.path().join("summary.json").exists());
}

#[test]
fn a_run_stops_at_guards_max_steps() {
    // Δt₀ = 1.5e-4 s (acoustic) gives ≈ 334 steps to 0.05 s, within 400; output times every
    // 5e-5 s cut every step to 5e-5 s, so the run needs 1000 and stops at 400.
    let text = minimal().replace(INLET, "").replace(
        "time = 1.0",
        "time = 0.05\n[output]\ninterval = 5e-5\nsnapshot_every = 0\n[guards]\nmax_steps = 400",
    );
    let (outcome, _dir) = common::run(&text, 1);
    assert!(
        matches!(
            outcome.failure,
            Some(SolverError::TooManySteps { step: 400, .. })
        ),
        "{:?}",
        outcome.failure
    );
    assert_eq!(outcome.summary.steps, 400);
}

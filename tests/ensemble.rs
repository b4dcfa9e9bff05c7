//! Ensembles and sizing: the ensemble file's checks, the draws, a resumed ensemble against
//! one run in one go, and `talus size` against a brute-force sweep.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use talus::ensemble::member::{finished, run_members};
use talus::ensemble::reduce::wilson;
use talus::ensemble::{EnsembleFile, Plan, reduce};
use talus::size::{Criterion, Sizing, size};

/// The shipped depth-averaged avaAlr scenario (about 0.3 s a run at Δs = 6 m on one core).
fn avaalr() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/avaAlr_depth_averaged_voellmy.toml")
}

/// An ensemble file in `dir` over the avaAlr scenario, with `body` after its first lines.
fn ensemble_file(dir: &Path, body: &str) -> PathBuf {
    let path = dir.join("ensemble.toml");
    let text = format!(
        "scenario = {:?}\nset = [\"depth_averaged.dx=6.0\"]\n{body}",
        avaalr().display().to_string()
    );
    std::fs::write(&path, text).expect("write the ensemble file");
    path
}

fn plan_of(path: &Path) -> Result<Plan, String> {
    let (file, text) = EnsembleFile::load(path).map_err(|e| e.to_string())?;
    file.plan(path, &text).map_err(|e| e.to_string())
}

#[test]
fn bad_variations_are_refused_naming_the_key() {
    let dir = tempfile::tempdir().expect("tempdir");
    for (body, key, says) in [
        (
            "members = 4\n[[vary]]\nkey = \"bed.friction.nonsense\"\nuniform = [0.1, 0.2]\n",
            "bed.friction.nonsense",
            "nonsense",
        ),
        (
            "members = 4\n[[vary]]\nkey = \"bed.friction.mu\"\nnormal = { mean = 0.2, sd = -0.05 }\n",
            "bed.friction.mu",
            "positive spread",
        ),
        (
            "members = 4\n[[vary]]\nkey = \"bed.friction.xi\"\nlognormal = { median = 2000.0, sigma = 0.0 }\n",
            "bed.friction.xi",
            "positive spread",
        ),
        (
            "sampling = \"grid\"\n[[vary]]\nkey = \"bed.friction.mu\"\nrange = { from = 0.3, to = 0.3, count = 3 }\n",
            "bed.friction.mu",
            "empty",
        ),
        (
            "members = 4\n[[vary]]\nkey = \"bed.friction.mu\"\nvalues = []\n",
            "bed.friction.mu",
            "empty",
        ),
        (
            "members = 4\n[[vary]]\nkey = \"bed.friction.mu\"\nuniform = [0.3, 0.1]\n",
            "bed.friction.mu",
            "empty",
        ),
        (
            "sampling = \"grid\"\n[[vary]]\nkey = \"bed.friction.mu\"\nuniform = [0.1, 0.3]\n",
            "bed.friction.mu",
            "count",
        ),
        (
            "members = 4\n[[vary]]\nkey = \"release[1].thickness\"\nvalues = [1.0, -0.5]\n",
            "release[1].thickness",
            "member",
        ),
    ] {
        let path = ensemble_file(dir.path(), body);
        let e = plan_of(&path).expect_err(body);
        assert!(
            e.contains(key) && e.contains(says),
            "for\n{body}the message is: {e}"
        );
        assert!(
            e.contains("ensemble.toml"),
            "the message names the file: {e}"
        );
    }
}

#[test]
fn the_latin_hypercube_is_seeded_and_stratified() {
    let dir = tempfile::tempdir().expect("tempdir");
    let body = |seed: u64| {
        format!(
            "members = 40\nseed = {seed}\n[[vary]]\nkey = \"bed.friction.mu\"\nuniform = [0.1, 0.3]\n[[vary]]\nkey = \"bed.friction.xi\"\nlognormal = {{ median = 2000.0, sigma = 0.3 }}\n"
        )
    };
    let a = plan_of(&ensemble_file(dir.path(), &body(5))).expect("plan");
    let b = plan_of(&ensemble_file(dir.path(), &body(5))).expect("plan");
    let c = plan_of(&ensemble_file(dir.path(), &body(6))).expect("plan");
    assert_eq!(a.members, b.members, "the same seed draws the same members");
    assert_ne!(a.members, c.members, "another seed draws others");
    // Each of the 40 strata of μ's range holds exactly one member.
    let mut strata: Vec<usize> = a
        .members
        .iter()
        .map(|m| ((m.values[0] - 0.1) / 0.2 * 40.0) as usize)
        .collect();
    strata.sort_unstable();
    assert_eq!(strata, (0..40).collect::<Vec<_>>());
    // ξ's median is the lognormal's: half the strata lie below it.
    let below = a.members.iter().filter(|m| m.values[1] < 2000.0).count();
    assert_eq!(below, 20);
}

#[test]
fn a_grid_has_every_combination() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = plan_of(&ensemble_file(
        dir.path(),
        "sampling = \"grid\"\n[[vary]]\nkey = \"bed.friction.mu\"\nrange = { from = 0.1, to = 0.3, count = 3 }\n[[vary]]\nkey = \"bed.friction.xi\"\nvalues = [1000.0, 3000.0]\n",
    ))
    .expect("plan");
    let values: Vec<Vec<f64>> = p.members.iter().map(|m| m.values.clone()).collect();
    assert_eq!(
        values,
        vec![
            vec![0.1, 1000.0],
            vec![0.1, 3000.0],
            vec![0.2, 1000.0],
            vec![0.2, 3000.0],
            vec![0.3, 1000.0],
            vec![0.3, 3000.0],
        ]
    );
}

#[test]
fn wilson_intervals_match_their_closed_forms() {
    let z = 1.959_963_984_540_054;
    // k = 0: [0, z²/(n + z²)]; k = n: [n/(n + z²), 1] (the score interval's ends there).
    let (lo, hi) = wilson(0, 200, z);
    assert_eq!(lo, 0.0);
    assert!((hi - z * z / (200.0 + z * z)).abs() < 1e-15);
    let (lo, hi) = wilson(50, 50, z);
    assert!((lo - 50.0 / (50.0 + z * z)).abs() < 1e-15);
    assert!((hi - 1.0).abs() < 1e-15);
    // Symmetric: the interval of n − k is the mirror of k's.
    let (a, b) = wilson(7, 30, z);
    let (c, d) = wilson(23, 30, z);
    assert!((a - (1.0 - d)).abs() < 1e-14 && (b - (1.0 - c)).abs() < 1e-14);
    // Wilson 1927's own use: 1 success in 10 at z = 1.96 gives about 0.018 to 0.404.
    let (lo, hi) = wilson(1, 10, 1.96);
    assert!(
        (lo - 0.0179).abs() < 5e-4 && (hi - 0.4042).abs() < 5e-4,
        "{lo} {hi}"
    );
}

/// Every file the reduce writes, by name.
const REDUCED: [&str; 9] = [
    "results.csv",
    "cdf.csv",
    "exceedance_along_path.csv",
    "exceedance_along_path.geojson",
    "load_exceedance.csv",
    "ensemble.md",
    "cdf_runout_s_m.png",
    "exceedance_along_path.png",
    "members.csv",
];

#[test]
fn an_interrupted_ensemble_resumes_to_the_same_files() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = ensemble_file(
        dir.path(),
        "members = 8\nseed = 3\n[[vary]]\nkey = \"bed.friction.mu\"\nuniform = [0.15, 0.3]\n[[vary]]\nkey = \"release[1].thickness\"\nnormal = { mean = 1.0, sd = 0.2 }\n[reduce]\nload = \"station_runout_zone_peak_pressure_kpa\"\n",
    );
    let plan = plan_of(&path).expect("plan");
    let whole = dir.path().join("whole");
    let resumed = dir.path().join("resumed");
    let r = run_members(&plan, &whole, 2, 1, None, &|_, _| {}).expect("run");
    assert_eq!(r.len(), 8);
    // Interrupted after the third member finishes, with another in progress.
    let stop = Arc::new(AtomicBool::new(false));
    let ended = AtomicUsize::new(0);
    let stopper = stop.clone();
    let first = run_members(&plan, &resumed, 2, 1, Some(stop.clone()), &move |_, _| {
        if ended.fetch_add(1, Ordering::SeqCst) + 1 == 3 {
            stopper.store(true, Ordering::SeqCst);
        }
    })
    .expect("first part");
    let done = (1..=8)
        .filter(|&n| finished(&plan, &resumed, n).is_some())
        .count();
    assert!(
        (3..8).contains(&done) && done == first.len(),
        "{done} members finished before the interruption"
    );
    assert!(
        reduce(&resumed, false).is_err(),
        "an unfinished ensemble is not reduced without --partial"
    );
    let rest = run_members(&plan, &resumed, 2, 1, None, &|_, _| {}).expect("resume");
    assert_eq!(rest.len(), 8, "every member is finished after the resume");
    let a = reduce(&whole, false).expect("reduce");
    reduce(&resumed, false).expect("reduce");
    assert_eq!(a.completed, 8);
    for f in REDUCED {
        let x = std::fs::read(whole.join(f)).expect(f);
        let y = std::fs::read(resumed.join(f)).expect(f);
        assert!(
            x == y,
            "{f} differs between the resumed ensemble and the whole one"
        );
    }
    // The exceedance is the members' count: at the release every member's flow is above
    // 1 kPa somewhere, so the largest fraction along the path is 1.
    let csv = std::fs::read_to_string(whole.join("exceedance_along_path.csv")).expect("csv");
    assert!(
        csv.lines().any(|l| l.contains(",8,1,")),
        "no bin where all 8 members exceed 1 kPa"
    );
}

#[test]
fn the_least_friction_that_holds_matches_a_brute_force_sweep() {
    // The runout falls as the Voellmy μ rises: the least μ with runout ≤ 2700 m, by
    // bisection to 0.01, against a sweep of μ in steps of 0.01.
    let dir = tempfile::tempdir().expect("tempdir");
    let set = vec!["depth_averaged.dx=6.0".to_string()];
    let criterion = Criterion::parse("runout_s_m<=2700").expect("criterion");
    let sizing = Sizing {
        scenario: avaalr(),
        ensemble: None,
        set: set.clone(),
        key: "bed.friction.mu".into(),
        from: 0.15,
        to: 0.35,
        tolerance: 0.01,
        criterion: criterion.clone(),
        fraction: 1.0,
        load: Some("station_runout_zone_peak_pressure_kpa".into()),
    };
    let z = size(&sizing, &dir.path().join("size"), 1, 1, None, &|_| {}).expect("size");
    // The sweep: an ensemble grid of μ.
    let sweep = ensemble_file(
        dir.path(),
        "sampling = \"grid\"\n[[vary]]\nkey = \"bed.friction.mu\"\nrange = { from = 0.15, to = 0.35, count = 21 }\n",
    );
    let plan = plan_of(&sweep).expect("plan");
    let mut records =
        run_members(&plan, &dir.path().join("sweep"), 2, 1, None, &|_, _| {}).expect("sweep");
    records.sort_by_key(|r| r.number);
    let runout = |r: &talus::ensemble::MemberRecord| {
        r.results
            .iter()
            .find(|x| x.name == "runout_s_m")
            .and_then(|x| x.value)
            .expect("runout")
    };
    let holds: Vec<bool> = records.iter().map(|r| runout(r) <= 2700.0).collect();
    let least = holds.iter().position(|&h| h).expect("some μ holds");
    assert!(
        holds[least..].iter().all(|&h| h),
        "the runout is not monotone in μ over the sweep: {holds:?}"
    );
    let mu_sweep = plan.members[least].values[0];
    // The bisection's answer holds, and lies within its tolerance above the sweep's boundary,
    // which is between the sweep's last failing μ and its first holding one.
    assert!(
        z.value <= mu_sweep + 0.01 + 1e-12 && z.value > mu_sweep - 0.01 - 1e-12,
        "bisection {} against the sweep's least μ {mu_sweep}",
        z.value
    );
    let at = z.trials.iter().find(|t| t.value == z.value).expect("trial");
    assert!(at.holds && at.result.is_some_and(|r| r <= 2700.0));
    assert!(at.load.is_some(), "the load at the answer is reported");
}

#[test]
fn sizing_over_an_ensemble_takes_the_fraction_of_its_members() {
    // Four members (ξ = 1000 … 4000 m/s²); the least μ with runout ≤ 2700 m in at least 3 of
    // them is the third smallest of the members' own least μ. Each bisection's answer lies
    // within its tolerance above the threshold it brackets, so the two agree within one
    // tolerance.
    let dir = tempfile::tempdir().expect("tempdir");
    let xi = [1000.0, 2000.0, 3000.0, 4000.0];
    let file = ensemble_file(
        dir.path(),
        "sampling = \"grid\"\n[[vary]]\nkey = \"bed.friction.xi\"\nvalues = [1000.0, 2000.0, 3000.0, 4000.0]\n",
    );
    let tol = 0.02;
    let base = Sizing {
        scenario: avaalr(),
        ensemble: None,
        set: vec!["depth_averaged.dx=6.0".to_string()],
        key: "bed.friction.mu".into(),
        from: 0.1,
        to: 0.4,
        tolerance: tol,
        criterion: Criterion::parse("runout_s_m<=2700").expect("criterion"),
        fraction: 1.0,
        load: None,
    };
    let over = Sizing {
        ensemble: Some(file),
        fraction: 0.75,
        ..base.clone()
    };
    let z = size(&over, &dir.path().join("over"), 2, 1, None, &|_| {}).expect("size");
    let mut own: Vec<f64> = xi
        .iter()
        .enumerate()
        .map(|(k, x)| {
            let mut s = base.clone();
            s.set.push(format!("bed.friction.xi={x:?}"));
            size(&s, &dir.path().join(format!("m{k}")), 1, 1, None, &|_| {})
                .expect("size")
                .value
        })
        .collect();
    own.sort_by(|a, b| a.total_cmp(b));
    assert!(
        (z.value - own[2]).abs() <= tol + 1e-12,
        "over the ensemble {} against the members' third least μ {} (all: {own:?})",
        z.value,
        own[2]
    );
    let at = z.trials.iter().find(|t| t.value == z.value).expect("trial");
    assert!(at.holding >= 3 && at.members == 4);
}

#[test]
fn every_shipped_ensemble_plans() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/ensembles");
    let mut planned = 0;
    for entry in std::fs::read_dir(&dir).expect("scenarios/ensembles/ is readable") {
        let path = entry.expect("an entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            let p = plan_of(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(
                p.members.len() >= 200,
                "{}: {} members",
                path.display(),
                p.members.len()
            );
            planned += 1;
        }
    }
    assert!(planned >= 2);
}

#[test]
fn a_bad_variation_is_an_input_error_of_the_command_line() {
    // Exit 2 (bad input), the key named, nothing planned.
    let dir = tempfile::tempdir().expect("tempdir");
    let path = ensemble_file(
        dir.path(),
        "members = 4\n[[vary]]\nkey = \"bed.friction.mu\"\nnormal = { mean = 0.2, sd = -0.05 }\n",
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_talus"))
        .args(["ensemble", "plan"])
        .arg(&path)
        .arg("-o")
        .arg(dir.path().join("out"))
        .output()
        .expect("talus runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("bed.friction.mu") && stderr.contains("spread"),
        "{stderr}"
    );
    assert!(!dir.path().join("out").join("plan.json").exists());
}

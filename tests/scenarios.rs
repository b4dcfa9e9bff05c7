//! Every scenario shipped in `scenarios/` parses and builds its scene (terrain, walls,
//! particles, structures, stations), so a user's first `talus run` of one cannot fail on the
//! file itself.

use std::path::Path;

use talus::run::prepare;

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
        let scene = prepare(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        // A scene with nothing in it would "run" without showing anything.
        assert!(
            !scene.solver.particles().x.is_empty() || scene.derived.inflow.is_some(),
            "{}: no particles and no inflow",
            path.display()
        );
        built.push(path);
    }
    // The seven shipped at the time of writing; a scenario removed by mistake shows here.
    assert!(built.len() >= 7, "{built:?}");
}

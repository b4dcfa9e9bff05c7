//! The README's scenario reference names every key of the schema.

use std::path::Path;

use talus::scenario::Scenario;

/// Dotted paths of every leaf key of a TOML value; arrays of tables contribute their keys
/// under the array's name (`release.s_start`).
fn leaf_keys(prefix: &str, v: &toml::Value, out: &mut Vec<String>) {
    match v {
        toml::Value::Table(t) => {
            for (k, v) in t {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                leaf_keys(&p, v, out);
            }
        }
        toml::Value::Array(a) if a.iter().all(|e| e.is_table()) && !a.is_empty() => {
            for e in a {
                leaf_keys(prefix, e, out);
            }
        }
        _ => out.push(prefix.to_string()),
    }
}

#[test]
fn readme_reference_names_every_scenario_key() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    // Scenarios that together use every optional key and every variant.
    let full = r#"
title = "all keys"
[terrain]
points = [[0.0, 1.0], [2.0, 0.0]]
upstream_wall = 0.1
downstream_wall = 0.1
[material]
density = 1500.0
rheology = { kind = "mohr_coulomb" }
[bed]
friction = { kind = "coulomb", angle = 27.0 }
[numerics]
dx = 0.01
sound_speed = 20.0
wall_repulsion = { strength = 1.0 }
[[release]]
s_start = 0.0
s_end = 0.5
thickness = 0.05
[[structure]]
name = "weir"
s = 1.5
height = 0.02
crest_width = 0.05
friction = { kind = "none" }
probe_distance = 0.3
load_threshold = 100.0
[inflow]
mass_rate = 7.0
thickness = 0.02
s = 0.02
until = 0.5
[[station]]
name = "above the weir"
s = 1.4
times = [0.5]
window = [0.5, 1.0]
[measure]
rest_speed = 0.05
[reference]
runout_s = 1.9
peak_pressure = 250.0
dead_zone_length = 0.1
[end]
time = 1.0
rest_speed = 0.01
steady_window = 0.2
"#;
    let variants = [
        full.to_string(),
        full.replace(
            "rheology = { kind = \"mohr_coulomb\" }",
            "rheology = { kind = \"newtonian\" }",
        )
        .replace("points = [[0.0, 1.0], [2.0, 0.0]]", "csv = \"p.csv\"")
        .replace("mass_rate = 7.0", "total_mass_rate = 0.35\nwidth = 0.05"),
        full.replace(
            "rheology = { kind = \"mohr_coulomb\" }",
            "rheology = { kind = \"mu_i\" }\n[channel]\nwidth = 0.05\nwall_friction_angle = 20.0",
        ),
        full.replace(
            "rheology = { kind = \"mohr_coulomb\" }",
            "rheology = { kind = \"herschel_bulkley\", yield_stress = 100.0, consistency = 10.0 }",
        ),
        r#"
[terrain]
points = [[0.0, 0.0], [0.1, 0.0]]
[periodic]
slope = 25.0
[material]
density = 1500.0
rheology = { kind = "mu_i" }
[numerics]
dx = 0.002
sound_speed = 15.0
gradient_correction = true
[[release]]
s_start = 0.0
s_end = 0.1
thickness = 0.02
[end]
time = 1.0
"#
        .to_string(),
    ];
    let mut keys = Vec::new();
    for text in &variants {
        let s = Scenario::parse(text, Path::new("all.toml")).expect("parses");
        let value = toml::Value::try_from(&s).expect("serialises");
        leaf_keys("", &value, &mut keys);
    }
    keys.sort();
    keys.dedup();
    assert!(keys.len() > 40, "{keys:?}");
    let missing: Vec<_> = keys
        .iter()
        .filter(|k| !readme.contains(&format!("| `{k}` |")))
        .collect();
    assert!(
        missing.is_empty(),
        "README.md's scenario reference lacks {missing:?}"
    );
}

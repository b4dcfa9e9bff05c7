//! The scenario reference (`docs/scenario.md`) against the schema: it names every key, and
//! every default the code fills in with a constant is the one it gives.

use std::collections::BTreeMap;
use std::path::Path;

use talus::scenario::Scenario;

/// Dotted paths of every leaf key of a TOML value with its value; arrays of tables contribute
/// their first element's keys under the array's name (`release.s_start`).
fn leaves(prefix: &str, v: &toml::Value, out: &mut BTreeMap<String, toml::Value>) {
    match v {
        toml::Value::Table(t) => {
            for (k, v) in t {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                leaves(&p, v, out);
            }
        }
        toml::Value::Array(a) if !a.is_empty() && a.iter().all(|e| e.is_table()) => {
            for e in a {
                leaves(prefix, e, out);
            }
        }
        _ => {
            out.entry(prefix.to_string()).or_insert_with(|| v.clone());
        }
    }
}

/// The reference table: key → its default cell.
fn reference() -> BTreeMap<String, String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/scenario.md");
    let text = std::fs::read_to_string(&path).expect("docs/scenario.md is shipped");
    let mut rows = BTreeMap::new();
    for line in text.lines().filter(|l| l.starts_with("| `")) {
        let cells: Vec<&str> = line.split(" | ").collect();
        assert!(cells.len() >= 4, "a reference row has four cells: {line}");
        let key = cells[0].trim_start_matches("| ").trim_matches('`');
        assert!(
            rows.insert(key.to_string(), cells[2].to_string()).is_none(),
            "{key} is listed twice"
        );
    }
    rows
}

/// The values in backticks of a default cell that parse as TOML values: the literal defaults.
fn literals(cell: &str) -> Vec<toml::Value> {
    cell.split('`')
        .skip(1)
        .step_by(2)
        .filter_map(|lit| {
            toml::from_str::<toml::Table>(&format!("v = {lit}"))
                .ok()
                .and_then(|t| t.get("v").cloned())
        })
        .collect()
}

/// Equal as TOML values, integers and floats alike (`20` documents `20.0`).
fn same(a: &toml::Value, b: &toml::Value) -> bool {
    let num = |v: &toml::Value| match v {
        toml::Value::Integer(i) => Some(*i as f64),
        toml::Value::Float(f) => Some(*f),
        _ => None,
    };
    match (num(a), num(b)) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    }
}

/// The resolved scenario's leaves: what `talus run` writes to `scenario.resolved.toml`.
fn resolved(text: &str) -> BTreeMap<String, toml::Value> {
    let s = Scenario::parse(text, Path::new("all.toml")).expect("parses");
    let value = toml::Value::try_from(&s).expect("serialises");
    let mut out = BTreeMap::new();
    leaves("", &value, &mut out);
    out
}

/// Scenarios that together use every optional key and every variant.
fn every_key() -> Vec<String> {
    let full = include_str!("scenes/every_key.toml");
    vec![
        full.to_string(),
        full.replace(
            "rheology = { kind = \"mohr_coulomb\", caps = \"lachamp2002_table1\" }",
            "rheology = { kind = \"newtonian\" }",
        )
        .replace(
            "points = [[0.0, 1.0], [2.0, 0.0]]",
            "csv = \"p.csv\"\nepsg = 31287",
        )
        .replace("mass_rate = 7.0", "total_mass_rate = 0.35\nwidth = 0.05"),
        full.replace(
            "rheology = { kind = \"mohr_coulomb\", caps = \"lachamp2002_table1\" }",
            "rheology = { kind = \"mu_i\" }\n[channel]\nwidth = 0.05\nwall_friction_angle = 20.0",
        ),
        full.replace(
            "rheology = { kind = \"mohr_coulomb\", caps = \"lachamp2002_table1\" }",
            "rheology = { kind = \"herschel_bulkley\", yield_stress = 100.0, consistency = 10.0 }",
        ),
        full.replace(
            "rheology = { kind = \"mohr_coulomb\", caps = \"lachamp2002_table1\" }",
            "rheology = { kind = \"drucker_prager\" }",
        ),
        full.replace(
            "mass_rate = 7.0\nthickness = 0.02",
            "hydrograph = \"hydrographs.csv\"\nstation = \"up\"\nhydrograph_start = 0.5",
        ),
        include_str!("scenes/periodic_strip.toml").to_string(),
        include_str!("scenes/every_output_depth_averaged.toml").replace(
            "friction = { kind = \"coulomb\", angle = 10.0 }",
            "friction = { kind = \"pouliquen\", delta1 = 21.0, delta2 = 33.0, beta = 0.136, length = 0.001 }",
        ),
        include_str!("scenes/every_output_depth_averaged.toml").replace(
            "dx = 0.01",
            "dx = 0.01\ninternal_friction_angle = 30.0\nwidth = [[0.0, 1.0], [0.3, 2.0]]",
        ),
    ]
}

#[test]
fn scenario_reference_names_every_key_of_the_schema() {
    let rows = reference();
    let mut keys = BTreeMap::new();
    for text in every_key() {
        keys.append(&mut resolved(&text));
    }
    // The scenes above cover the schema: a table of a handful of keys would pass vacuously.
    assert!(keys.len() > 60, "only {} keys: {keys:?}", keys.len());
    let missing: Vec<_> = keys.keys().filter(|k| !rows.contains_key(*k)).collect();
    assert!(
        missing.is_empty(),
        "docs/scenario.md's reference lacks {missing:?}"
    );
}

/// A scene with only the required keys (and one structure, station and inflow, so that their
/// defaults show), at spacing `dx`, density `density`, rheology `rheology`.
fn minimal(dx: f64, density: f64, rheology: &str) -> String {
    include_str!("scenes/minimal.toml")
        .replace("DX", &dx.to_string())
        .replace("DENSITY", &density.to_string())
        .replace("RHEOLOGY", rheology)
}

#[test]
fn scenario_reference_gives_every_constant_default() {
    let rows = reference();
    // Numbered by position in the file, not a constant of the schema.
    let numbered = ["structure.name", "station.name"];
    let rheologies = [
        r#"{ kind = "mohr_coulomb", caps = "lachamp2002_table1" }"#,
        r#"{ kind = "mu_i" }"#,
        r#"{ kind = "drucker_prager" }"#,
        r#"{ kind = "herschel_bulkley", yield_stress = 50.0, consistency = 1.0 }"#,
        r#"{ kind = "newtonian" }"#,
    ];
    let mut checked = 0;
    for rheology in rheologies {
        // Two scenes as different as they can be in what a default may be derived from.
        let (text_a, text_b) = (
            minimal(0.01, 1500.0, rheology),
            minimal(0.004, 900.0, rheology),
        );
        let given_keys = {
            let mut k = BTreeMap::new();
            leaves(
                "",
                &toml::Value::Table(toml::from_str(&text_a).expect("TOML")),
                &mut k,
            );
            k
        };
        let (a, b) = (resolved(&text_a), resolved(&text_b));
        for (key, va) in a.iter().filter(|(k, _)| !given_keys.contains_key(*k)) {
            let Some(cell) = rows.get(key) else {
                panic!("docs/scenario.md's reference lacks {key}");
            };
            let given = literals(cell);
            if b.get(key).is_some_and(|vb| same(va, vb)) && !numbered.contains(&key.as_str()) {
                // A constant default: the reference must give it.
                assert!(
                    given.iter().any(|g| same(g, va)),
                    "{key}: the code fills in {va}, docs/scenario.md says {cell:?}"
                );
                checked += 1;
            } else if !numbered.contains(&key.as_str()) {
                // A derived default: a literal in the reference would be wrong for one scene.
                assert!(
                    given.is_empty(),
                    "{key}: derived from the scene ({va} and {:?}), docs/scenario.md gives {cell:?}",
                    b.get(key)
                );
            }
        }
    }
    // Every rheology's scene fills in dozens of defaults; a handful would mean the scenes or
    // the table stopped being read.
    assert!(checked > 80, "only {checked} defaults checked");
}

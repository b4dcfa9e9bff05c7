//! Design values of a structure: the hydrostatic load of a pool at rest, run-up and the mass
//! over the crest of a stream that overtops a low weir and is held by a tall dam. Optimised
//! builds (`[profile.test]`).

mod common;

use common::data_rows;

const G: f64 = 9.81;

/// A pool of water 0.1 m deep, at rest between the upstream end wall and a 0.2 m dam.
const POOL: &str = r#"
title = "still pool behind a dam"
[terrain]
points = [[0.0, 0.0], [0.6, 0.0]]
upstream_wall = 0.3
[material]
density = 1000.0
rheology = { kind = "newtonian" }
[numerics]
dx = 0.005
sound_speed = 20.0
[[release]]
s_start = 0.0
s_end = 0.4
thickness = 0.1
[[structure]]
name = "dam"
s = 0.4
height = 0.2
probe_distance = 0.2
design_k = 0.0
[end]
time = 0.3
[output]
interval = 0.01
snapshot_every = 0
"#;

#[test]
fn a_pool_at_rest_loads_its_dam_hydrostatically_and_stays_behind_it() {
    let (outcome, _dir) = common::run(POOL, 2);
    assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
    let a = outcome.summary.structures[0]
        .assessment
        .as_ref()
        .expect("the dam's assessment");
    let d = &a.design;
    let (rho, h, dx) = (1000.0, 0.1, 0.005);
    // The surface is the top particle centre plus half a spacing: the pool's depth to within
    // half a spacing (its compression under its own weight, g h/c² = 0.25 %, is far less).
    assert!(
        (d.run_up_m - h).abs() < 0.5 * dx,
        "run-up {} m of a pool {h} m deep",
        d.run_up_m
    );
    assert!((d.freeboard_m - (0.2 - d.run_up_m)).abs() < 1e-12);
    assert_eq!(d.mass_over_crest_kg_per_m, 0.0);
    assert_eq!(a.regime, "subcritical");
    // At rest no k is given, and the rule with k = 0 is the hydrostatic load.
    assert!(a.k_peak.is_nan() && a.k_dynamic.is_nan() && a.k_momentum_balance.is_nan());
    assert_eq!((d.k, d.k_source.as_str()), (0.0, "structure.design_k"));
    // Depth is resolved to one particle layer: h ± Δx/2 moves ½ρgh² by ±Δx/h = 5 %.
    let hydrostatic_force = 0.5 * rho * G * h * h;
    for (what, f) in [
        ("the run's windowed peak force", d.peak_window_force_n_per_m),
        ("the rule's force", d.force_n_per_m),
    ] {
        let rel = (f - hydrostatic_force) / hydrostatic_force;
        assert!(
            rel.abs() < dx / h,
            "{what}: {f} N/m against ½ρgh² = {hydrostatic_force} N/m ({:+.1} %)",
            100.0 * rel
        );
    }
    // The band is a quarter of the loaded depth (the pool's, below the dam's height), 2.5 cm;
    // its most loaded place is at the bed, where the mean hydrostatic pressure over it is
    // ρ g (h − band/2). The same resolution.
    let band_mean = rho * G * (h - 0.5 * d.band_m);
    assert!(
        (d.band_m - 0.25 * h).abs() < 0.5 * dx,
        "band {} m",
        d.band_m
    );
    let rel = (d.peak_band_pressure_pa - band_mean) / band_mean;
    assert!(
        rel.abs() < dx / h,
        "band pressure {} Pa against ρg(h − b/2) = {band_mean} Pa",
        d.peak_band_pressure_pa
    );
    assert!(d.peak_band_pressure_pa <= outcome.summary.structures[0].peak_pressure_pa);
}

/// A stream 3 cm deep at 1 m/s (30 kg/(s·m), Fr ≈ 1.8) on a flat frictionless bed, onto a
/// structure `height` high at s = 0.4 m, for `time` seconds.
fn stream_on(height: f64, time: f64) -> String {
    format!(
        r#"
title = "stream on a structure"
[terrain]
points = [[0.0, 0.0], [0.8, 0.0]]
upstream_wall = 0.1
[material]
density = 1000.0
rheology = {{ kind = "newtonian" }}
[numerics]
dx = 0.005
sound_speed = 20.0
[inflow]
mass_rate = 30.0
thickness = 0.03
[[structure]]
name = "structure"
s = 0.4
height = {height}
probe_distance = 0.2
[end]
time = {time}
[output]
interval = 0.01
snapshot_every = 0
"#
    )
}

#[test]
fn a_stream_overtops_a_low_weir_at_its_inflow_rate_and_a_tall_dam_holds_it() {
    let q = 30.0;
    let (low, low_dir) = common::run(&stream_on(0.01, 1.6), 2);
    assert!(low.failure.is_none(), "{:?}", low.failure);
    let d = &low.summary.structures[0]
        .assessment
        .as_ref()
        .unwrap()
        .design;
    assert!(
        d.freeboard_m < 0.0,
        "a 1 cm weir under a 3 cm stream: run-up {} m",
        d.run_up_m
    );
    // Once the pool behind the weir has filled, what passes the crest is nearly what enters:
    // the mass over the crest grows at q. In this run it settles at 29.1 kg/(s·m) from 1.2 s
    // on, the pool upstream still taking 3 %; the 5 % band holds that, and would not hold a
    // crest that counted the pool's 10 kg/m, or the downstream outflow, wrongly.
    let crest = data_rows(&std::fs::read_to_string(low_dir.path().join("crest.csv")).unwrap());
    let last = crest.last().unwrap();
    let earlier = crest.iter().find(|r| r[0] >= last[0] - 0.4 - 1e-9).unwrap();
    let rate = (last[2] - earlier[2]) / (last[0] - earlier[0]);
    assert!(
        (rate - q).abs() < 0.05 * q,
        "mass over the crest grows at {rate} kg/(s·m), the inflow {q}"
    );
    assert!((d.mass_over_crest_kg_per_m - last[2]).abs() < 1e-9);

    let (tall, tall_dir) = common::run(&stream_on(0.2, 1.0), 2);
    assert!(tall.failure.is_none(), "{:?}", tall.failure);
    let d = &tall.summary.structures[0]
        .assessment
        .as_ref()
        .unwrap()
        .design;
    let crest = data_rows(&std::fs::read_to_string(tall_dir.path().join("crest.csv")).unwrap());
    assert!(
        crest.iter().all(|r| r[2] == 0.0),
        "nothing passes a 0.2 m dam"
    );
    assert_eq!(d.mass_over_crest_kg_per_m, 0.0);
    assert!(
        d.freeboard_m > 0.0,
        "run-up {} m on a 0.2 m dam",
        d.run_up_m
    );
    // The water held behind the dam, spread evenly over the 0.4 m of bed behind it, stands
    // at m/(ρ L); the flow runs toward the dam, so its surface there is at least that high
    // (within a spacing).
    let held = tall.summary.mass_balance.in_domain_kg_per_m;
    assert!(
        d.run_up_m >= held / 1000.0 / 0.4 - 0.005,
        "run-up {} m below the level {} m of the water held",
        d.run_up_m,
        held / 1000.0 / 0.4
    );
}

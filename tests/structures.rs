//! Structures: the load of a steady stream, the approaching flow at the probe, dead zones,
//! velocity profiles, and the inflow that feeds them. Optimised builds (`[profile.test]`).

mod common;

use common::data_rows;
use talus::validate::STREAM_ON_TALL_WALL;

#[test]
fn a_steady_stream_turned_by_a_tall_wall_loads_it_with_its_momentum_flux() {
    let (outcome, dir) = common::run(STREAM_ON_TALL_WALL, 2);
    assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
    let loads = data_rows(&std::fs::read_to_string(dir.path().join("structures.csv")).unwrap());
    let probes = data_rows(&std::fs::read_to_string(dir.path().join("probes.csv")).unwrap());
    assert_eq!(loads.len(), probes.len());
    // The stream reaches the wall at t_a; it is turned up the wall and, rising against gravity
    // at V, starts to fall back onto the wall's foot after about V/g. In between the stream
    // arriving at the probe is steady and the wall turns it fully: the momentum balance of a
    // control volume around the wall gives F = ρ h V² + ½ ρ g cos θ h² (DESIGN.md §4).
    // The first 0.05 s after arrival (the surge's front and its impact) are left out.
    let g = 9.81;
    let t_a = loads
        .iter()
        .find(|r| r[3] > 1.0)
        .expect("the stream arrives")[0];
    let (t0, t1) = (t_a + 0.05, t_a + 3.0 / g);
    let window: Vec<usize> = (0..loads.len())
        .filter(|&i| loads[i][0] >= t0 && loads[i][0] <= t1)
        .collect();
    assert!(window.len() >= 15, "{} samples in the window", window.len());
    let mean =
        |f: &dyn Fn(usize) -> f64| window.iter().map(|&i| f(i)).sum::<f64>() / window.len() as f64;
    // structures.csv: t, fx, fz, normal, particles, pmax; probes.csv: t, depth, density, v, Fr.
    let force = mean(&|i| loads[i][3]);
    let (h, rho, v) = (
        mean(&|i| probes[i][1]),
        mean(&|i| probes[i][2]),
        mean(&|i| probes[i][3]),
    );
    // The probe sees the stream the inlet makes: 3 cm at 3 m/s (one particle layer, Δx/h = 17 %,
    // is the resolution of the depth; the speed is prescribed at the inlet).
    assert!(
        (h - 0.03).abs() < 0.005 && (v - 3.0).abs() < 0.1,
        "h = {h}, v = {v}"
    );
    let expected = rho * h * v * v + 0.5 * rho * g * h * h;
    let rel = (force - expected) / expected;
    eprintln!(
        "F = {force:.1} N/m over {t0:.2}–{t1:.2} s, ρhv² + ½ρgh² = {expected:.1} N/m ({:+.1} %)",
        100.0 * rel
    );
    // The issue's band: 10 %.
    assert!(
        rel.abs() < 0.10,
        "F = {force:.1} N/m against {expected:.1} N/m"
    );
    let froude = v / (g * h).sqrt();
    let k = force / h / (rho * v * v);
    let k_balance = 1.0 + 1.0 / (2.0 * froude * froude);
    assert!(
        ((k - k_balance) / k_balance).abs() < 0.10,
        "k = {k:.3} against 1 + 1/(2Fr²) = {k_balance:.3}"
    );
}

#[test]
fn the_inflow_enters_at_its_mass_rate_and_is_counted_in_the_mass_balance() {
    let (outcome, dir) = common::run(STREAM_ON_TALL_WALL, 2);
    let s = &outcome.summary;
    let text = std::fs::read_to_string(dir.path().join("timeseries.csv")).unwrap();
    let header = text.lines().find(|l| !l.starts_with('#')).unwrap();
    let injected = header
        .split(',')
        .position(|c| c == "injected_mass_kg_per_m")
        .expect("an injected-mass column");
    let series = data_rows(&text);
    // Between any two rows the inlet adds
    // q Δt, to within one column of particles (rows × ρ₀ Δx²).
    let column = 6.0 * 1000.0 * 0.005 * 0.005;
    let (a, b) = (&series[5], series.last().unwrap());
    let added = b[injected] - a[injected];
    let expected = 90.0 * (b[0] - a[0]);
    assert!(
        (added - expected).abs() <= column,
        "{added} kg/m entered, expected {expected}"
    );
    assert_eq!(s.mass_balance.initial_kg_per_m, 0.0);
    assert!(
        s.mass_balance.relative_error.abs() < 1e-12,
        "{:?}",
        s.mass_balance
    );
    let inflow = s
        .derived
        .inflow
        .as_ref()
        .expect("inflow in the derived numerics");
    assert_eq!(inflow.rows, 6);
    assert!((inflow.speed_m_s - 3.0).abs() < 1e-12);
}

#[test]
fn a_run_ends_once_the_flow_is_steady() {
    // The stream without its wall: it runs out of the open end, after which the domain holds a
    // steady stream; the run ends then, long before end.time.
    let scenario = STREAM_ON_TALL_WALL
        .replace(
            "[[structure]]\nname = \"tall wall\"\ns = 0.4\nheight = 1.0\nprobe_distance = 0.2\n",
            "",
        )
        .replace("time = 0.5", "time = 5.0\nsteady_window = 0.1");
    let (outcome, _dir) = common::run(&scenario, 2);
    let s = &outcome.summary;
    assert!(
        s.stop_reason.starts_with("steady state"),
        "{}",
        s.stop_reason
    );
    // The front needs 0.6 m / 3 m/s = 0.2 s to leave, then one window of steadiness.
    assert!(
        s.end_time_s > 0.25 && s.end_time_s < 1.0,
        "ended at {} s",
        s.end_time_s
    );
    assert!(s.particles.outflow_downstream > 0);
}

#[test]
fn a_station_on_a_slope_weighs_the_block_under_it_layer_by_layer() {
    // A block 5 cm thick (ten layers) at rest on a 20° bed, as released; a station in its
    // middle 30 cm wide. The strip holds 2·0.15/(Δx cos θ) = 63.9 particle columns of each
    // layer, give or take one, so each layer's fill is 1 within 1/63.9 = 1.6 %, and so is the
    // depth at rest density against the thickness. Measuring heights from z_bed(s) instead of
    // the bed under each particle would smear the layers over 5.5 cm of bed height; leaving out
    // the strip's 1/cos θ would make every fill 6.4 % too large.
    let theta: f64 = 20f64.to_radians();
    let toml = format!(
        r#"[terrain]
points = [[0.0, 1.0], [1.0, {z1}]]
[material]
density = 1500.0
rheology = {{ kind = "mohr_coulomb", friction_angle = 27.0 }}
[numerics]
dx = 0.005
sound_speed = 20.0
[[release]]
s_start = 0.2
s_end = 0.8
thickness = 0.05
[end]
time = 1.0
"#,
        z1 = 1.0 - theta.tan()
    );
    let scene = common::scene(&toml);
    let (dx, half_width) = (0.005, 0.15);
    let layers = talus::measure::velocity_profile::profile_at(&scene.solver, 0.5, half_width);
    let band = dx * theta.cos() / (2.0 * half_width);
    assert_eq!(layers.len(), 10, "{layers:?}");
    for (k, l) in layers.iter().enumerate() {
        assert!(
            ((k as f64 + 0.5) * dx - l.eta).abs() < 1e-12,
            "layer {k} at {}",
            l.eta
        );
        assert!((l.fill - 1.0).abs() <= band, "layer {k}: fill {}", l.fill);
    }
    let depth = talus::measure::velocity_profile::rest_depth(&layers, dx);
    assert!(
        (depth - 0.05).abs() <= band * 0.05,
        "depth at rest density {depth} m against 0.05 m"
    );
}

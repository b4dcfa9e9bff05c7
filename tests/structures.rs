//! Structures: the load of a steady stream, the approaching flow at the probe, dead zones,
//! velocity profiles, and the inflow that feeds them. Optimised builds (`[profile.test]`).

mod common;

use common::data_rows;
use talus::run::RunOutcome;
use talus::validate::STREAM_ON_TALL_WALL;

/// The stream on the wall as a control volume sees it while the wall turns it.
struct TurnedStream {
    /// Mean normal force on the wall over the window (N/m).
    force: f64,
    /// Mean depth, density and velocity at the probe over the window.
    h: f64,
    rho: f64,
    v: f64,
    /// The window (s).
    window: (f64, f64),
}

/// The wall force of a stream turned by a tall wall, over the window between the stream's
/// arrival and its fall-back, and the approaching flow at the probe over the same window.
fn turned_stream(outcome: &RunOutcome, dir: &std::path::Path) -> TurnedStream {
    let loads = data_rows(&std::fs::read_to_string(dir.join("structures.csv")).unwrap());
    let probes = data_rows(&std::fs::read_to_string(dir.join("probes.csv")).unwrap());
    assert_eq!(loads.len(), probes.len());
    // The stream's body reaches the wall at t_a, when the wall carries half the inlet's
    // momentum flux q V: the thin, fast tongue that runs ahead of a stream's front (0.7 mm
    // deep at 3.6 m/s, 0.07 s ahead of the body after 1 m of bed) loads it far less. The
    // stream is turned up the wall and, rising against gravity at V, starts to fall back onto
    // the wall's foot after about V/g. In between the stream arriving at the probe is steady
    // and the wall turns it fully. The first 0.05 s after arrival (the surge's impact) are
    // left out.
    let inlet = outcome.summary.derived.inflow.as_ref().expect("an inflow");
    let momentum_flux = inlet.mass_rate_kg_per_s_m * inlet.speed_m_s;
    let t_a = loads
        .iter()
        .find(|r| r[3] > 0.5 * momentum_flux)
        .expect("the stream arrives")[0];
    let (t0, t1) = (t_a + 0.05, t_a + 3.0 / G);
    let window: Vec<usize> = (0..loads.len())
        .filter(|&i| loads[i][0] >= t0 && loads[i][0] <= t1)
        .collect();
    assert!(window.len() >= 15, "{} samples in the window", window.len());
    let mean =
        |f: &dyn Fn(usize) -> f64| window.iter().map(|&i| f(i)).sum::<f64>() / window.len() as f64;
    // structures.csv: t, fx, fz, normal, particles, pmax; probes.csv: t, depth, density, v, Fr.
    TurnedStream {
        force: mean(&|i| loads[i][3]),
        h: mean(&|i| probes[i][1]),
        rho: mean(&|i| probes[i][2]),
        v: mean(&|i| probes[i][3]),
        window: (t0, t1),
    }
}

const G: f64 = 9.81;

impl TurnedStream {
    /// The momentum balance of a control volume around the wall: F = ρ h V² + ½ ρ g h²
    /// (DESIGN.md §4), from the probe's h, ρ, V.
    fn momentum_balance(&self) -> f64 {
        self.rho * self.h * self.v * self.v + 0.5 * self.rho * G * self.h * self.h
    }

    /// Asserts the wall force within 10 % of the momentum balance (the band `talus validate`
    /// judges this case by); returns the force's relative difference. The load coefficient
    /// k = (F/h)/(ρv²) against 1 + 1/(2Fr²) is the same ratio divided through by ρhv², so it
    /// is printed, not asserted a second time.
    fn assert_balanced(&self, what: &str) -> f64 {
        let expected = self.momentum_balance();
        let rel = (self.force - expected) / expected;
        let froude = self.v / (G * self.h).sqrt();
        let k = self.force / self.h / (self.rho * self.v * self.v);
        eprintln!(
            "{what}: F = {:.1} N/m over {:.2}–{:.2} s, ρhv² + ½ρgh² = {expected:.1} N/m ({:+.1} %); k = {k:.3} against 1 + 1/(2Fr²) = {:.3}",
            self.force,
            self.window.0,
            self.window.1,
            100.0 * rel,
            1.0 + 1.0 / (2.0 * froude * froude)
        );
        assert!(
            rel.abs() < 0.10,
            "{what}: F = {:.1} N/m against {expected:.1} N/m",
            self.force
        );
        rel
    }
}

#[test]
fn a_steady_stream_turned_by_a_tall_wall_loads_it_with_its_momentum_flux() {
    let (outcome, dir) = common::run(STREAM_ON_TALL_WALL, 2);
    assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
    let stream = turned_stream(&outcome, dir.path());
    // The probe sees the stream the inlet makes: 3 cm at 3 m/s (one particle layer, Δx/h = 17 %,
    // is the resolution of the depth; the speed is prescribed at the inlet).
    assert!(
        (stream.h - 0.03).abs() < 0.005 && (stream.v - 3.0).abs() < 0.1,
        "h = {}, v = {}",
        stream.h,
        stream.v
    );
    stream.assert_balanced("the stream on a tall wall");
}

/// The stream on the tall wall with 1.0 m of bed above the wall instead of 0.4 m.
fn long_stream_on_tall_wall() -> String {
    let long = STREAM_ON_TALL_WALL
        .replace("[0.6, 0.0]]", "[1.2, 0.0]]")
        .replace("s = 0.4\n", "s = 1.0\n")
        .replace("time = 0.5", "time = 0.75");
    assert!(
        long.contains("[1.2, 0.0]]") && long.contains("s = 1.0\n") && long.contains("time = 0.75")
    );
    long
}

#[test]
fn a_stream_fed_at_a_cut_loads_the_wall_as_on_the_whole_profile_for_less_work() {
    // On the frictionless flat bed the inviscid stream keeps its depth and speed, so the bed
    // above the probe influences nothing at the wall: a scene may keep only the last 0.4 m
    // above the wall (terrain.keep) and feed the same stream there.
    let whole = long_stream_on_tall_wall();
    let cut = whole
        .replace(
            "upstream_wall = 0.1\n",
            "upstream_wall = 0.1\nkeep = [0.6, 1.2]\n",
        )
        .replace("time = 0.75", "time = 0.45");
    assert!(cut.contains("keep = [0.6, 1.2]") && cut.contains("time = 0.45"));
    let (a, dir_a) = common::run(&whole, 2);
    let (b, dir_b) = common::run(&cut, 2);
    assert!(a.failure.is_none() && b.failure.is_none());
    assert!(a.summary.terrain_cut.is_none());
    let check = b.summary.terrain_cut.as_ref().expect("the cut is checked");
    assert!(!check.influenced, "{:?}", check.signs);
    assert_eq!(check.kept_m, [0.6, 1.2]);
    assert_eq!(check.profile_m, [0.0, 1.2]);
    let inlet = b.summary.derived.inflow.as_ref().unwrap();
    assert!(
        (inlet.s_m - 0.605).abs() < 1e-12,
        "the inlet stands at the kept start + Δx"
    );
    let (fa, fb) = (
        turned_stream(&a, dir_a.path()),
        turned_stream(&b, dir_b.path()),
    );
    // Both meet the momentum balance of their own approaching flow, within the same band,
    // and the two approaching flows are the same stream (the depth to a particle layer, the
    // speed to the probe's resolution of the first test).
    fa.assert_balanced("whole profile");
    fb.assert_balanced("cut at s = 0.6 m");
    assert!((fa.h - fb.h).abs() < 0.005 && (fa.v - fb.v).abs() < 0.1);
    // The cut run carries 0.4 m of stream instead of 1.0 m, and is loaded 0.2 s sooner.
    let (pa, pb) = (a.summary.run.particle_steps, b.summary.run.particle_steps);
    eprintln!(
        "particle-steps: whole {pa}, cut {pb} ({:.0} %); forces {:.1} and {:.1} N/m",
        100.0 * pb as f64 / pa as f64,
        fa.force,
        fb.force
    );
    assert!(2 * pb < pa, "{pb} particle-steps on the cut against {pa}");
}

#[test]
fn material_crossing_a_cut_end_is_reported_as_its_influence() {
    // A water column released in the middle of a flat bed spreads both ways; the kept start
    // is 5 cm above it, which its front passes within a tenth of a second.
    let base = r#"[terrain]
points = [[0.0, 0.0], [1.0, 0.0]]
KEEP
[material]
density = 1000.0
rheology = { kind = "newtonian" }
[numerics]
dx = 0.01
sound_speed = 20.0
[[release]]
s_start = 0.45
s_end = 0.55
thickness = 0.1
[end]
time = 0.15
[output]
interval = 0.01
snapshot_every = 0
"#;
    let check = |terrain: &str| {
        let (outcome, _dir) = common::run(&base.replace("KEEP", terrain), 1);
        outcome.summary.terrain_cut.expect("the cut is checked")
    };
    let open = check("keep = [0.4, 1.0]");
    assert!(
        open.influenced && open.outflow_at_kept_start > 0,
        "{open:?}"
    );
    assert!(
        open.signs[0].contains("kept start s = 0.4 m"),
        "{:?}",
        open.signs
    );
    // The whole profile's far end is not a cut: nothing there counts.
    assert_eq!(open.outflow_at_kept_end, 0);
    let walled = check("keep = [0.4, 1.0]\nupstream_wall = 0.2");
    assert!(
        walled.influenced && walled.outflow_at_kept_start == 0,
        "{walled:?}"
    );
    assert!(
        walled.signs[0].contains("upstream end wall"),
        "{:?}",
        walled.signs
    );
    // Kept far enough up that the front does not reach it in 0.15 s (it spreads at about
    // 2√(g h₀) = 2 m/s: 0.3 m), the cut leaves no trace.
    let far = check("keep = [0.05, 1.0]\nupstream_wall = 0.2");
    assert!(!far.influenced, "{:?}", far.signs);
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
    // Over most of the run, so that a rate off by 1 % (0.4 kg/m) exceeds the one column
    // (0.15 kg/m) allowed: two rows close together would pass at any rate.
    assert!(b[0] - a[0] >= 0.4, "rows at {} s and {} s", a[0], b[0]);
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
    eprintln!(
        "steady stream: ended at {} s ({})",
        s.end_time_s, s.stop_reason
    );
    assert!(
        s.stop_reason.starts_with("steady state"),
        "{}",
        s.stop_reason
    );
    // The front needs 0.6 m / 3 m/s = 0.2 s to leave, then one window (0.1 s) of steadiness:
    // 0.3 s (measured 0.34 s). A second window allows for the stream settling behind its
    // front; a run still going at 0.4 s waited for more than the window it was given.
    assert!(
        s.end_time_s > 0.25 && s.end_time_s < 0.2 + 2.0 * 0.1,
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
rheology = {{ kind = "mohr_coulomb", friction_angle = 27.0, caps = "lachamp2002_table1" }}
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

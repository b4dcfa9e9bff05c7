//! Physics checks of the solver (DESIGN.md §5). Each runs a small scene in an optimised build
//! (see `[profile.test]` in Cargo.toml).

mod common;

use talus::measure::FlowRecord;
use talus::sph::Solver;
use talus::validate::MARTIN_MOYCE;

/// Advances to time `t` (s), recording the flow at every `every` (s).
fn advance(solver: &mut Solver, t: f64, every: f64, records: &mut Vec<FlowRecord>) {
    if records.is_empty() {
        solver.evaluate();
        records.push(FlowRecord::measure(solver));
    }
    while solver.time() < t - 1e-12 {
        let target = ((solver.time() / every + 1e-9).floor() + 1.0) * every;
        let target = target.min(t);
        while solver.time() < target - 1e-12 {
            let dt = target - solver.time();
            solver.step(dt).expect("the solver stays within its guards");
        }
        records.push(FlowRecord::measure(solver));
    }
}

const WATER_BOX: &str = r#"
[terrain]
points = [[0.0, 0.0], [0.2, 0.0]]
upstream_wall = 0.2
downstream_wall = 0.2
[material]
density = 1000.0
rheology = { kind = "newtonian" }
[numerics]
dx = 0.005
sound_speed = 15.0
[[release]]
s_start = 0.0
s_end = 0.2
thickness = 0.1
[end]
time = 1.0
"#;

/// `text` with the virtual lattice continuing each particle's measured pressure gradient
/// along the walls (`numerics.wall_pressure_along = "measured"`).
fn measured_along(text: &str) -> String {
    assert!(text.contains("[numerics]\n"));
    text.replace(
        "[numerics]\n",
        "[numerics]\nwall_pressure_along = \"measured\"\n",
    )
}

#[test]
fn hydrostatic_column_stays_at_rest_with_hydrostatic_pressure() {
    hydrostatic_column(WATER_BOX);
}

#[test]
fn hydrostatic_column_stays_at_rest_with_the_measured_gradient_along_the_walls() {
    // Along the box's vertical ends the pressure rises by ρ g per metre: the measured
    // gradient must give the rows what the hydrostatic increment gives them.
    hydrostatic_column(&measured_along(WATER_BOX));
}

/// The water column of `text` settles in 0.2 s and stays at rest, with the hydrostatic
/// pressure below its first two layers.
fn hydrostatic_column(text: &str) {
    let mut scene = common::scene(text);
    let (g, h, dx, rho0): (f64, f64, f64, f64) = (9.81, 0.1, 0.005, 1000.0);
    let solver = &mut scene.solver;
    let mut records = Vec::new();
    let mut min_z = f64::INFINITY;
    // Settle for 1 s, checking after every step that no particle is below the bed.
    solver.evaluate();
    records.push(FlowRecord::measure(solver));
    while solver.time() < 1.0 {
        solver
            .step(1.0 - solver.time())
            .expect("stays within its guards");
        min_z = solver
            .particles()
            .x
            .iter()
            .map(|p| p.y)
            .fold(min_z, f64::min);
        if solver.steps().is_multiple_of(200) {
            records.push(FlowRecord::measure(solver));
        }
    }
    assert!(min_z > 0.0, "a particle reached the bed: z = {min_z}");
    assert_eq!(
        solver.counts().wall_guard,
        0,
        "the wall force alone holds the column"
    );
    // The lattice start is not exactly the discrete equilibrium (the bottom layer feels
    // ~0.3 g at t = 0): allow 0.2 s of settling, then the column must stay at rest.
    let limit = 0.01 * (g * h).sqrt();
    let transient = records.iter().map(|r| r.max_speed).fold(0.0, f64::max);
    let settled = records
        .iter()
        .filter(|r| r.time > 0.2)
        .map(|r| r.max_speed)
        .fold(0.0, f64::max);
    eprintln!("largest speed: {transient:.5} m/s during settling, {settled:.5} m/s after 0.2 s");
    assert!(
        settled < limit,
        "largest speed after settling {settled} m/s ≥ 1 % of √(gH) = {limit} m/s"
    );
    // Pressure against depth below the free surface, deeper than the first two layers. The
    // surface is the top of the highest particles (half a spacing above their centres).
    solver.evaluate();
    let p = solver.particles();
    let surface = p.x.iter().map(|x| x.y).fold(f64::NEG_INFINITY, f64::max) + 0.5 * dx;
    let mut checked = 0;
    for (i, x) in p.x.iter().enumerate() {
        let depth = surface - x.y;
        if depth > 2.0 * dx {
            let expected = rho0 * g * depth;
            let got = solver.pressure()[i];
            assert!(
                (got - expected).abs() < 0.05 * expected,
                "at depth {depth:.4} m (s = {:.3}): P = {got:.1} Pa, ρ₀ g d = {expected:.1} Pa",
                x.x
            );
            checked += 1;
        }
    }
    assert!(checked > 500, "{checked} particles checked");
}

/// The dam-break column held in a closed box (the tank ends at the column's face), with
/// tension and without the density filter: nothing but the equations and the walls keeps it
/// at rest.
fn tension_box() -> String {
    let text = talus::validate::DAM_BREAK
        .replace("[[0.0, 0.0], [1.0, 0.0]]", "[[0.0, 0.0], [0.1, 0.0]]")
        .replace(
            "tension = true",
            "tension = true\ndensity_filter_interval = 0",
        );
    assert!(text.contains("[0.1, 0.0]]") && text.contains("density_filter_interval = 0"));
    text
}

#[test]
fn water_with_tension_stays_at_rest_in_a_box_without_the_density_filter() {
    // Where the free surface meets a side wall the top particles swing below ρ₀. The wall
    // force must then use the particle's own (negative) pressure, as its mirror particles do:
    // pushing with a positive floor pressure there does work the density equation never
    // books, and this column blew up in 0.11 s (speeds of 3 m/s) before that was so.
    let mut scene = common::scene(&tension_box());
    let mut records = Vec::new();
    advance(&mut scene.solver, 0.8, 0.01, &mut records);
    let (g, h): (f64, f64) = (9.81, 0.2);
    let limit = 0.01 * (g * h).sqrt();
    // The settling allowance of the hydrostatic test above (0.2 s for a 0.1 m column), for a
    // column twice as tall: the lattice start's sloshing is damped by α = 0.01 alone.
    let settled = records
        .iter()
        .filter(|r| r.time > 0.4)
        .map(|r| r.max_speed)
        .fold(0.0, f64::max);
    assert!(
        settled < limit,
        "largest speed after settling {settled} m/s ≥ 1 % of √(gH) = {limit} m/s"
    );
}

#[test]
fn dam_break_front_does_not_depend_on_the_speed_of_sound() {
    // Weak compressibility changes the flow by O(Ma²): with |u| ≤ 2√(g 2a) = 2.8 m/s,
    // Ma² ≤ 2 % at c = 20 m/s and 0.5 % at c = 40 m/s, so the fronts may differ by about
    // 2 %; 3 % allows for the front being one particle. (Before the wall force used
    // negative pressures, the two differed by 8 % at T = 2.)
    let a: f64 = 0.1;
    let t_scale = (2.0 * 9.81 / a).sqrt();
    let fronts = |c: &str| {
        let text =
            talus::validate::DAM_BREAK.replace("sound_speed = 20.0", &format!("sound_speed = {c}"));
        assert!(text.contains(&format!("sound_speed = {c}\n")));
        let mut scene = common::scene(&text);
        let mut records = Vec::new();
        let mut out = Vec::new();
        for t_star in [MARTIN_MOYCE[2].0, MARTIN_MOYCE[4].0] {
            advance(&mut scene.solver, t_star / t_scale, 1e9, &mut records);
            out.push(records.last().unwrap().front);
        }
        out
    };
    let (slow, fast) = (fronts("20.0"), fronts("40.0"));
    for (z20, z40) in slow.iter().zip(&fast) {
        let rel = (z20 - z40) / z40;
        assert!(
            rel.abs() < 0.03,
            "front {z20:.4} m at c = 20 m/s against {z40:.4} m at c = 40 m/s: {:+.1} %",
            100.0 * rel
        );
    }
}

#[test]
fn dam_break_front_leads_martin_moyce_by_less_than_20_percent() {
    let a: f64 = 0.1;
    let mut scene = common::scene(talus::validate::DAM_BREAK);
    let t_scale = (2.0 * 9.81 / a).sqrt();
    let mut records = Vec::new();
    let mut report = Vec::new();
    for (t_star, z_exp) in MARTIN_MOYCE {
        advance(&mut scene.solver, t_star / t_scale, 1e9, &mut records);
        let z = records.last().unwrap().front / a;
        report.push((t_star, z_exp, z, (z - z_exp) / z_exp));
    }
    eprintln!("(T, Z Martin & Moyce, Z talus, relative difference): {report:?}");
    for (t_star, z_exp, z, rel) in report {
        // The inviscid model, released instantly, leads the experiment at every time (the
        // experiment's gate took time to open, and its bed and water were not inviscid). The
        // lead is the model's, not the discretisation's: measured with tension at a/20 (this
        // test) +11, +17, +14, +11, +10 %; at a/40 +14, +19, +15, +13, +11 %; the same within
        // 1 point at c = 20, 40 and 80 m/s and with or without the density filter. It builds
        // up before T ≈ 1.2 and then stays (the front speeds agree after that). This test
        // bounds the lead at 20 % so that a real change in the solver shows.
        assert!(
            rel > 0.0,
            "at T = {t_star}: Z = {z:.3} trails the experiment's {z_exp}"
        );
        assert!(
            rel < 0.20,
            "at T = {t_star}: Z = {z:.3} leads the experiment's {z_exp} by {:.1} %",
            100.0 * rel
        );
    }
}

#[test]
fn mass_is_conserved_and_energy_never_grows_in_a_closed_box() {
    let mut scene = common::scene(
        r#"
[terrain]
points = [[0.0, 0.0], [0.4, 0.0]]
upstream_wall = 1.0
downstream_wall = 1.0
[material]
density = 1000.0
rheology = { kind = "newtonian" }
[numerics]
dx = 0.005
sound_speed = 30.0
[[release]]
s_start = 0.0
s_end = 0.1
thickness = 0.2
[end]
time = 0.5
"#,
    );
    let m0 = scene.solver.particles().total_mass();
    let n0 = scene.solver.particles().len();
    let mut records = Vec::new();
    advance(&mut scene.solver, 0.5, 0.005, &mut records);
    // The surge hits the far wall and runs back: a violent case.
    assert!(records.iter().any(|r| r.max_speed > 1.5));
    let e0 = records[0].total_energy();
    let mut max_rise: f64 = 0.0;
    for w in records.windows(2) {
        // Exactly the same particles with the same masses, summed in the same order.
        assert_eq!(w[1].particles, n0);
        assert_eq!(
            w[1].mass.to_bits(),
            m0.to_bits(),
            "mass changed at t = {}",
            w[1].time
        );
        max_rise = max_rise.max(w[1].total_energy() - w[0].total_energy());
    }
    eprintln!("largest energy rise between records: {max_rise:e} J/m of E₀ = {e0} J/m");
    // Energy may only fall: artificial viscosity dissipates, and every wall and pair force is
    // energy-consistent except the pressure floor of the wall force (boundary.rs), which lets
    // a particle below it gain at most its top-layer work m g Δx/2 per contact. So between
    // two records (5 ms) the rise must stay below one particle's m g Δx/2, and over the run
    // the energy must never exceed its start.
    let (m, dx) = (scene.solver.particles().m[0], 0.005);
    assert!(
        max_rise < m * 9.81 * dx / 2.0,
        "energy rose by {max_rise} J/m between two records"
    );
    assert!(
        records.iter().all(|r| r.total_energy() <= e0),
        "energy exceeded its start"
    );
    let last = records.last().unwrap();
    assert!(last.total_energy() < records[0].total_energy());
}

/// A block 0.5 m long and 0.025 m thick, φ = δ = 27°, on a straight slope. On 40° it reaches
/// about 6 m/s within the second (the surface layer), so c = 60 m/s keeps c ≈ 10 |u|max.
fn block_on_slope(angle_deg: f64) -> String {
    let length = 3.0;
    let drop = length * angle_deg.to_radians().tan();
    format!(
        r#"
[terrain]
points = [[0.0, {drop}], [{length}, 0.0]]
[material]
density = 1500.0
rheology = {{ kind = "mohr_coulomb", friction_angle = 27.0, caps = "lachamp2002_table1" }}
[bed]
friction = {{ kind = "coulomb", angle = 27.0 }}
[numerics]
dx = 0.005
sound_speed = 60.0
[[release]]
s_start = 0.1
s_end = 0.6
thickness = 0.025
[end]
time = 1.0
"#
    )
}

/// Centre of mass (m) of the particles.
fn centre_of_mass(solver: &Solver) -> talus::math::Vec2 {
    let p = solver.particles();
    let m = p.total_mass();
    p.x.iter()
        .zip(&p.m)
        .map(|(x, &mi)| x * mi)
        .sum::<talus::math::Vec2>()
        / m
}

#[test]
fn granular_block_on_40_degrees_moves_as_a_block_held_back_by_tan_27_degrees() {
    // On 40° nothing holds the block: it slides on the bed or shears just above it, where
    // the bed (δ) or the material (φ) gives first, and either passes at most tan 27° of the
    // normal load. So whatever the block does inside, its centre of mass accelerates at
    // g (sin θ − cos θ tan 27°) = 2.48 m/s² and travels 1.24 m in 1 s (measured 1.26 m). The
    // 10 % allows for the start, where the lattice settles and the travel lags by 6 % at
    // 0.25 s. A bed 20 % less rough moves it 1.51 m (+22 %), a frictionless one 2.5 × as
    // far; a rougher bed changes little, the block then shearing at φ just above it. Table
    // 1's caps: with the scene's (`caps = "scene"`: v_c = V/10 = 0.69 m/s, ζ⁰_max = 397 Pa·s)
    // the block travels 1.09 m (−12 %), 1.18 m with v_c = 0.2 m/s given: the stiff block
    // slides on its bed layer, which the hydrostatic increment along the bed pushes uphill
    // (the test below, with the measured gradient, holds it to 3 %).
    let mut scene = common::scene(&block_on_slope(40.0));
    let start = centre_of_mass(&scene.solver);
    advance(&mut scene.solver, 1.0, 0.1, &mut Vec::new());
    let travel = (centre_of_mass(&scene.solver) - start).norm();
    let (theta, delta, t) = (40f64.to_radians(), 27f64.to_radians(), 1.0);
    let block = 0.5 * 9.81 * (theta.sin() - theta.cos() * delta.tan()) * t * t;
    eprintln!("centre of mass moved {travel:.4} m, a block sliding on the bed {block:.4} m");
    assert!(
        ((travel - block) / block).abs() < 0.10,
        "centre of mass moved {travel} m, a block sliding on the bed {block} m"
    );
}

#[test]
fn granular_block_with_the_scene_caps_slides_at_coulomb_with_the_measured_gradient() {
    // The block of the test above with the caps derived from the scene (stiff enough to
    // move as a block) and the walls continuing the block's own pressure gradient along the
    // bed: its centre of mass travels g (sin θ − cos θ tan δ) t²/2 = 1.2386 m in 1 s within
    // 3 % (the issue's band for a block on θ > δ; measured 1.2521 m, +1.1 %, the start's
    // settling included). With the hydrostatic increment along the bed it travels 1.09 m
    // (−12 %): the rows' pressure, raised downslope as in a pool, pushes the bed layer uphill
    // and the bed's friction on that push holds it back; with no along-wall increment at all,
    // 1.2385 m.
    let text = measured_along(
        &block_on_slope(40.0).replace("caps = \"lachamp2002_table1\"", "caps = \"scene\""),
    );
    let mut scene = common::scene(&text);
    let start = centre_of_mass(&scene.solver);
    advance(&mut scene.solver, 1.0, 0.1, &mut Vec::new());
    let travel = (centre_of_mass(&scene.solver) - start).norm();
    let (theta, delta) = (40f64.to_radians(), 27f64.to_radians());
    let block = 0.5 * 9.81 * (theta.sin() - theta.cos() * delta.tan());
    eprintln!("centre of mass moved {travel:.4} m, a block sliding on the bed {block:.4} m");
    assert!(
        ((travel - block) / block).abs() < 0.03,
        "centre of mass moved {travel} m, a block sliding on the bed {block} m"
    );
}

#[test]
fn granular_block_with_the_measured_gradient_stays_on_15_degrees() {
    let text = measured_along(
        &block_on_slope(15.0).replace("caps = \"lachamp2002_table1\"", "caps = \"scene\""),
    );
    let mut scene = common::scene(&text);
    let start = centre_of_mass(&scene.solver);
    advance(&mut scene.solver, 1.0, 0.1, &mut Vec::new());
    let travel = (centre_of_mass(&scene.solver) - start).norm();
    assert!(travel < 2.0 * 0.005, "centre of mass moved {travel} m");
}

#[test]
fn granular_block_stays_on_15_degrees() {
    let mut scene = common::scene(&block_on_slope(15.0));
    let start = centre_of_mass(&scene.solver);
    advance(&mut scene.solver, 1.0, 0.1, &mut Vec::new());
    let travel = (centre_of_mass(&scene.solver) - start).norm();
    assert!(travel < 2.0 * 0.005, "centre of mass moved {travel} m");
}

#[test]
fn column_at_rest_loads_its_wall_with_the_hydrostatic_force() {
    column_load(WATER_BOX);
}

#[test]
fn column_at_rest_loads_its_wall_with_the_hydrostatic_force_with_the_measured_gradient() {
    column_load(&measured_along(WATER_BOX));
}

/// The water column of the hydrostatic test, settled; the load on the downstream end wall
/// against ½ ρ₀ g H² (isotropic stress: the pressure is hydrostatic).
fn column_load(text: &str) {
    let mut scene = common::scene(text);
    let solver = &mut scene.solver;
    while solver.time() < 0.5 {
        solver
            .step(0.5 - solver.time())
            .expect("stays within its guards");
    }
    solver.evaluate();
    let loads = talus::measure::impact::structure_loads(solver);
    let wall = loads
        .iter()
        .find(|l| l.name == "downstream end wall")
        .unwrap();
    // The column's height after settling: mass per width / (ρ₀ × width), 0.1 m by construction.
    let h = solver.particles().total_mass() / (1000.0 * 0.2);
    let expected = 0.5 * 1000.0 * 9.81 * h * h;
    eprintln!(
        "wall load {:?} N/m (normal {:.3}), ½ρ₀gH² = {expected:.3} N/m",
        wall.force, wall.normal_force
    );
    assert!(
        (wall.normal_force - expected).abs() < 0.05 * expected,
        "{} vs {expected}",
        wall.normal_force
    );
    assert!(
        wall.force.x > 0.0 && wall.force.y.abs() < 0.05 * expected,
        "pushes outwards, not up or down"
    );
    // The pressure along the face is ρ₀ g (H − z), band by band, within the 5 % of the
    // particles' own pressure in the hydrostatic test (measured within 1 %). Two bands at
    // the foot and two under the surface are left out, where the kernel is cut by the bed
    // or the free surface (the lowest band reads 20 % low, the highest 24 % high). The bands
    // partition the same pushes as the normal force, so their integral equals it by
    // construction and is not checked.
    let dx = 0.005;
    let inside: Vec<_> = wall
        .pressure_profile
        .iter()
        .filter(|(z, _)| *z > 2.0 * dx && *z < h - 2.0 * dx)
        .collect();
    // (0.1 m − 4 Δx)/Δx = 16 bands (an empty profile must not pass).
    assert_eq!(inside.len(), 16, "{:?}", wall.pressure_profile);
    for (z, p) in inside {
        let hydro = 1000.0 * 9.81 * (h - z);
        assert!(
            (p - hydro).abs() < 0.05 * hydro,
            "face pressure {p:.1} Pa at {z:.4} m, ρ₀g(H − z) = {hydro:.1} Pa"
        );
    }
    let upstream = loads
        .iter()
        .find(|l| l.name == "upstream end wall")
        .unwrap();
    assert!((upstream.normal_force - expected).abs() < 0.05 * expected);
}

#[test]
fn depth_envelope_of_a_column_at_rest_is_its_height() {
    let text = WATER_BOX.replace("time = 1.0", "time = 0.05");
    let (outcome, dir) = common::run(&text, 2);
    assert_eq!(
        outcome.summary.status,
        talus::output::summary::Status::Completed
    );
    let csv = std::fs::read_to_string(dir.path().join("envelopes.csv")).unwrap();
    assert!(csv.contains("# max_depth_m: largest flow depth normal to the bed"));
    let rows = common::data_rows(&csv);
    let header = csv.lines().find(|l| l.starts_with("s_m,")).unwrap();
    let column = |name: &str| header.split(',').position(|c| c == name).unwrap();
    let (speed, depth) = (column("max_speed_m_s"), column("max_depth_m"));
    // Inside the box (bins one support wide, away from the walls' bins) the column is 0.1 m
    // deep: 20 layers of 5 mm, the top centre 2.5 mm below the surface. At rest it moves by
    // less than a millimetre.
    let inside: Vec<_> = rows.iter().filter(|r| r[0] > 0.02 && r[0] < 0.18).collect();
    // 0.16 m of bins 2h = 12 mm wide: 13 bins (an empty file must not pass).
    assert!(inside.len() >= 12, "{} bins inside the box", inside.len());
    for r in inside {
        assert!(
            (r[depth] - 0.1).abs() < 1e-3,
            "depth {} at s = {}",
            r[depth],
            r[0]
        );
        assert!(r[speed] < 0.01, "speed {} at s = {}", r[speed], r[0]);
    }
}

#[test]
fn particles_escaping_beyond_the_set_share_stop_the_run_with_a_diagnosis() {
    use talus::math::vec2;
    use talus::sph::particles::Particles;
    use talus::sph::rheology::Newtonian;
    use talus::sph::solver::{Domain, SolverError};
    use talus::sph::{GuardLimits, Numerics};
    use talus::terrain::profile::Profile;
    use talus::terrain::walls::{BedFriction, Walls};
    let profile = Profile::new(&[(0.0, 0.0), (1.0, 0.0)], "flat").unwrap();
    let walls = Walls::build(&profile, BedFriction::None, &[], 0.024);
    let mut particles = Particles::default();
    for k in 0..10 {
        // Ten particles spread out on the bed; one of them thrown straight up at 50 m/s.
        let u = if k == 3 {
            vec2(0.0, 50.0)
        } else {
            vec2(0.0, 0.0)
        };
        particles.push(vec2(0.05 + 0.09 * k as f64, 0.005), u, 1000.0, 0.1);
    }
    let thrown = particles.id[3];
    let domain = Domain {
        x_min: 0.0,
        x_max: 1.0,
        z_min: -0.5,
        z_max: 0.5,
    };
    let guards = GuardLimits {
        max_escaped_fraction: 0.05,
        ..GuardLimits::default()
    };
    let mut solver = talus::sph::Solver::new(
        Numerics::new(0.01, 80.0),
        guards,
        1000.0,
        Box::new(Newtonian::default()),
        walls,
        domain,
        particles,
    );
    let err = loop {
        match solver.step(1.0) {
            Ok(_) => assert!(solver.time() < 0.1, "the particle should have left by now"),
            Err(e) => break e,
        }
    };
    let SolverError::Escaped {
        escaped,
        total,
        id,
        z,
        ..
    } = &err
    else {
        panic!("{err}")
    };
    assert_eq!((*escaped, *total, *id), (1, 10, thrown));
    assert!(*z > 0.5);
    let m = err.to_string();
    assert!(
        m.contains("1 of 10 particles")
            && m.contains("max_escaped_fraction")
            && m.contains(&format!("particle {thrown}")),
        "{m}"
    );
    assert_eq!(solver.counts().escaped, 1, "counted before stopping");
}

/// Side-wall friction of a channel W wide (DESIGN.md §3): a layer h deep sliding on a
/// frictionless flat bed (a periodic strip) loses mean speed at 2 μ_w P̄/(ρ W) = μ_w g h/W,
/// P̄ = ρ g h/2 the depth-averaged hydrostatic pressure, for as long as every particle moves.
#[test]
fn side_walls_decelerate_a_sliding_layer_at_mu_w_g_h_over_w() {
    let mut scene = common::scene(
        r#"
[terrain]
points = [[0.0, 0.0], [0.1, 0.0]]
[periodic]
slope = 0.0
[material]
density = 1000.0
rheology = { kind = "newtonian" }
[channel]
width = 0.05
wall_friction_angle = 20.0
[numerics]
dx = 0.002
sound_speed = 20.0
[[release]]
s_start = 0.0
s_end = 0.1
thickness = 0.02
[end]
time = 0.3
"#,
    );
    let u0 = 1.0;
    for u in &mut scene.solver.particles_mut().u {
        u.x = u0;
    }
    let mut records = Vec::new();
    advance(&mut scene.solver, 0.3, 0.3, &mut records);
    let p = scene.solver.particles();
    let mean = p.u.iter().zip(&p.m).map(|(u, m)| u.x * m).sum::<f64>() / p.total_mass();
    let (mu_w, g, h, w, t) = (20f64.to_radians().tan(), 9.81, 0.02, 0.05, 0.3);
    let expected_loss = mu_w * g * h / w * t;
    let loss = u0 - mean;
    eprintln!("side walls: mean speed lost {loss:.4} m/s, μ_w g h t/W = {expected_loss:.4} m/s");
    // The pressure is hydrostatic within 5 % (the hydrostatic test), hence the loss too.
    assert!(
        ((loss - expected_loss) / expected_loss).abs() < 0.05,
        "mean speed lost {loss:.4} m/s, μ_w g h t/W = {expected_loss:.4} m/s"
    );
    // The formula's premise: every particle still moves downstream, so the walls have
    // decelerated all of them all along. (The step's clamp that keeps friction from reversing
    // a velocity acts only below a speed of decel·Δt ≈ 1e-4 m/s, and is not tested here.)
    let slowest = p.u.iter().map(|u| u.x).fold(f64::INFINITY, f64::min);
    eprintln!("side walls: slowest particle {slowest:.4} m/s");
    assert!(slowest > 0.0, "a particle stopped: {slowest} m/s");
}

/// `numerics.viscous_step = "cap_viscosity"` on the founding paper's model as a Newtonian film
/// (the `paper_film` validation case: 20° < φ, so the material never yields and flows at its
/// dead-zone cap). The step is then the acoustic one, about eleven times the viscous limit of
/// ζ⁰_max = 150 Pa·s here, and the film is the exact Newtonian film at the lowered viscosity
/// ζ_step = ρ C h²/Δtₐ: h(q) = (3 ζ_step q/(ρ² g sin θ))^⅓. Were the cap not applied, the
/// explicit step would be unstable or, with the step cut, q would be eleven times smaller.
#[test]
fn capped_viscosity_film_flows_as_the_newtonian_film_at_the_step_cap() {
    let (h, dx, theta, rho, g) = (0.01, 0.001, 20f64.to_radians(), 1500.0, 9.81);
    let strip = talus::validate::PeriodicStrip {
        title: "the paper's model as a film at the step cap",
        slope_deg: 20.0,
        rho,
        rheology: r#"{ kind = "mohr_coulomb", caps = "lachamp2002_table1" }"#,
        dx,
        h,
        time: 0.06,
        interval: 0.06,
        numerics: "viscous_step = \"cap_viscosity\"\n",
    };
    let length = strip.length();
    let mut scene = common::scene(&strip.toml());
    let solver = &mut scene.solver;
    let limit_step = solver.initial_limits();
    let mut records = Vec::new();
    // Steady after a few 4h²/(π²ν) ≈ 4.5 ms at ν = ζ_step/ρ ≈ 9e-3 m²/s.
    advance(solver, 0.06, 0.06, &mut records);
    let nu_cap = solver.viscosity_cap_last();
    let zeta_step = rho * nu_cap;
    let h_sph = solver.numerics().h();
    // The step the cap carries is the acoustic one (the film moves at 2 cm/s ≪ c).
    let acoustic = 0.25 * h_sph / 15.0;
    assert!(
        (nu_cap - 0.125 * h_sph * h_sph / acoustic).abs() < 0.01 * nu_cap,
        "ν_cap = {nu_cap:.4e} m²/s"
    );
    assert!(
        (solver.steps() as f64) < 1.05 * 0.06 / acoustic,
        "{} steps: not the acoustic step",
        solver.steps()
    );
    assert!(limit_step.viscous >= limit_step.acoustic.min(limit_step.force));
    let p = solver.particles();
    // ζ was capped at ρ ν_cap with the density before the step's update; ρ has moved since by
    // far less than its whole hydrostatic range ρ g h/c² = 0.04 %, hence the 0.1 %.
    assert!(
        solver
            .stress()
            .iter()
            .zip(&p.rho)
            .all(|(s, r)| s.zeta <= 1.001 * r * nu_cap),
        "an apparent viscosity above the cap"
    );
    assert!(solver.counts().viscosity_capped > 0);
    let q = p.u.iter().zip(&p.m).map(|(u, m)| m * u.x).sum::<f64>() / length;
    let h_q = (3.0 * zeta_step * q / (rho * rho * g * theta.sin())).cbrt();
    let rel = (h_q - h) / h;
    eprintln!(
        "capped film: ζ_step = {zeta_step:.2} Pa·s, {} steps, depth at q {:+.2} %",
        solver.steps(),
        100.0 * rel
    );
    // The band of the paper_film case: the no-slip plane lies within the held first layer,
    // so h(q) is between h − Δx and h (the layer's centre, Δx/2, gives −Δx/(2h)).
    assert!(
        (-dx / h..=0.0).contains(&rel),
        "depth at q {:+.2} %",
        100.0 * rel
    );
}

/// Voellmy's bed friction in the slice (τ_b = μ σₙ + ρ g u²/ξ): a layer viscous enough to
/// slide as a plug on a 30° periodic strip from rest follows the plug's closed form
/// ū = u∞ tanh(a t/u∞), a = g (sin θ − μ cos θ), u∞ = √(ξ h cos θ (tan θ − μ)), the same law
/// the depth-averaged model is checked against. μ = 0 isolates the velocity-squared part (the
/// dry part is the Coulomb friction's own code); measured −1.9 % at 0.3 s, −1.4 % at 0.6 s.
#[test]
fn a_plug_on_a_voellmy_bed_follows_the_voellmy_closed_form() {
    let (theta_deg, mu, xi, h, eta): (f64, f64, f64, f64, f64) = (30.0, 0.0, 500.0, 0.02, 100.0);
    let mut scene = common::scene(&format!(
        r#"
[terrain]
points = [[0.0, 0.0], [0.04, 0.0]]
[periodic]
slope = {theta_deg}
[material]
density = 1000.0
rheology = {{ kind = "newtonian", viscosity = {eta} }}
[bed]
friction = {{ kind = "voellmy", mu = {mu}, xi = {xi} }}
[numerics]
dx = 0.002
sound_speed = 20.0
[[release]]
s_start = 0.0
s_end = 0.04
thickness = {h}
[end]
time = 0.3
"#
    ));
    let theta = theta_deg.to_radians();
    let g = 9.81;
    let a = g * (theta.sin() - mu * theta.cos());
    let u_inf = (xi * h * theta.cos() * (theta.tan() - mu)).sqrt();
    let mut records = Vec::new();
    let t = 0.3;
    advance(&mut scene.solver, t, t, &mut records);
    let p = scene.solver.particles();
    let mean = p.u.iter().zip(&p.m).map(|(u, m)| u.x * m).sum::<f64>() / p.total_mass();
    let (lo, hi) = p.u.iter().fold((f64::MAX, f64::MIN), |(lo, hi), u| {
        (lo.min(u.x), hi.max(u.x))
    });
    let expected = u_inf * (a * t / u_inf).tanh();
    eprintln!(
        "Voellmy plug at t = {t} s: mean {mean:.4} m/s (particles {lo:.4}–{hi:.4}), closed form {expected:.4} m/s"
    );
    // The plug's premise: the speeds spread no more than the shear across the layer allows,
    // τ_b h/(2η) ≤ ρ g h² sin θ/(2η) = 0.01 m/s, and 1 % of the speed for the settling.
    assert!(hi - lo <= 0.01 * mean + 1000.0 * g * h * h * theta.sin() / (2.0 * eta));
    // 3 %: the measured −1.9 % is more than the plug's shear (0.3 %) or the step explain,
    // and is left room for; a law off by its scale (the stress carried by every particle
    // instead of one per Δx of bed, ten layers here) would be off by far more.
    assert!(
        ((mean - expected) / expected).abs() < 0.03,
        "t = {t}: {mean} against {expected}"
    );
}

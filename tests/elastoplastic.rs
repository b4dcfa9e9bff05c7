//! The elastic–perfectly-plastic granular material (`kind = "drucker_prager"`, Bui, Fukagawa,
//! Sako & Ohno 2008) and the elastic–plastic μ(I) material (`kind = "mu_i_elastoplastic"`):
//! a block stays where Coulomb says it stays, at rest and not creeping, and slides as a block
//! where it slides; a heap fed slowly stands at the material's static angle.

mod common;

use talus::math::{Real, Vec2};
use talus::sph::solver::Solver;

/// g (m/s²).
const G: Real = 9.81;
/// The block's thickness h (m).
const THICKNESS: Real = 0.025;

/// A block 0.5 m long and 0.025 m thick (five particles), φ = δ = 27°, on a straight slope
/// `angle_deg` 3 m long, with the material's own numerics defaults (for `drucker_prager`: the
/// measured pressure gradient along the walls, no density filter, artificial viscosity
/// a = 0.1). On 40° it reaches about
/// 3 m/s within the second, so c = 60 m/s keeps c ≈ 20 |u|max.
fn block_on_slope(angle_deg: Real) -> String {
    let length = 3.0;
    let drop = length * angle_deg.to_radians().tan();
    format!(
        r#"
[terrain]
points = [[0.0, {drop}], [{length}, 0.0]]
[material]
density = 1500.0
rheology = {{ kind = "drucker_prager", friction_angle = 27.0 }}
[bed]
friction = {{ kind = "coulomb", angle = 27.0 }}
[numerics]
dx = 0.005
sound_speed = 60.0
[[release]]
s_start = 0.1
s_end = 0.6
thickness = {THICKNESS}
[end]
time = 2.5
"#
    )
}

fn centre_of_mass(solver: &Solver) -> Vec2 {
    let p = solver.particles();
    p.x.iter().zip(&p.m).map(|(x, &m)| x * m).sum::<Vec2>() / p.total_mass()
}

fn largest_speed(solver: &Solver) -> Real {
    solver
        .particles()
        .u
        .iter()
        .map(|u| u.norm())
        .fold(0.0, Real::max)
}

fn advance_to(solver: &mut Solver, t: Real) {
    while solver.time() < t - 1e-12 {
        solver.step(t - solver.time()).expect("step");
    }
}

/// Asserts that from `t0` for `span` (s) no particle of the block moves faster than the rest
/// criterion 10⁻³ √(g h), read every 0.1 s.
fn assert_at_rest_over(solver: &mut Solver, t0: Real, span: Real) {
    let limit = 1e-3 * (G * THICKNESS).sqrt();
    let reads = (span / 0.1).round() as usize;
    for k in 0..=reads {
        advance_to(solver, t0 + 0.1 * k as Real);
        let v = largest_speed(solver);
        eprintln!("t = {:.1} s: largest speed {v:.2e} m/s", solver.time());
        assert!(
            v < limit,
            "at t = {} s a particle moves at {v} m/s",
            solver.time()
        );
    }
}

#[test]
fn the_material_defaults_are_the_measured_wall_no_density_filter_and_a_tenth() {
    // Both written into the scenario, so that its resolved copy says what ran.
    let scene = common::scene(&block_on_slope(15.0));
    let n = scene.scenario.numerics.as_ref().unwrap();
    assert_eq!(
        n.wall_pressure_along,
        Some(talus::sph::params::WallPressureAlong::Measured)
    );
    assert_eq!(n.density_filter_interval, Some(0));
    assert_eq!(n.artificial_viscosity.alpha, Some(0.1));
    assert_eq!(n.tension, Some(false));
    assert_eq!(n.density_diffusion, Some(0.0));
    // The acoustic step at the longitudinal wave c √(2 (1 − ν)), ν = 0.3: C h/(c √1.4).
    let limits = scene.solver.initial_limits();
    let h = 1.2 * 0.005;
    assert!((limits.acoustic - 0.25 * h / (60.0 * 1.4f64.sqrt())).abs() < 1e-15);
    assert!(limits.viscous.is_infinite());
}

/// The block of `toml` on 40°, δ = 27°: its centre of mass travels within 3 % of
/// g (sin θ − cos θ tan δ) t²/2 in 1 s.
fn assert_slides_as_coulombs_block(toml: &str) {
    let mut scene = common::scene(toml);
    let start = centre_of_mass(&scene.solver);
    advance_to(&mut scene.solver, 1.0);
    let travel = (centre_of_mass(&scene.solver) - start).norm();
    let (theta, delta) = (40f64.to_radians(), 27f64.to_radians());
    let block = 0.5 * G * (theta.sin() - theta.cos() * delta.tan());
    eprintln!("centre of mass moved {travel:.4} m, a block sliding on the bed {block:.4} m");
    assert!(
        ((travel - block) / block).abs() < 0.03,
        "centre of mass moved {travel} m, a block sliding on the bed {block} m"
    );
}

#[test]
fn a_block_on_40_degrees_slides_at_coulombs_acceleration_within_3_percent() {
    // Its centre of mass travels g (sin θ − cos θ tan δ) t²/2 = 1.2384 m in 1 s; the band for
    // a block on θ > δ is 3 %. Measured: 1.2413 m (+0.23 %; +0.57 % with a = 0.01), the
    // start's settling included. The same block with the hydrostatic increment along the bed
    // travels 1.073 m (−13 %): the rows' pressure, raised downslope as in a pool, pushes the
    // bed layer uphill, which is why the material's default is the measured gradient.
    assert_slides_as_coulombs_block(&block_on_slope(40.0));
}

#[test]
fn a_block_on_15_degrees_comes_to_rest_and_stays() {
    // θ = 15° < δ = 27°: the block stays. Its vertical end faces slump within the first
    // 0.4 s (the centre of mass moves about 1 mm), then the only motion is the elastic
    // ringing, which the artificial viscosity damps: the largest speed of any particle must be
    // below the rest criterion 10⁻³ √(g h) = 0.50 mm/s from 2 s on (measured: 5e-16 m/s, the bed's
    // static friction holding a block whose ringing has died out). With a = 0.01 it rings at
    // 0.25–0.52 mm/s from 2 to 2.5 s; with the density filter every 20 steps at 1–3 mm/s. The
    // apparent-viscosity model creeps at ρ g h² sin θ/(2ζ⁰_max) instead, without end.
    let mut scene = common::scene(&block_on_slope(15.0));
    let s = &mut scene.solver;
    let start = centre_of_mass(s);
    advance_to(s, 2.0);
    let settled = centre_of_mass(s);
    assert_at_rest_over(s, 2.0, 0.5);
    // The slump moves the centre of mass by less than a spacing, and nothing after it.
    assert!(
        (settled - start).norm() < 0.005,
        "{}",
        (settled - start).norm()
    );
    let after = (centre_of_mass(s) - settled).norm();
    assert!(
        after < 1e-5,
        "the centre of mass moved {after} m after settling"
    );
}

/// The shelf's height above the flat bed (m), from which the stream falls.
const SHELF: Real = 0.12;
/// The spacing Δx (m) of the heap scene.
const HEAP_DX: Real = 0.0025;

/// A stream fed slowly along a shelf 0.12 m high that ends in a near-vertical face (the wall),
/// from which it falls onto a flat Coulomb bed (δ = φ = 27°) and builds half a heap against
/// the face; 3 s of feeding at 2 kg/(s·m) (the stream 5 mm deep at 0.27 m/s), then 2.5 s for
/// the shelf to drain and the heap to settle. The fall is 1.5 m/s at most: c = 30 m/s keeps
/// c ≈ 20 |u|max. With the equation of state's tension (see the test).
fn heap_against_a_wall() -> String {
    format!(
        r#"
[terrain]
points = [[0.0, {SHELF}], [0.03, {SHELF}], [{FACE}, 0.0], [0.6, 0.0]]
upstream_wall = 0.05
[material]
density = 1500.0
rheology = {{ kind = "drucker_prager", friction_angle = 27.0 }}
[bed]
friction = {{ kind = "coulomb", angle = 27.0 }}
[numerics]
dx = {HEAP_DX}
sound_speed = 30.0
tension = true
[inflow]
mass_rate = 2.0
thickness = 0.005
until = 3.0
[end]
time = 5.5
"#
    )
}

/// The foot of the shelf's face (m).
const FACE: Real = 0.032;

/// The free surface of the particles on the flat bed: for each column 2Δx wide, the highest
/// particle's height plus Δx/2, by the column's centre x (m).
fn free_surface(solver: &Solver, from_x: Real, to_x: Real) -> Vec<(Real, Real)> {
    let width = 2.0 * HEAP_DX;
    let columns = ((to_x - from_x) / width).ceil() as usize;
    let mut top = vec![Real::NEG_INFINITY; columns];
    for x in &solver.particles().x {
        if x.x >= from_x && x.x < to_x && x.y < SHELF - HEAP_DX {
            let k = ((x.x - from_x) / width) as usize;
            top[k] = top[k].max(x.y + 0.5 * HEAP_DX);
        }
    }
    top.iter()
        .enumerate()
        .filter(|(_, z)| z.is_finite())
        .map(|(k, &z)| (from_x + (k as Real + 0.5) * width, z))
        .collect()
}

/// The least-squares slope dz/dx of points (x, z).
fn fitted_slope(points: &[(Real, Real)]) -> Real {
    let n = points.len() as Real;
    let (mx, mz) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, z)| (a + x / n, b + z / n));
    let (sxz, sxx) = points.iter().fold((0.0, 0.0), |(a, b), (x, z)| {
        (a + (x - mx) * (z - mz), b + (x - mx) * (x - mx))
    });
    sxz / sxx
}

#[test]
fn a_heap_fed_slowly_against_a_wall_stands_at_the_friction_angle() {
    // A cohesionless Mohr–Coulomb material holds a free surface up to φ and flows on any
    // steeper one (the infinite slope: τ/σ = tan θ against tan φ), so a heap built by a slow
    // stream stands at φ = 27°; the band is 2°.
    // Measured: 0.0605 m high, the flank at 26.0°, the largest speed 2.2e-6 m/s at 5.5 s.
    //
    // Tension is set, not the material's default: without it the same heap is porous (its
    // outline 3.7 × the particles' volume Σ m/ρ, the density frozen at ρ₀ in a loose
    // arrangement), reaches the shelf, stands at 37° and still moves at 0.1 m/s at 5.5 s.
    // With tension a block on 40° lags Coulomb's by 17 %, which is why the default is
    // without.
    assert_heap_stands_at(&heap_against_a_wall(), 27.0);
}

/// Feeds the heap scene `toml`, and asserts that the heap's flank stands within 2° of
/// `angle` (degrees), that the heap is dense and that it is at rest at 5.5 s. The flank is
/// read between a fifth and four fifths of the heap's height, clear of the pile where the
/// stream lands and of the toe.
fn assert_heap_stands_at(toml: &str, angle_deg: Real) {
    let mut scene = common::scene(toml);
    advance_to(&mut scene.solver, 5.5);
    let s = &scene.solver;
    let surface = free_surface(s, FACE, 0.6);
    let height = surface.iter().map(|p| p.1).fold(0.0, Real::max);
    let flank: Vec<(Real, Real)> = surface
        .iter()
        .copied()
        .skip_while(|p| p.1 < height - 1e-9)
        .filter(|p| p.1 > 0.2 * height && p.1 < 0.8 * height)
        .collect();
    let angle = -fitted_slope(&flank).atan().to_degrees();
    // The heap is dense: its outline holds the particles' volume. Each column's top is its
    // highest particle's, so on a flank at φ the outline stands ½ · 2Δx · tan φ ≈ Δx/2 above
    // the mean surface over about 24 columns: 4 % of this heap's area; the toe's single
    // layer and the landing pile's rough top add to it. Measured 8.7 % (Drucker–Prager);
    // 15 % bounds it and is far from the porous heap's factor 3.7.
    let p = s.particles();
    let volume: Real = (0..p.len())
        .filter(|&k| p.x[k].x > FACE)
        .map(|k| p.m[k] / p.rho[k])
        .sum();
    let outline: Real = surface.iter().map(|&(_, z)| 2.0 * HEAP_DX * z).sum();
    // The heap's particles, beyond a kernel support from the face (at the face the shelf's
    // last grains may still trickle down).
    let v = (0..p.len())
        .filter(|&k| p.x[k].x > FACE + 2.0 * 1.2 * HEAP_DX)
        .map(|k| p.u[k].norm())
        .fold(0.0, Real::max);
    eprintln!(
        "heap {height:.4} m high, flank {angle:.2}° over {} columns, volume {volume:.5} m² in \
         an outline of {outline:.5} m², largest speed {v:.2e} m/s",
        flank.len()
    );
    assert!(flank.len() >= 8, "the flank spans {} columns", flank.len());
    assert!(
        (angle - angle_deg).abs() < 2.0,
        "the flank stands at {angle}°"
    );
    assert!(
        (outline / volume - 1.0).abs() < 0.15,
        "the outline {outline} m² against the particles' {volume} m²"
    );
    assert!(
        v < 1e-3 * (G * height).sqrt(),
        "a particle still moves at {v} m/s"
    );
}

#[test]
fn the_elastoplastic_mu_i_heap_stands_at_its_static_angle() {
    // μ(I) at rest is μ_s: a free surface holds up to arctan μ_s = 20.9° (the default), with
    // the material's own numerics (tension, density diffusion). Measured: 0.0517 m high, the
    // flank at 21.4°, the outline 5.1 % above the particles' volume, 3.6e-5 m/s at 5.5 s.
    let toml = heap_against_a_wall()
        .replace(
            r#"rheology = { kind = "drucker_prager", friction_angle = 27.0 }"#,
            r#"rheology = { kind = "mu_i_elastoplastic" }"#,
        )
        .replace("tension = true\n", "");
    assert_heap_stands_at(&toml, 20.9);
}

/// The steady strip of `talus validate`'s Bagnold case (a periodic layer h = 2 cm deep on 25°,
/// 20 spacings long, no-slip bed, gradient correction, no artificial viscosity), at h/10,
/// released at rest, of the elastic–plastic μ(I) material with its own numerics defaults.
fn bagnold_strip() -> String {
    r#"
[terrain]
points = [[0.0, 0.0], [0.04, 0.0]]
[periodic]
slope = 25.0
[material]
density = 1500.0
rheology = { kind = "mu_i_elastoplastic" }
[bed]
friction = { kind = "no_slip" }
[numerics]
dx = 0.002
sound_speed = 15.0
gradient_correction = true
artificial_viscosity = { alpha = 0.0 }
[[release]]
s_start = 0.0
s_end = 0.04
thickness = 0.02
[end]
time = 12.0
"#
    .to_string()
}

#[test]
fn the_elastoplastic_mu_i_defaults_are_tension_and_density_diffusion() {
    let scene = common::scene(&bagnold_strip());
    let n = scene.scenario.numerics.as_ref().unwrap();
    assert_eq!(n.tension, Some(true));
    assert_eq!(n.density_diffusion, Some(1.0));
    assert_eq!(n.density_filter_interval, Some(0));
    assert!(scene.solver.initial_limits().viscous.is_infinite());
}

#[test]
fn the_elastoplastic_mu_i_strip_takes_bagnolds_profile() {
    // μ(I) = tan 25° gives I = 0.132 and Bagnold's u(z) = (2/3)(I/d)√(ρ g cos θ/ρ_s)
    // (h^{3/2} − (h − z)^{3/2}), u_s = 1.093 m/s. The band at h/10 is the validation's for the
    // viscous μ(I) at that resolution, 10 % of u_s RMS over the layers (the viscous μ(I)
    // reaches 5 %). The layers' speeds are averaged over 8–12 s, where the flow is steady but
    // single samples scatter (9–14 % measured one by one); measured 9.6 %. Without tension and
    // diffusion the layer dilates, loses its pressure and with it its friction, and runs away.
    let mut scene = common::scene(&bagnold_strip());
    let (h, dx, theta): (Real, Real, Real) = (0.02, 0.002, 25f64.to_radians());
    let mu_i = talus::sph::rheology::MuI::default();
    let i = mu_i.steady_inertial_number(theta).unwrap();
    let k = (2.0 / 3.0) * (i / mu_i.grain_diameter) * (1500.0 * G * theta.cos() / 2500.0).sqrt();
    let exact = |z: Real| k * (h.powf(1.5) - (h - z).max(0.0).powf(1.5));
    let mut layers = [(0.0, 0usize); 12];
    for sample in 0..=8 {
        advance_to(&mut scene.solver, 8.0 + 0.5 * sample as Real);
        let p = scene.solver.particles();
        for (x, u) in p.x.iter().zip(&p.u) {
            let l = ((x.y / dx).max(0.0) as usize).min(layers.len() - 1);
            layers[l].0 += u.x;
            layers[l].1 += 1;
        }
    }
    let errors: Vec<Real> = layers
        .iter()
        .enumerate()
        .filter(|(_, l)| l.1 > 0)
        .map(|(l, s)| s.0 / s.1 as Real - exact((l as Real + 0.5) * dx))
        .collect();
    let rms = (errors.iter().map(|e| e * e).sum::<Real>() / errors.len() as Real).sqrt();
    eprintln!(
        "RMS {:.2} % of u_s = {:.3} m/s",
        100.0 * rms / exact(h),
        exact(h)
    );
    assert!(rms / exact(h) <= 0.10, "RMS {} of u_s", rms / exact(h));
}

#[test]
fn with_tension_and_density_diffusion_a_block_slides_as_coulombs_and_rests() {
    // With tension alone the block on 40° lags Coulomb's by 17 %: its pressure rings through
    // zero and the bed friction, which counts tension as zero, rectifies the swings. The
    // density diffusion smooths them away: measured +0.21 % (band 3 %); the block on 15° is
    // then at rest within 2.1e-14 m/s from 2 s on (the rest criterion 10⁻³ √(g h) =
    // 0.50 mm/s), where an elastic–plastic material is not diffused (below yield, or not
    // shearing).
    let with = |angle| {
        block_on_slope(angle).replace(
            "sound_speed = 60.0",
            "sound_speed = 60.0\ntension = true\ndensity_diffusion = 1.0",
        )
    };
    assert_slides_as_coulombs_block(&with(40.0));
    let mut scene = common::scene(&with(15.0));
    assert_at_rest_over(&mut scene.solver, 2.0, 0.5);
}

#[test]
fn the_elastoplastic_mu_i_block_slides_as_coulombs_and_comes_to_rest() {
    // The block scene with `mu_i_elastoplastic` and its own numerics (tension, density
    // diffusion). On 40° the bed's Coulomb friction sets the slide (band 3 %). On 15° its end
    // faces slump towards arctan μ_s = 20.9° more slowly than a rate-independent material's,
    // μ(I) rising only with the slumping rate: measured 1.2 mm/s at 2–2.5 s, 8.5e-11 m/s at
    // 4 s; on 40° +0.81 %. Rest is asserted from 4 s on, and that it stays.
    let mu_i = |angle| {
        block_on_slope(angle).replace(
            r#"rheology = { kind = "drucker_prager", friction_angle = 27.0 }"#,
            r#"rheology = { kind = "mu_i_elastoplastic" }"#,
        )
    };
    assert_slides_as_coulombs_block(&mu_i(40.0));
    let mut scene = common::scene(&mu_i(15.0));
    advance_to(&mut scene.solver, 4.0);
    let settled = centre_of_mass(&scene.solver);
    assert_at_rest_over(&mut scene.solver, 4.0, 1.0);
    let after = (centre_of_mass(&scene.solver) - settled).norm();
    assert!(after < 1e-5, "the centre of mass moved {after} m after 4 s");
}

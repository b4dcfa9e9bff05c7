//! The elastic–perfectly-plastic granular material (`kind = "drucker_prager"`, Bui, Fukagawa,
//! Sako & Ohno 2008): a block stays where Coulomb says it stays, at rest and not creeping, and
//! slides as a block where it slides.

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
    // The acoustic step at the longitudinal wave c √(2 (1 − ν)), ν = 0.3: C h/(c √1.4).
    let limits = scene.solver.initial_limits();
    let h = 1.2 * 0.005;
    assert!((limits.acoustic - 0.25 * h / (60.0 * 1.4f64.sqrt())).abs() < 1e-15);
    assert!(limits.viscous.is_infinite());
}

#[test]
fn a_block_on_40_degrees_slides_at_coulombs_acceleration_within_3_percent() {
    // Its centre of mass travels g (sin θ − cos θ tan δ) t²/2 = 1.2384 m in 1 s; the issue's
    // band for a block on θ > δ is 3 %. Measured: 1.2413 m (+0.23 %; +0.57 % with a = 0.01),
    // the start's settling included. The same block with the hydrostatic increment along the bed travels 1.073 m
    // (−13 %): the rows' pressure, raised downslope as in a pool, pushes the bed layer
    // uphill, which is why the material's default is the measured gradient.
    let mut scene = common::scene(&block_on_slope(40.0));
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
fn a_block_on_15_degrees_comes_to_rest_and_stays() {
    // θ = 15° < δ = 27°: the block stays. Its vertical end faces slump within the first
    // 0.4 s (the centre of mass moves about 1 mm), then the only motion is the elastic
    // ringing, which the artificial viscosity damps: the largest speed of any particle must be
    // below the issue's 10⁻³ √(g h) = 0.50 mm/s from 2 s on (measured: 5e-16 m/s, the bed's
    // static friction holding a block whose ringing has died out). With a = 0.01 it rings at
    // 0.25–0.52 mm/s from 2 to 2.5 s; with the density filter every 20 steps at 1–3 mm/s. The
    // apparent-viscosity model creeps at ρ g h² sin θ/(2ζ⁰_max) instead, without end.
    let mut scene = common::scene(&block_on_slope(15.0));
    let s = &mut scene.solver;
    let start = centre_of_mass(s);
    advance_to(s, 2.0);
    let settled = centre_of_mass(s);
    let limit = 1e-3 * (G * THICKNESS).sqrt();
    for k in 0..=5 {
        advance_to(s, 2.0 + 0.1 * k as Real);
        let v = largest_speed(s);
        eprintln!("t = {:.1} s: largest speed {v:.2e} m/s", s.time());
        assert!(
            v < limit,
            "at t = {} s a particle moves at {v} m/s",
            s.time()
        );
    }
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

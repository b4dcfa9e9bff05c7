//! Stopped runs keep their mass balance: what left in the stopping step is counted once.

mod common;

use talus::math::vec2;
use talus::output::summary::Status;
use talus::run::run_into_own_folder;

/// A step that breaks a particle stops before anything is counted as leaving: a column
/// leaving through the open upstream end in the same step stays in the domain, and the mass
/// balance holds at the stop. (Counting the leavers before the broken particle, and returning
/// before removing them, counted their mass twice.)
#[test]
fn a_broken_particle_stops_the_step_before_anything_is_counted_as_leaving() {
    let dir = tempfile::tempdir().unwrap();
    let text = r#"
[terrain]
points = [[0.0, 0.0], [1.0, 0.0]]
[material]
density = 1000.0
rheology = { kind = "newtonian" }
[numerics]
dx = 0.01
sound_speed = 20.0
[[release]]
s_start = 0.0
s_end = 0.5
thickness = 0.1
[end]
time = 0.1
[output]
snapshot_every = 0
"#;
    let mut scene = common::scene(text);
    let p = scene.solver.particles_mut();
    let mut leaving = 0;
    for i in 0..p.len() {
        if p.x[i].x < 0.01 {
            // The first column, a hair from the open end and moving out of it.
            p.x[i].x = 1e-6;
            p.u[i] = vec2(-1.0, 0.0);
            leaving += 1;
        }
    }
    // One particle in the middle crushed to twice ρ₀, beyond the 20 % band.
    let mid = (0..p.len())
        .min_by(|&a, &b| (p.x[a].x - 0.25).abs().total_cmp(&(p.x[b].x - 0.25).abs()))
        .unwrap();
    p.rho[mid] = 2000.0;
    assert!(leaving > 0);
    let outcome = run_into_own_folder(scene, &dir.path().join("out"), 1).unwrap();
    assert!(outcome.failure.is_some());
    assert_eq!(outcome.summary.status, Status::Failed);
    assert_eq!(outcome.summary.steps, 1);
    let m = &outcome.summary.mass_balance;
    assert_eq!(m.outflow_kg_per_m, 0.0);
    assert_eq!(m.relative_error, 0.0, "{m:?}");
}

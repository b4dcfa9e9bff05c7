//! `talus bench`: solver throughput on a water dam break and a granular flume block, at
//! several particle counts and thread counts.
//!
//! For each case: the scene is built, run for `flow_time` simulated seconds (0: not at all)
//! so that the timed steps are those of a flow under way, a few steps more settle the time
//! step and the memory, then `repeats` timed batches of `steps` steps; the figures are
//! medians over the batches. Reported: particle-steps per second, wall seconds per simulated
//! second (wall time of a step over its Δt), and bytes per particle (the solver's heap over
//! its particles).

use std::time::Instant;

use crate::math::Real;
use crate::scenario::{Scenario, Scene};

/// One measured configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct BenchRow {
    /// "dam break" or "granular flume".
    pub case: &'static str,
    /// Particles.
    pub particles: usize,
    /// Worker threads.
    pub threads: usize,
    /// Median particle-steps per second.
    pub particle_steps_per_s: Real,
    /// Median wall seconds per simulated second.
    pub wall_per_simulated_s: Real,
    /// Solver heap bytes per particle.
    pub bytes_per_particle: Real,
    /// Time step of the last batch (s).
    pub dt: Real,
}

/// Why a benchmark could not run.
#[derive(Debug, thiserror::Error)]
#[error("bench {case} with {particles} particles: {message}")]
pub struct BenchError {
    /// The benchmark case (`dam_break` or `granular`).
    pub case: &'static str,
    /// The particle count asked for.
    pub particles: usize,
    /// What went wrong.
    pub message: String,
}

/// A water column a × 2a (a = 0.1 m) of about `n` particles in a closed tank.
pub fn dam_break_scenario(n: usize) -> String {
    let a: Real = 0.1;
    let dx = a * (2.0 / n as Real).sqrt();
    format!(
        r#"[terrain]
points = [[0.0, 0.0], [0.4, 0.0]]
upstream_wall = 0.3
downstream_wall = 0.3
[material]
density = 1000.0
rheology = {{ kind = "newtonian" }}
[numerics]
dx = {dx}
sound_speed = 20.0
[[release]]
s_start = 0.0
s_end = {a}
thickness = {t}
[end]
time = 1.0
"#,
        t = 2.0 * a
    )
}

/// A block of glass beads of about `n` particles on the founding paper's 30° flume, Table 1
/// rheology, frictionless bed.
pub fn granular_scenario(n: usize) -> String {
    // A block 25 × as long as thick: n = 25 t²/dx² with t = 2 cm.
    let t: Real = 0.02;
    let dx = t * (25.0 / n as Real).sqrt();
    let theta: Real = 30.0_f64.to_radians();
    format!(
        r#"[terrain]
points = [[0.0, {z}], [2.0, 0.0]]
upstream_wall = 0.1
[material]
density = 1500.0
rheology = {{ kind = "mohr_coulomb" }}
[numerics]
dx = {dx}
sound_speed = 20.0
[[release]]
s_start = 0.0
s_end = {l}
thickness = {t}
[end]
time = 1.0
"#,
        z = 2.0 * theta.tan(),
        l = 25.0 * t * theta.cos()
    )
}

fn median(v: &mut [Real]) -> Real {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// Measures one case, after `flow_time` simulated seconds (s).
pub fn measure(
    case: &'static str,
    toml: &str,
    threads: usize,
    steps: usize,
    repeats: usize,
    flow_time: Real,
) -> Result<BenchRow, BenchError> {
    let err = |particles: usize, message: String| BenchError {
        case,
        particles,
        message,
    };
    let path = std::path::Path::new("bench.toml");
    let scenario = Scenario::parse(toml, path).map_err(|e| err(0, e.to_string()))?;
    let mut scene = Scene::build(scenario, path).map_err(|e| err(0, e.to_string()))?;
    let n = scene.solver.particles().len();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| err(n, e.to_string()))?;
    pool.install(|| {
        let solver = &mut scene.solver;
        solver.evaluate();
        while solver.time() < flow_time {
            solver
                .step(Real::INFINITY)
                .map_err(|e| err(n, e.to_string()))?;
        }
        for _ in 0..3 {
            solver
                .step(Real::INFINITY)
                .map_err(|e| err(n, e.to_string()))?;
        }
        let (mut rate, mut ratio) = (Vec::new(), Vec::new());
        let mut dt = 0.0;
        for _ in 0..repeats.max(1) {
            let t0 = solver.time();
            let start = Instant::now();
            let mut ps = 0u64;
            for _ in 0..steps.max(1) {
                ps += solver.particles().len() as u64;
                let r = solver
                    .step(Real::INFINITY)
                    .map_err(|e| err(n, e.to_string()))?;
                dt = r.dt;
            }
            let wall = start.elapsed().as_secs_f64();
            rate.push(ps as Real / wall);
            ratio.push(wall / (solver.time() - t0));
        }
        Ok(BenchRow {
            case,
            particles: n,
            threads,
            particle_steps_per_s: median(&mut rate),
            wall_per_simulated_s: median(&mut ratio),
            bytes_per_particle: solver.heap_bytes() as Real / n as Real,
            dt,
        })
    })
}

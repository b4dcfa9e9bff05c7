//! `talus bench`: solver throughput on a water dam break and a granular flume block, at
//! several particle counts and thread counts; and the depth-averaged model's runout of the
//! shipped avalanche paths, from release to rest.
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
    /// "dam break", "granular flume" or "granular flume (Drucker–Prager)".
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
rheology = {{ kind = "mohr_coulomb", caps = "lachamp2002_table1" }}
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

/// [`granular_scenario`] with the elastic–perfectly-plastic material (`drucker_prager`,
/// φ = 27°) in place of Table 1's Mohr–Coulomb, and its own numerics defaults.
pub fn granular_drucker_prager_scenario(n: usize) -> String {
    granular_scenario(n).replace(
        r#"rheology = { kind = "mohr_coulomb", caps = "lachamp2002_table1" }"#,
        r#"rheology = { kind = "drucker_prager", friction_angle = 27.0 }"#,
    )
}

/// [`granular_scenario`] with the elastic–plastic μ(I) material (`mu_i_elastoplastic`) and its
/// own numerics defaults (tension and density diffusion among them).
pub fn granular_mu_i_elastoplastic_scenario(n: usize) -> String {
    granular_scenario(n).replace(
        r#"rheology = { kind = "mohr_coulomb", caps = "lachamp2002_table1" }"#,
        r#"rheology = { kind = "mu_i_elastoplastic" }"#,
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

/// A shipped avalanche path for the depth-averaged runout benchmark.
#[derive(Clone, Copy, Debug)]
pub struct ApproachPath {
    /// Its name (the CSV's `case` column).
    pub name: &'static str,
    /// Its profile CSV (`s_m`, `z_m`), shipped in `terrain/`.
    pub profile_csv: &'static str,
    /// Chainage of the release (m): where the path runs inside the release polygon
    /// (terrain-real's scenario JSON).
    pub release: (Real, Real),
    /// Release thickness normal to the slope (m).
    pub thickness: Real,
}

/// The AvaFrame test paths shipped in `terrain/avaframe/`, each released 1 m thick.
pub const APPROACH_PATHS: [ApproachPath; 2] = [
    ApproachPath {
        name: "depth-averaged avaAlr",
        profile_csv: include_str!("../terrain/avaframe/avaAlr/avaAlr_profile_5m.csv"),
        release: (8.4, 378.15),
        thickness: 1.0,
    },
    ApproachPath {
        name: "depth-averaged avaWog",
        profile_csv: include_str!("../terrain/avaframe/avaWog/avaWog_profile_5m.csv"),
        release: (9.47, 383.48),
        thickness: 1.0,
    },
];

/// The depth-averaged runout of one path.
#[derive(Clone, Debug, PartialEq)]
pub struct ApproachRow {
    /// The path's name.
    pub case: &'static str,
    /// Particles released.
    pub particles: usize,
    /// Worker threads.
    pub threads: usize,
    /// Chainage of the farthest particle at rest (m).
    pub runout_s_m: Real,
    /// Simulated time to rest (s).
    pub simulated_s: Real,
    /// Steps to rest.
    pub steps: u64,
    /// Median wall time from release to rest over the repeats (s).
    pub wall_s: Real,
    /// Particle-steps per second of the median run.
    pub particle_steps_per_s: Real,
}

/// Runs `path` with about `n` particles over its release, snow at 200 kg/m³ on a Coulomb bed
/// of δ = 20° (the shipped slice scenario's), from release until every particle is at rest or
/// 600 s, `repeats` times on `threads` threads.
pub fn approach_runout(
    path: &ApproachPath,
    n: usize,
    threads: usize,
    repeats: usize,
) -> Result<ApproachRow, BenchError> {
    use crate::depth_averaged::{BasalFriction, Bed, DepthAveraged, Params};
    let err = |message: String| BenchError {
        case: path.name,
        particles: n,
        message,
    };
    let profile = crate::terrain::profile::Profile::from_csv_text(path.profile_csv, path.name)
        .map_err(|e| err(e.to_string()))?;
    // The curvature averaged as a scenario's default averages it.
    let bed = Bed::new(&profile)
        .with_curvature_length(crate::scenario::scene::CURVATURE_LENGTHS * path.thickness);
    let (from, to) = (bed.xi_at_s(path.release.0), bed.xi_at_s(path.release.1));
    let dx = (to - from) / n.max(1) as Real;
    let params = Params {
        density: 200.0,
        ..Params::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| err(e.to_string()))?;
    let mut walls = Vec::new();
    let mut last = None;
    for _ in 0..repeats.max(1) {
        let start = Instant::now();
        let (model, particle_steps) = pool.install(|| {
            let mut model = DepthAveraged::new(
                bed.clone(),
                BasalFriction::Coulomb { angle: 20.0 },
                params,
                (from, to),
                dx,
                |_| path.thickness,
            );
            let mut particle_steps = 0u64;
            while model.time() < 600.0 {
                particle_steps += model.column().len() as u64;
                model.step(1.0);
                if model.column().u.iter().all(|u| *u == 0.0) {
                    break;
                }
            }
            (model, particle_steps)
        });
        walls.push(start.elapsed().as_secs_f64());
        last = Some((model, particle_steps));
    }
    let Some((model, particle_steps)) = last else {
        return Err(err("no run".into()));
    };
    let wall = median(&mut walls);
    let c = model.column();
    let runout =
        c.xi.iter()
            .map(|x| model.bed().point(*x).0)
            .fold(Real::NAN, Real::max);
    Ok(ApproachRow {
        case: path.name,
        particles: c.len(),
        threads,
        runout_s_m: runout,
        simulated_s: model.time(),
        steps: model.steps(),
        wall_s: wall,
        particle_steps_per_s: particle_steps as Real / wall,
    })
}

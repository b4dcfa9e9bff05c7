//! One solver step on ~20 000 particles: a water dam break (one neighbour pass for continuity,
//! one for momentum) and a granular Mohr–Coulomb block (the strain-rate pass as well), with 1
//! and 2 threads; then each stage of the step alone (neighbour list, walls, velocity-gradient
//! pass, force pass, integration), so that the share of each shows. Criterion reports
//! elements (particle-steps, or particles through one stage) per second.

use std::path::Path;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use talus::scenario::{Scenario, Scene};
use talus::sph::Stage;

const DAM_BREAK: &str = r#"
[terrain]
points = [[0.0, 0.0], [3.0, 0.0]]
upstream_wall = 1.5
downstream_wall = 1.5
[material]
density = 1000.0
rheology = { kind = "newtonian" }
[numerics]
dx = 0.005
sound_speed = 60.0
[[release]]
s_start = 0.0
s_end = 0.5
thickness = 1.0
[end]
time = 1.0
"#;

const GRANULAR: &str = r#"
[terrain]
points = [[0.0, 3.0], [6.0, 0.0]]
[material]
density = 1500.0
rheology = { kind = "mohr_coulomb" }
[bed]
friction = { kind = "coulomb", angle = 27.0 }
[numerics]
dx = 0.005
sound_speed = 40.0
[[release]]
s_start = 0.1
s_end = 3.4
thickness = 0.1
[end]
time = 1.0
"#;

fn scene(text: &str) -> Scene {
    let s = Scenario::parse(text, Path::new("bench.toml")).expect("bench scenario");
    Scene::build(s, Path::new("bench.toml")).expect("bench scene")
}

/// A pool of `threads` threads and the scene after 20 steps: the flow has started, so that a
/// step is a typical one.
fn started(text: &str, threads: usize) -> (rayon::ThreadPool, Scene) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut scene = scene(text);
    pool.install(|| {
        for _ in 0..20 {
            scene.solver.step(1.0).unwrap();
        }
    });
    (pool, scene)
}

/// The dam break of `DAM_BREAK` once its flow is under way: at t = 0.1 s (T = t√(g/a) ≈ 0.44,
/// the front at about 1.2 a), with particles out of their lattice. The initial lattice
/// flatters a pass: whether a candidate is a neighbour, and nearer than h, is the same
/// pattern for every particle there, and a coin toss in a flow.
fn flowing_dam_break(threads: usize) -> (rayon::ThreadPool, Scene) {
    let (pool, mut scene) = started(DAM_BREAK, threads);
    pool.install(|| {
        while scene.solver.time() < 0.1 {
            scene.solver.step(1.0).unwrap();
        }
    });
    (pool, scene)
}

fn bench_steps(c: &mut Criterion) {
    for (name, text) in [("dam_break", DAM_BREAK), ("granular", GRANULAR)] {
        for threads in [1, 2] {
            let (pool, mut scene) = started(text, threads);
            let n = scene.solver.particles().len() as u64;
            let mut group = c.benchmark_group(format!("step/{name}"));
            group.throughput(Throughput::Elements(n));
            group.sample_size(20);
            group.bench_function(format!("{n}_particles_{threads}_threads"), |b| {
                b.iter(|| pool.install(|| scene.solver.step(1.0).unwrap()))
            });
            group.finish();
        }
    }
}

const STAGES: [(&str, Stage); 5] = [
    ("neighbour_list", Stage::Neighbours),
    ("walls", Stage::Walls),
    ("velocity_gradient_pass", Stage::VelocityGradient),
    ("force_pass", Stage::Forces),
    ("integration", Stage::Integration),
];

/// Each stage of a step alone, on `scene` with the threads of `pool`, as group `group`.
fn bench_each_stage(c: &mut Criterion, group: &str, pool: &rayon::ThreadPool, scene: &mut Scene) {
    let n = scene.solver.particles().len() as u64;
    let threads = pool.current_num_threads();
    let mut group = c.benchmark_group(group);
    group.throughput(Throughput::Elements(n));
    group.sample_size(20);
    for (stage_name, stage) in STAGES {
        group.bench_function(
            format!("{stage_name}_{n}_particles_{threads}_threads"),
            |b| b.iter(|| pool.install(|| scene.solver.run_stage(stage))),
        );
    }
    group.finish();
}

fn bench_stages(c: &mut Criterion) {
    for (name, text) in [("dam_break", DAM_BREAK), ("granular", GRANULAR)] {
        let (pool, mut scene) = started(text, 2);
        bench_each_stage(c, &format!("stage/{name}"), &pool, &mut scene);
    }
}

/// The flowing dam break's stages with 1 and 2 threads: how well each stage shares its work.
fn bench_stages_flowing(c: &mut Criterion) {
    for threads in [2, 1] {
        let (pool, mut scene) = flowing_dam_break(threads);
        bench_each_stage(c, "stage_flowing/dam_break", &pool, &mut scene);
    }
}

criterion_group!(benches, bench_steps, bench_stages, bench_stages_flowing);
criterion_main!(benches);

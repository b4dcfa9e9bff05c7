//! Froude similarity: one granular scene at four scales over three decades of length.
//!
//! A cohesionless frictional material on a Coulomb bed has no scale of its own but g and the
//! scene's length L: with lengths × λ, times and speeds × √λ (so dx × λ, the sound speed and
//! the output interval × √λ), every dimensionless result must be the same. Mohr–Coulomb with
//! the scene's caps (`caps = "scene"`, from the scene's depth and drop) scales so; with the
//! founding paper's Table 1 caps, sized for a 1 cm flume, it does not.

mod common;

use talus::math::Real;

/// The four scales: L = 0.05, 0.5, 5 and 50 m.
const SCALES: [Real; 4] = [0.05, 0.5, 5.0, 50.0];

/// g (m/s²) and ρ (kg/m³) of the scene.
const G: Real = 9.81;
const RHO: Real = 1500.0;

/// The scene at scale `l` (m): a block 1.5 L long and 0.3 L thick released on a 35° slope
/// 4 L long (horizontally) with a Coulomb bed δ = φ = 27°, a flat runout beyond, and a wall
/// 0.6 L high 1 L past the slope's foot; Δx = L/30 (nine particles through the block), the
/// sound speed 50 √L m/s, about 16 √(g L) and ten times the fastest particle, the step the
/// acoustic one (`cap_viscosity`) and 5 √L s of flow.
fn scene(l: Real, rheology: &str) -> String {
    let theta: Real = 35f64.to_radians();
    let foot_s = 4.0 * l / theta.cos();
    let root = l.sqrt();
    format!(
        r#"[terrain]
points = [[0.0, {top}], [{foot_x}, 0.0], [{end_x}, 0.0]]
[material]
density = {RHO}
rheology = {rheology}
[bed]
friction = {{ kind = "coulomb", angle = 27.0 }}
[numerics]
dx = {dx}
sound_speed = {c}
viscous_step = "cap_viscosity"
[[release]]
s_start = {s0}
s_end = {s1}
thickness = {thick}
[[structure]]
name = "wall"
s = {wall_s}
height = {wall_h}
probe_distance = {probe}
[output]
interval = {interval}
[end]
time = {t_end}
"#,
        top = 4.0 * l * theta.tan(),
        foot_x = 4.0 * l,
        end_x = 10.0 * l,
        dx = l / 30.0,
        c = 50.0 * root,
        s0 = 0.5 * l,
        s1 = 2.0 * l,
        thick = 0.3 * l,
        wall_s = foot_s + 1.0 * l,
        wall_h = 0.6 * l,
        probe = 0.5 * l,
        interval = 0.05 * root,
        t_end = 5.0 * root,
    )
}

/// The dimensionless results of one run: runout/L, the deposit's length/L and height/L,
/// the wall's peak force/(ρ g L²) and k_peak.
#[derive(Debug, PartialEq)]
struct Dimensionless {
    runout: Real,
    deposit_length: Real,
    deposit_height: Real,
    settled_force: Real,
    impulse: Real,
    peak_force: Real,
    k_peak: Real,
}

impl Dimensionless {
    fn values(&self) -> [(&'static str, Real); 7] {
        [
            ("runout/L", self.runout),
            ("deposit length/L", self.deposit_length),
            ("deposit height/L", self.deposit_height),
            ("settled force/(ρ g L²)", self.settled_force),
            ("impulse/(ρ √g L^(5/2))", self.impulse),
            ("peak force/(ρ g L²)", self.peak_force),
            ("k_peak", self.k_peak),
        ]
    }
}

fn run_at(l: Real, rheology: &str) -> Dimensionless {
    run_scene_at(l, &scene(l, rheology))
}

/// The dimensionless results of the scene `text` at scale `l`.
fn run_scene_at(l: Real, text: &str) -> Dimensionless {
    let (outcome, dir) = common::run(text, 2);
    assert!(outcome.failure.is_none(), "L = {l}: {:?}", outcome.failure);
    let s = &outcome.summary;
    let wall = &s.structures[0];
    let k_peak = wall.assessment.as_ref().map_or(Real::NAN, |a| a.k_peak);
    // The deposit's length between the 1st and 99th percentiles of the particles along x
    // (every particle has the same mass): one straggler does not set it.
    let p = &outcome.final_particles;
    let mut xs: Vec<Real> = p.iter().map(|q| q.0).collect();
    xs.sort_by(Real::total_cmp);
    let (x_lo, x_hi) = (xs[xs.len() / 100], xs[xs.len() - 1 - xs.len() / 100]);
    // Its height: the 99th percentile of the heights of the particles on the flat.
    let mut zs: Vec<Real> = p.iter().filter(|q| q.0 > 4.0 * l).map(|q| q.1).collect();
    zs.sort_by(Real::total_cmp);
    let z_hi = zs[zs.len() - 1 - zs.len() / 100];
    Dimensionless {
        runout: s.runout.runout_s_m / l,
        deposit_length: (x_hi - x_lo) / l,
        deposit_height: z_hi / l,
        settled_force: settled_force(dir.path(), 3.0 * l.sqrt()) / (RHO * G * l * l),
        impulse: wall.impulse_n_s_per_m / (RHO * G.sqrt() * l * l * l.sqrt()),
        peak_force: wall.peak_normal_force_n_per_m / (RHO * G * l * l),
        k_peak,
    }
}

/// The mean normal force on the structure `wall` (N/m) over the output times from `t0` (s) to
/// the end, from `structures.csv`: the deposit's load once it has come to rest.
fn settled_force(dir: &std::path::Path, t0: Real) -> Real {
    let text = std::fs::read_to_string(dir.join("structures.csv")).expect("structures.csv");
    let w = text
        .lines()
        .find_map(|l| {
            let rest = l.strip_prefix("# w")?;
            let (n, name) = rest.split_once(" is `")?;
            name.starts_with("wall`").then(|| n.to_string())
        })
        .expect("the wall's columns");
    let header = text.lines().find(|l| !l.starts_with('#')).expect("header");
    let column = header
        .split(',')
        .position(|c| c == format!("w{w}_normal_N_per_m"))
        .expect("normal force column");
    let rows: Vec<Vec<Real>> = common::data_rows(&text)
        .into_iter()
        .filter(|r| r[0] >= t0 * (1.0 - 1e-12))
        .collect();
    rows.iter().map(|r| r[column]).sum::<Real>() / rows.len() as Real
}

/// The largest spread (max − min)/mean of each result over the scales.
fn spreads(runs: &[Dimensionless]) -> Vec<(&'static str, Real)> {
    (0..runs[0].values().len())
        .map(|k| {
            let v: Vec<Real> = runs.iter().map(|r| r.values()[k].1).collect();
            let (lo, hi) = v
                .iter()
                .fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            let mean = v.iter().sum::<Real>() / v.len() as Real;
            (runs[0].values()[k].0, (hi - lo) / mean.abs())
        })
        .collect()
}

/// The rheology: Mohr–Coulomb with the scene's caps.
const SCENE_CAPS: &str = r#"{ kind = "mohr_coulomb", friction_angle = 27.0, caps = "scene" }"#;

#[test]
fn the_scene_caps_are_the_papers_scaling_and_are_written_into_the_scenario() {
    // d = the 0.3 L block, Δz = the block's top above the flat, V = √(2 g Δz):
    // ζ¹_max = ρ g d²/V, v_c = V/10, ζ⁰_max = 300 ζ¹_max, in the summary's derived figures and
    // filled into the scenario, whose resolved copy then runs the same.
    let scene = common::scene(&scene(1.0, SCENE_CAPS));
    let f = scene.derived.flow_scale.as_ref().expect("a flow scale");
    assert_eq!(f.depth_m, 0.3);
    assert_eq!(f.depth_from, "release[1] thickness");
    let v = (2.0 * G * f.drop_m).sqrt();
    assert_eq!(f.speed_m_s, v);
    // Δz: from the highest particle (the travel angle's origin) down to the flat at z = 0.
    assert_eq!(f.drop_m, scene.release_top.1);
    assert!(f.drop_m > 2.5 && f.drop_m < 4.0 * 35f64.to_radians().tan());
    let zeta1 = RHO * G * 0.09 / v;
    assert!((f.zeta_max_flow_pa_s.unwrap() - zeta1).abs() < 1e-12 * zeta1);
    assert!((f.zeta_max_rest_pa_s.unwrap() - 300.0 * zeta1).abs() < 1e-9 * zeta1);
    assert!((f.critical_speed_m_s.unwrap() - v / 10.0).abs() < 1e-12 * v);
    let Some(talus::sph::rheology::RheologyConfig::MohrCoulomb(m)) =
        &scene.scenario.material.rheology
    else {
        panic!("{:?}", scene.scenario.material.rheology)
    };
    assert_eq!(m.zeta_max_flow, f.zeta_max_flow_pa_s);
    assert_eq!(m.zeta_max_rest, f.zeta_max_rest_pa_s);
    assert_eq!(m.critical_speed, f.critical_speed_m_s);
}

#[test]
fn at_scales_of_powers_of_four_the_scene_caps_give_the_same_bits() {
    // λ = 4^k scales every length by a power of two and every time and speed by its exact
    // square root, so each floating-point operation of a scale-free code gives the same bits
    // times a power of two: every dimensionless result must be equal, not close. Any number
    // of the model or the measurements that carries a unit (a cap, a critical speed, a
    // threshold in m or m/s) breaks the equality. L = 1/16 to 256 m, 3.6 decades.
    let runs: Vec<Dimensionless> = [0.0625, 1.0, 16.0, 256.0]
        .iter()
        .map(|&l| run_at(l, SCENE_CAPS))
        .collect();
    eprintln!("{:?}", runs[0]);
    for r in &runs[1..] {
        assert_eq!(*r, runs[0]);
    }
}

#[test]
fn at_four_decades_of_scale_the_scene_caps_hold_within_3_percent() {
    // λ = 10 is not exact in binary: the runs differ by rounding, which the impact on the
    // wall amplifies as any chaotic particle system does. The runout and the deposit's
    // length and height hold within the 3 % band (measured 0.01, 0.70, 2.06 %). The wall's
    // loads do not: settled force 14 %, impulse 7 %, peak force 46 %, k_peak a factor 5.5;
    // scales within 3 % of each other spread them as far (the ignored test below), and the
    // powers-of-four runs give them bit for bit, so this is the scene's sensitivity to
    // rounding at 400 particles, not a scale effect. They are reported, not held.
    let runs: Vec<Dimensionless> = SCALES.iter().map(|&l| run_at(l, SCENE_CAPS)).collect();
    for (l, r) in SCALES.iter().zip(&runs) {
        eprintln!("L = {l} m: {r:?}");
    }
    for (k, (name, spread)) in spreads(&runs).into_iter().enumerate() {
        eprintln!("{name}: spread {:.2} %", 100.0 * spread);
        if k < 3 {
            assert!(
                spread.is_finite() && spread < 0.03,
                "{name} differs by {:.1} % over the four scales: {runs:?}",
                100.0 * spread
            );
        }
    }
}

#[test]
fn with_the_measured_wall_gradient_the_settled_load_holds_within_3_percent_too() {
    // The same four decades with the walls continuing the flow's own pressure gradient
    // (`numerics.wall_pressure_along = "measured"`) instead of the hydrostatic increment,
    // which the wall face applies to a deposit that was an impact a moment before. The
    // runout and the deposit hold as with the default (measured 0.02, 0.31, 2.63 %), and so
    // does the settled force (1.33 %, against 14 % with the default); the impulse spreads
    // 3.9 %, the peak force 14 % and k_peak still by a factor 20 (reported, not held).
    let runs: Vec<Dimensionless> = SCALES
        .iter()
        .map(|&l| {
            let text = scene(l, SCENE_CAPS).replace(
                "viscous_step = \"cap_viscosity\"\n",
                "viscous_step = \"cap_viscosity\"\nwall_pressure_along = \"measured\"\n",
            );
            assert!(text.contains("measured"));
            run_scene_at(l, &text)
        })
        .collect();
    for (k, (name, spread)) in spreads(&runs).into_iter().enumerate() {
        eprintln!("{name}: spread {:.2} %", 100.0 * spread);
        if k < 4 {
            assert!(
                spread.is_finite() && spread < 0.03,
                "{name} differs by {:.1} % over the four scales: {runs:?}",
                100.0 * spread
            );
        }
    }
}

/// The scene with the equation of state with tension, the measured wall gradient and the
/// wall 0.5 L past the slope's foot (a dense flow stops short of the scene's own wall).
fn dense_scene(l: Real) -> String {
    let theta: Real = 35f64.to_radians();
    let wall_s = 4.0 * l / theta.cos() + 1.0 * l;
    scene(l, SCENE_CAPS)
        .replace(
            "viscous_step = \"cap_viscosity\"\n",
            "viscous_step = \"cap_viscosity\"\ntension = true\nwall_pressure_along = \"measured\"\n[guards]\ndilation = \"stop\"\n",
        )
        .replace(
            &format!("name = \"wall\"\ns = {wall_s}\n"),
            &format!("name = \"wall\"\ns = {}\n", 4.5 * l),
        )
}

#[test]
fn with_tension_and_the_measured_wall_the_runout_height_and_impulse_hold_within_3_percent() {
    // The four decades with the flow kept dense (the dilation guard stops any run whose
    // interior opens up below a fill of 0.8) and the wall where the flow reaches it. Measured:
    // runout 0.01 %, deposit height 0.5 %, impulse 2.5 % (held); settled force 3.7 %, peak
    // force 3.2 %, k_peak 11 % and the deposit's length (1st to 99th percentile along x, set
    // by the thin tail left on the slope) 60 % (reported, not held).
    let runs: Vec<Dimensionless> = SCALES
        .iter()
        .map(|&l| {
            let text = dense_scene(l);
            assert!(text.contains("tension = true") && text.contains(&format!("s = {}", 4.5 * l)));
            run_scene_at(l, &text)
        })
        .collect();
    for (name, spread) in spreads(&runs) {
        eprintln!("{name}: spread {:.2} %", 100.0 * spread);
        if ["runout/L", "deposit height/L", "impulse/(ρ √g L^(5/2))"].contains(&name) {
            assert!(
                spread.is_finite() && spread < 0.03,
                "{name} differs by {:.1} % over the four scales: {runs:?}",
                100.0 * spread
            );
        }
    }
}

#[test]
fn the_papers_table_1_caps_are_not_the_same_at_two_scales() {
    // The trap the scene caps remove: Table 1's ζ¹_max = 0.5 Pa·s carries the friction of a
    // 1 cm flow only. At L = 1/16 m (a 1.9 cm block) and L = 16 m (4.8 m), a power of four
    // apart so that rounding plays no part, the runout must differ, and by far more than the
    // 3 % band, or the tests above would not tell a scale-bound model from a scale-free one.
    let rheology =
        r#"{ kind = "mohr_coulomb", friction_angle = 27.0, caps = "lachamp2002_table1" }"#;
    let runs: Vec<Dimensionless> = [0.0625, 16.0]
        .iter()
        .map(|&l| run_at(l, rheology))
        .collect();
    eprintln!("Table 1 caps: {runs:?}");
    let spreads = spreads(&runs);
    for (name, spread) in &spreads {
        eprintln!("{name}: spread {:.2} %", 100.0 * spread);
    }
    assert!(
        spreads[0].1 > 0.10,
        "runout/L differs by only {:.1} % between L = 1/16 and 16 m: {runs:?}",
        100.0 * spreads[0].1
    );
}

#[test]
#[ignore]
fn wall_loads_spread_as_much_between_nearby_scales_as_between_decades() {
    // What the decades' spread of the wall loads is made of: six scales within 3 % of 1 m,
    // where no scale effect can act, spread them as far (measured: settled force 11.7 %,
    // impulse 6.2 %, peak force 38.7 %, k_peak by a factor 22; against the decades' 14.2,
    // 7.3, 46, a factor 5.5). `cargo test --release --test similarity -- --ignored`.
    let runs: Vec<Dimensionless> = [1.0, 1.01, 0.99, 1.02, 0.98, 1.03]
        .iter()
        .map(|&l| run_at(l, SCENE_CAPS))
        .collect();
    for (name, spread) in spreads(&runs) {
        eprintln!(
            "scales within 3 % of 1 m, {name}: spread {:.2} %",
            100.0 * spread
        );
    }
    assert!(spreads(&runs)[0].1 < 0.03);
}

/// The rheology: elastic–perfectly-plastic, Drucker–Prager matched to φ (Bui et al. 2008).
const DRUCKER_PRAGER: &str = r#"{ kind = "drucker_prager", friction_angle = 27.0 }"#;

/// The scene with the Drucker–Prager material (its own numerics defaults: the measured wall
/// gradient, no density filter) and the wall `wall_past_foot` L past the slope's foot.
fn drucker_prager_scene(l: Real, wall_past_foot: Real) -> String {
    let theta: Real = 35f64.to_radians();
    let wall_s = 4.0 * l / theta.cos() + 1.0 * l;
    let text = scene(l, DRUCKER_PRAGER).replace(
        &format!("name = \"wall\"\ns = {wall_s}\n"),
        &format!("name = \"wall\"\ns = {}\n", (4.0 + wall_past_foot) * l),
    );
    assert!(text.contains(&format!("s = {}\n", (4.0 + wall_past_foot) * l)));
    text
}

/// Every dimensionless result of `runs` (one per scale of [`SCALES`]) within 3 % over the
/// scales, each printed.
fn assert_every_result_within_3_percent(runs: &[Dimensionless]) {
    for (l, r) in SCALES.iter().zip(runs) {
        eprintln!("L = {l} m: {r:?}");
    }
    for (name, spread) in spreads(runs) {
        eprintln!("{name}: spread {:.2} %", 100.0 * spread);
        assert!(
            spread.is_finite() && spread < 0.03,
            "{name} differs by {:.1} % over the four scales: {runs:?}",
            100.0 * spread
        );
    }
}

#[test]
fn the_elastic_plastic_material_holds_every_result_within_3_percent_over_four_decades() {
    // Froude similarity, on the wall 0.5 L past the foot where the flow reaches it while
    // still moving: runout, the deposit's length and height, the settled force, the impulse,
    // the peak force and k_peak, each within 3 % over L = 0.05 to 50 m. Measured: 0.00, 0.11,
    // 0.00, 0.01, 0.01, 0.00 and 0.00 % (with a = 0.01 in place of the material's 0.1: 0.00,
    // 0.72, 0.45, 0.40, 0.36, 0.71, 0.48 %). Nothing in the model carries a scale: the
    // stiffness is G = 0.4 ρ₀ c² with c ∝ √L, the yield stress P sin φ, the bed Coulomb's.
    let runs: Vec<Dimensionless> = SCALES
        .iter()
        .map(|&l| run_scene_at(l, &drucker_prager_scene(l, 0.5)))
        .collect();
    assert_every_result_within_3_percent(&runs);
}

/// The grain diameter (m) of the elastic–plastic μ(I) scene at L = 0.05 m (the glass beads of
/// Jop et al.), scaled with L: I = γ̇ d/√(P/ρ_s) is the same at every scale only so.
const GRAIN_AT_5_CM: Real = 0.53e-3;

#[test]
fn the_elastic_plastic_mu_i_material_holds_every_result_within_3_percent_with_d_scaled() {
    // As the Drucker–Prager test above, with μ(I) as the yield and d ∝ L (0.53 mm at
    // L = 0.05 m, 0.53 m at 50 m); its numerics defaults add tension and the density
    // diffusion, whose δ h c scales as L^{3/2} and whose weights' rate √(g/h) as 1/√L, as
    // Froude similarity asks. Measured: 0.00, 0.33, 0.00, 0.23, 0.12, 0.00 and 0.03 %.
    let runs: Vec<Dimensionless> = SCALES
        .iter()
        .map(|&l| {
            let rheology = format!(
                r#"{{ kind = "mu_i_elastoplastic", grain_diameter = {} }}"#,
                GRAIN_AT_5_CM * l / 0.05
            );
            let text = drucker_prager_scene(l, 0.5).replace(DRUCKER_PRAGER, &rheology);
            assert!(text.contains("mu_i_elastoplastic"));
            run_scene_at(l, &text)
        })
        .collect();
    assert_every_result_within_3_percent(&runs);
}

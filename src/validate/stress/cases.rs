//! The stress cases and their scenes: field-scale flows (0.5–5 m deep) at coarse spacings, each
//! a few seconds in a release build. Every scene bounds its own run: `guards.max_steps` is four
//! times the steps its acoustic limit needs at its largest expected speed, so a run that
//! would hang stops with a named cause instead, and its particles are fixed by its release.
//!
//! Longer than the usual 600 lines: the twenty cases' scenes and the judges of their bands sit
//! in one file with the table that pairs them with their expected outcomes, so that a case is
//! read in one place.

use super::{Ended, Expect, Judged, StressCase};
use crate::math::{Real, vec2};
use crate::sph::Solver;

/// Dry granular material at field scale: bulk density 1500 kg/m³, φ = 35°, with the viscosity
/// caps of the founding paper's scaling (Eqs. 22–23) for a flow d = 1 m deep at v_max = 10 m/s:
/// ζ¹_max ≈ ρ g d²/v_max ≈ 1500 Pa·s, v_c = 5 % of v_max = 0.5 m/s, ζ⁰_max ≈ ρ g d²/v_c ≈
/// 30000 Pa·s. Lower caps let a block creep or shear at ρ g d sin θ/ζ_max: the slope cases
/// would measure the regularisation, not the friction.
const GRANULAR: Material = Material {
    toml: r#"[material]
density = 1500.0
rheology = { kind = "mohr_coulomb", friction_angle = 35.0, cohesion = 0.0, critical_speed = 0.5, zeta_max_rest = 30000.0, zeta_max_flow = 1500.0 }"#,
    nu_max: 30000.0 / 1500.0,
};

/// Inviscid water.
const WATER: Material = Material {
    toml: "[material]\ndensity = 1000.0\nrheology = { kind = \"newtonian\" }",
    nu_max: 0.0,
};

/// Snow as in the avaAlr scenario: 200 kg/m³, Mohr–Coulomb φ = 25°, its caps.
const SNOW: Material = Material {
    toml: "[material]\ndensity = 200.0\nrheology = { kind = \"mohr_coulomb\", friction_angle = 25.0, cohesion = 0.0, critical_speed = 4.0, zeta_max_rest = 500.0, zeta_max_flow = 50.0 }",
    nu_max: 500.0 / 200.0,
};

/// A material's `[material]` table and its largest kinematic viscosity ζ_max/ρ₀ (m²/s), which
/// sets the viscous step limit.
struct Material {
    toml: &'static str,
    nu_max: Real,
}

/// The bed friction angle δ of the sliding cases (°), below the material's φ = 35° so that
/// the block slides on the bed rather than shearing within.
const BED_ANGLE: Real = 30.0;

/// Gravity (m/s²), the scenario default.
const G: Real = 9.81;

/// A scene's parts, written as one scenario.
struct Scene<'a> {
    title: &'a str,
    /// The `[terrain]` table's keys.
    terrain: &'a str,
    material: Material,
    /// The bed's Coulomb friction angle (°); `None`: frictionless.
    bed: Option<Real>,
    dx: Real,
    sound_speed: Real,
    /// Further `[numerics]` keys.
    numerics: &'a str,
    /// The `[[release]]` and `[[structure]]` tables.
    body: &'a str,
    end: Real,
    interval: Real,
    /// The largest speed the scene is expected to reach (m/s), for its step bound.
    max_speed: Real,
    /// `numerics.cfl` (0.25 unless a case stresses it).
    cfl: Real,
}

impl Scene<'_> {
    fn toml(&self) -> String {
        let bed = match self.bed {
            Some(angle) => format!("friction = {{ kind = \"coulomb\", angle = {angle:?} }}"),
            None => "friction = { kind = \"none\" }".into(),
        };
        // The smaller of the acoustic limit C h/(c + |u|) and the viscous one 0.125 h² ρ/ζ
        // (h = 1.2 Δx, the default factors), four times over.
        let h = 1.2 * self.dx;
        let acoustic = self.cfl * h / (self.sound_speed + self.max_speed);
        let viscous = 0.125 * h * h / self.material.nu_max;
        let steps = 4.0 * self.end / acoustic.min(viscous);
        format!(
            "title = {:?}\n[terrain]\n{}\n{}\n[bed]\n{bed}\n[numerics]\ndx = {:?}\nsound_speed = {:?}\ncfl = {:?}\n{}\n{}\n[end]\ntime = {:?}\n[output]\ninterval = {:?}\nsnapshot_every = 0\n[guards]\nmax_steps = {}\n",
            self.title,
            self.terrain,
            self.material.toml,
            self.dx,
            self.sound_speed,
            self.cfl,
            self.numerics,
            self.body,
            self.end,
            self.interval,
            steps.ceil() as u64,
        )
    }
}

/// The terrain of a straight slope `deg` (°) steep, 14 m along the ground, open at both ends.
fn slope_terrain(deg: Real) -> String {
    let (sin, cos) = deg.to_radians().sin_cos();
    format!(
        "points = [[0.0, {:?}], [{:?}, 0.0]]",
        14.0 * sin,
        14.0 * cos
    )
}

/// A release from 2 m to 6 m along the ground of a straight slope `deg` steep.
fn slope_release(deg: Real, thickness: Real) -> String {
    let cos = deg.to_radians().cos();
    format!(
        "[[release]]\ns_start = {:?}\ns_end = {:?}\nthickness = {thickness:?}",
        2.0 * cos,
        6.0 * cos
    )
}

/// A granular block `thickness` deep released on a straight slope `deg` steep with a Coulomb
/// bed, run for 1 s.
fn slide(deg: Real, dx: Real, thickness: Real) -> String {
    let (terrain, body) = (slope_terrain(deg), slope_release(deg, thickness));
    Scene {
        title: &format!("Block {thickness} m deep on a {deg}° slope, δ = {BED_ANGLE}°"),
        terrain: &terrain,
        material: GRANULAR,
        bed: Some(BED_ANGLE),
        dx,
        sound_speed: 100.0,
        numerics: "",
        body: &body,
        end: 1.0,
        interval: 0.05,
        max_speed: 10.0,
        cfl: 0.25,
    }
    .toml()
}

/// The block of [`slide`] at `DEG` degrees, 1 m deep at Δx = 0.1 m.
fn slide_scene<const DEG: u32>() -> String {
    slide(DEG as Real, 0.1, 1.0)
}

/// The early motion of a block on a slope θ with a Coulomb bed δ: the bed carries the
/// weight's normal part m g cos θ and resists with tan δ times it, so the centre of mass
/// accelerates at a = g (sin θ − tan δ cos θ) when that is positive and stays at rest when not,
/// however the block deforms. Its travel along the slope by t, from the release's centre 4 m
/// down the ground (equal masses: the mean position is the centre of mass's), is compared with
/// ½ a t² within 5 % of ½ g t², the travel of free fall: a bed without friction at 20°
/// (0.17 g t²) or a friction doubled at 45° (0.2 g t² off) leaves the band by far. Travel
/// along the slope, not the velocity's x component, so that the block's thinning as it
/// spreads (a velocity normal to the bed) is not read as a slide.
fn slide_band<const DEG: u32>(e: &Ended) -> Judged {
    let theta = (DEG as Real).to_radians();
    let a = (G * (theta.sin() - BED_ANGLE.to_radians().tan() * theta.cos())).max(0.0);
    let t = e.summary.end_time_s;
    let n = e.particles.len().max(1) as Real;
    // Along the slope from its top vertex (0, 14 sin θ), downhill along (cos θ, −sin θ).
    let top = 14.0 * theta.sin();
    let along = |p: &(Real, Real, Real)| p.0 * theta.cos() - (p.1 - top) * theta.sin();
    let travel = e.particles.iter().map(along).sum::<Real>() / n - 4.0;
    let (expected, tol) = (0.5 * a * t * t, 0.05 * 0.5 * G * t * t);
    Judged {
        quantity: format!("centre of mass's travel along the slope by t = {t} s (m)"),
        reference: format!("½ g (sin θ − tan δ cos θ)⁺ t² = {expected:.3} m"),
        result: format!("{travel:.3} m ({:+.3})", travel - expected),
        band: format!("± 0.05 · ½ g t² = ± {tol:.3} m"),
        pass: (travel - expected).abs() <= tol,
    }
}

/// The Mach cases: a granular block slides without friction down 14 m of a 45° slope onto a
/// flat 10 m long and into a tall end wall at about 15 m/s, with the sound speed `c`.
fn impact(c: Real, cfl: Real) -> String {
    let body = slope_release(45.0, 1.0);
    Scene {
        title: &format!("Block into an end wall at about 15 m/s, c = {c} m/s"),
        terrain: "points = [[0.0, 9.899], [9.899, 0.0], [19.899, 0.0]]\ndownstream_wall = 15.0",
        material: GRANULAR,
        bed: None,
        dx: 0.2,
        sound_speed: c,
        numerics: "",
        body: &body,
        end: 3.0,
        interval: 0.05,
        max_speed: 20.0,
        cfl,
    }
    .toml()
}

/// Everything stays in a closed scene: no outflow, nothing escaped.
fn kept_in_domain(e: &Ended) -> Judged {
    let m = &e.summary.mass_balance;
    Judged {
        quantity: "mass that left the domain (kg/m)".into(),
        reference: "the scene is closed: its walls keep everything".into(),
        result: format!(
            "outflow {}, escaped {}",
            m.outflow_kg_per_m, m.escaped_kg_per_m
        ),
        band: "both 0".into(),
        pass: m.outflow_kg_per_m == 0.0 && m.escaped_kg_per_m == 0.0,
    }
}

/// Nothing escaped through the top or bottom (an open end may let material out).
fn nothing_escaped(e: &Ended) -> Judged {
    let m = &e.summary.mass_balance;
    Judged {
        quantity: "mass escaped through the top or bottom (kg/m)".into(),
        reference: "the flow keeps its mass: in the domain or out through the open end".into(),
        result: format!(
            "escaped {}, out through the end {:.1}",
            m.escaped_kg_per_m, m.outflow_kg_per_m
        ),
        band: "escaped 0".into(),
        pass: m.escaped_kg_per_m == 0.0,
    }
}

/// Sets every particle moving at `speed` (m/s) along x.
fn launch(solver: &mut Solver, speed: Real) {
    for u in &mut solver.particles_mut().u {
        *u = vec2(speed, 0.0);
    }
}

/// Leaves the initial state as built.
fn as_built(_: &mut Solver) -> usize {
    0
}

/// The granular block of the Mach cases 1 m deep at Δx = 0.2 m, for the time-step cases with
/// `numerics.cfl` and `numerics.force_factor` both at `factor`.
fn impact_at_factor(c: Real, factor: Real) -> String {
    impact(c, factor).replace(
        &format!("cfl = {factor:?}\n"),
        &format!("cfl = {factor:?}\nforce_factor = {factor:?}\n"),
    )
}

/// A release two particles deep (0.5 m at Δx = 0.25 m) on the 45° slope of [`slide`].
fn thin_two() -> String {
    slide(45.0, 0.25, 0.5)
}

/// A thin flow's results are named unresolved: `summary.json`'s warnings say so. Its slide
/// speed against [`slide_band`]'s reference is shown beside, to say why.
fn named_unresolved(e: &Ended) -> Judged {
    let slide = slide_band::<45>(e);
    let named = e
        .summary
        .derived
        .warnings
        .iter()
        .any(|w| w.contains("unresolved"));
    Judged {
        quantity: "the run is named unresolved (summary.json derived.warnings)".into(),
        reference: slide.reference,
        result: format!(
            "{}; slide {}",
            if named { "named" } else { "not named" },
            slide.result
        ),
        band: "named".into(),
        pass: named,
    }
}

/// A release one particle deep (0.25 m at Δx = 0.25 m) on the 45° slope of [`slide`].
fn thin_one() -> String {
    slide(45.0, 0.25, 0.25)
}

/// A granular block slides down a 45° slope into a 45° counter-slope: a concave 90° foot,
/// closed on both sides by slopes higher than the block can climb. Coulomb bed δ = 20°.
fn concave_foot() -> String {
    Scene {
        title: "Block into a concave 90° foot (45° slope against a 45° counter-slope)",
        terrain: "points = [[0.0, 10.0], [10.0, 0.0], [20.0, 10.0]]",
        material: GRANULAR,
        bed: Some(20.0),
        dx: 0.1,
        sound_speed: 150.0,
        numerics: "",
        body: "[[release]]\ns_start = 1.414\ns_end = 4.243\nthickness = 1.0",
        end: 4.0,
        interval: 0.05,
        max_speed: 15.0,
        cfl: 0.25,
    }
    .toml()
}

/// A granular block slides down a 26.6° slope (δ = 10°) to a convex cliff edge, falls 20 m
/// down an 88.6° face and lands on a flat open at its end.
fn cliff_edge() -> String {
    Scene {
        title: "Block off a convex cliff edge, 20 m high",
        terrain: "points = [[0.0, 30.0], [20.0, 20.0], [20.5, 0.0], [40.0, 0.0]]",
        material: GRANULAR,
        bed: Some(10.0),
        dx: 0.2,
        sound_speed: 250.0,
        numerics: "",
        body: "[[release]]\ns_start = 1.789\ns_end = 5.367\nthickness = 1.0",
        end: 5.0,
        interval: 0.05,
        max_speed: 25.0,
        cfl: 0.25,
    }
    .toml()
}

/// A granular layer 0.6 m deep at 8 m/s on a frictionless flat meets a step 2 m high
/// (84°), more than three times its depth, with a flat beyond, open at its end.
fn step_up() -> String {
    Scene {
        title: "Flow 0.6 m deep at 8 m/s against a step 2 m high",
        terrain: "points = [[0.0, 0.0], [20.0, 0.0], [20.2, 2.0], [40.0, 2.0]]",
        material: GRANULAR,
        bed: None,
        dx: 0.1,
        sound_speed: 100.0,
        numerics: "",
        body: "[[release]]\ns_start = 4.0\ns_end = 10.0\nthickness = 0.6",
        end: 3.0,
        interval: 0.05,
        max_speed: 10.0,
        cfl: 0.25,
    }
    .toml()
}

/// A granular block 1 m deep at 20 m/s on a frictionless flat hits a wall 25 m high (above
/// the run-up u²/2g = 20.4 m) and 5 cm thick, half a particle spacing: thinner than the
/// kernel's support, so particles on its two sides would interact through it.
fn thin_wall() -> String {
    Scene {
        title: "Block at 20 m/s into a wall 5 cm thick",
        terrain: "points = [[0.0, 0.0], [30.0, 0.0]]",
        material: GRANULAR,
        bed: None,
        dx: 0.1,
        sound_speed: 200.0,
        numerics: "",
        body: "[[release]]\ns_start = 2.0\ns_end = 8.0\nthickness = 1.0\n[[structure]]\nname = \"thin wall\"\ns = 15.0\nheight = 25.0\ncrest_width = 0.05\nprobe_distance = 2.0",
        end: 1.5,
        interval: 0.05,
        max_speed: 20.0,
        cfl: 0.25,
    }
    .toml()
}

/// The thin wall's back face (m): the foot at s = 15 m and the 5 cm crest.
const THIN_WALL_BACK: Real = 15.05;

/// Nothing passed the thin wall: it is taller than the run-up, so any particle beyond its back
/// face went through it.
fn none_through_thin_wall(e: &Ended) -> Judged {
    let through = e.particles.iter().filter(|p| p.0 > THIN_WALL_BACK).count();
    Judged {
        quantity: "particles beyond the thin wall at the end".into(),
        reference: "the wall is taller than the run-up u²/2g = 20.4 m: nothing passes".into(),
        result: through.to_string(),
        band: "0".into(),
        pass: through == 0,
    }
}

/// A granular block 1 m deep at rest on a flat Coulomb bed (δ = 30°) between end walls.
fn block_at_rest() -> String {
    Scene {
        title: "Block 1 m deep at rest on a flat Coulomb bed between end walls",
        terrain: "points = [[0.0, 0.0], [10.0, 0.0]]\nupstream_wall = 2.0\ndownstream_wall = 2.0",
        material: GRANULAR,
        bed: Some(BED_ANGLE),
        dx: 0.1,
        sound_speed: 60.0,
        numerics: "",
        body: "[[release]]\ns_start = 3.0\ns_end = 7.0\nthickness = 1.0",
        end: 1.0,
        interval: 0.05,
        max_speed: 3.0,
        cfl: 0.25,
    }
    .toml()
}

/// Moves the bottom row of particles one spacing down, half a spacing into the bed, as a
/// state read back from elsewhere might hold them; returns how many.
fn sink_bottom_row(solver: &mut Solver) -> usize {
    let dx = solver.numerics().dx;
    let p = solver.particles_mut();
    let mut moved = 0;
    for x in &mut p.x {
        if x.y < dx {
            x.y -= dx;
            moved += 1;
        }
    }
    moved
}

/// Sends the top row of particles straight up at 100 m/s, out through the domain's top within
/// a tenth of a second; returns 0 (none is placed behind a wall).
fn throw_top_row(solver: &mut Solver) -> usize {
    let dx = solver.numerics().dx;
    let p = solver.particles_mut();
    let top = p.x.iter().map(|x| x.y).fold(Real::NEG_INFINITY, Real::max);
    for (x, u) in p.x.iter().zip(p.u.iter_mut()) {
        if x.y > top - 0.5 * dx {
            *u = vec2(0.0, 100.0);
        }
    }
    0
}

/// A release laid across a structure: the scene refuses it.
fn release_in_structure() -> String {
    block_at_rest().replace(
        "thickness = 1.0\n",
        "thickness = 1.0\n[[structure]]\ns = 5.0\nheight = 2.0\n",
    )
}

/// Inviscid water 2 m deep at rest in a tank 4 m long, with tension (`numerics.tension`):
/// the free surface's particles, short of neighbours, read a density below ρ₀ when the
/// Shepard filter re-initialises it, and so a negative pressure pulling them in.
fn tensile_tank() -> String {
    Scene {
        title: "Water at rest in a tank, with tension",
        terrain: "points = [[0.0, 0.0], [4.0, 0.0]]\nupstream_wall = 3.0\ndownstream_wall = 3.0",
        material: WATER,
        bed: None,
        dx: 0.1,
        sound_speed: 60.0,
        numerics: "tension = true",
        body: "[[release]]\ns_start = 0.0\ns_end = 4.0\nthickness = 2.0",
        end: 3.0,
        interval: 0.05,
        max_speed: 6.0,
        cfl: 0.25,
    }
    .toml()
}

/// Water at rest stays at rest: its largest speed at the end within 5 % of √(g H), the speed
/// of the tank's long waves (H = 2 m), against which a surface torn by tension moves.
fn tank_at_rest(e: &Ended) -> Judged {
    let wave = (G * 2.0 as Real).sqrt();
    let v = e
        .series
        .numbers("max_speed_m_s")
        .last()
        .copied()
        .unwrap_or(Real::NAN);
    Judged {
        quantity: "largest speed at the end (m/s)".into(),
        reference: "hydrostatic rest: 0".into(),
        result: format!("{v:.3}"),
        band: format!("≤ 0.05 √(g H) = {:.3}", 0.05 * wave),
        pass: v <= 0.05 * wave,
    }
}

/// AvaFrame's avaAlr path (terrain/avaframe/avaAlr, AIMEC's thalweg sampled every 5 m), its
/// profile as vertices.
fn avaalr_points() -> String {
    let csv = include_str!("../../../terrain/avaframe/avaAlr/avaAlr_profile_5m.csv");
    let points: Vec<String> = csv
        .lines()
        .skip(1)
        .filter_map(|line| {
            let mut cells = line.split(',');
            let s = cells.next()?;
            let z = cells.nth(2)?;
            Some(format!("[{s}, {z}]"))
        })
        .collect();
    format!("points = [{}]", points.join(", "))
}

/// Snow (200 kg/m³, Mohr–Coulomb φ = 25°, the avaAlr scenario's caps) 5 m deep released over
/// the avaAlr release area (s = 8.4 to 378.2 m) on a frictionless bed: it reaches about
/// 45 m/s in 6 s. Δx = 1 m; sound speed `c`.
fn real_path(c: Real) -> String {
    let terrain = avaalr_points();
    Scene {
        title: &format!("Very fast snow on the avaAlr path, frictionless bed, c = {c} m/s"),
        terrain: &terrain,
        material: SNOW,
        bed: None,
        dx: 1.0,
        sound_speed: c,
        numerics: "",
        body: "[[release]]\ns_start = 8.4\ns_end = 378.2\nthickness = 5.0",
        end: 6.0,
        interval: 0.25,
        max_speed: 80.0,
        cfl: 0.25,
    }
    .toml()
}

/// The largest speed stays below free fall from the release's top to the lowest point
/// reached, √(2 g Δz): a frictionless slide loses nothing, but gains no more than its drop.
fn below_free_fall(e: &Ended) -> Judged {
    let top = e.summary.runout.release_top_z_m;
    let low = e
        .particles
        .iter()
        .map(|p| p.1)
        .fold(Real::INFINITY, Real::min);
    let bound = (2.0 * G * (top - low)).sqrt();
    let v = e.summary.max_speed_m_s;
    Judged {
        quantity: "largest speed (m/s)".into(),
        reference: format!("free fall √(2 g Δz) = {bound:.1} m/s"),
        result: format!("{v:.1}"),
        band: "below free fall".into(),
        pass: v < bound,
    }
}

/// Every case of the stress suite, in the report's order.
pub static CASES: [StressCase; 20] = [
    StressCase {
        name: "mach_0_6",
        tests: "Mach > 0.3: a block down 45° without friction, about 12 m/s at the foot, c = 20 m/s",
        expect: Expect::Stops("density"),
        why: "stopping a flow at Mach M compresses it by about M (water hammer ρ c u): M ≈ 0.6 is three times the 20 % band",
        scene: || impact(20.0, 0.25),
        init: as_built,
        band: None,
        ci: true,
    },
    StressCase {
        name: "mach_0_1",
        tests: "the Mach case's control: c = 120 m/s, M ≈ 0.1",
        expect: Expect::Holds,
        why: "at M ≈ 0.1 the impact compresses by about 10 %, inside the band",
        scene: || impact(120.0, 0.25),
        init: as_built,
        band: Some(kept_in_domain),
        ci: false,
    },
    StressCase {
        name: "step_factor_0_5",
        tests: "time-step factors at their limit: cfl = force_factor = 0.5 on the Mach control",
        expect: Expect::Holds,
        why: "0.5 is the largest factor admitted: a step's travel stays below the kernel support",
        scene: || impact_at_factor(120.0, 0.5),
        init: as_built,
        band: Some(kept_in_domain),
        ci: false,
    },
    StressCase {
        name: "step_factor_0_6",
        tests: "time-step factors past the stable limit: cfl = 0.6",
        expect: Expect::Refused("numerics.cfl"),
        why: "past 0.5 a step may carry a particle through a wall's guard band: refused",
        scene: || impact_at_factor(120.0, 0.6),
        init: as_built,
        band: None,
        ci: true,
    },
    StressCase {
        name: "slope_0",
        tests: "slopes 0–70°: a 1 m block on a flat Coulomb bed (δ = 30°)",
        expect: Expect::Holds,
        why: "below δ the bed holds the block: its edges slump, its centre of mass stays",
        scene: slide_scene::<0>,
        init: as_built,
        band: Some(slide_band::<0>),
        ci: false,
    },
    StressCase {
        name: "slope_20",
        tests: "slopes 0–70°: the block on 20°, below δ = 30°",
        expect: Expect::Holds,
        why: "below δ the bed holds the block at rest",
        scene: slide_scene::<20>,
        init: as_built,
        band: Some(slide_band::<20>),
        ci: false,
    },
    StressCase {
        name: "slope_45",
        tests: "slopes 0–70°: the block on 45°, above δ = 30°",
        expect: Expect::Holds,
        why: "above δ the block slides at g (sin θ − tan δ cos θ)",
        scene: slide_scene::<45>,
        init: as_built,
        band: Some(slide_band::<45>),
        ci: false,
    },
    StressCase {
        name: "slope_70",
        tests: "slopes 0–70°: the block on 70°, steeper than its own φ = 35°",
        expect: Expect::Holds,
        why: "above δ the block slides at g (sin θ − tan δ cos θ), however it shears",
        scene: slide_scene::<70>,
        init: as_built,
        band: Some(slide_band::<70>),
        ci: true,
    },
    StressCase {
        name: "thin_2",
        tests: "a flow two particles thick: 0.5 m at Δx = 0.25 m on 45°",
        expect: Expect::Holds,
        why: "two rows are admitted but named unresolved in summary.json: its slide speed is not to be trusted",
        scene: thin_two,
        init: as_built,
        band: Some(named_unresolved),
        ci: false,
    },
    StressCase {
        name: "thin_1",
        tests: "a flow one particle thick: 0.25 m at Δx = 0.25 m",
        expect: Expect::Refused("release[1].thickness"),
        why: "with one particle through the depth the kernel sees no depth: refused",
        scene: thin_one,
        init: as_built,
        band: None,
        ci: true,
    },
    StressCase {
        name: "concave_foot",
        tests: "a concave 90° foot: 45° against 45°, δ = 20°",
        expect: Expect::Holds,
        why: "the corner's wedge is solid once: nothing leaks through the foot",
        scene: concave_foot,
        init: as_built,
        band: Some(kept_in_domain),
        ci: false,
    },
    StressCase {
        name: "cliff_edge",
        tests: "a convex cliff edge: off 26.6° over an 88.6° face 20 m high, landing at about 20 m/s",
        expect: Expect::Holds,
        why: "the flow leaves the bed at the edge and lands: c = 250 m/s keeps the landing's compression in band",
        scene: cliff_edge,
        init: as_built,
        band: Some(nothing_escaped),
        ci: false,
    },
    StressCase {
        name: "step_up",
        tests: "a step higher than the flow: 2 m against 0.6 m at 8 m/s",
        expect: Expect::Holds,
        why: "the run-up u²/2g = 3.3 m tops the step: part passes, nothing leaks",
        scene: step_up,
        init: |s| {
            launch(s, 8.0);
            0
        },
        band: Some(nothing_escaped),
        ci: false,
    },
    StressCase {
        name: "thin_wall_20",
        tests: "a thin wall hit at 20 m/s: 5 cm thick (half Δx), 25 m high, c = 200 m/s",
        expect: Expect::Stops("density"),
        why: "none crosses the wall (a step moves a particle 3 mm, the wall is 5 cm); the flat face meets the wall at once and the corner of bed and wall, supported by both walls' lattices, compresses beyond the band although ρ c u alone is 10 %",
        scene: thin_wall,
        init: |s| {
            launch(s, 20.0);
            0
        },
        band: Some(none_through_thin_wall),
        ci: false,
    },
    StressCase {
        name: "inside_bed",
        tests: "particles started inside walls: a block's bottom row moved into the bed",
        expect: Expect::Holds,
        why: "the wall guard puts each back in front of the bed in the first step",
        scene: block_at_rest,
        init: sink_bottom_row,
        band: Some(kept_in_domain),
        ci: false,
    },
    StressCase {
        name: "thrown_out",
        tests: "particles thrown out of the domain: a block's top row sent up at 100 m/s",
        expect: Expect::Stops("left the domain through its top"),
        why: "a tenth of the particles escape at once, beyond guards.max_escaped_fraction: the escape guard stops the run, their mass counted once, as escaped",
        scene: block_at_rest,
        init: throw_top_row,
        band: None,
        ci: true,
    },
    StressCase {
        name: "release_in_structure",
        tests: "particles started inside walls: a release laid across a structure",
        expect: Expect::Refused("overlaps structure[1]"),
        why: "a release inside a wall would start in the solid: refused",
        scene: release_in_structure,
        init: as_built,
        band: None,
        ci: false,
    },
    StressCase {
        name: "tensile_surface",
        tests: "tensile instability at a free surface: water at rest with tension",
        expect: Expect::Holds,
        why: "the surface's pull is balanced by its neighbours' pressure: the water stays at rest",
        scene: tensile_tank,
        init: as_built,
        band: Some(tank_at_rest),
        ci: false,
    },
    StressCase {
        name: "real_path_fast",
        tests: "very fast flows on a real path: snow 5 m deep on avaAlr, frictionless, c = 450 m/s",
        expect: Expect::Holds,
        why: "at about 45 m/s, M ≈ 0.1",
        scene: || real_path(450.0),
        init: as_built,
        band: Some(below_free_fall),
        ci: false,
    },
    StressCase {
        name: "real_path_mach",
        tests: "very fast flows on a real path at Mach > 0.3: avaAlr, c = 100 m/s",
        expect: Expect::Stops("density"),
        why: "at about 45 m/s, M ≈ 0.45: the bends of the path compress it by about M, beyond the band",
        scene: || real_path(100.0),
        init: as_built,
        band: None,
        ci: false,
    },
];

//! The depth-averaged model against closed forms: the dam break on an inclined Coulomb plane
//! (Mangeney, Heinrich & Roche 2000), the Voellmy flow on a uniform slope (its transient and
//! its steady speed), a Coulomb block stopping on a slope gentler than its friction angle, mass
//! conservation, and the same bits at any number of threads.

use talus::depth_averaged::{BasalFriction, DepthAveraged, Params};
use talus::math::Real;
use talus::validate::depth_averaged::{
    dam_break, incline, parabolic_cap, parabolic_cap_with, pouliquen_layer, pouliquen_steady_speed,
    run_to, voellmy_layer,
};

const G: Real = 9.81;

#[test]
fn the_dam_break_on_a_coulomb_incline_meets_mangeney_and_converges() {
    let runs: Vec<_> = [0.1, 0.05, 0.025].into_iter().map(dam_break).collect();
    let errors: Vec<(Real, Real)> = runs
        .iter()
        .map(|r| (r.front_error, r.rms_depth_error))
        .collect();
    eprintln!("dam break (front, RMS h) at Δ = 0.1, 0.05, 0.025 m: {errors:?}");
    // Mass bitwise constant: no particle left the bed, none was lost.
    assert!(runs.iter().all(|r| r.mass_ratio == 1.0));
    // The acceptance bands of the depth-averaged model (docs/validation.md): 3 % of the front,
    // 5 % RMS of h at the finest spacing, the errors falling with the spacing.
    let (front, rms) = errors[2];
    assert!(front <= 0.03, "front error {front}");
    assert!(rms <= 0.05, "RMS depth error {rms}");
    assert!(
        errors
            .windows(2)
            .all(|w| w[1].0 < w[0].0 && w[1].1 < w[0].1),
        "{errors:?}"
    );
}

#[test]
fn a_voellmy_layer_on_a_uniform_slope_follows_its_closed_form() {
    for (t, u, expected) in voellmy_layer(0.5, &[2.0, 5.0, 20.0]) {
        eprintln!("t = {t} s: u = {u} m/s, closed form {expected} m/s");
        // 1 %: the acceptance band of the steady Voellmy flow. The step's error is first order
        // in Δt: at Δ = 1 m (Δt ≈ 0.1 s) the speed is 1.1 % low at 2 s, at 0.5 m 0.5 %.
        assert!(
            (u - expected).abs() <= 0.01 * expected,
            "t = {t}: {u} vs {expected}"
        );
    }
}

#[test]
fn a_pouliquen_layer_flows_to_its_steady_speed_and_one_below_h_stop_stays() {
    // 1 m deep on 25°: h_stop = 0.222 m, the steady flow Fr = β h/h_stop. The band is the
    // Voellmy layer's, 1 %: the same first-order step error in Δt at this spacing.
    let steady = pouliquen_steady_speed(1.0, (25.0 as Real).to_radians());
    for (t, u, expected) in pouliquen_layer(1.0, 0.5, &[2.0, 5.0, 25.0]) {
        eprintln!("t = {t} s: u = {u} m/s, the layer's ODE {expected} m/s, steady {steady} m/s");
        assert!(
            (u - expected).abs() <= 0.01 * expected,
            "t = {t}: {u} vs {expected}"
        );
    }
    // By 25 s the ODE has relaxed onto the steady uniform flow (its rate near it is
    // g cos θ ∂μ/∂Fr / √(g h cos θ) ≈ 0.28 /s, e^(−7) ≈ 10⁻³ left).
    let (_, _, at_25) = pouliquen_layer(1.0, 0.5, &[25.0])[0];
    assert!(
        (at_25 - steady).abs() <= 0.002 * steady,
        "{at_25} vs {steady}"
    );
    // 0.1 m deep, under h_stop: μ(h, β) = 0.516 > tan 25° = 0.466, so it never starts.
    for (t, u, _) in pouliquen_layer(0.1, 0.05, &[1.0, 3.0]) {
        assert_eq!(u, 0.0, "t = {t}: a layer under h_stop moves at {u} m/s");
    }
}

#[test]
fn a_parabolic_cap_spreads_as_savage_and_hutter_s_similarity_solution() {
    let (rms, l, rear) = parabolic_cap(0.05);
    eprintln!("cap after 2 s: L = {l} m; RMS depth error {rms}");
    assert!(
        rear > 0.0,
        "the cap's rear must move downhill for the solution to hold"
    );
    // Not the initial half-length: the cap did spread.
    assert!(l > 9.0, "{l}");
    // The band of the dam break's depth, 5 % RMS of the cap's height.
    assert!(rms <= 0.05, "RMS {rms}");
}

#[test]
fn a_coulomb_block_stops_where_its_energy_runs_out() {
    // A block sliding at u₀ on a slope θ < δ decelerates at a = g (tan δ cos θ − sin θ) and,
    // as a point mass, stops after d = u₀²/(2a) (the energy line tan α = tan δ). The layer's
    // depth-integrated pressure holds the energy ½ M g cos θ h₀ more, which can carry its
    // centre of mass at most g cos θ h₀/(2a) farther, a fraction g h₀ cos θ/u₀² of d.
    let (theta_deg, delta_deg, u0, h0): (Real, Real, Real, Real) = (20.0, 30.0, 10.0, 0.5);
    let (theta, delta) = (theta_deg.to_radians(), delta_deg.to_radians());
    let mut model = DepthAveraged::new(
        incline(theta_deg, 200.0),
        BasalFriction::Coulomb { angle: delta_deg },
        Params::default(),
        (20.0, 40.0),
        0.1,
        |_| h0,
    );
    model.set_speed(|_| u0);
    let com = |m: &DepthAveraged| {
        let c = m.column();
        c.xi.iter().zip(&c.m).map(|(x, m)| x * m).sum::<Real>() / m.mass()
    };
    let start = com(&model);
    let mut t = 0.0;
    while model.column().u.iter().any(|u| *u != 0.0) {
        t += 0.1;
        run_to(&mut model, t);
        assert!(t < 60.0, "still moving after 60 s");
    }
    let a = G * (delta.tan() * theta.cos() - theta.sin());
    let d = u0 * u0 / (2.0 * a);
    let travelled = com(&model) - start;
    let band = G * h0 * theta.cos() / (u0 * u0);
    eprintln!("centre of mass ran {travelled} m, point mass {d} m, band {band}");
    assert!(
        (travelled / d - 1.0).abs() <= band,
        "{travelled} m against {d} m"
    );
}

#[test]
fn the_depth_averaged_model_gives_the_same_bits_at_any_number_of_threads() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut model = DepthAveraged::new(
                incline(30.0, 40.0),
                BasalFriction::Voellmy {
                    mu: 0.2,
                    xi: 1000.0,
                },
                Params::default(),
                (5.0, 15.0),
                0.05,
                |x| 1.0 + 0.1 * (x - 10.0),
            );
            run_to(&mut model, 0.5);
            model.column().clone()
        })
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(4));
}

/// Froude similarity: the dam break scaled by λ in length (√λ in time and speed) gives the
/// same dimensionless state. The model has no scale of its own (every tunable is a ratio), so
/// the positions and speeds agree to rounding, far below any physical difference.
#[test]
fn the_depth_averaged_dam_break_is_the_same_at_every_scale() {
    let state = |lambda: Real| {
        let mut model = DepthAveraged::new(
            incline(30.0, 40.0 * lambda),
            BasalFriction::Coulomb { angle: 20.0 },
            Params::default(),
            (5.0 * lambda, 15.0 * lambda),
            0.05 * lambda,
            |_| lambda,
        );
        run_to(&mut model, lambda.sqrt());
        let c = model.column().clone();
        let x: Vec<Real> = c.xi.iter().map(|x| x / lambda).collect();
        let u: Vec<Real> = c.u.iter().map(|u| u / lambda.sqrt()).collect();
        (x, u, model.steps())
    };
    let (x1, u1, steps) = state(1.0);
    for lambda in [0.01, 5.0] {
        let (x, u, s) = state(lambda);
        assert_eq!(s, steps, "λ = {lambda}: the same steps");
        for k in 0..x1.len() {
            assert!(
                (x[k] - x1[k]).abs() < 1e-9 * 40.0,
                "λ = {lambda}, particle {k}"
            );
            assert!(
                (u[k] - u1[k]).abs() < 1e-9 * 10.0,
                "λ = {lambda}, particle {k}"
            );
        }
    }
}

#[test]
fn the_pouliquen_law_is_the_depth_averaged_models_and_named_elsewhere() {
    use talus::scenario::Scenario;
    let law = "friction = { kind = \"pouliquen\", delta1 = 21.0, delta2 = 33.0, beta = 0.136, length = 0.001 }";
    let scene = |table: &str, friction: &str| {
        format!(
            "[terrain]\npoints = [[0.0, 1.0], [2.0, 0.0]]\n[material]\ndensity = 1500.0\nrheology = {{ kind = \"mu_i\" }}\n[bed]\n{friction}\n{table}\n[[release]]\ns_start = 0.1\ns_end = 0.5\nthickness = 0.03\n[end]\ntime = 1.0\n"
        )
    };
    let path = std::path::Path::new("pouliquen.toml");
    assert!(Scenario::parse(&scene("[depth_averaged]\ndx = 0.01", law), path).is_ok());
    for (text, says) in [
        (
            scene("[numerics]\ndx = 0.005\nsound_speed = 20.0", law),
            "the depth-averaged model's basal law",
        ),
        (
            scene(
                "[depth_averaged]\ndx = 0.01",
                &law.replace("delta2 = 33.0", "delta2 = 20.0"),
            ),
            "0 ≤ delta1 < delta2 < 90",
        ),
        (
            scene(
                "[depth_averaged]\ndx = 0.01",
                &law.replace(", length = 0.001", ""),
            ),
            "needs `delta1` and `delta2`",
        ),
        (
            scene(
                "[depth_averaged]\ndx = 0.01",
                "friction = { kind = \"coulomb\", angle = 20.0, beta = 0.1 }",
            ),
            "takes no `delta1`",
        ),
    ] {
        let e = Scenario::parse(&text, path).unwrap_err().to_string();
        assert!(e.contains(says), "expected {says:?} in: {e}");
    }
}

/// Savage & Hutter's earth pressure: the parabolic cap keeps its similarity solution with the
/// active k while it stretches and with the passive k while it is compressed, and each run is
/// told apart from the isotropic k = 1 by more than the band.
#[test]
fn savage_hutter_s_earth_pressure_is_active_on_a_stretching_cap_and_passive_on_a_compressed_one() {
    use talus::depth_averaged::EarthPressure;
    // φ = 35° on the cap's bed, δ = 25°: k_act = 0.705, k_pass = 3.256.
    let earth = EarthPressure::savage_hutter(35.0, 25.0).unwrap();
    let EarthPressure::SavageHutter { active, passive } = earth else {
        unreachable!()
    };
    // Stretching from rest of its half-length, as the isotropic cap (2 s).
    let (rms, l, rear) = parabolic_cap_with(0.05, earth, active, 0.0, 2.0);
    let (rms_iso, _, _) = parabolic_cap_with(0.05, earth, 1.0, 0.0, 2.0);
    eprintln!("stretching: k_act = {active}: RMS {rms} (against k = 1: {rms_iso}), L = {l} m");
    assert!(rear > 0.0, "every part must move downhill for the solution");
    // The band of the isotropic cap, 5 % RMS of its height.
    assert!(rms <= 0.05, "RMS {rms}");
    assert!(rms_iso > 0.05, "k = 1 must miss the band: {rms_iso}");
    // Compressed: the half-length shrinking at 5 m/s, for 0.3 s while it still shrinks (the
    // passive pressure turns it at about 0.5 s).
    let (rms, l, rear) = parabolic_cap_with(0.05, earth, passive, -5.0, 0.3);
    let (rms_iso, _, _) = parabolic_cap_with(0.05, earth, 1.0, -5.0, 0.3);
    eprintln!("compressed: k_pass = {passive}: RMS {rms} (against k = 1: {rms_iso}), L = {l} m");
    assert!(rear > 0.0);
    assert!(l < 5.0, "the cap must still be compressed: L = {l} m");
    assert!(rms <= 0.05, "RMS {rms}");
    assert!(rms_iso > 0.05, "k = 1 must miss the band: {rms_iso}");
}

/// Cohesion c adds c/(ρh) to the basal deceleration: a 1 m layer on 30° with δ = 20° and
/// c = 300 Pa accelerates at g (sin θ − cos θ tan δ) − c/(ρh) in its middle, and with
/// c = 1000 Pa, more than ρ g h (sin θ − cos θ tan δ) = 544 Pa, it does not start.
#[test]
fn cohesion_slows_a_layer_by_c_over_rho_h_and_holds_one_thinner_than_its_yield_depth() {
    let (theta_deg, delta_deg, h): (Real, Real, Real) = (30.0, 20.0, 1.0);
    let (theta, delta) = (theta_deg.to_radians(), delta_deg.to_radians());
    let rho = Params::default().density;
    let layer = |cohesion: Real| {
        DepthAveraged::new(
            incline(theta_deg, 1000.0),
            BasalFriction::Coulomb { angle: delta_deg },
            Params {
                cohesion,
                ..Params::default()
            },
            (50.0, 250.0),
            0.5,
            |_| h,
        )
    };
    let mut model = layer(300.0);
    let t = 5.0;
    run_to(&mut model, t);
    let c = model.column();
    let middle = (0..c.len())
        .min_by(|&i, &j| (c.xi[i] - 150.0).abs().total_cmp(&(c.xi[j] - 150.0).abs()))
        .unwrap();
    // The middle keeps its depth until the rarefactions from the ends (2.9 m/s) reach it, after
    // 34 s. That depth is the kernel sum's on a uniform row, which is h to within the
    // dam break's depth band at this spacing (it is 0.6 % high here); the deceleration is
    // c over the depth the model has.
    let depth = c.sigma[middle] / rho;
    assert!((depth - h).abs() <= 0.01 * h, "kernel-sum depth {depth} m");
    let a = G * (theta.sin() - theta.cos() * delta.tan()) - 300.0 / (rho * depth);
    let expected = a * t;
    eprintln!(
        "middle at {t} s: {} m/s, closed form {expected} m/s",
        c.u[middle]
    );
    // Constant deceleration: the step integrates it exactly, to rounding.
    assert!(
        (c.u[middle] - expected).abs() <= 1e-9 * expected,
        "{}",
        c.u[middle]
    );
    let mut held = layer(1000.0);
    run_to(&mut held, 2.0);
    let fastest = held
        .column()
        .u
        .iter()
        .fold(0.0, |a: Real, u| a.max(u.abs()));
    assert_eq!(fastest, 0.0, "a layer under its yield depth moves");
}

/// The channel's width: in a constant width the depths and speeds are those per metre of
/// width and the masses scale with it; where it widens, a layer at rest of uniform depth
/// feels no force along the bed (the banks take the pressure's difference), which it would
/// without the banks' reaction.
#[test]
fn a_channel_width_changes_the_mass_a_depth_makes_and_its_banks_hold_a_layer_at_rest() {
    use talus::depth_averaged::Width;
    let dam_break = |width: Width| {
        let mut model = DepthAveraged::new(
            incline(30.0, 40.0),
            BasalFriction::Coulomb { angle: 20.0 },
            Params::default(),
            (5.0, 15.0),
            0.05,
            |_| 1.0,
        )
        .with_width(width);
        let mass = model.mass();
        run_to(&mut model, 1.0);
        (model, mass)
    };
    let (one, m1) = dam_break(Width::default());
    let (wide, m20) = dam_break(Width::Constant(20.0));
    assert!((m20 / m1 - 20.0).abs() < 1e-12, "{m20} / {m1}");
    assert_eq!(one.steps(), wide.steps());
    for x in [10.0, 14.0, 16.0, 18.0] {
        let (a, b) = (one.depth_at(x), wide.depth_at(x));
        assert!((a - b).abs() <= 1e-9 * a.max(1e-3), "ξ = {x}: {a} vs {b}");
    }
    for (a, b) in one.column().u.iter().zip(&wide.column().u) {
        assert!((a - b).abs() <= 1e-9, "{a} vs {b}");
    }

    // A flat frictionless bed, 1 m deep from 5 to 45 m, in a channel widening from 2 to 6 m
    // between 15 and 35 m: uniform depth, so k g ∂h/∂ξ = 0 and the interior must not move. The
    // section's pressure force F grows with W, so without the banks' reaction it would be
    // pushed at ½ k g h W'/W (0.25 to 0.5 m/s² here).
    let widening = Width::Profile {
        xi: vec![15.0, 35.0],
        width: vec![2.0, 6.0],
    };
    let mut pool = DepthAveraged::new(
        incline(0.0, 60.0),
        BasalFriction::None,
        Params::default(),
        (5.0, 45.0),
        0.05,
        |_| 1.0,
    )
    .with_width(widening.clone());
    let dt = 1e-4;
    pool.step(dt);
    let c = pool.column();
    let mut worst: Real = 0.0;
    for i in 0..c.len() {
        // 1 m (13 smoothing lengths) inside the widening's ends, where W' jumps.
        if (16.0..=34.0).contains(&c.xi[i]) {
            let (w, rate) = widening.at(c.xi[i]);
            let bank = 0.5 * G * 1.0 * rate / w;
            worst = worst.max((c.u[i] / dt).abs() / bank);
            // The kernel sum's depth on a uniform row, as in the layer above (0.6 % high).
            let h = c.sigma[i] / pool_density();
            assert!((h - 1.0).abs() <= 0.01, "ξ = {}: depth {h} m", c.xi[i]);
        }
    }
    eprintln!("largest acceleration in the widening: {worst} of the banks' reaction");
    assert!(worst < 0.05, "{worst}");
}

fn pool_density() -> Real {
    Params::default().density
}

//! The depth-averaged model against closed forms: the dam break on an inclined Coulomb plane
//! (Mangeney, Heinrich & Roche 2000), the Voellmy flow on a uniform slope (its transient and
//! its steady speed), a Coulomb block stopping on a slope gentler than its friction angle, mass
//! conservation, and the same bits at any number of threads.

use talus::depth_averaged::{BasalFriction, DepthAveraged, Params};
use talus::math::Real;
use talus::validate::depth_averaged::{
    dam_break, incline, parabolic_cap, pouliquen_layer, pouliquen_steady_speed, run_to,
    voellmy_layer,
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

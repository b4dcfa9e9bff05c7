//! The depth-averaged model against closed forms: the dam break on an inclined Coulomb plane
//! (Mangeney, Heinrich & Roche 2000), the Voellmy flow on a uniform slope (its transient and
//! its steady speed), a Coulomb block stopping on a slope gentler than its friction angle, mass
//! conservation, and the same bits at any number of threads.

use talus::depth_averaged::{BasalFriction, Bed, DepthAveraged, Params};
use talus::math::Real;
use talus::terrain::profile::Profile;

const G: Real = 9.81;

/// A straight incline of `angle_deg`, `length` m along the bed.
fn incline(angle_deg: Real, length: Real) -> Bed {
    let a = angle_deg.to_radians();
    let points = [(0.0, length * a.sin()), (length * a.cos(), 0.0)];
    Bed::new(&Profile::new(&points, "incline").unwrap())
}

fn run_to(model: &mut DepthAveraged, t: Real) {
    while model.time() < t - 1e-12 {
        let left = t - model.time();
        model.step(left);
    }
}

/// Mangeney et al. (2000), Eqs. for the dam break on a Coulomb incline: with X = x − ½mt²,
/// c₀ = √(g h₀ cos θ), m = g (sin θ − cos θ tan δ),
/// h = (2c₀ − X/t)²/(9 g cos θ) for −c₀t ≤ X ≤ 2c₀t, h₀ behind, 0 ahead.
fn mangeney_depth(x: Real, t: Real, h0: Real, theta: Real, delta: Real) -> Real {
    let c0 = (G * h0 * theta.cos()).sqrt();
    let m = G * (theta.sin() - theta.cos() * delta.tan());
    let big_x = x - 0.5 * m * t * t;
    if big_x < -c0 * t {
        h0
    } else if big_x > 2.0 * c0 * t {
        0.0
    } else {
        (2.0 * c0 - big_x / t).powi(2) / (9.0 * G * theta.cos())
    }
}

/// Depth, as a fraction of h₀, at which the front is read: the analytic depth falls as
/// ((x_f − x)/(3c₀t))² to zero at x_f, which particles of finite mass cannot reach (the last
/// particle lags x_f by about (3c₀t)(1.5 Δ/(3c₀t))^⅓), so the front is compared where the
/// depth is still resolved: 10⁻³ h₀, 3c₀t √10⁻³ = 0.28 m (4 %) short of x_f.
const FRONT_DEPTH: Real = 1e-3;

/// The dam break at spacing `dx`: (front error, RMS depth error over the rarefaction) relative
/// to the distance the front ran and to h₀.
fn dam_break(dx: Real) -> (Real, Real) {
    let (theta_deg, delta_deg, h0, t): (Real, Real, Real, Real) = (30.0, 20.0, 1.0, 1.0);
    let (theta, delta) = (theta_deg.to_radians(), delta_deg.to_radians());
    let dam = 15.0;
    // Reservoir 10 m long: the rarefaction from its back end (speed c₀ into the mass) stays
    // behind X = −c₀t, where the comparison starts, until t = 10/(2c₀) = 1.7 s.
    let mut model = DepthAveraged::new(
        incline(theta_deg, 40.0),
        BasalFriction::Coulomb { angle: delta_deg },
        Params::default(),
        (dam - 10.0, dam),
        dx,
        |_| h0,
    );
    let mass = model.mass();
    run_to(&mut model, t);
    assert_eq!(model.mass(), mass, "no particle left the bed");
    assert_eq!(model.outflow_mass(), 0.0);
    let c0 = (G * h0 * theta.cos()).sqrt();
    let m = G * (theta.sin() - theta.cos() * delta.tan());
    let x_front = 2.0 * c0 * t + 0.5 * m * t * t;
    // The analytic position of the front depth, and the model's: the farthest point (on a
    // 1 mm grid back from beyond the kernels' reach) where the depth reaches it.
    let expected = x_front - 3.0 * c0 * t * FRONT_DEPTH.sqrt();
    let c = model.column();
    let last = c.xi.iter().copied().fold(Real::MIN, Real::max);
    let support = 2.0 * c.ell.iter().copied().fold(0.0, Real::max);
    let mut x = last + support + 1e-3;
    while model.depth_at(x) < FRONT_DEPTH * h0 {
        x -= 1e-3;
    }
    let front = x - dam;
    let samples = 200;
    let (lo, hi) = (-c0 * t + 0.5 * m * t * t, x_front);
    let sq: Real = (0..samples)
        .map(|k| {
            let x = lo + (hi - lo) * (k as Real + 0.5) / samples as Real;
            let e = model.depth_at(dam + x) - mangeney_depth(x, t, h0, theta, delta);
            e * e
        })
        .sum();
    (
        (front - expected).abs() / expected,
        (sq / samples as Real).sqrt() / h0,
    )
}

#[test]
fn the_dam_break_on_a_coulomb_incline_meets_mangeney_and_converges() {
    let errors: Vec<(Real, Real)> = [0.1, 0.05, 0.025].into_iter().map(dam_break).collect();
    eprintln!("dam break (front, RMS h) at Δ = 0.1, 0.05, 0.025 m: {errors:?}");
    // The acceptance bands of the depth-averaged model (docs/validation.md): 3 % of the front,
    // 5 % RMS of h at the finest spacing, the front's error falling with the spacing.
    let (front, rms) = errors[2];
    assert!(front <= 0.03, "front error {front}");
    assert!(rms <= 0.05, "RMS depth error {rms}");
    assert!(errors.windows(2).all(|w| w[1].0 < w[0].0), "{errors:?}");
}

#[test]
fn a_voellmy_layer_on_a_uniform_slope_follows_its_closed_form() {
    // du/dt = g (sin θ − μ cos θ) − (g/ξ) u²/h from rest: u = u∞ tanh(a t/u∞), a = g (sin θ −
    // μ cos θ), u∞ = √(ξ h cos θ (tan θ − μ)). The layer's middle keeps its depth until the
    // rarefactions from its ends (speed √(g h cos θ) ≈ 2.9 m/s) reach it, after 100/2.9 = 34 s.
    let (theta_deg, mu, xi, h): (Real, Real, Real, Real) = (30.0, 0.2, 500.0, 1.0);
    let theta = theta_deg.to_radians();
    let mut model = DepthAveraged::new(
        incline(theta_deg, 1000.0),
        BasalFriction::Voellmy { mu, xi },
        Params::default(),
        (50.0, 250.0),
        0.5,
        |_| h,
    );
    let a = G * (theta.sin() - mu * theta.cos());
    let u_inf = (xi * h * theta.cos() * (theta.tan() - mu)).sqrt();
    for t in [2.0, 5.0, 20.0] {
        run_to(&mut model, t);
        let c = model.column();
        let com: Real = c.xi.iter().zip(&c.m).map(|(x, m)| x * m).sum::<Real>() / model.mass();
        let middle = (0..c.len())
            .min_by(|&i, &j| (c.xi[i] - com).abs().total_cmp(&(c.xi[j] - com).abs()))
            .unwrap();
        let expected = u_inf * (a * t / u_inf).tanh();
        let u = c.u[middle];
        eprintln!("t = {t} s: u = {u} m/s, closed form {expected} m/s (u∞ = {u_inf})");
        // 1 %: the acceptance band of the steady Voellmy flow. The step's error is first order
        // in Δt: at Δ = 1 m (Δt ≈ 0.1 s) the speed is 1.1 % low at 2 s, at 0.5 m 0.5 %.
        assert!(
            (u - expected).abs() <= 0.01 * expected,
            "t = {t}: {u} vs {expected}"
        );
    }
}

#[test]
fn a_parabolic_cap_spreads_as_savage_and_hutter_s_similarity_solution() {
    // Savage & Hutter (1991): a cap h = h_m(t) (1 − ((ξ − ξ_c)/L)²) with u linear in ξ stays a
    // cap while every part moves downhill. Its centre accelerates at a = g (sin θ − cos θ tan δ)
    // and its half-length obeys L'' = (3/2) k g cos θ V/L², V = (4/3) h_m L its area, h_m =
    // 3V/(4L). Solved here by RK4 at a step far below the model's.
    let (theta_deg, delta_deg, h0, l0, u0): (Real, Real, Real, Real, Real) =
        (35.0, 25.0, 1.0, 5.0, 10.0);
    let (theta, delta) = (theta_deg.to_radians(), delta_deg.to_radians());
    let centre0 = 30.0;
    let area = 4.0 / 3.0 * h0 * l0;
    let t_end = 2.0;
    let mut model = DepthAveraged::new(
        incline(theta_deg, 200.0),
        BasalFriction::Coulomb { angle: delta_deg },
        Params::default(),
        (centre0 - l0, centre0 + l0),
        0.05,
        |x| h0 * (1.0 - ((x - centre0) / l0).powi(2)),
    );
    model.set_speed(|_| u0);
    run_to(&mut model, t_end);
    let k = Params::default().earth_pressure;
    let accel = |l: Real| 1.5 * k * G * theta.cos() * area / (l * l);
    let (mut l, mut dl, dt) = (l0, 0.0, 1e-5);
    for _ in 0..(t_end / dt).round() as usize {
        // RK4 on (L, L').
        let (k1l, k1v) = (dl, accel(l));
        let (k2l, k2v) = (dl + 0.5 * dt * k1v, accel(l + 0.5 * dt * k1l));
        let (k3l, k3v) = (dl + 0.5 * dt * k2v, accel(l + 0.5 * dt * k2l));
        let (k4l, k4v) = (dl + dt * k3v, accel(l + dt * k3l));
        l += dt / 6.0 * (k1l + 2.0 * k2l + 2.0 * k3l + k4l);
        dl += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
    assert!(
        u0 - dl > 0.0,
        "the cap's rear must move downhill for the solution to hold"
    );
    let a = G * (theta.sin() - theta.cos() * delta.tan());
    let centre = centre0 + u0 * t_end + 0.5 * a * t_end * t_end;
    let h_max = 3.0 * area / (4.0 * l);
    let samples = 200;
    let sq: Real = (0..samples)
        .map(|j| {
            let x = centre - l + 2.0 * l * (j as Real + 0.5) / samples as Real;
            let e = model.depth_at(x) - h_max * (1.0 - ((x - centre) / l).powi(2));
            e * e
        })
        .sum();
    let rms = (sq / samples as Real).sqrt() / h_max;
    eprintln!("cap at t = {t_end} s: L = {l} m, h_m = {h_max} m; RMS depth error {rms}");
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

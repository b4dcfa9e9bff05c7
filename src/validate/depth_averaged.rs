//! The depth-averaged model against closed forms: the dam break on an inclined Coulomb plane
//! (Mangeney, Heinrich & Roche 2000), Savage & Hutter (1991)'s parabolic cap, and the Voellmy
//! layer on a uniform slope. Each is a function the tests call too.

use super::{Check, ValidateError, Validator};
use crate::depth_averaged::{BasalFriction, Bed, DepthAveraged, EarthPressure, Params};
use crate::math::Real;
use crate::output::plot::{Chart, Series};
use crate::terrain::profile::Profile;

const G: Real = 9.81;

/// A straight incline of `angle_deg`, `length` m along the bed.
pub fn incline(angle_deg: Real, length: Real) -> Bed {
    let a = angle_deg.to_radians();
    let points = [(0.0, length * a.sin()), (length * a.cos(), 0.0)];
    match Profile::new(&points, "incline") {
        Ok(p) => Bed::new(&p),
        Err(e) => unreachable!("two finite points in order: {e}"),
    }
}

/// Runs `model` to time `t` (s), the last step shortened to land on it.
pub fn run_to(model: &mut DepthAveraged, t: Real) {
    while model.time() < t - 1e-12 {
        let left = t - model.time();
        model.step(left);
    }
}

/// Mangeney et al. (2000): with X = x − ½mt², c₀ = √(g h₀ cos θ), m = g (sin θ − cos θ tan δ),
/// h = (2c₀ − X/t)²/(9 g cos θ) for −c₀t ≤ X ≤ 2c₀t, h₀ behind, 0 ahead.
pub fn mangeney_depth(x: Real, t: Real, h0: Real, theta: Real, delta: Real) -> Real {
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

/// Depth, as a fraction of h₀, at which the dam break's front is read: the closed form's
/// depth falls as ((x_f − x)/(3c₀t))² to zero at x_f, which particles of finite mass cannot
/// reach (the last one lags x_f by about 3c₀t (1.5 Δ/(3c₀t))^⅓), so the front is compared
/// where the depth is still resolved: 10⁻³ h₀, 3c₀t √10⁻³ = 0.28 m (4 %) short of x_f.
pub const FRONT_DEPTH: Real = 1e-3;

/// The dam break at one spacing, against the closed form.
#[derive(Clone, Debug, PartialEq)]
pub struct DamBreak {
    /// Spacing (m).
    pub dx: Real,
    /// |front − closed form's| over the closed form's front position (both at `FRONT_DEPTH`).
    pub front_error: Real,
    /// RMS depth error over the rarefaction, over h₀.
    pub rms_depth_error: Real,
    /// (x from the dam (m), model depth (m), closed form (m)) over the rarefaction.
    pub profile: Vec<(Real, Real, Real)>,
    /// Mass in the domain over the released mass.
    pub mass_ratio: Real,
}

/// The dam break on a 30° Coulomb incline (δ = 20°), h₀ = 1 m, reservoir 10 m, 1 s, at `dx`.
pub fn dam_break(dx: Real) -> DamBreak {
    let (theta_deg, delta_deg, h0, t): (Real, Real, Real, Real) = (30.0, 20.0, 1.0, 1.0);
    let (theta, delta) = (theta_deg.to_radians(), delta_deg.to_radians());
    let dam = 15.0;
    // The rarefaction from the reservoir's back end (speed c₀ into the mass) stays behind
    // X = −c₀t, where the comparison starts, until t = 10/(2c₀) = 1.7 s.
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
    let c0 = (G * h0 * theta.cos()).sqrt();
    let m = G * (theta.sin() - theta.cos() * delta.tan());
    let x_front = 2.0 * c0 * t + 0.5 * m * t * t;
    // The farthest point, on a 1 mm grid back from beyond the kernels' reach, where the depth
    // reaches FRONT_DEPTH h₀; and the closed form's.
    let expected = x_front - 3.0 * c0 * t * FRONT_DEPTH.sqrt();
    let c = model.column();
    let last = c.xi.iter().copied().fold(Real::MIN, Real::max);
    let support = 2.0 * c.ell.iter().copied().fold(0.0, Real::max);
    let mut x = last + support + 1e-3;
    while model.depth_at(x) < FRONT_DEPTH * h0 && x > dam - 10.0 {
        x -= 1e-3;
    }
    let front = x - dam;
    let samples = 200;
    let (lo, hi) = (-c0 * t + 0.5 * m * t * t, x_front);
    let profile: Vec<(Real, Real, Real)> = (0..samples)
        .map(|k| {
            let x = lo + (hi - lo) * (k as Real + 0.5) / samples as Real;
            (
                x,
                model.depth_at(dam + x),
                mangeney_depth(x, t, h0, theta, delta),
            )
        })
        .collect();
    let sq: Real = profile.iter().map(|p| (p.1 - p.2).powi(2)).sum();
    DamBreak {
        dx,
        front_error: (front - expected).abs() / expected,
        rms_depth_error: (sq / samples as Real).sqrt() / h0,
        profile,
        mass_ratio: model.mass() / mass,
    }
}

/// Savage & Hutter (1991)'s parabolic cap: h = h_m (1 − ((ξ − ξ_c)/L)²), u linear in ξ, stays a
/// cap while every part moves downhill; its centre accelerates at g (sin θ − cos θ tan δ) and
/// L'' = (3/2) k g cos θ V/L², V = (4/3) h_m L, h_m = 3V/(4L). On 35° with δ = 25°, 10 m long,
/// 1 m high, launched at 10 m/s, after 2 s at spacing `dx`: the RMS depth error over the cap
/// (over its height), L (m), and the solution's premise, u₀ − L' (m/s): the rear, at
/// u₀ + a t − L', still moves downhill where it is positive. The ODE is solved by RK4 at 10 μs;
/// k = 1.
pub fn parabolic_cap(dx: Real) -> (Real, Real, Real) {
    parabolic_cap_with(dx, EarthPressure::Constant(1.0), 1.0, 0.0, 2.0)
}

/// The parabolic cap of [`parabolic_cap`] with the earth pressure `earth`, against the
/// similarity solution of the constant `k`: launched with the half-length growing at `dl0`
/// (m/s; u = u₀ + dl0 (ξ − ξ_c)/L, negative: compressed) and run for `t_end` (s). While the
/// cap stretches (L' ≥ 0) Savage and Hutter's k is the active one everywhere, while it is
/// compressed the passive one.
pub fn parabolic_cap_with(
    dx: Real,
    earth: EarthPressure,
    k: Real,
    dl0: Real,
    t_end: Real,
) -> (Real, Real, Real) {
    let (theta_deg, delta_deg, h0, l0, u0): (Real, Real, Real, Real, Real) =
        (35.0, 25.0, 1.0, 5.0, 10.0);
    let (theta, delta) = (theta_deg.to_radians(), delta_deg.to_radians());
    let centre0 = 30.0;
    let area = 4.0 / 3.0 * h0 * l0;
    let mut model = DepthAveraged::new(
        incline(theta_deg, 200.0),
        BasalFriction::Coulomb { angle: delta_deg },
        Params::default(),
        (centre0 - l0, centre0 + l0),
        dx,
        |x| h0 * (1.0 - ((x - centre0) / l0).powi(2)),
    )
    .with_earth_pressure(earth);
    model.set_speed(|x| u0 + dl0 * (x - centre0) / l0);
    run_to(&mut model, t_end);
    let accel = |l: Real| 1.5 * k * G * theta.cos() * area / (l * l);
    let (mut l, mut dl, dt) = (l0, dl0, 1e-5);
    for _ in 0..(t_end / dt).round() as usize {
        let (k1l, k1v) = (dl, accel(l));
        let (k2l, k2v) = (dl + 0.5 * dt * k1v, accel(l + 0.5 * dt * k1l));
        let (k3l, k3v) = (dl + 0.5 * dt * k2v, accel(l + 0.5 * dt * k2l));
        let (k4l, k4v) = (dl + dt * k3v, accel(l + dt * k3l));
        l += dt / 6.0 * (k1l + 2.0 * k2l + 2.0 * k3l + k4l);
        dl += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
    let a = G * (theta.sin() - theta.cos() * delta.tan());
    let centre = centre0 + u0 * t_end + 0.5 * a * t_end * t_end;
    let h_max = 3.0 * area / (4.0 * l);
    let samples = 200;
    let sq: Real = (0..samples)
        .map(|j| {
            let x = centre - l + 2.0 * l * (j as Real + 0.5) / samples as Real;
            (model.depth_at(x) - h_max * (1.0 - ((x - centre) / l).powi(2))).powi(2)
        })
        .sum();
    ((sq / samples as Real).sqrt() / h_max, l, u0 - dl)
}

/// A Voellmy layer (μ = 0.2, ξ = 500 m/s², 1 m deep, 200 m long) on a 30° slope from rest at
/// spacing `dx`: at each of `times` (s), the speed of the particle nearest the centre of mass
/// and the closed form u∞ tanh(a t/u∞), a = g (sin θ − μ cos θ), u∞ = √(ξ h cos θ (tan θ − μ)).
/// The layer's middle keeps its depth until the rarefactions from its ends (√(g h cos θ) ≈
/// 2.9 m/s) reach it, after 100/2.9 = 34 s.
pub fn voellmy_layer(dx: Real, times: &[Real]) -> Vec<(Real, Real, Real)> {
    let (theta_deg, mu, xi, h): (Real, Real, Real, Real) = (30.0, 0.2, 500.0, 1.0);
    let theta = theta_deg.to_radians();
    let mut model = DepthAveraged::new(
        incline(theta_deg, 1000.0),
        BasalFriction::Voellmy { mu, xi },
        Params::default(),
        (50.0, 250.0),
        dx,
        |_| h,
    );
    let a = G * (theta.sin() - mu * theta.cos());
    let u_inf = (xi * h * theta.cos() * (theta.tan() - mu)).sqrt();
    let mut out = Vec::new();
    for &t in times {
        run_to(&mut model, t);
        let c = model.column();
        let com: Real = c.xi.iter().zip(&c.m).map(|(x, m)| x * m).sum::<Real>() / model.mass();
        let middle = (0..c.len())
            .min_by(|&i, &j| (c.xi[i] - com).abs().total_cmp(&(c.xi[j] - com).abs()))
            .unwrap_or(0);
        out.push((
            t,
            c.u.get(middle).copied().unwrap_or(Real::NAN),
            u_inf * (a * t / u_inf).tanh(),
        ));
    }
    out
}

/// Pouliquen & Forterre's law of the layers below (δ₁ = 21°, δ₂ = 33°, β = 0.136, L = 0.1 m).
const POULIQUEN: BasalFriction = BasalFriction::Pouliquen {
    delta1: 21.0,
    delta2: 33.0,
    beta: 0.136,
    length: 0.1,
};

/// A layer `h` deep (m) and 200 m long on a 25° slope from rest, on Pouliquen & Forterre's
/// law, at spacing `dx`: at each of `times` (s), the speed of the particle nearest the centre of
/// mass and the reference, the ODE du/dt = g (sin θ − μ(h, u/√(g h cos θ)) cos θ) of a layer
/// that keeps its depth, integrated by RK4 at 10⁻⁴ s. It tends to the steady uniform flow
/// u = β (h/h_stop) √(g h cos θ) (h_stop = 0.222 m here) when h > h_stop; a layer thinner than
/// h_stop does not start. The middle keeps its depth until the rarefactions from the ends
/// (√(g h cos θ) ≈ 3 m/s at 1 m) reach it, after about 33 s.
pub fn pouliquen_layer(h: Real, dx: Real, times: &[Real]) -> Vec<(Real, Real, Real)> {
    let theta_deg: Real = 25.0;
    let theta = theta_deg.to_radians();
    let mut model = DepthAveraged::new(
        incline(theta_deg, 1000.0),
        POULIQUEN,
        Params::default(),
        (50.0, 250.0),
        dx,
        |_| h,
    );
    let g_n = G * theta.cos();
    let accel = |u: Real| G * theta.sin() - POULIQUEN.dry_coefficient(h, u, g_n) * g_n;
    let (mut t_ref, mut u_ref, step) = (0.0, 0.0, 1e-4);
    let mut out = Vec::new();
    for &t in times {
        run_to(&mut model, t);
        while t_ref < t - 0.5 * step {
            let k1 = accel(u_ref);
            let k2 = accel(u_ref + 0.5 * step * k1);
            let k3 = accel(u_ref + 0.5 * step * k2);
            let k4 = accel(u_ref + step * k3);
            // The law stops a layer rather than pushing it uphill.
            u_ref = (u_ref + step * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0).max(0.0);
            t_ref += step;
        }
        let c = model.column();
        let com: Real = c.xi.iter().zip(&c.m).map(|(x, m)| x * m).sum::<Real>() / model.mass();
        let middle = (0..c.len())
            .min_by(|&i, &j| (c.xi[i] - com).abs().total_cmp(&(c.xi[j] - com).abs()))
            .unwrap_or(0);
        out.push((t, c.u.get(middle).copied().unwrap_or(Real::NAN), u_ref));
    }
    out
}

/// The steady uniform speed of a layer `h` deep on a slope θ under the law of
/// [`pouliquen_layer`] (m/s): Fr = β h/h_stop(θ), h_stop = L (tan δ₂ − tan θ)/(tan θ − tan δ₁).
pub fn pouliquen_steady_speed(h: Real, theta: Real) -> Real {
    let BasalFriction::Pouliquen {
        delta1,
        delta2,
        beta,
        length,
    } = POULIQUEN
    else {
        return Real::NAN;
    };
    let (t1, t2, t) = (
        delta1.to_radians().tan(),
        delta2.to_radians().tan(),
        theta.tan(),
    );
    let h_stop = length * (t2 - t) / (t - t1);
    beta * h / h_stop * (G * h * theta.cos()).sqrt()
}

impl Validator {
    /// The depth-averaged model's closed forms (module docs).
    pub(super) fn depth_averaged(&mut self) -> Result<(), ValidateError> {
        let options = "depth-averaged SPH, k = 1, η = 1.5, C = 0.4, α = 0.5";
        let check = |quantity: String, reference: String, value: Real, band: Real| Check {
            case: "depth_averaged".into(),
            quantity,
            reference,
            result: format!("{:.2} %", 100.0 * value),
            difference: format!("{:.2} %", 100.0 * value),
            band: format!("≤ {} %", 100.0 * band),
            pass: Some(value <= band),
            options: options.into(),
        };
        let runs: Vec<DamBreak> = [0.1, 0.05, 0.025].into_iter().map(dam_break).collect();
        let mut checks = Vec::new();
        for r in &runs {
            // The acceptance bands at the finest spacing; the coarser ones are reported.
            let finest = r.dx == 0.025;
            let reference = "Mangeney, Heinrich & Roche (2000), 30°, δ = 20°, h₀ = 1 m, t = 1 s";
            let mut c = check(
                format!("front at 10⁻³ h₀, Δ = {} m", r.dx),
                reference.into(),
                r.front_error,
                0.03,
            );
            if !finest {
                (c.band, c.pass) = ("reported".into(), None);
            }
            checks.push(c);
            let mut c = check(
                format!("RMS depth error over the rarefaction / h₀, Δ = {} m", r.dx),
                reference.into(),
                r.rms_depth_error,
                0.05,
            );
            if !finest {
                (c.band, c.pass) = ("reported".into(), None);
            }
            checks.push(c);
        }
        let (cap, l, rear) = parabolic_cap(0.05);
        let mut c = check(
            "RMS depth error over the cap / its height, Δ = 0.05 m".into(),
            format!("Savage & Hutter (1991) parabolic cap, 35°, δ = 25°, 2 s: L = {l:.3} m"),
            cap,
            0.05,
        );
        // The closed form holds only while the cap's rear moves downhill.
        c.pass = c.pass.map(|p| p && rear > 0.0);
        checks.push(c);
        for (t, u, expected) in voellmy_layer(0.5, &[2.0, 5.0, 20.0]) {
            let mut c = check(
                format!("speed of the layer's middle at t = {t} s, Δ = 0.5 m"),
                format!(
                    "u∞ tanh(a t/u∞) = {expected:.3} m/s (μ = 0.2, ξ = 500 m/s², 30°, h = 1 m)"
                ),
                ((u - expected) / expected).abs(),
                0.01,
            );
            c.result = format!("{u:.3} m/s");
            c.difference = format!("{:+.2} %", 100.0 * (u - expected) / expected);
            checks.push(c);
        }
        let steady = pouliquen_steady_speed(1.0, (25.0 as Real).to_radians());
        for (t, u, expected) in pouliquen_layer(1.0, 0.5, &[2.0, 5.0, 25.0]) {
            let mut c = check(
                format!("speed of a Pouliquen layer's middle at t = {t} s, Δ = 0.5 m"),
                format!(
                    "the layer's ODE, {expected:.3} m/s (δ₁ = 21°, δ₂ = 33°, β = 0.136, L = 0.1 m, 25°, h = 1 m; steady {steady:.3} m/s)"
                ),
                ((u - expected) / expected).abs(),
                0.01,
            );
            c.result = format!("{u:.3} m/s");
            c.difference = format!("{:+.2} %", 100.0 * (u - expected) / expected);
            checks.push(c);
        }
        self.checks.extend(checks);
        let finest = &runs[2];
        let mut chart = Chart::new(
            "Depth-averaged dam break on a Coulomb incline at t = 1 s",
            "distance from the dam along the bed (m)",
            "depth h (m)",
        );
        chart.series.push(Series::line(
            "talus, Δ = 0.025 m",
            finest.profile.iter().map(|p| (p.0, p.1)).collect(),
        ));
        chart.series.push(Series::dashed(
            "Mangeney et al. (2000)",
            finest.profile.iter().map(|p| (p.0, p.2)).collect(),
        ));
        self.figure(
            "depth_averaged_dam_break",
            "Depth-averaged dam break against Mangeney et al. (2000)",
            &chart,
        )
    }
}

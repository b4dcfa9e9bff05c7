//! The founding paper's Mohr–Coulomb model as a Newtonian film in a periodic strip, against
//! its closed-form depth at the measured flow rate.

use super::strip::{PeriodicStrip, layer_means};
use super::{Check, ValidateError, Validator};
use crate::math::Real;
use crate::output::plot::{Chart, Series};

/// A viscosity cap of the paper's model under which the film flows.
struct Cap {
    /// The cap, as a row names it.
    label: &'static str,
    /// The cap, as a chart's title names it.
    short: &'static str,
    /// Keys added to the `mohr_coulomb` rheology table.
    extra: &'static str,
    /// The cap ζ (Pa·s).
    zeta: Real,
    /// End time (s), from rest.
    time: Real,
}

/// The caps compared: the dead-zone one, and with `both` the flowing one too.
fn caps(both: bool) -> Vec<Cap> {
    // Table 1: every particle below v_c = 0.2 m/s (u_s = 1.7 mm/s), so the dead-zone cap
    // ζ⁰_max = 150 Pa·s applies throughout; with v_c = 0 the flowing cap ζ¹_max = 0.5 Pa·s
    // does (u_s = 0.50 m/s). Steady after a few ρh²/ζ: 1 ms and 0.3 s.
    let mut caps = vec![Cap {
        label: "dead-zone cap ζ⁰_max = 150 Pa·s (Table 1)",
        short: "ζ⁰_max = 150 Pa·s",
        extra: "",
        zeta: 150.0,
        time: 0.03,
    }];
    if both {
        caps.push(Cap {
            label: "flowing cap ζ¹_max = 0.5 Pa·s (v_c = 0)",
            short: "ζ¹_max = 0.5 Pa·s",
            extra: ", critical_speed = 0.0",
            zeta: 0.5,
            time: 1.5,
        });
    }
    caps
}

/// The film at cap `cap`: 1 cm deep on 20° (tan 20° = 0.364 < sin 27° = 0.454).
struct Film<'a> {
    /// Depth (m).
    h: Real,
    /// Slope (degrees).
    theta_deg: Real,
    /// Density ρ₀ (kg/m³).
    rho: Real,
    /// Gravity (m/s²).
    g: Real,
    /// sin θ.
    sin_theta: Real,
    /// The viscosity cap it flows at.
    cap: &'a Cap,
}

impl<'a> Film<'a> {
    /// The case's film at `cap`.
    fn new(cap: &'a Cap) -> Self {
        let (h, theta_deg, rho, g): (Real, Real, Real, Real) = (0.01, 20.0, 1500.0, 9.81);
        let sin_theta = theta_deg.to_radians().sin();
        Self {
            h,
            theta_deg,
            rho,
            g,
            sin_theta,
            cap,
        }
    }

    /// The exact speed at height `z`: u = ρ g sin θ (h z − z²/2)/ζ.
    fn u(&self, z: Real) -> Real {
        let Self {
            h,
            rho,
            g,
            sin_theta,
            ..
        } = *self;
        rho * g * sin_theta * (h * z - 0.5 * z * z) / self.cap.zeta
    }

    /// The case's chart for this cap, with the exact profile drawn (u/u_s against z/h).
    fn chart(&self) -> Chart {
        let (h, u_s) = (self.h, self.u(self.h));
        let mut chart = Chart::new(
            format!("Paper's model on 20°, {}: a Newtonian film", self.cap.short),
            "u / u_s (exact surface speed)",
            "height above the bed z / h",
        );
        chart.series.push(Series::dashed(
            "exact: u = ρ g sin θ (h z − z²/2)/ζ",
            (0..=40)
                .map(|j| {
                    let z = h * j as Real / 40.0;
                    (self.u(z) / u_s, z / h)
                })
                .collect(),
        ));
        chart
    }

    /// The strip at `n` spacings deep (spacing `dx`): its scenario and its length (m).
    fn strip(&self, n: u32, dx: Real) -> (String, Real) {
        let Cap {
            label, extra, time, ..
        } = *self.cap;
        let strip = PeriodicStrip {
            title: &format!("The paper's model on 20 degrees, {label}, h/{n}"),
            slope_deg: self.theta_deg,
            rho: self.rho,
            rheology: &format!(
                r#"{{ kind = "mohr_coulomb", caps = "lachamp2002_table1"{extra} }}"#
            ),
            dx,
            h: self.h,
            time,
            interval: time / 10.0,
            numerics: "",
        };
        (strip.toml(), strip.length())
    }

    /// The depth of the film that carries `q` (kg/(s·m)): h(q) = (3ζq/(ρ² g sin θ))^⅓.
    fn depth(&self, q: Real) -> Real {
        let Self {
            rho, g, sin_theta, ..
        } = *self;
        (3.0 * self.cap.zeta * q / (rho * rho * g * sin_theta)).cbrt()
    }

    /// The row of the strip `n` spacings deep (spacing `dx`) that carried `q`, at depth
    /// `h_q`, `rel` from h.
    fn check(&self, n: u32, dx: Real, q: Real, h_q: Real, rel: Real) -> Check {
        let Self {
            h,
            rho,
            g,
            sin_theta,
            ..
        } = *self;
        let Cap {
            label, zeta, time, ..
        } = *self.cap;
        let q_exact = rho * rho * g * sin_theta * h.powi(3) / (3.0 * zeta);
        // The no-slip bed holds the first particle layer (its centre at Δx/2, its
        // mass over 0 … Δx) at rest: the film flows as if its bed were Δx/2 higher,
        // q ∝ (h − Δx/2)³, so the depth at the measured flow rate is short by
        // Δx/(2h), and by a little more at second order (the pinned layer's upper
        // half, at rest, carries the (Δx/2)² u'/2 a film would: −(3/8)(Δx/h)² in q).
        // The band is where the no-slip plane can lie, within the held layer:
        // h(q) between h − Δx and h; a film deeper than h (dilated, or yielding
        // where it should not) leaves it.
        let band = dx / h;
        let pinned = -dx / (2.0 * h);
        Check {
            case: "paper_film".into(),
            quantity: format!("depth at the measured flow rate, {label}, Δx = h/{n}"),
            reference: format!(
                "h = (3ζq/(ρ² g sin θ))^⅓ = {:.2} mm at q = {q_exact:.4} kg/(s·m)",
                1000.0 * h
            ),
            result: format!("q = {q:.4} kg/(s·m), h(q) = {:.3} mm", 1000.0 * h_q),
            difference: format!(
                "{:+.2} % ({:+.2} % from the pinned layer's {:+.2} %)",
                100.0 * rel,
                100.0 * (rel - pinned),
                100.0 * pinned
            ),
            band: format!(
                "−{:.2} … 0 % (−Δx/h … 0: the no-slip plane within the held first layer)",
                100.0 * band
            ),
            pass: Some((-band..=0.0).contains(&rel)),
            options: format!(
                "paper's Mohr–Coulomb (φ = 27°), {label}, no-slip bed, gradient correction, no artificial viscosity, periodic strip 20 Δx, {time} s from rest"
            ),
        }
    }
}

impl Validator {
    /// The steady depth of the paper's Mohr–Coulomb model at a fixed flow rate, where a
    /// closed form exists: on a slope with tan θ < sin φ the driving shear stress
    /// ρ g sin θ (h − z) stays below the yield stress (P + σₐ) sin φ = ρ g cos θ sin φ (h − z)
    /// at every depth, so the material never yields and flows as a Newtonian film at its cap
    /// ζ (Lachamp et al. 2002, Eqs. 9 and 12: ζ⁰_max below v_c, ζ¹_max above):
    /// u(z) = ρ g sin θ (h z − z²/2)/ζ, q = ρ² g sin θ h³/(3ζ), so h(q) = (3ζq/(ρ² g sin θ))^⅓.
    /// A periodic strip on 20° (tan 20° = 0.364 < sin 27° = 0.454), h = 1 cm, no-slip bed: the
    /// depth at the measured flow rate is compared with the depth the strip holds, at each of
    /// `resolutions` (h/Δx), under the dead-zone cap and with `both_caps` the flowing one.
    pub(super) fn paper_film(
        &mut self,
        resolutions: &[u32],
        both_caps: bool,
    ) -> Result<(), ValidateError> {
        for (k, cap) in caps(both_caps).iter().enumerate() {
            self.paper_film_at(k, &Film::new(cap), resolutions)?;
        }
        Ok(())
    }

    /// The `k`th cap's rows, convergence row and figure.
    fn paper_film_at(
        &mut self,
        k: usize,
        film: &Film,
        resolutions: &[u32],
    ) -> Result<(), ValidateError> {
        let (h, rho, label) = (film.h, film.rho, film.cap.label);
        let u_s = film.u(h);
        let mut chart = film.chart();
        let mut errors = Vec::new();
        for &n in resolutions {
            let dx = h / n as Real;
            let (toml, length) = film.strip(n, dx);
            let ran = self.run(&format!("paper_film_{k}_h{n}"), &toml)?;
            // q = Σ m u / L, each particle's mass ρ Δx² per metre of width.
            let q = rho * dx * dx * ran.solver_particles.iter().map(|p| p.2).sum::<Real>() / length;
            let h_q = film.depth(q);
            let rel = (h_q - h) / h;
            errors.push((dx, rel.abs()));
            chart.series.push(Series::line(
                format!("talus, Δx = h/{n}"),
                layer_means(&ran.solver_particles, dx, n)
                    .iter()
                    .map(|(z, u)| (u / u_s, z / h))
                    .collect(),
            ));
            self.checks.push(film.check(n, dx, q, h_q, rel));
        }
        self.check_falls_with_dx(
            "paper_film",
            &format!("the depth error falls as Δx falls, {label}"),
            &errors,
        );
        self.figure(
            &format!("paper_film_{k}"),
            &format!("The paper's model on 20° ({label}) against its closed form"),
            &chart,
        )
    }
}

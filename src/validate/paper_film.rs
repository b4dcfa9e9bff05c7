//! The founding paper's Mohr–Coulomb model as a Newtonian film in a periodic strip, against
//! its closed-form depth at the measured flow rate.

use super::strip::{PeriodicStrip, layer_means};
use super::{Check, ValidateError, Validator};
use crate::math::Real;
use crate::output::plot::{Chart, Series};

impl Validator {
    /// The steady depth of the paper's Mohr–Coulomb model at a fixed flow rate, where a
    /// closed form exists: on a slope with tan θ < sin φ the driving shear stress
    /// ρ g sin θ (h − z) stays below the yield stress (P + σₐ) sin φ = ρ g cos θ sin φ (h − z)
    /// at every depth, so the material never yields and flows as a Newtonian film at its cap
    /// ζ (Lachamp et al. 2002, Eqs. 9 and 12: ζ⁰_max below v_c, ζ¹_max above):
    /// u(z) = ρ g sin θ (h z − z²/2)/ζ, q = ρ² g sin θ h³/(3ζ), so h(q) = (3ζq/(ρ² g sin θ))^⅓.
    /// A periodic strip on 20° (tan 20° = 0.364 < sin 27° = 0.454), h = 1 cm, no-slip bed: the
    /// depth at the measured flow rate is compared with the depth the strip holds.
    pub(super) fn paper_film(
        &mut self,
        resolutions: &[u32],
        both_caps: bool,
    ) -> Result<(), ValidateError> {
        let (h, theta_deg, rho, g): (Real, Real, Real, Real) = (0.01, 20.0, 1500.0, 9.81);
        let sin_theta = theta_deg.to_radians().sin();
        // Table 1: every particle below v_c = 0.2 m/s (u_s = 1.7 mm/s), so the dead-zone cap
        // ζ⁰_max = 150 Pa·s applies throughout; with v_c = 0 the flowing cap ζ¹_max = 0.5 Pa·s
        // does (u_s = 0.50 m/s). Steady after a few ρh²/ζ: 1 ms and 0.3 s.
        let mut caps = vec![(
            "dead-zone cap ζ⁰_max = 150 Pa·s (Table 1)",
            "ζ⁰_max = 150 Pa·s",
            "",
            150.0,
            0.03,
        )];
        if both_caps {
            caps.push((
                "flowing cap ζ¹_max = 0.5 Pa·s (v_c = 0)",
                "ζ¹_max = 0.5 Pa·s",
                ", critical_speed = 0.0",
                0.5,
                1.5,
            ));
        }
        for (k, &(label, short, extra, zeta, time)) in caps.iter().enumerate() {
            let exact_u = |z: Real| rho * g * sin_theta * (h * z - 0.5 * z * z) / zeta;
            let u_s = exact_u(h);
            let mut chart = Chart::new(
                format!("Paper's model on 20°, {short}: a Newtonian film"),
                "u / u_s (exact surface speed)",
                "height above the bed z / h",
            );
            chart.series.push(Series::dashed(
                "exact: u = ρ g sin θ (h z − z²/2)/ζ",
                (0..=40)
                    .map(|j| {
                        let z = h * j as Real / 40.0;
                        (exact_u(z) / u_s, z / h)
                    })
                    .collect(),
            ));
            let mut errors = Vec::new();
            for &n in resolutions {
                let dx = h / n as Real;
                let strip = PeriodicStrip {
                    title: &format!("The paper's model on 20 degrees, {label}, h/{n}"),
                    slope_deg: theta_deg,
                    rho,
                    rheology: &format!(r#"{{ kind = "mohr_coulomb"{extra} }}"#),
                    dx,
                    h,
                    time,
                    interval: time / 10.0,
                };
                let ran = self.run(&format!("paper_film_{k}_h{n}"), &strip.toml())?;
                // q = Σ m u / L, each particle's mass ρ Δx² per metre of width.
                let q = rho * dx * dx * ran.solver_particles.iter().map(|p| p.2).sum::<Real>()
                    / strip.length();
                let q_exact = rho * rho * g * sin_theta * h.powi(3) / (3.0 * zeta);
                let h_q = (3.0 * zeta * q / (rho * rho * g * sin_theta)).cbrt();
                let rel = (h_q - h) / h;
                errors.push((dx, rel.abs()));
                chart.series.push(Series::line(
                    format!("talus, Δx = h/{n}"),
                    layer_means(&ran.solver_particles, dx, n)
                        .iter()
                        .map(|(z, u)| (u / u_s, z / h))
                        .collect(),
                ));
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
                self.checks.push(Check {
                    case: "paper_film".into(),
                    quantity: format!(
                        "depth at the measured flow rate, {label}, Δx = h/{n}"
                    ),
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
                });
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
            )?;
        }
        Ok(())
    }
}

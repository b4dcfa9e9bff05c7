//! Steady uniform μ(I) flow in a periodic strip against Bagnold's profile.

use super::strip::{PeriodicStrip, layer_means};
use super::{Check, ValidateError, Validator};
use crate::math::Real;
use crate::output::plot::{Chart, Series};
use crate::sph::rheology::MuI;

/// Bagnold's profile of a steady uniform μ(I) flow, slope 25°, depth h = 2 cm (DESIGN.md §5):
/// u(z) = (2/3) (I/d) √(ρ g cos θ/ρ_s) [h^{3/2} − (h − z)^{3/2}], μ(I) = tan θ.
struct Bagnold {
    /// Slope (degrees).
    theta_deg: Real,
    /// Depth (m).
    h: Real,
    /// Bulk density ρ (kg/m³).
    rho: Real,
    /// The steady inertial number I.
    i: Real,
    /// The profile's scale (2/3) (I/d) √(ρ g cos θ/ρ_s).
    k: Real,
}

impl Bagnold {
    /// The case's flow, under the default μ(I) (Jop et al. 2006 glass beads).
    fn on_25_degrees() -> Result<Self, ValidateError> {
        let (h, theta_deg): (Real, Real) = (0.02, 25.0);
        let theta = theta_deg.to_radians();
        let m = MuI::default();
        let rho = 1500.0;
        let i = m
            .steady_inertial_number(theta)
            .ok_or_else(|| ValidateError::Case {
                case: "bagnold".into(),
                message: "25° lies outside μ(I)'s steady band".into(),
            })?;
        let k = (2.0 / 3.0)
            * (i / m.grain_diameter)
            * (rho * 9.81 * theta.cos() / m.grain_density).sqrt();
        Ok(Self {
            theta_deg,
            h,
            rho,
            i,
            k,
        })
    }

    /// The exact speed at height `z` above the bed.
    fn u(&self, z: Real) -> Real {
        self.k * (self.h.powf(1.5) - (self.h - z).max(0.0).powf(1.5))
    }

    /// The exact surface speed.
    fn u_s(&self) -> Real {
        self.u(self.h)
    }

    /// The case's chart, with the exact profile drawn.
    fn chart(&self) -> Chart {
        let h = self.h;
        let mut chart = Chart::new(
            "Steady uniform μ(I) flow on 25°: Bagnold's profile",
            "velocity along the bed (m/s)",
            "height above the bed z (m)",
        );
        chart.series.push(Series::dashed(
            "Bagnold (exact)",
            (0..=40)
                .map(|k| {
                    let z = h * k as Real / 40.0;
                    (self.u(z), z)
                })
                .collect(),
        ));
        chart
    }

    /// The strip at `n` spacings deep (spacing `dx`), run 12 s when it starts `from_rest`,
    /// else 4 s.
    fn strip(&self, n: u32, dx: Real, from_rest: bool) -> String {
        PeriodicStrip {
            title: &format!("Bagnold profile, mu(I) on 25 degrees, h/{n}"),
            slope_deg: self.theta_deg,
            rho: self.rho,
            rheology: r#"{ kind = "mu_i" }"#,
            dx,
            h: self.h,
            time: if from_rest { 12.0 } else { 4.0 },
            interval: 0.1,
            numerics: "",
        }
        .toml()
    }

    /// RMS of u − u_Bagnold over the `(z, u)` layers, over u_s.
    fn rms(&self, layers: &[(Real, Real)]) -> Real {
        (layers
            .iter()
            .map(|(z, u)| (u - self.u(*z)).powi(2))
            .sum::<Real>()
            / layers.len() as Real)
            .sqrt()
            / self.u_s()
    }

    /// The row of the strip `n` spacings deep, whose error is `rms`.
    fn check(&self, n: u32, rms: Real, from_rest: bool) -> Check {
        let (i, u_s) = (self.i, self.u_s());
        let band = if n >= 40 { 0.03 } else { 0.10 };
        Check {
            case: "bagnold".into(),
            quantity: format!("RMS of u − u_Bagnold over the layers / u_s, Δx = h/{n}"),
            reference: format!("Bagnold, μ(I) = tan 25°: I = {i:.4}, u_s = {u_s:.4} m/s"),
            result: format!("{:.2} %", 100.0 * rms),
            difference: format!("{:.2} % of u_s", 100.0 * rms),
            band: format!("≤ {:.0} %", 100.0 * band),
            pass: Some(rms <= band),
            options: format!(
                "μ(I) (Jop et al. 2006 glass beads), no-slip bed, gradient correction, no artificial viscosity, periodic strip 20 Δx, {}",
                if from_rest {
                    "12 s from rest"
                } else {
                    "4 s from Bagnold's profile"
                }
            ),
        }
    }
}

impl Validator {
    /// Steady uniform μ(I) flow on a no-slip bed in a periodic strip, slope 25°, depth
    /// h = 2 cm, against Bagnold's profile, at each of `resolutions` (h/Δx).
    pub(super) fn bagnold(&mut self, resolutions: &[u32]) -> Result<(), ValidateError> {
        let exact = Bagnold::on_25_degrees()?;
        let h = exact.h;
        let mut chart = exact.chart();
        let mut errors = Vec::new();
        for &n in resolutions {
            let dx = h / n as Real;
            // At h/10 the flow starts from rest and runs 12 s: steady from about 8 s (measured).
            // The finer strips start from Bagnold's profile and run 4 s, to keep the full set
            // within an hour; at h/10 that start gave 10.4 % after 4 s (a transient from the
            // pinned first layer, not yet relaxed) against 5.0 % steady from rest, so the
            // finer rows may still carry some of that transient.
            let from_rest = n <= 10;
            let toml = exact.strip(n, dx, from_rest);
            let ran = self.run_from(&format!("bagnold_h{n}"), &toml, self.threads, |solver| {
                if from_rest {
                    return;
                }
                let p = solver.particles_mut();
                for i in 0..p.len() {
                    p.u[i] = crate::math::Vec2::new(exact.u(p.x[i].y.clamp(0.0, h)), 0.0);
                }
            })?;
            let layers = layer_means(&ran.solver_particles, dx, n);
            let rms = exact.rms(&layers);
            errors.push((dx, rms));
            chart.series.push(Series::line(
                format!("talus, Δx = h/{n}"),
                layers.iter().map(|(z, u)| (*u, *z)).collect(),
            ));
            self.checks.push(exact.check(n, rms, from_rest));
        }
        self.check_falls_with_dx("bagnold", "the error falls as Δx falls", &errors);
        self.figure(
            "bagnold_profile",
            "Bagnold's profile against talus at each resolution",
            &chart,
        )
    }
}

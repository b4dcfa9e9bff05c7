//! The μ(I) rheology of dense granular flows.

use serde::{Deserialize, Serialize};

use super::{LocalState, Rheology};
use crate::math::Real;

/// μ(I) rheology (Jop, Forterre & Pouliquen 2006, Nature 441, 727–730):
///
/// μ(I) = μ_s + (μ₂ − μ_s)/(1 + I₀/I),   I = γ̇ d/√(P/ρ_s),   ζ = min(μ(I) P/γ̇, ζ_max)
///
/// with γ̇ = |ε̇₁ − ε̇₂| the shear rate, P ≥ 0 the pressure, d the grain diameter and ρ_s the
/// grain density. The shear stress ζγ̇ = μ(I) P is a friction that grows with the inertial
/// number from μ_s (quasi-static) to μ₂ (fast): steady uniform flows exist only on slopes with
/// μ_s < tan θ < μ₂, where they take Bagnold's profile u ∝ h^{3/2} − (h − z)^{3/2}. The cap
/// ζ_max regularises the model where γ̇ → 0 (a plug, material at rest).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MuI {
    /// Static friction angle, arctan μ_s (degrees). Default 20.9 (glass beads, Jop et al. 2005).
    #[serde(default = "default_mu_s")]
    pub static_angle: Real,
    /// Limiting friction angle, arctan μ₂ (degrees). Default 32.76.
    #[serde(default = "default_mu_2")]
    pub limit_angle: Real,
    /// I₀ (dimensionless). Default 0.279.
    #[serde(default = "default_i0")]
    pub i0: Real,
    /// Grain diameter d (m). Default 0.53 mm.
    #[serde(default = "default_d")]
    pub grain_diameter: Real,
    /// Grain density ρ_s (kg/m³). Default 2500 (glass).
    #[serde(default = "default_rho_s")]
    pub grain_density: Real,
    /// Cap ζ_max (Pa·s). Default 10: well above μP/γ̇ in a sheared flume flow (≈ 1.5 Pa·s at
    /// the bed of a 2 cm glass-bead flow on 25°), and loose enough for the viscous time step
    /// C h² ρ/ζ_max to stay near the acoustic one at Δx = 1 mm.
    #[serde(default = "default_cap")]
    pub zeta_max: Real,
}

fn default_mu_s() -> Real {
    20.9
}
fn default_mu_2() -> Real {
    32.76
}
fn default_i0() -> Real {
    0.279
}
fn default_d() -> Real {
    0.53e-3
}
fn default_rho_s() -> Real {
    2500.0
}
fn default_cap() -> Real {
    10.0
}

impl Default for MuI {
    fn default() -> Self {
        Self {
            static_angle: default_mu_s(),
            limit_angle: default_mu_2(),
            i0: default_i0(),
            grain_diameter: default_d(),
            grain_density: default_rho_s(),
            zeta_max: default_cap(),
        }
    }
}

impl MuI {
    /// μ(I).
    pub fn friction(&self, i: Real) -> Real {
        let (mu_s, mu_2) = (
            self.static_angle.to_radians().tan(),
            self.limit_angle.to_radians().tan(),
        );
        if i <= 0.0 {
            return mu_s;
        }
        mu_s + (mu_2 - mu_s) / (1.0 + self.i0 / i)
    }

    /// The inertial number of a steady uniform flow on slope θ (rad): μ(I) = tan θ solved for
    /// I, I = I₀ (tan θ − μ_s)/(μ₂ − tan θ); `None` outside μ_s < tan θ < μ₂.
    pub fn steady_inertial_number(&self, theta: Real) -> Option<Real> {
        let (mu_s, mu_2) = (
            self.static_angle.to_radians().tan(),
            self.limit_angle.to_radians().tan(),
        );
        let t = theta.tan();
        (t > mu_s && t < mu_2).then(|| self.i0 * (t - mu_s) / (mu_2 - t))
    }

    pub(super) fn validate(&self) -> Result<(), String> {
        let key = "material.rheology";
        if !(self.static_angle > 0.0
            && self.static_angle < self.limit_angle
            && self.limit_angle < 90.0)
        {
            return Err(format!(
                "{key}: expected 0 < static_angle < limit_angle < 90 degrees, got {} and {}",
                self.static_angle, self.limit_angle
            ));
        }
        for (name, v) in [
            ("i0", self.i0),
            ("grain_diameter", self.grain_diameter),
            ("grain_density", self.grain_density),
            ("zeta_max", self.zeta_max),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("{key}.{name} must be a positive number, got {v}"));
            }
        }
        Ok(())
    }
}

impl Rheology for MuI {
    fn name(&self) -> &'static str {
        "mu_i"
    }
    fn apparent_viscosity(&self, s: &LocalState) -> Real {
        let p = s.pressure.max(0.0);
        if s.shear_rate <= 0.0 {
            return if p > 0.0 { self.zeta_max } else { 0.0 };
        }
        let i = s.shear_rate * self.grain_diameter / (p / self.grain_density).sqrt().max(1e-300);
        (self.friction(i) * p / s.shear_rate).min(self.zeta_max)
    }
    fn max_viscosity(&self) -> Real {
        self.zeta_max
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_runs_from_mu_s_to_mu_2_and_the_steady_number_inverts_it() {
        let m = MuI::default();
        assert!((m.friction(1e-12) - 20.9f64.to_radians().tan()).abs() < 1e-9);
        assert!((m.friction(1e12) - 32.76f64.to_radians().tan()).abs() < 1e-9);
        let theta = 25f64.to_radians();
        let i = m.steady_inertial_number(theta).unwrap();
        assert!((m.friction(i) - theta.tan()).abs() < 1e-12);
        assert!(m.steady_inertial_number(20f64.to_radians()).is_none());
    }

    #[test]
    fn stress_is_mu_p_below_the_cap() {
        let m = MuI::default();
        let s = LocalState {
            pressure: 200.0,
            shear_rate: 50.0,
            speed: 1.0,
            density: 1500.0,
        };
        let zeta = m.apparent_viscosity(&s);
        let i = 50.0 * m.grain_diameter / (200.0 / m.grain_density).sqrt();
        assert!((zeta * 50.0 - m.friction(i) * 200.0).abs() < 1e-9);
    }
}

//! An elastic–plastic granular material whose yield friction is μ(I) (Dunatunga & Kamrin 2015).

use serde::{Deserialize, Serialize};

use super::{LocalState, MuI, Plasticity, Rheology, YieldFriction};
use crate::math::Real;

/// Elastic–plastic with the μ(I) rheology as its yield (Dunatunga & Kamrin 2015, J. Fluid
/// Mech. 779, 483–513, who pair μ(I) with an elastic response below yield and separation at
/// zero pressure):
///
/// R = √(((σxx − σzz)/2)² + σxz²) ≤ μ(I) P,   μ(I) = μ_s + (μ₂ − μ_s)/(1 + I₀/I),
/// I = γ̇ d/√(P/ρ_s)
///
/// with the deviatoric stress a state of each particle, advanced by Hooke's law with the
/// Jaumann rate and scaled back onto the surface, as [`super::DruckerPrager`] does. γ̇ is the
/// particle's shear rate |ε̇₁ − ε̇₂| (the whole rate, which in a steady flow is the plastic
/// rate: the elastic part is then zero). In steady simple shear the returned stress lies
/// along the strain rate to O(R/G), so τ = μ(I) P: μ(I)'s steady flows with Bagnold's
/// profile on μ_s < tan θ < μ₂, where a rate-independent Drucker–Prager material has none.
/// Below μ_s P the material is an elastic solid: no ζ_max cap (which [`MuI`] needs where
/// γ̇ → 0), no creep, no viscous step limit. The step is acoustic at c √(2 (1 − ν)).
///
/// What carries a scale is d: under Froude similarity (lengths × λ) I is unchanged when d is
/// scaled with λ too.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElastoplasticMuI {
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
    /// Plane-strain Poisson ratio ν of the elastic part (dimensionless, 0 ≤ ν < 0.5):
    /// G = (1 − 2ν) ρ₀ c². Default 0.3, as [`super::DruckerPrager`]'s.
    #[serde(default = "default_nu")]
    pub poisson_ratio: Real,
}

fn default_mu_s() -> Real {
    MuI::default().static_angle
}
fn default_mu_2() -> Real {
    MuI::default().limit_angle
}
fn default_i0() -> Real {
    MuI::default().i0
}
fn default_d() -> Real {
    MuI::default().grain_diameter
}
fn default_rho_s() -> Real {
    MuI::default().grain_density
}
fn default_nu() -> Real {
    0.3
}

impl Default for ElastoplasticMuI {
    fn default() -> Self {
        Self {
            static_angle: default_mu_s(),
            limit_angle: default_mu_2(),
            i0: default_i0(),
            grain_diameter: default_d(),
            grain_density: default_rho_s(),
            poisson_ratio: default_nu(),
        }
    }
}

impl ElastoplasticMuI {
    /// The same μ(I) as a viscous [`MuI`] (its cap unused), for μ(I) = tan θ and the like.
    pub fn mu_i(&self) -> MuI {
        MuI {
            static_angle: self.static_angle,
            limit_angle: self.limit_angle,
            i0: self.i0,
            grain_diameter: self.grain_diameter,
            grain_density: self.grain_density,
            ..MuI::default()
        }
    }

    pub(super) fn validate(&self) -> Result<(), String> {
        self.mu_i().validate()?;
        super::drucker_prager::validate_poisson_ratio(self.poisson_ratio)
    }
}

impl Rheology for ElastoplasticMuI {
    fn name(&self) -> &'static str {
        "mu_i_elastoplastic"
    }
    /// No apparent viscosity: the stress is the particle's own state.
    fn apparent_viscosity(&self, _: &LocalState) -> Real {
        0.0
    }
    fn max_viscosity(&self) -> Real {
        0.0
    }
    fn plasticity(&self) -> Option<Plasticity> {
        Some(Plasticity {
            friction: YieldFriction::MuI {
                mu_s: self.static_angle.to_radians().tan(),
                mu_2: self.limit_angle.to_radians().tan(),
                i0: self.i0,
                d_sqrt_rho_s: self.grain_diameter * self.grain_density.sqrt(),
            },
            cohesion: 0.0,
            shear_modulus_ratio: 1.0 - 2.0 * self.poisson_ratio,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_yield_friction_is_the_viscous_mu_i_at_the_same_inertial_number() {
        let m = ElastoplasticMuI::default();
        let law = m.plasticity().unwrap();
        let viscous = m.mu_i();
        for (p, gamma) in [(200.0, 50.0), (1e4, 0.3), (5.0, 400.0)] {
            let i = gamma * m.grain_diameter / (p / m.grain_density).sqrt();
            let mu = law.friction.mu(p, gamma);
            assert!((mu - viscous.friction(i)).abs() < 1e-12, "{p} {gamma}");
        }
        // At rest μ_s; at zero pressure (I infinite) μ₂.
        assert!((law.friction.mu(100.0, 0.0) - 20.9f64.to_radians().tan()).abs() < 1e-12);
        assert!((law.friction.mu(0.0, 1.0) - 32.76f64.to_radians().tan()).abs() < 1e-12);
        // A trial stress beyond μ(I) P is scaled back onto it.
        let (p, gamma) = (1000.0, 20.0);
        let s = law.advance([0.0, 0.0], [0.0, 1e6], 1.0, p, gamma);
        assert!((s[1] - law.friction.mu(p, gamma) * p).abs() < 1e-9);
    }

    #[test]
    fn rejects_a_static_angle_above_the_limit() {
        let m = ElastoplasticMuI {
            static_angle: 40.0,
            ..ElastoplasticMuI::default()
        };
        assert!(m.validate().unwrap_err().contains("static_angle"));
    }
}

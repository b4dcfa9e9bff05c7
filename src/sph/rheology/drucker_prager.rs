//! An elastic–perfectly-plastic granular material (Bui, Fukagawa, Sako & Ohno 2008).

use serde::{Deserialize, Serialize};

use super::{LocalState, Plasticity, Rheology, YieldFriction};
use crate::math::Real;

/// Elastic–perfectly-plastic with a Drucker–Prager yield surface matched to Mohr–Coulomb's φ
/// in plane strain, and a return mapping onto it (Bui, Fukagawa, Sako & Ohno 2008, Int. J.
/// Numer. Anal. Meth. Geomech. 32, 1537–1570).
///
/// The deviatoric stress s is a state of each particle, advanced by Hooke's law with the
/// Jaumann rate (its plastic part left to the return):
///
/// ṡ = 2G (ε̇ − ½ tr(ε̇) I) + ω s − s ω,   ω = ½(∇u − ∇uᵀ)
///
/// and brought back onto the yield surface whenever it leaves it, by scaling it back (Bui et
/// al.'s stress-scaling return). In the slice's plane, where σ_yy is the intermediate
/// principal stress, Drucker–Prager matched to Mohr–Coulomb in plane strain is Mohr's circle
/// touching Coulomb's line:
///
/// R = √(((σxx − σzz)/2)² + σxz²) ≤ (P + σₐ) sin φ
///
/// the same yield stress as [`super::MohrCoulomb`]'s flowing state. The plastic flow is
/// deviatoric (a dilatancy angle ψ = 0, their non-associated case); the pressure P is the
/// equation of state's. Below yield the material is an elastic solid: a deposit at rest stays
/// at rest, with no dead-zone cap to creep through and no viscous step limit.
///
/// The stiffness is a numerical one, like the sound speed c of weakly compressible SPH: the
/// equation of state's areal bulk modulus is K = ρ₀ c², and G = (1 − 2ν) K, ν the
/// plane-strain Poisson ratio. So under Froude similarity (c ∝ √L) G scales as the stresses
/// do, and nothing in the model carries a scale. The fastest elastic wave, √((K + G)/ρ₀) =
/// c √(2 (1 − ν)), sets the acoustic step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DruckerPrager {
    /// Internal friction angle φ (degrees). Default 27 (glass beads, Lachamp et al. 2002,
    /// Table 1).
    #[serde(default = "default_phi")]
    pub friction_angle: Real,
    /// Cohesion σₐ (Pa), added to the pressure as in [`super::MohrCoulomb`]. Default 0.
    #[serde(default)]
    pub cohesion: Real,
    /// Plane-strain Poisson ratio ν of the elastic part (dimensionless, 0 ≤ ν < 0.5):
    /// G = (1 − 2ν) ρ₀ c². Default 0.3 (a sand's order of magnitude; the stiffness is numerical
    /// anyway, and ν sets only the share of shear in it).
    #[serde(default = "default_nu")]
    pub poisson_ratio: Real,
}

fn default_phi() -> Real {
    27.0
}

fn default_nu() -> Real {
    0.3
}

impl Default for DruckerPrager {
    fn default() -> Self {
        Self {
            friction_angle: default_phi(),
            cohesion: 0.0,
            poisson_ratio: default_nu(),
        }
    }
}

impl DruckerPrager {
    pub(super) fn validate(&self) -> Result<(), String> {
        if !(self.friction_angle >= 0.0 && self.friction_angle < 90.0) {
            return Err(format!(
                "material.rheology.friction_angle must be in [0, 90) degrees, got {}",
                self.friction_angle
            ));
        }
        if !(self.cohesion >= 0.0 && self.cohesion.is_finite()) {
            return Err(format!(
                "material.rheology.cohesion must be ≥ 0 Pa, got {}",
                self.cohesion
            ));
        }
        validate_poisson_ratio(self.poisson_ratio)
    }
}

/// The elastic part's plane-strain Poisson ratio ν must be in [0, 0.5); the error names the key.
pub(super) fn validate_poisson_ratio(nu: Real) -> Result<(), String> {
    if !(0.0..0.5).contains(&nu) {
        return Err(format!(
            "material.rheology.poisson_ratio must be in [0, 0.5), got {nu}"
        ));
    }
    Ok(())
}

impl Rheology for DruckerPrager {
    fn name(&self) -> &'static str {
        "drucker_prager"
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
            friction: YieldFriction::Coulomb {
                sin_phi: self.friction_angle.to_radians().sin(),
            },
            cohesion: self.cohesion,
            shear_modulus_ratio: 1.0 - 2.0 * self.poisson_ratio,
        })
    }
}

impl YieldFriction {
    /// μ at the pressure `pressure` (Pa, ≥ 0) and shear rate `shear_rate` (1/s).
    #[inline(always)]
    pub fn mu(&self, pressure: Real, shear_rate: Real) -> Real {
        match *self {
            Self::Coulomb { sin_phi } => sin_phi,
            Self::MuI {
                mu_s,
                mu_2,
                i0,
                d_sqrt_rho_s,
            } => {
                // μ_s + (μ₂ − μ_s) I/(I₀ + I) with I = γ̇ d √ρ_s/√P, multiplied through by √P
                // so that P = 0 (I infinite) gives μ₂ without a division by zero.
                let a = shear_rate * d_sqrt_rho_s;
                let b = i0 * pressure.sqrt();
                if a + b > 0.0 {
                    mu_s + (mu_2 - mu_s) * a / (a + b)
                } else {
                    mu_s
                }
            }
        }
    }
}

impl Plasticity {
    /// The deviatoric stress (sxx = −szz, sxz) (Pa) after a step of `dt` (s) from `s` at the
    /// rate `rate` (Pa/s), brought back onto the yield surface R = μ (P + σₐ) at the new
    /// pressure `pressure` (Pa; tension counts as zero) and the shear rate `shear_rate` (1/s)
    /// by scaling.
    #[inline(always)]
    pub fn advance(
        &self,
        s: [Real; 2],
        rate: [Real; 2],
        dt: Real,
        pressure: Real,
        shear_rate: Real,
    ) -> [Real; 2] {
        let trial = [s[0] + dt * rate[0], s[1] + dt * rate[1]];
        let r = (trial[0] * trial[0] + trial[1] * trial[1]).sqrt();
        let p = pressure.max(0.0);
        let r_max = (p + self.cohesion) * self.friction.mu(p, shear_rate);
        if r > r_max {
            let k = if r > 0.0 { r_max / r } else { 0.0 };
            [trial[0] * k, trial[1] * k]
        } else {
            trial
        }
    }

    /// Whether the deviatoric stress `s` lies on the yield surface at `pressure` (Pa) and
    /// `shear_rate` (1/s), to 1 % of its radius (the return was made at the previous step's
    /// pressure and shear rate); a state without pressure always does.
    pub fn is_at_yield(&self, s: [Real; 2], pressure: Real, shear_rate: Real) -> bool {
        let p = pressure.max(0.0);
        let r = (s[0] * s[0] + s[1] * s[1]).sqrt();
        r >= 0.99 * (p + self.cohesion) * self.friction.mu(p, shear_rate)
    }

    /// The Jaumann rate ṡ = 2G ε̇′ + ω s − s ω (Pa/s) of the deviatoric stress `s` (sxx = −szz,
    /// sxz) under the velocity gradient (∂ux/∂x, ∂ux/∂z, ∂uz/∂x, ∂uz/∂z) (1/s), with 2G (Pa).
    #[inline(always)]
    pub fn rate(two_g: Real, s: [Real; 2], g: (Real, Real, Real, Real)) -> [Real; 2] {
        let (gxx, gxz, gzx, gzz) = g;
        // ε̇′xx = −ε̇′zz = ½(∂ux/∂x − ∂uz/∂z), ε̇xz = ½(∂ux/∂z + ∂uz/∂x), ωxz = ½(∂ux/∂z − ∂uz/∂x).
        let (d_xx, d_xz, w) = (0.5 * (gxx - gzz), 0.5 * (gxz + gzx), 0.5 * (gxz - gzx));
        // (ω s − s ω) with s = [[a, b], [b, −a]], ω = [[0, w], [−w, 0]]: (2 w b, −2 w a).
        [two_g * d_xx + 2.0 * w * s[1], two_g * d_xz - 2.0 * w * s[0]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> Plasticity {
        DruckerPrager::default().plasticity().unwrap()
    }

    #[test]
    fn returns_onto_the_mohr_coulomb_circle_and_keeps_elastic_states() {
        let p = law();
        let sin_phi = 27f64.to_radians().sin();
        // Inside the surface: the trial stress is kept.
        let s = p.advance([10.0, 0.0], [100.0, 50.0], 0.1, 1000.0, 0.0);
        assert_eq!(s, [20.0, 5.0]);
        // Outside: scaled back onto R = P sin φ, its direction kept.
        let s = p.advance([0.0, 0.0], [3000.0, 4000.0], 1.0, 1000.0, 5.0);
        let r = (s[0] * s[0] + s[1] * s[1]).sqrt();
        assert!((r - 1000.0 * sin_phi).abs() < 1e-9);
        assert!((s[0] / s[1] - 0.75).abs() < 1e-12);
        // Tension carries no shear in a cohesionless material.
        assert_eq!(
            p.advance([5.0, 5.0], [0.0, 0.0], 1.0, -10.0, 0.0),
            [0.0, 0.0]
        );
    }

    #[test]
    fn a_returned_state_is_at_yield_and_an_elastic_one_is_not() {
        let p = law();
        let returned = p.advance([0.0, 0.0], [3000.0, 4000.0], 1.0, 1000.0, 5.0);
        assert!(p.is_at_yield(returned, 1000.0, 5.0));
        assert!(!p.is_at_yield([20.0, 5.0], 1000.0, 0.0));
        // Without pressure a cohesionless material has no strength: any state is at yield.
        assert!(p.is_at_yield([0.0, 0.0], -10.0, 0.0));
    }

    #[test]
    fn the_jaumann_rate_rotates_a_stress_with_the_material() {
        // A rigid rotation at Ω (counter-clockwise, x towards z: ux = −Ω z, uz = Ω x) turns a
        // pure shear (1, 0) through 2Ωt: (cos 2Ωt, sin 2Ωt). Integrated to a quarter turn by
        // the midpoint rule, whose error over 1000 steps is far below 1e-5.
        let omega = 1.0;
        let g = (0.0, -omega, omega, 0.0);
        let n = 1000;
        let t_end = std::f64::consts::FRAC_PI_4;
        let dt = t_end / n as Real;
        let mut s = [1.0, 0.0];
        for _ in 0..n {
            let k1 = Plasticity::rate(0.0, s, g);
            let mid = [s[0] + 0.5 * dt * k1[0], s[1] + 0.5 * dt * k1[1]];
            let k2 = Plasticity::rate(0.0, mid, g);
            s = [s[0] + dt * k2[0], s[1] + dt * k2[1]];
        }
        // 2Ωt = π/2: (0, 1).
        assert!(s[0].abs() < 1e-5 && (s[1] - 1.0).abs() < 1e-5, "{s:?}");
        // Pure shear strain rate ε̇xz = γ̇/2 gives ṡxz = G γ̇.
        let r = Plasticity::rate(2.0 * 7.0, [0.0, 0.0], (0.0, 2.0, 0.0, 0.0));
        assert!((r[1] - 7.0 * 2.0).abs() < 1e-12 && r[0].abs() < 1e-12);
    }

    #[test]
    fn rejects_a_poisson_ratio_of_one_half() {
        let m = DruckerPrager {
            poisson_ratio: 0.5,
            ..DruckerPrager::default()
        };
        assert!(m.validate().unwrap_err().contains("poisson_ratio"));
    }
}

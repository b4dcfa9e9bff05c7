//! The equation of state.

use crate::math::Real;

/// Weakly compressible equation of state, Lachamp et al. (2002), Eq. 15 (Monaghan 1989):
/// P = P₀ + c² (ρ − ρ₀), with P₀ = 0; without tension, P = c² max(ρ − ρ₀, 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearEos {
    /// Reference density ρ₀ (kg/m³).
    pub rho0: Real,
    /// Speed of sound c (m/s).
    pub c: Real,
    /// Whether P may be negative.
    pub tension: bool,
}

impl LinearEos {
    /// Pressure P (Pa) at density ρ.
    #[inline]
    pub fn pressure(&self, rho: Real) -> Real {
        let p = self.c * self.c * (rho - self.rho0);
        if self.tension { p } else { p.max(0.0) }
    }

    /// Density at pressure P (Pa), the inverse of [`LinearEos::pressure`].
    #[inline]
    pub fn density(&self, p: Real) -> Real {
        self.rho0 + p / (self.c * self.c)
    }

    /// Elastic energy per unit mass stored by compression (J/kg): e = ∫ P/ρ² dρ from ρ₀,
    /// = c² (ln(ρ/ρ₀) + ρ₀/ρ − 1) (zero below ρ₀ without tension). Used in energy budgets.
    #[inline]
    pub fn elastic_energy(&self, rho: Real) -> Real {
        if !self.tension && rho < self.rho0 {
            return 0.0;
        }
        self.c * self.c * ((rho / self.rho0).ln() + self.rho0 / rho - 1.0)
    }
}

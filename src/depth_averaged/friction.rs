//! Basal friction of the depth-averaged model.

use serde::{Deserialize, Serialize};

use crate::math::Real;

/// The basal shear stress τ_b that resists the flow, from the normal stress σₙ on the bed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum BasalFriction {
    /// No friction.
    None,
    /// Coulomb: τ_b = tan δ σₙ, with the bed friction angle δ (degrees).
    Coulomb {
        /// Bed friction angle δ (degrees).
        angle: Real,
    },
    /// Voellmy (1955), the default friction law of RAMMS and common in AvaFrame:
    /// τ_b = μ σₙ + ρ g u²/ξ, with the dry-friction coefficient μ (dimensionless) and the
    /// turbulent friction coefficient ξ (m/s²).
    Voellmy {
        /// Dry-friction coefficient μ (dimensionless).
        mu: Real,
        /// Turbulent friction coefficient ξ (m/s²).
        xi: Real,
    },
}

impl BasalFriction {
    /// The Coulomb coefficient of the normal stress: tan δ, μ, or 0.
    pub fn dry_coefficient(&self) -> Real {
        match *self {
            Self::None => 0.0,
            Self::Coulomb { angle } => angle.to_radians().tan(),
            Self::Voellmy { mu, .. } => mu,
        }
    }

    /// The velocity-squared part's coefficient per unit depth, g/ξ (1/m) over h: the
    /// deceleration it gives is (g/ξ) u²/h. Zero but for Voellmy.
    pub fn turbulent_coefficient(&self, g: Real) -> Real {
        match *self {
            Self::Voellmy { xi, .. } => g / xi,
            _ => 0.0,
        }
    }

    /// What is wrong with the parameters, if anything.
    pub fn check(&self) -> Result<(), String> {
        match *self {
            Self::None => Ok(()),
            Self::Coulomb { angle } if (0.0..90.0).contains(&angle) => Ok(()),
            Self::Coulomb { angle } => {
                Err(format!("bed friction angle {angle}°: expected 0 ≤ δ < 90"))
            }
            Self::Voellmy { mu, xi } if mu >= 0.0 && mu.is_finite() && xi > 0.0 => Ok(()),
            Self::Voellmy { mu, xi } => Err(format!(
                "Voellmy μ = {mu}, ξ = {xi} m/s²: expected μ ≥ 0 and ξ > 0"
            )),
        }
    }
}

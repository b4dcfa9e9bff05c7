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
    /// Pouliquen & Forterre (2002), the basal friction of a dense granular layer of depth h at
    /// Froude number Fr = |u|/√(g h cos θ):
    ///
    /// μ(h, Fr) = tan δ₁ + (tan δ₂ − tan δ₁)/(β h/(L Fr) + 1) for Fr ≥ β, μ(h, β) below,
    ///
    /// so that a layer thinner than h_stop(θ) = L (tan δ₂ − tan θ)/(tan θ − tan δ₁) stops and a
    /// steady uniform one flows at Fr = β h/h_stop(θ). The start hysteresis (their δ₃) is left
    /// out: a layer starts and stops at h_stop.
    Pouliquen {
        /// δ₁ (degrees): below it no layer flows.
        delta1: Real,
        /// δ₂ (degrees): above it every layer accelerates.
        delta2: Real,
        /// β (dimensionless).
        beta: Real,
        /// L (m).
        length: Real,
    },
}

impl BasalFriction {
    /// The coefficient of the normal stress for a layer `h` deep (m) moving at `u` (m/s)
    /// under the normal gravity `g_n` = g cos θ (m/s²): tan δ, μ, Pouliquen's μ(h, Fr), or 0.
    pub fn dry_coefficient(&self, h: Real, u: Real, g_n: Real) -> Real {
        match *self {
            Self::None => 0.0,
            Self::Coulomb { angle } => angle.to_radians().tan(),
            Self::Voellmy { mu, .. } => mu,
            Self::Pouliquen {
                delta1,
                delta2,
                beta,
                length,
            } => {
                let (t1, t2) = (delta1.to_radians().tan(), delta2.to_radians().tan());
                let fr = if h > 0.0 && g_n > 0.0 {
                    (u.abs() / (g_n * h).sqrt()).max(beta)
                } else {
                    beta
                };
                t1 + (t2 - t1) / (beta * h / (length * fr) + 1.0)
            }
        }
    }

    /// The bed's friction angle δ (degrees) as Savage and Hutter's earth pressure reads it:
    /// Coulomb's δ, Voellmy's arctan μ, Pouliquen's δ₁ (a layer at rest), 0 without friction.
    pub fn bed_angle(&self) -> Real {
        match *self {
            Self::None => 0.0,
            Self::Coulomb { angle } => angle,
            Self::Voellmy { mu, .. } => mu.atan().to_degrees(),
            Self::Pouliquen { delta1, .. } => delta1,
        }
    }

    /// Whether the dry coefficient depends on the layer's speed (Pouliquen's law).
    pub fn depends_on_speed(&self) -> bool {
        matches!(self, Self::Pouliquen { .. })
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
            Self::Pouliquen {
                delta1,
                delta2,
                beta,
                length,
            } if (0.0..delta2).contains(&delta1) && delta2 < 90.0 && beta > 0.0 && length > 0.0 => {
                Ok(())
            }
            Self::Pouliquen {
                delta1,
                delta2,
                beta,
                length,
            } => Err(format!(
                "Pouliquen δ₁ = {delta1}°, δ₂ = {delta2}°, β = {beta}, L = {length} m: expected 0 ≤ δ₁ < δ₂ < 90, β > 0 and L > 0"
            )),
        }
    }
}

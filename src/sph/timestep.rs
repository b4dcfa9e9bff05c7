//! The time-step limits.

use serde::{Deserialize, Serialize};

use crate::math::Real;
use crate::sph::params::Numerics;

/// The three stability limits of an explicit weakly compressible SPH step (s).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeStepLimits {
    /// Acoustic (CFL) limit C h/(c + |u|max).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub acoustic: Real,
    /// Force limit C √(h/|a|max).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub force: Real,
    /// Viscous limit C h²/νmax, ν = ζ/ρ; infinite for an inviscid material.
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub viscous: Real,
}

impl TimeStepLimits {
    /// The limits for the largest speed (m/s), acceleration (m/s²) and kinematic viscosity
    /// ζ/ρ (m²/s) over the particles.
    pub fn new(n: &Numerics, max_speed: Real, max_acc: Real, max_nu: Real) -> Self {
        Self::with_wave_speed(n, n.sound_speed, max_speed, max_acc, max_nu)
    }

    /// [`TimeStepLimits::new`] with the acoustic limit at the fastest wave speed `wave` (m/s)
    /// in place of the sound speed: an elastic–plastic material's longitudinal wave is faster.
    pub fn with_wave_speed(
        n: &Numerics,
        wave: Real,
        max_speed: Real,
        max_acc: Real,
        max_nu: Real,
    ) -> Self {
        let h = n.h();
        Self {
            acoustic: n.cfl * h / (wave + max_speed),
            force: if max_acc > 0.0 {
                n.force_factor * (h / max_acc).sqrt()
            } else {
                Real::INFINITY
            },
            viscous: if max_nu > 0.0 {
                n.viscous_factor * h * h / max_nu
            } else {
                Real::INFINITY
            },
        }
    }

    /// The step: the smallest limit.
    pub fn dt(&self) -> Real {
        self.acoustic.min(self.force).min(self.viscous)
    }

    /// Which limit is the smallest.
    pub fn binding(&self) -> &'static str {
        let dt = self.dt();
        if dt == self.viscous {
            "viscous"
        } else if dt == self.force {
            "force"
        } else {
            "acoustic"
        }
    }
}

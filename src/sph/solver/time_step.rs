//! Stage 3: the time-step limits, and the viscosity cap that stands in for the viscous one
//! under `ViscousStep::CapViscosity`.

use super::Solver;
use crate::math::Real;
use crate::sph::params::ViscousStep;
use crate::sph::timestep::TimeStepLimits;

impl Solver {
    /// The time-step limits for the current state, before any step has been taken: the
    /// acoustic limit at rest, the force limit under gravity alone, the viscous limit at the
    /// rheology's largest viscosity (lowered to what the step carries under
    /// `ViscousStep::CapViscosity`).
    pub fn initial_limits(&self) -> TimeStepLimits {
        let nu = self.rheology.max_viscosity() / self.eos.rho0;
        let nu_cap = self.viscosity_cap(0.0, self.numerics.gravity);
        TimeStepLimits::with_wave_speed(
            &self.numerics,
            self.wave_speed,
            0.0,
            self.numerics.gravity,
            nu.min(nu_cap),
        )
    }

    /// The largest kinematic viscosity ζ/ρ (m²/s) the last step allowed: C h²/Δtₐ with Δtₐ
    /// the acoustic and force limits' step, under `numerics.viscous_step = "cap_viscosity"`;
    /// ∞ otherwise (and before the first step).
    pub fn viscosity_cap_last(&self) -> Real {
        self.nu_cap
    }

    /// C h²/Δtₐ (m²/s) for the largest speed (m/s) and acceleration (m/s²) under
    /// `ViscousStep::CapViscosity`, with Δtₐ the smaller of the acoustic and force limits;
    /// ∞ under `ViscousStep::LimitStep`. Explicit diffusion at this kinematic viscosity is
    /// stable at Δtₐ, so capping ζ/ρ here leaves the step to the other two limits.
    pub(super) fn viscosity_cap(&self, max_speed: Real, max_acc: Real) -> Real {
        match self.numerics.viscous_step {
            ViscousStep::LimitStep => Real::INFINITY,
            ViscousStep::CapViscosity => {
                let l = TimeStepLimits::with_wave_speed(
                    &self.numerics,
                    self.wave_speed,
                    max_speed,
                    max_acc,
                    0.0,
                );
                let h = self.numerics.h();
                self.numerics.viscous_factor * h * h / l.acoustic.min(l.force)
            }
        }
    }
}

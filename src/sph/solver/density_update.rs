//! Stage 4: the density update ρ ← ρ + Δt dρ/dt, then pressure from the equation of state
//! (Eq. 15) and σ/ρ² for pass 2.

use rayon::prelude::*;

use super::force_pass::{minus_p_over_rho2, sigma_over_rho2};
use super::{MIN_CHUNK, Solver};
use crate::math::Real;

impl Solver {
    /// Without tension a particle below ρ₀ carries no pressure; its density is held at ρ₀
    /// (the same state for the momentum and energy equations), so that a particle that left
    /// the bulk keeps a sane volume m/ρ and resists at once when it is pressed again, rather
    /// than letting itself be squeezed against a wall until its deficit is filled.
    pub(super) fn density_floor(&self) -> Real {
        if self.eos.tension {
            Real::NEG_INFINITY
        } else {
            self.eos.rho0
        }
    }

    /// ρ ← max(ρ + Δt dρ/dt, floor) ([`Solver::density_floor`]).
    pub(super) fn advance_density(&mut self, dt: Real) {
        let (rates, floor) = (&self.rates, self.density_floor());
        self.particles
            .rho
            .par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .zip(rates.par_iter())
            .for_each(|(rho, r)| *rho = (*rho + dt * r.drho).max(floor));
    }

    /// s ← the return onto the yield surface of s + Δt ṡ at the new pressure, for an
    /// elastic–plastic material ([`crate::sph::rheology::Plasticity::advance`]); the stress state pass 2 reads.
    /// Nothing for an apparent-viscosity rheology.
    pub(super) fn advance_deviatoric(&mut self, dt: Real) {
        let Some((law, _)) = self.plastic else {
            return;
        };
        let (rates, pressure) = (&self.deviatoric_rate, &self.pressure);
        self.deviatoric
            .par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .zip(self.stress.par_iter_mut())
            .enumerate()
            .for_each(|(i, (s, stress))| {
                *s = law.advance(*s, rates[i], dt, pressure[i], stress.shear_rate);
                (stress.tau_xx, stress.tau_xz) = (s[0], s[1]);
            });
    }

    /// [`Solver::advance_density`], then P and σ/ρ² from the new ρ
    /// ([`Solver::update_pressure`], [`Solver::update_stress_over_rho2`]), in one pass.
    pub(super) fn advance_density_and_stress(&mut self, dt: Real) {
        let n = self.particles.len();
        let (eos, floor) = (self.eos, self.density_floor());
        let (rates, stress) = (&self.rates, &self.stress);
        self.pressure.resize(n, 0.0);
        let state = self
            .particles
            .rho
            .par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .zip(self.pressure.par_iter_mut())
            .enumerate()
            .map(move |(i, (rho, p))| {
                *rho = (*rho + dt * rates[i].drho).max(floor);
                *p = eos.pressure(*rho);
                (i, *rho, *p)
            });
        if self.rheology.is_inviscid() {
            self.minus_p_over_rho2.resize(n, 0.0);
            let out = &mut self.minus_p_over_rho2;
            state
                .zip(out.par_iter_mut())
                .for_each(|((_, rho, p), s)| *s = minus_p_over_rho2(p, rho));
        } else {
            self.sigma_over_rho2.resize(n, [0.0; 3]);
            let out = &mut self.sigma_over_rho2;
            state
                .zip(out.par_iter_mut())
                .for_each(|((i, rho, p), sig)| *sig = sigma_over_rho2(p, &stress[i], rho));
        }
    }
}

//! Stage 4, every `numerics.density_filter_interval` steps: the Shepard density
//! re-initialisation in place of the plain density update.

use rayon::prelude::*;

use super::{MIN_CHUNK, Solver};
use crate::math::Real;

impl Solver {
    /// Density re-initialisation: a kernel average of the excess density ρ − ρ₀ (that is, of
    /// pressure), after the Shepard filter of Colagrossi & Landrini (2003):
    ///
    /// ρₐ ← ρ₀ + [Σᵦ Vᵦ Wₐᵦ (ρᵦ − ρ₀) + (Pₐ Ψₐ + ρₐ Hₐ)/c²] / max(1, Σᵦ Vᵦ Wₐᵦ + Ψₐ),
    ///
    /// over the particle itself and its neighbours, Vᵦ = mᵦ/ρᵦ, with the walls' virtual
    /// particles (kernel share Ψ, hydrostatic head H) at the extrapolated pressure. Where the
    /// support is empty — a free surface — the missing share counts as zero excess (P = 0),
    /// so an isolated particle, which no neighbour can decompress, loses the pressure it
    /// carried instead of keeping it as a loaded spring. The continuity equation lets density
    /// drift where the velocity divergence is mis-estimated (free surfaces, stretching flows);
    /// this removes the drift.
    pub(super) fn filter_density(&mut self) {
        let (kernel, cells, particles, contacts) = (
            &self.kernel,
            &self.cells,
            &self.particles,
            &self.wall_contacts,
        );
        let eos = self.eos;
        let (rho0, c2) = (eos.rho0, eos.c * eos.c);
        let floor = if eos.tension {
            Real::NEG_INFINITY
        } else {
            rho0
        };
        self.scratch_real.resize(particles.len(), 0.0);
        self.scratch_real
            .par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .enumerate()
            .for_each(|(i, out)| {
                // The particle itself, then its neighbours.
                let self_vw = particles.m[i] / particles.rho[i] * kernel.w(0.0);
                let (mut excess, mut share) = (self_vw * (particles.rho[i] - rho0), self_vw);
                cells.for_each_listed(i, &particles.x, |j, _, r2| {
                    let vw = particles.m[j] / particles.rho[j] * kernel.w(r2.sqrt());
                    excess += vw * (particles.rho[j] - rho0);
                    share += vw;
                });
                let wall = contacts.get(i);
                let rho = particles.rho[i];
                excess +=
                    (eos.pressure(rho) * wall.virtual_fraction + rho * wall.virtual_head) / c2;
                share += wall.virtual_fraction;
                *out = (rho0 + excess / share.max(1.0)).max(floor);
            });
        self.particles.rho.copy_from_slice(&self.scratch_real);
    }
}

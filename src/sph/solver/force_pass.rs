//! Stage 5, [`Stage::Forces`](super::Stage::Forces): σ/ρ² from the new pressure, then pass 2
//! over the neighbours: du/dt (Eq. 4 with Eq. 10, artificial viscosity Eqs. 7–8), gravity and
//! the wall force.

use rayon::prelude::*;

use super::gradient_pass::Stress;
use super::{MIN_CHUNK, Solver};
use crate::math::{Mat2, Real, Vec2};
use crate::sph::boundary;
use crate::sph::params::{WallForce, WallPressureAlong};

/// σ/ρ² (xx, xz, zz) with σ = −P I + τ (Eq. 10).
#[inline(always)]
pub(super) fn sigma_over_rho2(p: Real, t: &Stress, rho: Real) -> [Real; 3] {
    let inv = 1.0 / (rho * rho);
    [(-p + t.tau_xx) * inv, t.tau_xz * inv, (-p - t.tau_xx) * inv]
}

/// −P/ρ², the σ/ρ² of an inviscid material.
#[inline(always)]
pub(super) fn minus_p_over_rho2(p: Real, rho: Real) -> Real {
    -p / (rho * rho)
}

impl Solver {
    /// σ/ρ² with σ = −P I + τ (Eq. 10), from the current pressure and density; for an
    /// inviscid material, whose σ is −P I, the one number −P/ρ².
    pub(super) fn update_stress_over_rho2(&mut self) {
        let n = self.particles.len();
        let (stress, pressure, rho) = (&self.stress, &self.pressure, &self.particles.rho);
        if self.rheology.is_inviscid() {
            self.minus_p_over_rho2.resize(n, 0.0);
            self.minus_p_over_rho2
                .par_iter_mut()
                .with_min_len(MIN_CHUNK)
                .enumerate()
                .for_each(|(i, s)| *s = minus_p_over_rho2(pressure[i], rho[i]));
            return;
        }
        self.sigma_over_rho2.resize(n, [0.0; 3]);
        self.sigma_over_rho2
            .par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .enumerate()
            .for_each(|(i, sig)| *sig = sigma_over_rho2(pressure[i], &stress[i], rho[i]));
    }

    /// Pass 2: du/dt (Eq. 4 with Eq. 10 and Eqs. 7–8), gravity and the wall force; returns
    /// the largest |du/dt| (m/s²), for the next step's force limit.
    pub(super) fn pass_momentum(&mut self) -> Real {
        if self.rheology.is_inviscid() {
            self.pass_momentum_impl::<false>()
        } else {
            self.pass_momentum_impl::<true>()
        }
    }

    /// [`Solver::pass_momentum`] for a viscous (`VISCOUS`) or an inviscid material.
    fn pass_momentum_impl<const VISCOUS: bool>(&mut self) -> Real {
        let (kernel, cells, particles, pressure, sig, iso) = (
            &self.kernel,
            &self.cells,
            &self.particles,
            &self.pressure,
            &self.sigma_over_rho2,
            &self.minus_p_over_rho2,
        );
        let (wall_model, gravity) = (&self.wall_model, self.gravity);
        let measured = wall_model.force == WallForce::VirtualLattice
            && wall_model.along == WallPressureAlong::Measured;
        let grad_table = &self.grad_table;
        let contacts = &self.wall_contacts;
        let h = kernel.h;
        let c = self.numerics.sound_speed;
        let av = self.numerics.artificial_viscosity;
        let eta2 = (av.eta_factor * h).powi(2);
        let (minus_ac, beta_h) = (-av.alpha() * c, av.beta * h);
        self.rates
            .par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .enumerate()
            .map(|(i, out)| {
                let (ui, rhoi, mi) = (particles.u[i], particles.rho[i], particles.m[i]);
                let (si, isoi) = if VISCOUS {
                    (sig[i], 0.0)
                } else {
                    ([0.0; 3], iso[i])
                };
                let mut acc = Vec2::zeros();
                cells.for_each_listed(i, &particles.x, |j, r, r2| {
                    let gw = r * grad_table.factor(r2);
                    let mj = particles.m[j];
                    let vr = (ui - particles.u[j]).dot(&r);
                    // Eqs. 7–8, Π = μ(−a c + b μ)/ρ̄ with μ = h v/(r² + η²), v = uₐᵦ·rₐᵦ
                    // when the pair approaches (v < 0), else Π = 0, and ρ̄ = (mₐρₐ + mᵦρᵦ)/
                    // (mₐ + mᵦ), written with one division: Π = h v (mₐ + mᵦ)(−a c d + b h v)
                    // /(d² (mₐρₐ + mᵦρᵦ)), d = r² + η². It is computed for every pair with
                    // v = 0 for a receding one (Π = 0): whether a pair approaches is a coin
                    // toss in a flow, and the branch cost more than the arithmetic.
                    let v = vr.min(0.0);
                    let d = r2 + eta2;
                    let pi = h * v * (mi + mj) * (minus_ac * d + beta_h * v)
                        / (d * d * (mi * rhoi + mj * particles.rho[j]));
                    // Eq. 4: Σᵦ mᵦ (σₐ/ρₐ² + σᵦ/ρᵦ² − Πₐᵦ I)·∇ₐWₐᵦ
                    if VISCOUS {
                        let sj = sig[j];
                        let sxx = si[0] + sj[0] - pi;
                        let sxz = si[1] + sj[1];
                        let szz = si[2] + sj[2] - pi;
                        acc.x += mj * (sxx * gw.x + sxz * gw.y);
                        acc.y += mj * (sxz * gw.x + szz * gw.y);
                    } else {
                        acc += gw * (mj * (isoi + iso[j] - pi));
                    }
                });
                let contact = contacts.get(i);
                // The pressure gradient the virtual rows continue along the wall: a second,
                // short pass over the neighbours of the particles a wall reaches.
                let gamma = if measured && contact.touches() {
                    let (mut num, mut moment) = (Vec2::zeros(), Mat2::zeros());
                    let pi = pressure[i];
                    cells.for_each_listed(i, &particles.x, |j, r, r2| {
                        let gw = r * grad_table.factor(r2);
                        let vj = particles.m[j] / particles.rho[j];
                        num += gw * (vj * (pressure[j] - pi));
                        // xᵦ − xₐ = −r.
                        moment -= gw * r.transpose() * vj;
                    });
                    boundary::pressure_gradient(num, moment, rhoi)
                } else {
                    Vec2::zeros()
                };
                let wall_acc = wall_model.acceleration(contact, ui, pressure[i], rhoi, mi, gamma);
                out.wall_acc = wall_acc;
                out.pressure_gradient = gamma;
                out.acc = acc + gravity + wall_acc;
                out.acc.norm_squared()
            })
            .reduce(|| 0.0, Real::max)
            .sqrt()
    }
}

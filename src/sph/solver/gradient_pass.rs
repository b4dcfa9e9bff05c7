//! Stage 2b, [`Stage::VelocityGradient`](super::Stage::VelocityGradient): pressure from the
//! equation of state, then pass 1 over the neighbours: dρ/dt (Eq. 5) and, unless the material
//! is inviscid, the velocity gradient → ε̇ → ζ (rheology) → deviatoric stress τ (Eq. 10).

use rayon::prelude::*;

use super::{MIN_CHUNK, Rates, Solver};
use crate::math::{Real, Vec2};
use crate::sph::rheology::{LocalState, Plasticity, Rheology};

/// Per-particle stress state from pass 1.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stress {
    /// Apparent viscosity ζ (Pa·s).
    pub zeta: Real,
    /// Shear rate |ε̇₁ − ε̇₂| (1/s).
    pub shear_rate: Real,
    /// Deviatoric stress τxx = −τzz (Pa).
    pub tau_xx: Real,
    /// Deviatoric stress τxz (Pa).
    pub tau_xz: Real,
}

/// What pass 1 finds besides its per-particle output.
#[derive(Clone, Copy, Debug)]
pub(super) struct PassOne {
    /// Largest ζ/ρ (m²/s), for the viscous step limit.
    pub(super) max_nu: Real,
    /// Particles whose ζ reached the viscosity cap ρ ν_cap.
    pub(super) capped: u64,
}

/// A velocity gradient (∂ux/∂x, ∂ux/∂z, ∂uz/∂x, ∂uz/∂z), or the correction matrix gathered with
/// it, in the same order.
type Gradient = (Real, Real, Real, Real);

impl Solver {
    /// P from ρ (the equation of state); returns the largest particle speed (m/s), found in
    /// the same pass.
    pub(super) fn update_pressure(&mut self) -> Real {
        let n = self.particles.len();
        let eos = self.eos;
        self.pressure.resize(n, 0.0);
        self.pressure
            .par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .zip(self.particles.rho.par_iter())
            .zip(self.particles.u.par_iter())
            .map(|((p, &rho), u)| {
                *p = eos.pressure(rho);
                u.norm_squared()
            })
            .reduce(|| 0.0, Real::max)
            .sqrt()
    }

    /// Pass 1: dρ/dt (Eq. 5, walls included, from the contacts found just before), neighbour
    /// counts and, unless the material is inviscid, ε̇ → ζ → τ; returns the largest ζ/ρ and
    /// the count of capped viscosities, found in the same pass.
    pub(super) fn pass_density_and_stress(&mut self) -> PassOne {
        if self.rheology.is_inviscid() {
            self.pass_density_and_stress_impl::<false>()
        } else {
            self.pass_density_and_stress_impl::<true>()
        }
    }

    /// [`Solver::pass_density_and_stress`] for a viscous (`VISCOUS`) or an inviscid material.
    fn pass_density_and_stress_impl<const VISCOUS: bool>(&mut self) -> PassOne {
        let n = self.particles.len();
        self.stress.resize(n, Stress::default());
        self.rates.resize(n, Rates::default());
        // Written only for an elastic–plastic material, but zipped with the others always.
        self.deviatoric_rate.resize(n, [0.0; 2]);
        // An elastic–plastic material's pairs are diffused with weights from the last step,
        // written after this pass for the next (see there). Below yield, or at a deposit's
        // limit equilibrium, the density is part of an elastic solid's equilibrium, which the
        // diffusion's reference, a fluid at rest, is not: a deposit diffused there keeps
        // moving (a block on 15° at 1–2 mm/s for as long as it was run). Gated only by yield,
        // by a hard shear-rate threshold, or by a particle's own flag rather than the pair's,
        // the deposit kept moving or the heap packed 24 % closer than its densities said.
        let diffusion_on = self.numerics.density_diffusion() > 0.0 && self.plastic.is_some();
        self.flowing.resize(if diffusion_on { n } else { 0 }, 0.0);
        let flowing = &self.flowing;
        let (cells, particles, pressure) = (&self.cells, &self.particles, &self.pressure);
        let (plastic, deviatoric) = (self.plastic, &self.deviatoric);
        let grad_table = &self.grad_table;
        let (wall_model, contacts) = (&self.wall_model, &self.wall_contacts);
        let rheology = self.rheology.as_ref();
        let correct = self.numerics.gradient_correction;
        let nu_cap = self.nu_cap;
        // δ h c of the density diffusion term.
        let diffusion = self.numerics.density_diffusion() * self.numerics.h() * self.eos.c;
        // The shear rate of full diffusion, √(g/h): a flow's rate at the scale of a smoothing
        // length, the same under Froude similarity.
        let full_rate = (self.gravity.norm() / self.numerics.h()).sqrt();
        let rho_g = self.gravity * (self.eos.rho0 / (self.eos.c * self.eos.c));
        let (max_nu, capped) = self
            .stress
            .par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .zip(self.rates.par_iter_mut())
            .zip(self.deviatoric_rate.par_iter_mut())
            .enumerate()
            .map(|(i, ((stress, rates), rate))| {
                let (ui, rhoi) = (particles.u[i], particles.rho[i]);
                let mut drho = 0.0;
                let mut diffused = 0.0;
                let mut count = 0u32;
                // (∇u)ₐ = Σᵦ (mᵦ/ρᵦ)(uᵦ − uₐ) ⊗ ∇ₐWₐᵦ
                let (mut gxx, mut gxz, mut gzx, mut gzz) = (0.0, 0.0, 0.0, 0.0);
                let (mut mxx, mut mxz, mut mzx, mut mzz) = (0.0, 0.0, 0.0, 0.0);
                cells.for_each_listed(i, &particles.x, |j, r, r2| {
                    count += 1;
                    let gw = r * grad_table.factor(r2);
                    let mj = particles.m[j];
                    let uji = particles.u[j] - ui;
                    // Eq. 5: dρₐ/dt = Σᵦ mᵦ (uₐ − uᵦ)·∇ₐWₐᵦ
                    drho -= mj * uji.dot(&gw);
                    if diffusion > 0.0 {
                        let w = if plastic.is_none() {
                            1.0
                        } else {
                            flowing[i].min(flowing[j])
                        };
                        // ψₐᵦ·∇ₐWₐᵦ with xᵦ − xₐ = −r: −2 (ρᵦ − ρₐ + ρ₀ g·r/c²) r·∇ₐW/r².
                        let rhoj = particles.rho[j];
                        let excess = rhoj - rhoi + rho_g.dot(&r);
                        diffused -= w * 2.0 * excess * r.dot(&gw) / r2 * (mj / rhoj);
                    }
                    if VISCOUS {
                        let vj = mj / particles.rho[j];
                        let du = uji * vj;
                        gxx += du.x * gw.x;
                        gxz += du.x * gw.y;
                        gzx += du.y * gw.x;
                        gzz += du.y * gw.y;
                        if correct {
                            // xᵦ − xₐ = −r
                            mxx -= vj * r.x * gw.x;
                            mxz -= vj * r.x * gw.y;
                            mzx -= vj * r.y * gw.x;
                            mzz -= vj * r.y * gw.y;
                        }
                    }
                });
                if VISCOUS {
                    let mut g = (gxx, gxz, gzx, gzz);
                    if correct {
                        g = corrected_gradient(g, (mxx, mxz, mzx, mzz));
                    }
                    if let Some((_, two_g)) = plastic {
                        // The stress is the particle's state; pass 1 gives its Jaumann rate.
                        let s = deviatoric[i];
                        *rate = Plasticity::rate(two_g, s, g);
                        *stress = Stress {
                            zeta: 0.0,
                            shear_rate: shear_rate(g),
                            tau_xx: s[0],
                            tau_xz: s[1],
                        };
                    } else {
                        *stress = stress_from_gradient(g, rheology, pressure[i], ui, rhoi, nu_cap);
                    }
                }
                if diffusion > 0.0 {
                    drho += diffusion * diffused;
                }
                drho += wall_model.density_rate(contacts.get(i), ui, rhoi);
                *rates = Rates {
                    drho,
                    neighbours: count,
                    ..Rates::default()
                };
                // The time-step limit's ν and the capped count (zero for an inviscid material).
                let nu = stress.zeta / rhoi;
                (
                    nu,
                    u64::from(nu_cap.is_finite() && stress.zeta >= rhoi * nu_cap),
                )
            })
            .reduce(|| (0.0, 0), |a, b| (a.0.max(b.0), a.1 + b.1));
        if diffusion_on && let Some((law, _)) = plastic {
            // The weight of each particle's diffusion in the next step: an elastic–plastic
            // material is diffused where it flows, on its yield surface (or without
            // pressure), in proportion to its shear rate up to √(g/h). A pair is weighted by
            // the lesser of its two, which keeps the diffusion conservative.
            let stress = &self.stress;
            self.flowing_next.resize(n, 0.0);
            self.flowing_next
                .par_iter_mut()
                .with_min_len(MIN_CHUNK)
                .enumerate()
                .for_each(|(i, w)| {
                    let gamma = stress[i].shear_rate;
                    *w = if law.is_at_yield(deviatoric[i], pressure[i], gamma) {
                        (gamma / full_rate).min(1.0)
                    } else {
                        0.0
                    };
                });
            std::mem::swap(&mut self.flowing, &mut self.flowing_next);
        }
        PassOne { max_nu, capped }
    }
}

/// Bonet & Lok (1999): ∇u = G M⁻¹, with G the gathered gradient and M the gathered
/// Σᵦ Vᵦ (xᵦ − xₐ) ⊗ ∇ₐWₐᵦ; G is kept where M is near-singular (det M ≤ 0.25).
#[inline(always)]
fn corrected_gradient(g: Gradient, m: Gradient) -> Gradient {
    let (gxx, gxz, gzx, gzz) = g;
    let (mxx, mxz, mzx, mzz) = m;
    let det = mxx * mzz - mxz * mzx;
    if det > 0.25 {
        let (ixx, ixz, izx, izz) = (mzz / det, -mxz / det, -mzx / det, mxx / det);
        (
            gxx * ixx + gxz * izx,
            gxx * ixz + gxz * izz,
            gzx * ixx + gzz * izx,
            gzx * ixz + gzz * izz,
        )
    } else {
        g
    }
}

/// |ε̇₁ − ε̇₂| = √((ε̇xx − ε̇zz)² + 4 ε̇xz²) of the velocity gradient `g`, ε̇ = ½(∇u + ∇uᵀ).
#[inline(always)]
fn shear_rate(g: Gradient) -> Real {
    let (gxx, gxz, gzx, gzz) = g;
    let exz = 0.5 * (gxz + gzx);
    ((gxx - gzz).powi(2) + 4.0 * exz * exz).sqrt()
}

/// ε̇ → ζ → τ of a particle with velocity gradient `g`, pressure `pressure`, velocity `ui` and
/// density `rhoi`, with ζ capped at ρ ν_cap.
#[inline(always)]
fn stress_from_gradient(
    g: Gradient,
    rheology: &dyn Rheology,
    pressure: Real,
    ui: Vec2,
    rhoi: Real,
    nu_cap: Real,
) -> Stress {
    let (gxx, gxz, gzx, gzz) = g;
    let exz = 0.5 * (gxz + gzx);
    let shear_rate = shear_rate(g);
    let zeta = rheology
        .apparent_viscosity(&LocalState {
            pressure,
            shear_rate,
            speed: ui.norm(),
            density: rhoi,
        })
        .min(rhoi * nu_cap);
    // τ = 2ζ(ε̇ − ½ tr(ε̇) I): τxx = ζ (ε̇xx − ε̇zz), τxz = 2ζ ε̇xz
    Stress {
        zeta,
        shear_rate,
        tau_xx: zeta * (gxx - gzz),
        tau_xz: 2.0 * zeta * exz,
    }
}

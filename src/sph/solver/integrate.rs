//! Stage 6: kick (with side-wall and wall friction) and drift, then the wall guard, the
//! periodic wrap and the per-particle checks, whose flags [`Solver::check_and_remove`] reads.

use rayon::prelude::*;

use super::{MIN_CHUNK, Rates, Solver};
use crate::math::{Real, Vec2};
use crate::sph::boundary::{self, WallContact};
use crate::sph::inflow::Inflow;
use crate::sph::particles::Particles;
use crate::terrain::walls::BedFriction;

// Per-particle flags set in the parallel integration and read serially after it.
/// Put back in front of a wall by the guard.
pub(super) const GUARDED: u8 = 1;
/// A non-finite position or velocity, or a non-finite or non-positive density.
pub(super) const NON_FINITE: u8 = 2;
/// Compressed beyond `guards.max_density_deviation`.
pub(super) const OUT_OF_BAND: u8 = 4;
/// Left through the downstream end.
pub(super) const LEFT_DOWNSTREAM: u8 = 8;
/// Left through the upstream end.
pub(super) const LEFT_UPSTREAM: u8 = 16;
/// Left through the top or bottom.
pub(super) const ESCAPED: u8 = 32;

/// What the kick of one step reads besides the particle itself.
#[derive(Clone, Copy)]
struct Kick<'a> {
    /// Step length (s).
    dt: Real,
    /// Particle spacing (m): a no-slip wall holds the particles closer than this.
    dx: Real,
    /// Side walls of a channel: (width W (m), friction coefficient μ_w).
    side_walls: Option<(Real, Real)>,
    /// The inflow, while it is active.
    inlet: Option<&'a Inflow>,
    /// The friction of each wall owner.
    friction: &'a [BedFriction],
    /// Magnitude of gravity (m/s²), for Voellmy's velocity-squared part.
    g: Real,
}

impl Kick<'_> {
    /// The velocity after the kick u + Δt du/dt: slowed by the side walls, then set to the
    /// buffer's velocity in the inflow buffer, or given the wall's tangential reaction.
    #[inline(always)]
    fn velocity(
        &self,
        u: Vec2,
        r: &Rates,
        wall: &WallContact,
        pressure: Real,
        rho: Real,
        buffered: bool,
    ) -> Vec2 {
        let Self {
            dt,
            dx,
            side_walls,
            inlet,
            friction,
            g,
        } = *self;
        let mut v = u + r.acc * dt;
        if let Some((width, mu_w)) = side_walls
            && !buffered
        {
            // Side walls: a deceleration 2 μ_w P/(ρ W) against u, never reversing it.
            let decel = 2.0 * mu_w * pressure.max(0.0) / (rho * width);
            let speed = v.norm();
            if speed > 0.0 {
                v *= (1.0 - decel * dt / speed).max(0.0);
            }
        }
        if buffered {
            v = inlet.map_or(v, |f| f.velocity());
        } else if wall.touches() {
            match friction[wall.owner as usize] {
                BedFriction::None => {}
                BedFriction::Coulomb { angle } => {
                    v = boundary::coulomb_friction(v, r.wall_acc, angle.to_radians().tan(), dt)
                }
                BedFriction::NoSlip => {
                    if wall.distance < dx {
                        v = boundary::no_slip(v, r.wall_acc);
                    }
                }
                BedFriction::Pouliquen { delta1, .. } => {
                    v = boundary::coulomb_friction(v, r.wall_acc, delta1.to_radians().tan(), dt)
                }
                BedFriction::Voellmy { mu, xi } => {
                    v = boundary::coulomb_friction(v, r.wall_acc, mu, dt);
                    if wall.distance < dx {
                        v = boundary::turbulent_friction(v, r.wall_acc, g / (xi * dx), dt);
                    }
                }
            }
        }
        v
    }
}

impl Solver {
    /// Kick and drift by `dt`, with the guard, the periodic wrap and the flags of each
    /// particle's checks.
    pub(super) fn integrate(&mut self, dt: Real) {
        let n = self.particles.len();
        self.flags.clear();
        self.flags.resize(n, 0);
        let (walls, rates, contacts) = (&self.walls, &self.rates, &self.wall_contacts);
        let min_gap = self.numerics.guard_distance * self.numerics.dx;
        let (rho0, band) = (self.eos.rho0, self.guards.max_density_deviation);
        let domain = self.domain;
        let period = self.period;
        let pressure = &self.pressure;
        let inlet = self.inflow.as_ref().filter(|f| f.active(self.time));
        let kick = Kick {
            dt,
            dx: self.numerics.dx,
            side_walls: self.side_walls,
            inlet,
            friction: &self.wall_friction,
            g: self.gravity.norm(),
        };
        let Particles { x, u, rho, .. } = &mut self.particles;
        x.par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .zip(u.par_iter_mut())
            .zip(rho.par_iter())
            .zip(self.flags.par_iter_mut())
            .enumerate()
            .for_each(|(i, (((x, u), rho), flag))| {
                let (r, wall) = (&rates[i], contacts.get(i));
                // Kick, with the wall's tangential reaction; the inflow buffer moves as
                // prescribed.
                let buffered = inlet.is_some_and(|f| f.in_buffer(*x));
                let mut v = kick.velocity(*u, r, wall, pressure[i], *rho, buffered);
                // Drift and density.
                let mut p = *x + v * dt;
                // A particle farther than 2h from every wall at the start of the step cannot
                // reach one: the acoustic and force limits keep a step's travel below
                // C h + C² h = 0.31 h (defaults), so only wall neighbours are guarded.
                if wall.touches()
                    && !buffered
                    && let Some((p_new, v_new)) = boundary::guard(walls, p, v, min_gap)
                {
                    p = p_new;
                    v = v_new;
                    *flag |= GUARDED;
                }
                if let Some((x0, length)) = period {
                    p.x = x0 + (p.x - x0).rem_euclid(length);
                }
                *x = p;
                *u = v;
                if !(p.x.is_finite()
                    && p.y.is_finite()
                    && v.x.is_finite()
                    && v.y.is_finite()
                    && rho.is_finite()
                    && *rho > 0.0)
                {
                    *flag |= NON_FINITE;
                } else if *rho / rho0 - 1.0 > band {
                    *flag |= OUT_OF_BAND;
                }
                if p.x > domain.x_max {
                    *flag |= LEFT_DOWNSTREAM;
                } else if p.x < domain.x_min {
                    *flag |= LEFT_UPSTREAM;
                } else if p.y > domain.z_max || p.y < domain.z_min {
                    *flag |= ESCAPED;
                }
            });
    }
}

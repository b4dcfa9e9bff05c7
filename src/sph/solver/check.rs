//! Stage 6, after the integration: the flags it set read in particle order, a diagnosis for
//! the first particle that broke, the counts of what left, and the removal of those particles.

use serde::{Deserialize, Serialize};

use super::Solver;
use super::integrate::{ESCAPED, GUARDED, LEFT_DOWNSTREAM, LEFT_UPSTREAM, NON_FINITE, OUT_OF_BAND};
use crate::math::Real;
use crate::sph::params::Numerics;
use crate::sph::particles::retain;
use crate::sph::timestep::TimeStepLimits;

/// Counts of everything that left the domain or triggered a guard.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GuardCounts {
    /// Times the wall guard put a particle back in front of a wall.
    pub wall_guard: u64,
    /// Particles that left through the downstream end of the profile.
    pub outflow_downstream: u64,
    /// Particles that left through the upstream end of the profile.
    pub outflow_upstream: u64,
    /// Particles that left through the top or bottom of the domain.
    pub escaped: u64,
    /// Mass that left through either end (kg/m).
    pub outflow_mass: Real,
    /// Of it, the mass that left through the downstream end (kg/m).
    pub outflow_downstream_mass: Real,
    /// Mass that escaped (kg/m).
    pub escaped_mass: Real,
    /// Particles that entered through the inflow, the initial buffer included.
    pub injected: u64,
    /// Mass that entered through the inflow (kg/m).
    pub injected_mass: Real,
    /// Particle-steps whose apparent viscosity was lowered to what the step carries
    /// (`numerics.viscous_step = "cap_viscosity"`).
    pub viscosity_capped: u64,
}

/// Why a run stopped early.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SolverError {
    /// A quantity became NaN or infinite.
    #[error(
        "step {step}, t = {time:.6} s: particle {id} at (s = {x:.4} m, z = {z:.4} m) has a non-finite {quantity}; the last time step was {dt:.3e} s"
    )]
    NonFinite {
        /// Steps taken, this one included.
        step: u64,
        /// Simulated time at the end of the step (s).
        time: Real,
        /// The particle's id.
        id: u32,
        /// Its chainage s (m).
        x: Real,
        /// Its elevation (m).
        z: Real,
        /// What is not finite: "position", "velocity" or "or non-positive density".
        quantity: &'static str,
        /// The step's length (s).
        dt: Real,
    },
    /// A density left its admissible band.
    #[error(
        "step {step}, t = {time:.6} s: particle {id} at (s = {x:.4} m, z = {z:.4} m) has density {rho:.2} kg/m³, {deviation:+.1} % from ρ₀ = {rho0} kg/m³, beyond the admissible compression of {band:.1} % (guards.max_density_deviation); the flow is too fast for the speed of sound or particles are being crushed against a wall"
    )]
    DensityOutOfBand {
        /// Steps taken, this one included.
        step: u64,
        /// Simulated time at the end of the step (s).
        time: Real,
        /// The particle's id.
        id: u32,
        /// Its chainage s (m).
        x: Real,
        /// Its elevation (m).
        z: Real,
        /// Its density (kg/m³).
        rho: Real,
        /// Reference density ρ₀ (kg/m³).
        rho0: Real,
        /// Deviation from ρ₀ (%).
        deviation: Real,
        /// The admissible compression, `guards.max_density_deviation` (%).
        band: Real,
    },
    /// Too many particles escaped through the top or bottom.
    #[error(
        "step {step}, t = {time:.6} s: {escaped} of {total} particles ({share:.3} %) left the domain through its top or bottom, more than guards.max_escaped_fraction allows ({limit:.3} %); the last was particle {id} at (s = {x:.4} m, z = {z:.4} m) moving at ({ux:.3}, {uz:.3}) m/s"
    )]
    Escaped {
        /// Steps taken, this one included.
        step: u64,
        /// Simulated time at the end of the step (s).
        time: Real,
        /// Particles escaped so far.
        escaped: u64,
        /// Particles at the start and injected since.
        total: u64,
        /// The escaped share (%).
        share: Real,
        /// `guards.max_escaped_fraction` (%).
        limit: Real,
        /// The particle's id.
        id: u32,
        /// Its chainage s (m).
        x: Real,
        /// Its elevation (m).
        z: Real,
        /// Its velocity along s (m/s).
        ux: Real,
        /// Its vertical velocity (m/s).
        uz: Real,
    },
    /// The time step fell below the smallest admissible one: the state has blown up.
    #[error(
        "step {step}, t = {time:.6} s: the time step fell to {dt:.3e} s ({binding} limit), below the smallest admissible {smallest:.3e} s (guards.min_step_ratio times the first step); the largest speed is {max_speed:.3e} m/s and the largest acceleration {max_acc:.3e} m/s²: the flow has blown up"
    )]
    StepCollapsed {
        /// Steps taken before this one.
        step: u64,
        /// Simulated time (s).
        time: Real,
        /// The step the limits allowed (s).
        dt: Real,
        /// Which limit bound: "acoustic", "force" or "viscous".
        binding: &'static str,
        /// The smallest admissible step (s).
        smallest: Real,
        /// Largest particle speed (m/s).
        max_speed: Real,
        /// Largest acceleration of the last step (m/s²).
        max_acc: Real,
    },
    /// The run took `guards.max_steps` steps.
    #[error(
        "step {step}, t = {time:.6} s: guards.max_steps = {step} steps taken; the run would need more (raise guards.max_steps, or check what keeps the step at {dt:.3e} s)"
    )]
    TooManySteps {
        /// Steps taken.
        step: u64,
        /// Simulated time (s).
        time: Real,
        /// The last step (s).
        dt: Real,
    },
}

impl Solver {
    /// Before a step: fails when its limits fall below the smallest admissible step or the
    /// run has taken `guards.max_steps` steps, so that the state stays the last good one.
    pub(super) fn check_step(&self, limits: &TimeStepLimits) -> Result<(), SolverError> {
        let dt = limits.dt();
        if dt.is_nan() || dt < self.smallest_step {
            let max_speed = limits_speed(&self.numerics, self.wave_speed, limits);
            return Err(SolverError::StepCollapsed {
                step: self.steps,
                time: self.time,
                dt,
                binding: limits.binding(),
                smallest: self.smallest_step,
                max_speed,
                max_acc: self.last_max_acc,
            });
        }
        if self.steps >= self.guards.max_steps {
            return Err(SolverError::TooManySteps {
                step: self.steps,
                time: self.time,
                dt: self.last.map_or(dt, |r| r.dt),
            });
        }
        Ok(())
    }

    /// Reads the integration's flags: a diagnosis for the first particle with a non-finite
    /// value or a density out of its band, then the guard and outflow counts, the escaped
    /// share's check, and the removal of the particles that left.
    ///
    /// The counts of what left and the particles in the domain stay one mass balance at every
    /// stop: a broken particle stops the step before anything is counted as leaving (the
    /// particles that would have left are still in the domain), and when too many escaped,
    /// the escaped particles are removed before the error is returned (their mass counted
    /// once, as escaped).
    pub(super) fn check_and_remove(&mut self, dt: Real) -> Result<(), SolverError> {
        if let Some(i) = self
            .flags
            .iter()
            .position(|f| f & (NON_FINITE | OUT_OF_BAND) != 0)
        {
            return Err(if self.flags[i] & NON_FINITE != 0 {
                self.non_finite(i, dt)
            } else {
                self.density_out_of_band(i)
            });
        }
        let mut leaving = false;
        let mut last_escape = None;
        for (i, &f) in self.flags.iter().enumerate() {
            if f == 0 {
                continue;
            }
            if f & GUARDED != 0 {
                self.counts.wall_guard += 1;
            }
            let m = self.particles.m[i];
            if f & LEFT_DOWNSTREAM != 0 {
                self.counts.outflow_downstream += 1;
                self.counts.outflow_mass += m;
                self.counts.outflow_downstream_mass += m;
                leaving = true;
            } else if f & LEFT_UPSTREAM != 0 {
                self.counts.outflow_upstream += 1;
                self.counts.outflow_mass += m;
                leaving = true;
            } else if f & ESCAPED != 0 {
                self.counts.escaped += 1;
                self.counts.escaped_mass += m;
                leaving = true;
                last_escape = Some(i);
            }
        }
        // The diagnosis reads the particle before it is removed.
        let escaped = last_escape.map_or(Ok(()), |i| self.check_escaped(i));
        if leaving {
            self.remove_leaving();
        }
        escaped
    }

    /// The diagnosis of particle `i`, with a non-finite value after a step of `dt`.
    fn non_finite(&self, i: usize, dt: Real) -> SolverError {
        let (id, p) = (self.particles.id[i], self.particles.x[i]);
        let quantity = if !(self.particles.rho[i].is_finite() && self.particles.rho[i] > 0.0) {
            "or non-positive density"
        } else if !(p.x.is_finite() && p.y.is_finite()) {
            "position"
        } else {
            "velocity"
        };
        SolverError::NonFinite {
            step: self.steps,
            time: self.time,
            id,
            x: p.x,
            z: p.y,
            quantity,
            dt,
        }
    }

    /// The diagnosis of particle `i`, compressed beyond its band.
    fn density_out_of_band(&self, i: usize) -> SolverError {
        let (id, p) = (self.particles.id[i], self.particles.x[i]);
        let rho = self.particles.rho[i];
        SolverError::DensityOutOfBand {
            step: self.steps,
            time: self.time,
            id,
            x: p.x,
            z: p.y,
            rho,
            rho0: self.eos.rho0,
            deviation: 100.0 * (rho / self.eos.rho0 - 1.0),
            band: 100.0 * self.guards.max_density_deviation,
        }
    }

    /// An error naming particle `i`, the last to escape, when the escaped share exceeds
    /// `guards.max_escaped_fraction`.
    fn check_escaped(&self, i: usize) -> Result<(), SolverError> {
        let total = self.initial_count + self.counts.injected;
        let share = self.counts.escaped as Real / total.max(1) as Real;
        if share > self.guards.max_escaped_fraction {
            let (p, v) = (self.particles.x[i], self.particles.u[i]);
            return Err(SolverError::Escaped {
                step: self.steps,
                time: self.time,
                escaped: self.counts.escaped,
                total,
                share: 100.0 * share,
                limit: 100.0 * self.guards.max_escaped_fraction,
                id: self.particles.id[i],
                x: p.x,
                z: p.y,
                ux: v.x,
                uz: v.y,
            });
        }
        Ok(())
    }

    /// Removes the particles flagged as having left, from the particles and every
    /// per-particle array that outlives a step.
    fn remove_leaving(&mut self) {
        let keep: Vec<bool> = self
            .flags
            .iter()
            .map(|f| f & (LEFT_DOWNSTREAM | LEFT_UPSTREAM | ESCAPED) == 0)
            .collect();
        self.particles.retain(&keep);
        retain(&mut self.pressure, &keep);
        retain(&mut self.stress, &keep);
        retain(&mut self.sigma_over_rho2, &keep);
        retain(&mut self.minus_p_over_rho2, &keep);
        retain(&mut self.rates, &keep);
        if self.plastic.is_some() {
            retain(&mut self.deviatoric, &keep);
        }
        if !self.flowing.is_empty() {
            retain(&mut self.flowing, &keep);
        }
    }
}

/// The largest speed (m/s) behind the acoustic limit C h/(c + |u|max), c the wave speed
/// `wave` (m/s).
fn limits_speed(n: &Numerics, wave: Real, limits: &TimeStepLimits) -> Real {
    (n.cfl * n.h() / limits.acoustic - wave).max(0.0)
}

//! The solver's state as a value: what a step changes, so that a run continued from it steps
//! on bitwise as the run that wrote it would have.

use serde::{Deserialize, Serialize};

use super::{GuardCounts, Solver, StepReport};
use crate::math::Real;
use crate::sph::particles::Particles;
use crate::sph::timestep::TimeStepLimits;

/// Everything a step reads that an earlier step wrote: the particles (in their current order,
/// which the next sort starts from), the clock, the counts, the last step's length and limits,
/// the largest acceleration (the next step's force limit) and the inlet's newest column. The
/// rest of a solver is made again from the scenario; the per-particle rates and stresses are
/// recomputed by the first stages of every step before they are read.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SolverState {
    particles: Particles,
    time: Real,
    steps: u64,
    counts: GuardCounts,
    /// The last step: (Δt, acoustic, force and viscous limits) (s).
    last: Option<[Real; 4]>,
    last_max_acc: Real,
    inflow_newest: Option<Real>,
    /// An elastic–plastic material's deviatoric stress (sxx, sxz) of each particle (Pa), in
    /// the particles' order; empty otherwise. Always written: postcard is not
    /// self-describing, so a field skipped when empty could not be read back.
    deviatoric: Vec<[Real; 2]>,
    /// Its density diffusion's weight of each particle from the last step (in [0, 1]), in the
    /// particles' order; empty when nothing is diffused. Always written, as `deviatoric`.
    flowing: Vec<Real>,
}

impl SolverState {
    /// Simulated time of the state (s).
    pub fn time(&self) -> Real {
        self.time
    }
}

/// Why a state does not fit a solver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RestoreError {
    /// The particle arrays do not make one cloud.
    #[error("the particle arrays differ in length or hold an id past the next one")]
    Particles,
    /// An elastic–plastic material's stress state does not hold one entry per particle.
    #[error("the state holds {held} deviatoric stresses for {particles} particles")]
    Deviatoric {
        /// Entries held.
        held: usize,
        /// Particles.
        particles: usize,
    },
    /// The state has an inlet and the solver none, or the other way round.
    #[error("the state {state} an inlet and the scene {scene}")]
    Inflow {
        /// "has" or "has no".
        state: &'static str,
        /// "has" or "has none".
        scene: &'static str,
    },
}

impl Solver {
    /// The state a checkpoint holds.
    pub fn state(&self) -> SolverState {
        SolverState {
            particles: self.particles.clone(),
            time: self.time,
            steps: self.steps,
            counts: self.counts,
            last: self
                .last
                .map(|r| [r.dt, r.limits.acoustic, r.limits.force, r.limits.viscous]),
            last_max_acc: self.last_max_acc,
            inflow_newest: self.inflow.as_ref().map(|f| f.newest()),
            // One entry per particle: those the inlet placed after the last sort unstressed.
            deviatoric: if self.plastic.is_some() {
                let mut d = self.deviatoric.clone();
                d.resize(self.particles.len(), [0.0; 2]);
                d
            } else {
                Vec::new()
            },
            // One entry per particle, as the deviatoric stress: those placed since not flowing.
            flowing: if self.flowing.is_empty() {
                Vec::new()
            } else {
                let mut f = self.flowing.clone();
                f.resize(self.particles.len(), 0.0);
                f
            },
        }
    }

    /// Puts `state` in place of the solver's own: the solver must be made from the same scene
    /// (walls, numerics, inlet) as the one that wrote it.
    pub fn restore(&mut self, state: SolverState) -> Result<(), RestoreError> {
        if !state.particles.is_consistent() {
            return Err(RestoreError::Particles);
        }
        let stressed = self.plastic.is_some() && !state.particles.is_empty();
        if stressed && state.deviatoric.len() != state.particles.len() {
            return Err(RestoreError::Deviatoric {
                held: state.deviatoric.len(),
                particles: state.particles.len(),
            });
        }
        match (self.inflow.as_mut(), state.inflow_newest) {
            (Some(f), Some(newest)) => f.set_newest(newest),
            (None, None) => {}
            (Some(_), None) => {
                return Err(RestoreError::Inflow {
                    state: "has no",
                    scene: "has one",
                });
            }
            (None, Some(_)) => {
                return Err(RestoreError::Inflow {
                    state: "has",
                    scene: "has none",
                });
            }
        }
        self.particles = state.particles;
        self.time = state.time;
        self.steps = state.steps;
        self.counts = state.counts;
        self.last = state.last.map(|[dt, acoustic, force, viscous]| StepReport {
            dt,
            limits: TimeStepLimits {
                acoustic,
                force,
                viscous,
            },
        });
        self.last_max_acc = state.last_max_acc;
        self.deviatoric = state.deviatoric;
        self.flowing = state.flowing;
        // A hydrograph's inlet moves at the speed of the time it is at.
        if let Some(f) = self.inflow.as_mut() {
            f.set_time(self.time);
        }
        Ok(())
    }
}

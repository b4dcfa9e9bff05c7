//! Whole-flow quantities at one instant.

use serde::{Deserialize, Serialize};

use crate::math::Real;
use crate::sph::Solver;

/// A particle counts as material (for the front and runout) when it has at least this many
/// neighbours within the kernel support 2h: isolated splashes do not move the front.
pub const MATERIAL_NEIGHBOURS: u32 = 3;

/// One instant of a run. Energies and masses are per metre of width.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FlowRecord {
    /// Simulated time (s).
    pub time: Real,
    /// Steps taken so far.
    pub steps: u64,
    /// Last step length (s); 0 before the first.
    pub dt: Real,
    /// Particles in the domain.
    pub particles: usize,
    /// Front chainage (m): the largest x of a particle with at least
    /// [`MATERIAL_NEIGHBOURS`] neighbours within 2h; NaN when there is none.
    pub front: Real,
    /// Front speed (m/s): the change of `front` since the previous output time over the time
    /// between them; 0 at the first. Filled in by the run, which keeps the previous record.
    pub front_speed: Real,
    /// Largest particle speed (m/s).
    pub max_speed: Real,
    /// Kinetic energy Σ ½ m |u|² (J/m).
    pub kinetic_energy: Real,
    /// Potential energy Σ m g z (J/m).
    pub potential_energy: Real,
    /// Elastic energy of compression Σ m e(ρ) (J/m), e from the equation of state.
    pub elastic_energy: Real,
    /// Mass in the domain (kg/m).
    pub mass: Real,
    /// Mass that left through an open end of the profile (kg/m).
    pub outflow_mass: Real,
    /// Mass that escaped through the top or bottom (kg/m).
    pub escaped_mass: Real,
    /// Mass that entered through the inflow so far (kg/m).
    pub injected_mass: Real,
    /// Wall-guard corrections so far.
    pub wall_guard: u64,
    /// Mass-weighted median fill of the material's interior (–; the `fill` module): 1 in the
    /// packing of the release; NaN where no particle has a full support, or not measured.
    /// Filled in by the run, which knows the guard's `guards.min_fill`.
    pub interior_fill: Real,
    /// Share of the interior's mass whose fill is below `guards.min_fill` (–).
    pub dilated_fraction: Real,
    /// Chainage range of the dilated interior (m); NaN when none is.
    pub dilated_from_s: Real,
    /// See `dilated_from_s` (m).
    pub dilated_to_s: Real,
}

impl FlowRecord {
    /// Measures the solver's current state. Sums run in array order on one thread, so the
    /// record does not depend on the number of threads.
    pub fn measure(solver: &Solver) -> Self {
        let p = solver.particles();
        let g = solver.numerics().gravity;
        let eos = solver.eos();
        let rates = solver.rates();
        let (mut ke, mut pe, mut ee, mut mass, mut vmax2) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let mut front = Real::NAN;
        for i in 0..p.len() {
            let m = p.m[i];
            let v2 = p.u[i].norm_squared();
            ke += 0.5 * m * v2;
            pe += m * g * p.x[i].y;
            ee += m * eos.elastic_energy(p.rho[i]);
            mass += m;
            vmax2 = Real::max(vmax2, v2);
            let material = rates
                .get(i)
                .is_some_and(|r| r.neighbours >= MATERIAL_NEIGHBOURS);
            if material && (front.is_nan() || p.x[i].x > front) {
                front = p.x[i].x;
            }
        }
        let c = solver.counts();
        Self {
            time: solver.time(),
            steps: solver.steps(),
            dt: solver.last_step().map_or(0.0, |s| s.dt),
            particles: p.len(),
            front,
            front_speed: 0.0,
            max_speed: vmax2.sqrt(),
            kinetic_energy: ke,
            potential_energy: pe,
            elastic_energy: ee,
            mass,
            outflow_mass: c.outflow_mass,
            escaped_mass: c.escaped_mass,
            injected_mass: c.injected_mass,
            wall_guard: c.wall_guard,
            interior_fill: Real::NAN,
            dilated_fraction: 0.0,
            dilated_from_s: Real::NAN,
            dilated_to_s: Real::NAN,
        }
    }

    /// The record with the fill `f` of its instant.
    pub fn with_fill(mut self, f: &crate::measure::fill::Fill) -> Self {
        self.interior_fill = f.median;
        self.dilated_fraction = f.dilated_fraction;
        (self.dilated_from_s, self.dilated_to_s) = f.dilated_s;
        self
    }

    /// Total mechanical energy KE + PE + elastic (J/m).
    pub fn total_energy(&self) -> Real {
        self.kinetic_energy + self.potential_energy + self.elastic_energy
    }
}

//! Envelopes along the path: the largest speed and the largest flow depth seen at each
//! chainage over the run.

use serde::{Deserialize, Serialize};

use super::flow::MATERIAL_NEIGHBOURS;
use crate::math::Real;
use crate::sph::Solver;

/// Largest speed and flow depth per chainage bin, over every observed instant.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Envelopes {
    /// Chainage of the first bin's start (m).
    pub s0: Real,
    /// Bin width (m).
    pub ds: Real,
    /// Largest particle speed seen in each bin (m/s); 0 where no material passed.
    pub max_speed: Vec<Real>,
    /// Largest flow depth normal to the bed seen in each bin (m): the largest height above
    /// the bed, measured normal to it, of a particle centre, plus half a particle spacing.
    pub max_depth: Vec<Real>,
}

impl Envelopes {
    /// Bins of width `ds` (m) over the solver's profile.
    pub fn new(solver: &Solver, ds: Real) -> Self {
        let (s0, s1) = solver.walls().profile().s_range();
        let n = ((s1 - s0) / ds).ceil().max(1.0) as usize;
        Self {
            s0,
            ds,
            max_speed: vec![0.0; n],
            max_depth: vec![0.0; n],
        }
    }

    /// Takes the solver's current state into account: every material particle (at least
    /// [`MATERIAL_NEIGHBOURS`] neighbours within 2h) in its bin. Reads the solver only.
    pub fn observe(&mut self, solver: &Solver) {
        let p = solver.particles();
        let profile = solver.walls().profile();
        let rates = solver.rates();
        let half = 0.5 * solver.numerics().dx;
        for i in 0..p.len() {
            if rates
                .get(i)
                .is_none_or(|r| r.neighbours < MATERIAL_NEIGHBOURS)
            {
                continue;
            }
            let x = p.x[i];
            let Some(z) = profile.z_at(x.x) else { continue };
            let k = (((x.x - self.s0) / self.ds) as usize).min(self.max_speed.len() - 1);
            let depth = (x.y - z) * profile.slope_at(x.x).cos() + half;
            self.max_depth[k] = self.max_depth[k].max(depth);
            self.max_speed[k] = self.max_speed[k].max(p.u[i].norm());
        }
    }

    /// Centre chainage of bin `k` (m).
    pub fn s(&self, k: usize) -> Real {
        self.s0 + (k as Real + 0.5) * self.ds
    }
}

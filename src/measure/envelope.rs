//! Envelopes along the path: the largest particle speed, depth-averaged speed, impact
//! pressure ρ ū² and flow depth seen at each chainage over the run.

use serde::{Deserialize, Serialize};

use super::flow::MATERIAL_NEIGHBOURS;
use crate::math::Real;
use crate::sph::Solver;

/// Largest speeds, pressure and flow depth per chainage bin, over every observed instant.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Envelopes {
    /// Chainage of the first bin's start (m).
    pub s0: Real,
    /// Bin width (m).
    pub ds: Real,
    /// Chainage of the last bin's end, the profile's (m): the last bin may be narrower.
    pub s1: Real,
    /// Bulk density ρ of the impact pressure ρ ū²: the material's density (kg/m³).
    pub density: Real,
    /// Largest particle speed seen in each bin (m/s); 0 where no material passed.
    pub max_speed: Vec<Real>,
    /// Largest depth-averaged speed ū seen in each bin (m/s): at one instant, the speed of the
    /// mass-weighted mean velocity of the bin's material particles, |Σ mᵢ uᵢ| / Σ mᵢ (the
    /// bin spans the whole depth, so this is the mean over the column, as depth-averaged
    /// models define their speed); 0 where no material passed.
    pub max_mean_speed: Vec<Real>,
    /// Largest impact pressure ρ ū² seen in each bin (Pa), of the depth-averaged speed ū at
    /// the same instant: the pressure along-path analysis tools map (a flowing mass stopped
    /// head-on, k = 1).
    pub max_pressure: Vec<Real>,
    /// Largest flow depth normal to the bed seen in each bin (m): the largest height above
    /// the bed, measured normal to it, of a particle centre, plus half a particle spacing.
    pub max_depth: Vec<Real>,
}

impl Envelopes {
    /// Bins of width `ds` (m) over the solver's profile, of a material of density `density`
    /// (kg/m³).
    pub fn new(solver: &Solver, ds: Real, density: Real) -> Self {
        Self::over(solver.walls().profile().s_range(), ds, density)
    }

    /// Bins of width `ds` (m) over the chainage range `(s0, s1)` (m), of a material of density
    /// `density` (kg/m³), that nothing has passed yet.
    pub fn over((s0, s1): (Real, Real), ds: Real, density: Real) -> Self {
        let n = ((s1 - s0) / ds).ceil().max(1.0) as usize;
        Self {
            s0,
            ds,
            s1,
            density,
            max_speed: vec![0.0; n],
            max_mean_speed: vec![0.0; n],
            max_pressure: vec![0.0; n],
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
        // This instant's mass and momentum per bin, for the depth-averaged speed.
        let n = self.max_speed.len();
        let mut mass = vec![0.0; n];
        let mut momentum = vec![crate::math::Vec2::zeros(); n];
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
            mass[k] += p.m[i];
            momentum[k] += p.m[i] * p.u[i];
        }
        for k in 0..n {
            if mass[k] > 0.0 {
                let mean = momentum[k].norm() / mass[k];
                self.max_mean_speed[k] = self.max_mean_speed[k].max(mean);
                self.max_pressure[k] = self.max_pressure[k].max(self.density * mean * mean);
            }
        }
    }

    /// The largest bin centre chainage (m) where the pressure envelope reaches `threshold`
    /// (Pa): the pressure runout at that threshold; `None` where it is reached nowhere.
    pub fn pressure_reach(&self, threshold: Real) -> Option<Real> {
        (0..self.max_pressure.len())
            .rev()
            .find(|&k| self.max_pressure[k] >= threshold)
            .map(|k| self.s(k))
    }

    /// Centre chainage of bin `k` (m): of its part on the profile, for the last.
    pub fn s(&self, k: usize) -> Real {
        let a = self.s0 + k as Real * self.ds;
        0.5 * (a + (a + self.ds).min(self.s1))
    }
}

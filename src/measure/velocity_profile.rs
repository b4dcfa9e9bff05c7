//! Velocity profiles normal to the bed at a station (the paper's Fig. 6: a near-rest layer, a
//! sheared layer and a plug).
//!
//! The column at the station (see [`super::column`]) is cut into layers one particle spacing
//! Δx thick, from the bed up; each layer's velocity is the mass-weighted mean of its
//! particles'. A window profile averages every output time in the window, layer by layer,
//! weighting each instant by the mass it had in the layer.

use super::column::column_at;
use crate::math::Real;
use crate::sph::Solver;

/// One layer of a profile.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Layer {
    /// Height of the layer's centre above the bed, normal to it (m).
    pub eta: Real,
    /// Mean velocity along the bed (m/s).
    pub u_along: Real,
    /// Mean velocity normal to the bed (m/s).
    pub u_normal: Real,
    /// Particle samples in the layer (summed over the instants of a window).
    pub samples: u64,
}

/// Sums of a profile: per layer, Σm, Σm u_along, Σm u_normal, samples.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ProfileSums {
    sums: Vec<[Real; 3]>,
    samples: Vec<u64>,
    /// Instants added.
    pub instants: u64,
    dx: Real,
}

impl ProfileSums {
    /// Adds the column at `s` now.
    pub fn add(&mut self, solver: &Solver, s: Real) {
        let dx = solver.numerics().dx;
        self.dx = dx;
        self.instants += 1;
        for c in column_at(solver, s) {
            let k = (c.eta / dx) as usize;
            if k >= self.sums.len() {
                self.sums.resize(k + 1, [0.0; 3]);
                self.samples.resize(k + 1, 0);
            }
            self.sums[k][0] += c.m;
            self.sums[k][1] += c.m * c.u_along;
            self.sums[k][2] += c.m * c.u_normal;
            self.samples[k] += 1;
        }
    }

    /// The profile: layers that held material, lowest first.
    pub fn layers(&self) -> Vec<Layer> {
        self.sums
            .iter()
            .zip(&self.samples)
            .enumerate()
            .filter(|(_, (s, _))| s[0] > 0.0)
            .map(|(k, (s, n))| Layer {
                eta: (k as Real + 0.5) * self.dx,
                u_along: s[1] / s[0],
                u_normal: s[2] / s[0],
                samples: *n,
            })
            .collect()
    }
}

/// The instantaneous profile at `s`.
pub fn profile_at(solver: &Solver, s: Real) -> Vec<Layer> {
    let mut sums = ProfileSums::default();
    sums.add(solver, s);
    sums.layers()
}

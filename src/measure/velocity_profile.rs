//! Velocity profiles normal to the bed at a station (the paper's Fig. 6: a near-rest layer, a
//! sheared layer and a plug).
//!
//! The column at the station (see [`super::column`]), every particle in it, splashes too, is
//! cut into layers one particle spacing Δx thick, from the bed up; each layer's velocity is the
//! mass-weighted mean of its particles'. A window profile averages every output time in the window, layer by layer,
//! weighting each instant by the mass it had in the layer.
//!
//! Each layer also says how full it is: its mean mass per instant over ρ₀ times its area
//! (the strip's width along x by Δx/cos θ vertically). Σ fill · Δx is the flow's depth at rest
//! density, the depth of a continuous layer holding the same mass; it resolves depths finer
//! than a spacing, where the highest layer's top moves only by whole spacings.

use super::column::{Held, column_at};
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
    /// Mean mass in the layer per instant over ρ₀ times the layer's area: 1 for a layer
    /// full at rest density, less where it is broken or holds the free surface.
    pub fill: Real,
}

/// Sums of a profile: per layer, Σm, Σm u_along, Σm u_normal, samples.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ProfileSums {
    sums: Vec<[Real; 3]>,
    samples: Vec<u64>,
    /// Instants added.
    pub instants: u64,
    dx: Real,
    /// Mass of a full layer, ρ₀ · 2 half_width · Δx/cos θ (kg/m).
    full_mass: Real,
}

impl ProfileSums {
    /// Adds the column at `s`, `half_width` either side along x, now.
    pub fn add(&mut self, solver: &Solver, s: Real, half_width: Real) {
        let dx = solver.numerics().dx;
        let theta = solver.walls().profile().slope_at(s);
        self.dx = dx;
        self.full_mass = solver.eos().rho0 * 2.0 * half_width * dx / theta.cos();
        self.instants += 1;
        for c in column_at(solver, s, half_width, Held::All) {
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
                fill: s[0] / (self.instants as Real * self.full_mass),
            })
            .collect()
    }
}

/// Flow depth at rest density (m): Σ fill · Δx over `layers` of thickness `dx`.
pub fn rest_depth(layers: &[Layer], dx: Real) -> Real {
    layers.iter().map(|l| l.fill * dx).sum()
}

/// Depth-averaged velocity along the bed over `layers` (m/s): Σ fill u / Σ fill, the
/// mass-weighted mean; NaN without material.
pub fn mean_velocity(layers: &[Layer]) -> Real {
    let fill: Real = layers.iter().map(|l| l.fill).sum();
    layers.iter().map(|l| l.fill * l.u_along).sum::<Real>() / fill
}

/// The instantaneous profile at `s`, `half_width` either side along x.
pub fn profile_at(solver: &Solver, s: Real, half_width: Real) -> Vec<Layer> {
    let mut sums = ProfileSums::default();
    sums.add(solver, s, half_width);
    sums.layers()
}

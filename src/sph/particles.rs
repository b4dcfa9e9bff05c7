//! Particle state as a structure of arrays.

use serde::{Deserialize, Serialize};

use crate::math::{Real, Vec2};

/// The state the integrator advances: one entry per particle in each array.
///
/// The solver keeps the arrays sorted by neighbour cell; `id` follows each particle through
/// the reordering.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Particles {
    /// Position (x = chainage, z) (m).
    pub x: Vec<Vec2>,
    /// Velocity (m/s).
    pub u: Vec<Vec2>,
    /// Density ρ (kg/m³).
    pub rho: Vec<Real>,
    /// Mass per metre of width m (kg/m).
    pub m: Vec<Real>,
    /// Stable identifier, unique in a run.
    pub id: Vec<u32>,
    next_id: u32,
}

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Appends one particle.
    pub fn push(&mut self, x: Vec2, u: Vec2, rho: Real, m: Real) {
        let id = self.next_id;
        self.next_id += 1;
        self.x.push(x);
        self.u.push(u);
        self.rho.push(rho);
        self.m.push(m);
        self.id.push(id);
    }

    /// Reorders every array: entry k becomes old entry `order[k]`. `real` is a scratch array
    /// of reals the caller may use for other things between calls (its contents are lost).
    /// Two parallel passes, (x, ρ, id) then (u, m): one per array would be five regions, each
    /// paying the workers' fork and join; one for all would need a second buffer of vectors.
    pub fn permute(&mut self, order: &[u32], scratch: &mut PermuteScratch, real: &mut Vec<Real>) {
        use rayon::prelude::*;
        let n = order.len();
        scratch.v2.resize(n, Vec2::zeros());
        scratch.index.resize(n, 0);
        real.resize(n, 0.0);
        let (x, rho, id) = (&self.x, &self.rho, &self.id);
        scratch
            .v2
            .par_iter_mut()
            .with_min_len(PERMUTE_CHUNK)
            .zip(real.par_iter_mut())
            .zip(scratch.index.par_iter_mut())
            .zip(order.par_iter())
            .for_each(|(((xk, rk), ik), &from)| {
                let from = from as usize;
                (*xk, *rk, *ik) = (x[from], rho[from], id[from]);
            });
        std::mem::swap(&mut self.x, &mut scratch.v2);
        std::mem::swap(&mut self.rho, real);
        std::mem::swap(&mut self.id, &mut scratch.index);
        let (u, m) = (&self.u, &self.m);
        scratch
            .v2
            .par_iter_mut()
            .with_min_len(PERMUTE_CHUNK)
            .zip(real.par_iter_mut())
            .zip(order.par_iter())
            .for_each(|((uk, mk), &from)| {
                let from = from as usize;
                (*uk, *mk) = (u[from], m[from]);
            });
        std::mem::swap(&mut self.u, &mut scratch.v2);
        std::mem::swap(&mut self.m, real);
    }

    /// Keeps the particles for which `keep[k]` is true, in order.
    pub fn retain(&mut self, keep: &[bool]) {
        retain(&mut self.x, keep);
        retain(&mut self.u, keep);
        retain(&mut self.rho, keep);
        retain(&mut self.m, keep);
        retain(&mut self.id, keep);
    }

    /// Total mass per metre of width (kg/m), summed in array order.
    pub fn total_mass(&self) -> Real {
        self.m.iter().sum()
    }

    /// Gives back capacity beyond the particles held: a cloud filled by pushes (the release
    /// blocks) holds up to twice what it needs.
    pub fn shrink_to_fit(&mut self) {
        self.x.shrink_to_fit();
        self.u.shrink_to_fit();
        self.rho.shrink_to_fit();
        self.m.shrink_to_fit();
        self.id.shrink_to_fit();
    }

    /// Whether the arrays make one cloud: one entry per particle in each, and every id below
    /// the next one to be given (a state read back from a file is checked so).
    pub fn is_consistent(&self) -> bool {
        let n = self.x.len();
        [self.u.len(), self.rho.len(), self.m.len(), self.id.len()]
            .iter()
            .all(|&k| k == n)
            && self.id.iter().all(|&id| id < self.next_id)
    }

    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        self.x.capacity() * 16
            + self.u.capacity() * 16
            + self.rho.capacity() * 8
            + self.m.capacity() * 8
            + self.id.capacity() * 4
    }
}

/// Reusable buffers for [`Particles::permute`], so that the step loop does not allocate (the
/// reals' buffer is the caller's).
#[derive(Debug, Default)]
pub struct PermuteScratch {
    v2: Vec<Vec2>,
    index: Vec<u32>,
}

impl PermuteScratch {
    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        self.v2.capacity() * 16 + self.index.capacity() * 4
    }
}

/// Fewest particles a parallel task of [`Particles::permute`] takes.
const PERMUTE_CHUNK: usize = 256;

/// Keeps `v[k]` where `keep[k]`.
pub fn retain<T>(v: &mut Vec<T>, keep: &[bool]) {
    let mut k = 0;
    v.retain(|_| {
        let r = keep[k];
        k += 1;
        r
    });
}

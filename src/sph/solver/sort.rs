//! Stage 1, [`Stage::Neighbours`](super::Stage::Neighbours): the counting sort by cell.

use rayon::prelude::*;

use super::{MIN_CHUNK, Solver};

impl Solver {
    /// The cell list, the particles reordered by cell, and each particle's neighbours marked;
    /// an elastic–plastic material's stress state and diffusion weight are reordered with them (a
    /// particle the inlet placed since the last sort starts unstressed and not flowing).
    pub(super) fn sort(&mut self) {
        let support = self.kernel.support();
        let order = self.cells.build(&self.particles.x, support);
        self.particles
            .permute(order, &mut self.scratch, &mut self.scratch_real);
        if self.plastic.is_some() {
            reorder(
                &mut self.deviatoric,
                &mut self.deviatoric_rate,
                order,
                [0.0; 2],
            );
        }
        if !self.flowing.is_empty() {
            reorder(&mut self.flowing, &mut self.flowing_next, order, 0.0);
        }
        self.cells
            .list_neighbours(&self.particles.x, support * support);
    }
}

/// Puts `state` in the particles' new `order`, through `buffer` (whose contents are lost); a
/// particle the inlet placed since the last sort, past `state`'s end, starts at `fresh`.
fn reorder<T: Copy + Send + Sync>(
    state: &mut Vec<T>,
    buffer: &mut Vec<T>,
    order: &[u32],
    fresh: T,
) {
    let n = order.len();
    state.resize(n, fresh);
    buffer.resize(n, fresh);
    let from = &*state;
    buffer
        .par_iter_mut()
        .with_min_len(MIN_CHUNK)
        .zip(order.par_iter())
        .for_each(|(s, &k)| *s = from[k as usize]);
    std::mem::swap(state, buffer);
}

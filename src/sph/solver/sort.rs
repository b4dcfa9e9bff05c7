//! Stage 1, [`Stage::Neighbours`](super::Stage::Neighbours): the counting sort by cell.

use rayon::prelude::*;

use super::{MIN_CHUNK, Solver};

impl Solver {
    /// The cell list, the particles reordered by cell, and each particle's neighbours marked;
    /// an elastic–plastic material's stress state is reordered with them (a particle the inlet
    /// placed since the last sort starts unstressed).
    pub(super) fn sort(&mut self) {
        let support = self.kernel.support();
        let order = self.cells.build(&self.particles.x, support);
        self.particles
            .permute(order, &mut self.scratch, &mut self.scratch_real);
        if self.plastic.is_some() {
            let n = order.len();
            self.deviatoric.resize(n, [0.0; 2]);
            self.deviatoric_rate.resize(n, [0.0; 2]);
            let from = &self.deviatoric;
            self.deviatoric_rate
                .par_iter_mut()
                .with_min_len(MIN_CHUNK)
                .zip(order.par_iter())
                .for_each(|(s, &k)| *s = from[k as usize]);
            std::mem::swap(&mut self.deviatoric, &mut self.deviatoric_rate);
        }
        self.cells
            .list_neighbours(&self.particles.x, support * support);
    }
}

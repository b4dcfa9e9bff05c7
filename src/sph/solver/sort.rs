//! Stage 1, [`Stage::Neighbours`](super::Stage::Neighbours): the counting sort by cell.

use super::Solver;

impl Solver {
    /// The cell list, the particles reordered by cell, and each particle's neighbours marked.
    pub(super) fn sort(&mut self) {
        let support = self.kernel.support();
        let order = self.cells.build(&self.particles.x, support);
        self.particles
            .permute(order, &mut self.scratch, &mut self.scratch_real);
        self.cells
            .list_neighbours(&self.particles.x, support * support);
    }
}

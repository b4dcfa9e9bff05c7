//! Cell-linked neighbour search.
//!
//! Cells are squares of side equal to the search radius (the kernel support 2h), so every
//! neighbour of a particle lies in the 3 × 3 block of cells around it. The terrain of a real
//! path is kilometres long and a few hundred metres high, so a dense grid over the bounding box
//! would be mostly empty; instead cells are stored column by column: a counting sort by column
//! (dense over the columns, O(N + columns)), then a stable insertion sort by row inside each
//! column (O(N) in practice, because the particles are kept in the previous step's order and
//! move less than a cell per step). The sort, and the listing of occupied cells, are cut into
//! shares of whole columns, one per thread, each writing its own part of the arrays, so that
//! no stage of the build runs on one thread alone. Only occupied cells exist. Each occupied cell stores, for
//! the columns to its left, itself and to its right, the contiguous range of particles in rows
//! r − 1 … r + 1, found by binary search among the occupied cells of that column.
//!
//! The solver permutes its particle arrays into the sorted order, so a cell's particles, and
//! the three rows of neighbours, are contiguous in memory.
//!
//! Once per step, [`CellList::list_neighbours`] marks which candidates of those three ranges
//! are neighbours, one bit each, without a branch; the passes then visit the marked ones
//! only ([`CellList::for_each_listed`]). (Marking inside the first pass, just before its
//! visit, was measured slower on one thread and on two: 2.75 M against 2.82 M
//! particle-steps/s on the flowing dam break.) In a flow, whether the next candidate lies within 2h
//! is a coin toss that the processor's branch predictor loses two passes out of two (on the
//! initial lattice it is the same pattern for every particle and is learnt): measured, the
//! passes ran 2.5 × slower in a flowing dam break than on its lattice with the same
//! candidates. [`CellList::for_each_neighbour`] keeps the filtering gather.

use crate::math::{Real, Vec2};

/// The neighbour structure for one particle configuration.
#[derive(Debug, Default, Clone)]
pub struct CellList {
    /// Side of a cell (m): the search radius, enlarged by 1e-9 relative so that rounding in
    /// the cell index can never separate two points closer than the radius by two cells.
    cell: Real,
    origin: Vec2,
    columns: usize,
    /// Sort permutation: `order[k]` is the index (before sorting) of the k-th sorted particle.
    order: Vec<u32>,
    keys: Vec<(u32, u32)>,
    /// (column, row, input index) of each particle, sorted by column, then row.
    keys_sorted: Vec<[u32; 3]>,
    column_count: Vec<u32>,
    cursor: Vec<u32>,
    /// First occupied cell of each column (length columns + 1).
    column_cells: Vec<u32>,
    /// Row of each occupied cell.
    cell_row: Vec<u32>,
    /// Column of each occupied cell.
    cell_column: Vec<u32>,
    /// First sorted particle of each occupied cell (length cells + 1).
    cell_start: Vec<u32>,
    /// For each occupied cell, the particle ranges [start, end) of its 3 × 3 neighbourhood,
    /// one per column (left, own, right).
    cell_ranges: Vec<[(u32, u32); 3]>,
    /// Occupied cell of each sorted particle.
    particle_cell: Vec<u32>,
    /// A periodic strip: (x₀, L), positions in [x₀, x₀ + L) and x wrapping around.
    period: Option<(Real, Real)>,
    /// For each occupied cell, the x shift to add to the particles of each of its three
    /// neighbour ranges (±L across the period, else 0); empty without a period.
    cell_shift: Vec<[Real; 3]>,
    /// For each sorted particle and each of its three ranges (a, b), bit k set when particle
    /// a + k is a neighbour ([`CellList::list_neighbours`]); a range longer than
    /// [`LISTED_RANGE`] is not marked and is filtered instead.
    listed: Vec<[u32; 3]>,
    /// The squared radius of the last [`CellList::list_neighbours`] (m²).
    listed_radius2: Real,
    /// Each share's histogram of the keys' columns (shares × columns).
    share_count: Vec<u32>,
    /// (first column, first sorted particle) of each share, then (columns, n).
    share_bounds: Vec<(usize, usize)>,
}

/// Most shares the build is cut into (one per thread).
const MAX_SHARES: usize = 64;

/// Longest candidate range whose neighbours are marked as bits (one `u32`); about 17
/// candidates in a lattice's range at 2h = 2.4 Δx, so only a strongly compressed or
/// tightly packed cell falls back to filtering.
pub const LISTED_RANGE: usize = 32;

/// Fewest particles (or cells) a parallel task takes.
const CHUNK: usize = 256;

impl CellList {
    /// Makes x periodic with period `length` from `x0` (positions must lie in
    /// [x0, x0 + length), and `length` be at least three search radii).
    pub fn set_periodic(&mut self, x0: Real, length: Real) {
        self.period = Some((x0, length));
    }

    /// The x shift (m) to add to the particles of range `slot` of occupied cell `cell`.
    #[inline(always)]
    fn shift(&self, cell: usize, slot: usize) -> Real {
        shift_of(&self.cell_shift, cell, slot)
    }

    /// The three contiguous ranges of sorted particle indices that hold every neighbour of
    /// sorted particle `i` (and some particles farther than the radius, to be filtered).
    #[inline]
    pub fn neighbour_ranges(&self, i: usize) -> &[(u32, u32); 3] {
        &self.cell_ranges[self.particle_cell[i] as usize]
    }

    /// Calls `f(j, xᵢ − xⱼ, |xᵢ − xⱼ|²)` for every sorted particle j ≠ i closer to sorted
    /// particle i than `radius2`'s square root, in a fixed order (the gather every pass uses).
    #[inline(always)]
    pub fn for_each_neighbour(
        &self,
        i: usize,
        x: &[Vec2],
        radius2: Real,
        mut f: impl FnMut(usize, Vec2, Real),
    ) {
        let xi = x[i];
        let cell = self.particle_cell[i] as usize;
        for (slot, &(a, b)) in self.neighbour_ranges(i).iter().enumerate() {
            let a = a as usize;
            // xᵢ − (xⱼ + shift): a periodic image across the strip's ends.
            let xi = Vec2::new(xi.x - self.shift(cell, slot), xi.y);
            filter_range(x, a, b as usize, i, xi, radius2, &mut f);
        }
    }

    /// Marks, for every sorted particle i, the candidates j ≠ i of its three ranges closer than
    /// `radius2`'s root (the same test as [`CellList::for_each_neighbour`]), for
    /// [`CellList::for_each_listed`]. Valid until the positions change.
    pub fn list_neighbours(&mut self, x: &[Vec2], radius2: Real) {
        use rayon::prelude::*;
        self.listed_radius2 = radius2;
        // Out of the structure while it is shared by the workers.
        let mut marks = std::mem::take(&mut self.listed);
        marks.resize(x.len(), [0; 3]);
        let cells = &*self;
        marks
            .par_iter_mut()
            .with_min_len(CHUNK)
            .enumerate()
            .for_each(|(i, m)| *m = cells.marks_of(i, x));
        self.listed = marks;
    }

    /// The marks of sorted particle i: in each of its three ranges (a, b), bit k set when
    /// particle a + k (≠ i) is closer than the root of `listed_radius2`; a range longer than [`LISTED_RANGE`] gets no marks (it is
    /// filtered when visited).
    #[inline(always)]
    fn marks_of(&self, i: usize, x: &[Vec2]) -> [u32; 3] {
        let radius2 = self.listed_radius2;
        let cell = self.particle_cell[i] as usize;
        let mut marks = [0u32; 3];
        for (slot, &(a, b)) in self.cell_ranges[cell].iter().enumerate() {
            let (a, b) = (a as usize, b as usize);
            let mut bits = 0u32;
            if b - a <= LISTED_RANGE {
                let (xi, zi) = (x[i].x - self.shift(cell, slot), x[i].y);
                // Four candidates at a time, so that the compiler can pair them.
                let chunks = x[a..b].chunks_exact(4);
                let rest = chunks.remainder();
                for (c, q) in chunks.enumerate() {
                    let d2: [Real; 4] = std::array::from_fn(|l| {
                        let (dx, dz) = (xi - q[l].x, zi - q[l].y);
                        dx * dx + dz * dz
                    });
                    let m = u32::from(d2[0] < radius2)
                        | u32::from(d2[1] < radius2) << 1
                        | u32::from(d2[2] < radius2) << 2
                        | u32::from(d2[3] < radius2) << 3;
                    bits |= m << (4 * c);
                }
                let base = (b - a) - rest.len();
                for (k, xj) in rest.iter().enumerate() {
                    let (dx, dz) = (xi - xj.x, zi - xj.y);
                    bits |= u32::from(dx * dx + dz * dz < radius2) << (base + k);
                }
                if (a..b).contains(&i) {
                    bits &= !(1 << (i - a));
                }
            }
            marks[slot] = bits;
        }
        marks
    }

    /// Calls `f(j, xᵢ − xⱼ, |xᵢ − xⱼ|²)` for every neighbour j of sorted particle i that the last
    /// [`CellList::list_neighbours`] marked (ranges too long to mark are filtered here), in
    /// the same order as [`CellList::for_each_neighbour`] with the same radius, so that every
    /// sum comes out bitwise the same.
    #[inline(always)]
    pub fn for_each_listed(&self, i: usize, x: &[Vec2], mut f: impl FnMut(usize, Vec2, Real)) {
        let xi = x[i];
        let cell = self.particle_cell[i] as usize;
        let marks = &self.listed[i];
        for (slot, &(a, b)) in self.neighbour_ranges(i).iter().enumerate() {
            let a = a as usize;
            let xi = Vec2::new(xi.x - self.shift(cell, slot), xi.y);
            if b as usize - a <= LISTED_RANGE {
                let mut bits = marks[slot];
                while bits != 0 {
                    let j = a + bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    let r = xi - x[j];
                    f(j, r, r.norm_squared());
                }
            } else {
                filter_range(x, a, b as usize, i, xi, self.listed_radius2, &mut f);
            }
        }
    }

    /// Number of occupied cells.
    pub fn occupied_cells(&self) -> usize {
        self.cell_row.len()
    }

    /// Heap bytes held by the structure.
    pub fn heap_bytes(&self) -> usize {
        self.order.capacity() * 4
            + self.keys.capacity() * 8
            + self.keys_sorted.capacity() * 12
            + (self.column_count.capacity() + self.column_cells.capacity()) * 4
            + (self.cell_row.capacity() + self.cell_column.capacity()) * 4
            + self.cell_start.capacity() * 4
            + self.cell_ranges.capacity() * 24
            + self.particle_cell.capacity() * 4
            + self.cell_shift.capacity() * 24
            + self.listed.capacity() * 12
            + self.share_count.capacity() * 4
            + self.share_bounds.capacity() * 16
    }
}

/// Resizes `v` to `n` entries; when it must grow, to an eighth more than `n` rather than
/// `Vec::resize`'s doubling, so that arrays sized by the occupied cells, a count that creeps up
/// as a flow spreads, do not hold twice what they need.
fn resize_snug<T: Clone>(v: &mut Vec<T>, n: usize, fill: T) {
    if n > v.capacity() {
        v.reserve_exact(n + n / 8 - v.len());
    }
    v.resize(n, fill);
}

/// The x shift (m) of range `slot` of occupied cell `cell`: 0 without a period (no shifts kept).
#[inline(always)]
fn shift_of(cell_shift: &[[Real; 3]], cell: usize, slot: usize) -> Real {
    cell_shift.get(cell).map_or(0.0, |s| s[slot])
}

/// The filtering gather over the candidates a..b of sorted particle i at (shifted) `xi`:
/// `f(j, xᵢ − xⱼ, r²)` for each j ≠ i with r² < `radius2`.
#[inline(always)]
fn filter_range(
    x: &[Vec2],
    a: usize,
    b: usize,
    i: usize,
    xi: Vec2,
    radius2: Real,
    f: &mut impl FnMut(usize, Vec2, Real),
) {
    for (k, xj) in x[a..b].iter().enumerate() {
        let r = xi - xj;
        let r2 = r.norm_squared();
        if r2 < radius2 && a + k != i {
            f(a + k, r, r2);
        }
    }
}

mod build;
mod oracle;

pub use oracle::{
    pairs_brute_force, pairs_brute_force_periodic, pairs_cell_list, pairs_cell_list_periodic,
};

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

/// Sorts the shares bounded by `bounds` (a window of [`CellList`]'s `share_bounds`) side by
/// side: each places the keys of its columns, in input order, at its columns' cursors in
/// `sorted`, sorts each of its columns by row (stable insertion sort, O(n) when the input is
/// the previous step's order) and counts the occupied cells of each of its columns into
/// `cells_in_column`. The slices are the window's parts of the whole arrays: `sorted` from the
/// window's first particle, `cursor` and `cells_in_column` from its first column.
fn sort_shares(
    bounds: &[(usize, usize)],
    keys: &[(u32, u32)],
    sorted: &mut [[u32; 3]],
    cursor: &mut [u32],
    cells_in_column: &mut [u32],
) {
    let ((c0, p0), (c1, _)) = (bounds[0], bounds[bounds.len() - 1]);
    if bounds.len() > 2 {
        let mid = bounds.len() / 2;
        let (cm, pm) = bounds[mid];
        let (sorted_a, sorted_b) = sorted.split_at_mut(pm - p0);
        let (cursor_a, cursor_b) = cursor.split_at_mut(cm - c0);
        let (cells_a, cells_b) = cells_in_column.split_at_mut(cm - c0);
        rayon::join(
            || sort_shares(&bounds[..=mid], keys, sorted_a, cursor_a, cells_a),
            || sort_shares(&bounds[mid..], keys, sorted_b, cursor_b, cells_b),
        );
        return;
    }
    let (lo, hi) = (c0 as u32, c1 as u32);
    for (i, &(c, r)) in keys.iter().enumerate() {
        if (lo..hi).contains(&c) {
            let slot = &mut cursor[(c - lo) as usize];
            sorted[*slot as usize - p0] = [c, r, i as u32];
            *slot += 1;
        }
    }
    for column in sorted.chunk_by_mut(|a, b| a[0] == b[0]) {
        for k in 1..column.len() {
            let key = column[k];
            let mut j = k;
            while j > 0 && column[j - 1][1] > key[1] {
                column[j] = column[j - 1];
                j -= 1;
            }
            column[j] = key;
        }
        let cells = 1 + column.windows(2).filter(|w| w[0][1] != w[1][1]).count();
        cells_in_column[(column[0][0] - lo) as usize] = cells as u32;
    }
}

/// The occupied cells' arrays and each sorted particle's cell and input index, for one window
/// of shares (the cell slices from the window's first cell, the particle slices from its first
/// particle).
struct CellsOut<'a> {
    row: &'a mut [u32],
    column: &'a mut [u32],
    start: &'a mut [u32],
    particle_cell: &'a mut [u32],
    order: &'a mut [u32],
}

/// Fills [`CellsOut`] for the shares bounded by `bounds`, side by side, from the sorted keys
/// and the first occupied cell of each column (`column_cells`, whole).
fn fill_cells(
    bounds: &[(usize, usize)],
    column_cells: &[u32],
    sorted: &[[u32; 3]],
    out: CellsOut<'_>,
) {
    let ((c0, p0), (_, p1)) = (bounds[0], bounds[bounds.len() - 1]);
    let first_cell = column_cells[c0] as usize;
    if bounds.len() > 2 {
        let mid = bounds.len() / 2;
        let (cm, pm) = bounds[mid];
        let cell_split = column_cells[cm] as usize - first_cell;
        let (row_a, row_b) = out.row.split_at_mut(cell_split);
        let (column_a, column_b) = out.column.split_at_mut(cell_split);
        let (start_a, start_b) = out.start.split_at_mut(cell_split);
        let (pc_a, pc_b) = out.particle_cell.split_at_mut(pm - p0);
        let (order_a, order_b) = out.order.split_at_mut(pm - p0);
        rayon::join(
            || {
                let out = CellsOut {
                    row: row_a,
                    column: column_a,
                    start: start_a,
                    particle_cell: pc_a,
                    order: order_a,
                };
                fill_cells(&bounds[..=mid], column_cells, sorted, out)
            },
            || {
                let out = CellsOut {
                    row: row_b,
                    column: column_b,
                    start: start_b,
                    particle_cell: pc_b,
                    order: order_b,
                };
                fill_cells(&bounds[mid..], column_cells, sorted, out)
            },
        );
        return;
    }
    // Cells started so far in this share; a share begins with a column, hence with a cell.
    let mut cells = 0;
    for (k, &[c, r, i]) in (p0..p1).zip(&sorted[p0..p1]) {
        if k == p0 || sorted[k - 1][..2] != [c, r] {
            out.row[cells] = r;
            out.column[cells] = c;
            out.start[cells] = k as u32;
            cells += 1;
        }
        out.particle_cell[k - p0] = (first_cell + cells - 1) as u32;
        out.order[k - p0] = i;
    }
}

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

    /// Sorts `positions` into cells of side `radius`. Returns the permutation to apply to every
    /// particle array (`sorted[k] = unsorted[order[k]]`); after the caller has applied it,
    /// [`CellList::neighbour_ranges`] is valid for the sorted positions.
    pub fn build(&mut self, positions: &[Vec2], radius: Real) -> &[u32] {
        use rayon::prelude::*;
        let n = positions.len();
        self.cell = radius * (1.0 + 1e-9);
        let (mut lo, mut hi) = positions
            .par_iter()
            .with_min_len(CHUNK)
            .fold(
                || {
                    (
                        Vec2::repeat(Real::INFINITY),
                        Vec2::repeat(Real::NEG_INFINITY),
                    )
                },
                |(lo, hi), p| (lo.inf(p), hi.sup(p)),
            )
            .reduce(
                || {
                    (
                        Vec2::repeat(Real::INFINITY),
                        Vec2::repeat(Real::NEG_INFINITY),
                    )
                },
                |(a, b), (c, d)| (a.inf(&c), b.sup(&d)),
            );
        if n == 0 {
            lo = Vec2::zeros();
            hi = Vec2::zeros();
        }
        let inv = 1.0 / self.cell;
        // Columns: cells of side `cell`, or across a period, `columns` equal cells no narrower.
        let inv_x = match self.period {
            Some((x0, length)) => {
                lo.x = x0;
                self.columns = ((length * inv) as usize).max(1);
                self.columns as Real / length
            }
            None => {
                self.columns = (((hi.x - lo.x) * inv) as usize) + 1;
                inv
            }
        };
        self.origin = lo;
        let last_column = (self.columns - 1) as u32;
        // Keys: (column, row) of each particle, in input order.
        self.keys.clear();
        self.keys
            .par_extend(positions.par_iter().with_min_len(CHUNK).map(|p| {
                let c = (((p.x - lo.x) * inv_x) as u32).min(last_column);
                let r = ((p.y - lo.y) * inv) as u32;
                (c, r)
            }));
        // Counting sort by column (stable), then by row within each column, and the occupied
        // cells, in shares of whole columns, one share a thread (`sort_shares`, `fill_cells`).
        let shares = rayon::current_num_threads().clamp(1, MAX_SHARES);
        let columns = self.columns;
        // Per-share histograms of the keys' columns, the shares' keys in parallel.
        let per_share = n.div_ceil(shares).max(1);
        self.share_count.clear();
        self.share_count.resize(shares * columns, 0);
        self.share_count
            .par_chunks_mut(columns)
            .zip(self.keys.par_chunks(per_share))
            .for_each(|(count, keys)| {
                for &(c, _) in keys {
                    count[c as usize] += 1;
                }
            });
        self.column_count.clear();
        self.column_count.resize(columns + 1, 0);
        for c in 0..columns {
            let in_column: u32 = (0..shares).map(|b| self.share_count[b * columns + c]).sum();
            self.column_count[c + 1] = self.column_count[c] + in_column;
        }
        // Share boundaries: whole columns, about n/shares particles each.
        self.share_bounds.clear();
        self.share_bounds.push((0, 0));
        let mut c = 0;
        for t in 1..shares {
            let target = (t * n / shares) as u32;
            while c < columns && self.column_count[c] < target {
                c += 1;
            }
            self.share_bounds.push((c, self.column_count[c] as usize));
        }
        self.share_bounds.push((columns, n));
        // Every entry of the arrays below is written before it is read, so they are only
        // resized, never cleared: a clear and refill of n entries is a serial stretch long
        // enough (≈ 10 µs at 20 000 particles) for an idle worker to fall asleep, and waking
        // it costs the next parallel region tens of µs.
        self.keys_sorted.resize(n, [0; 3]);
        self.cursor.clear();
        self.cursor.extend_from_slice(&self.column_count[..columns]);
        self.column_cells.clear();
        self.column_cells.resize(columns + 1, 0);
        sort_shares(
            &self.share_bounds,
            &self.keys,
            &mut self.keys_sorted,
            &mut self.cursor,
            &mut self.column_cells[1..],
        );
        for c in 0..columns {
            self.column_cells[c + 1] += self.column_cells[c];
        }
        let cells = self.column_cells[columns] as usize;
        resize_snug(&mut self.cell_row, cells, 0);
        resize_snug(&mut self.cell_column, cells, 0);
        resize_snug(&mut self.cell_start, cells + 1, 0);
        self.cell_start[cells] = n as u32;
        self.particle_cell.resize(n, 0);
        self.order.resize(n, 0);
        fill_cells(
            &self.share_bounds,
            &self.column_cells,
            &self.keys_sorted,
            CellsOut {
                row: &mut self.cell_row,
                column: &mut self.cell_column,
                start: &mut self.cell_start[..cells],
                particle_cell: &mut self.particle_cell,
                order: &mut self.order,
            },
        );
        // Neighbourhood ranges of each occupied cell, the cells in parallel.
        self.cell_ranges.clear();
        resize_snug(&mut self.cell_ranges, cells, [(0, 0); 3]);
        self.cell_shift.clear();
        let columns = self.columns as i64;
        let (period, column_cells, cell_row, cell_column, cell_start) = (
            self.period,
            &self.column_cells,
            &self.cell_row,
            &self.cell_column,
            &self.cell_start,
        );
        // Across the period the neighbour column's particles are seen shifted by ∓L; fewer than
        // three columns would meet one column twice, so then only the own column counts.
        let wrap = |c: i64, dc: i64| -> Option<(i64, Real)> {
            let cc = c + dc;
            match period {
                Some(_) if columns < 3 && dc != 0 => None,
                Some((_, length)) if cc < 0 => Some((cc + columns, -length)),
                Some((_, length)) if cc >= columns => Some((cc - columns, length)),
                _ => Some((cc, 0.0)),
            }
        };
        self.cell_ranges
            .par_iter_mut()
            .with_min_len(CHUNK)
            .enumerate()
            .for_each(|(k, ranges)| {
                let (c, row) = (cell_column[k] as i64, cell_row[k]);
                for (slot, dc) in [-1i64, 0, 1].into_iter().enumerate() {
                    let Some((cc, _)) = wrap(c, dc) else {
                        continue;
                    };
                    if cc < 0 || cc >= columns {
                        continue;
                    }
                    let (a, b) = (
                        column_cells[cc as usize] as usize,
                        column_cells[cc as usize + 1] as usize,
                    );
                    let rows = &cell_row[a..b];
                    let first = a + rows.partition_point(|&r| r + 1 < row);
                    let last = a + rows.partition_point(|&r| r <= row + 1);
                    ranges[slot] = (cell_start[first], cell_start[last]);
                }
            });
        // The shifts exist only across a period (24 bytes a cell saved otherwise).
        if period.is_some() {
            self.cell_shift.resize(cells, [0.0; 3]);
            self.cell_shift
                .par_iter_mut()
                .with_min_len(CHUNK)
                .enumerate()
                .for_each(|(k, shift)| {
                    let c = cell_column[k] as i64;
                    for (slot, dc) in [-1i64, 0, 1].into_iter().enumerate() {
                        shift[slot] = wrap(c, dc).map_or(0.0, |(_, s)| s);
                    }
                });
        }
        &self.order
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

/// Every unordered pair (i < j) closer than `radius`, by brute force: the test oracle.
pub fn pairs_brute_force(positions: &[Vec2], radius: Real) -> Vec<(usize, usize)> {
    let r2 = radius * radius;
    let mut out = Vec::new();
    for i in 0..positions.len() {
        for j in i + 1..positions.len() {
            if (positions[i] - positions[j]).norm_squared() < r2 {
                out.push((i, j));
            }
        }
    }
    out
}

/// Every unordered pair (i < j, indices of the *unsorted* input) closer than `radius`, found
/// with the cell list.
pub fn pairs_cell_list(positions: &[Vec2], radius: Real) -> Vec<(usize, usize)> {
    let mut cells = CellList::default();
    let order = cells.build(positions, radius).to_vec();
    let sorted: Vec<Vec2> = order.iter().map(|&k| positions[k as usize]).collect();
    let r2 = radius * radius;
    let mut out = Vec::new();
    for i in 0..sorted.len() {
        for &(a, b) in cells.neighbour_ranges(i) {
            for j in a as usize..b as usize {
                if j != i && (sorted[i] - sorted[j]).norm_squared() < r2 {
                    let (p, q) = (order[i] as usize, order[j] as usize);
                    if p < q {
                        out.push((p, q));
                    }
                }
            }
        }
    }
    out.sort_unstable();
    out
}

/// Every unordered pair (i < j) closer than `radius` in a strip periodic in x from `x0` with
/// period `length`, by brute force over the minimum image: the periodic test oracle.
pub fn pairs_brute_force_periodic(
    positions: &[Vec2],
    radius: Real,
    length: Real,
) -> Vec<(usize, usize)> {
    let r2 = radius * radius;
    let mut out = Vec::new();
    for i in 0..positions.len() {
        for j in i + 1..positions.len() {
            let mut d = positions[i] - positions[j];
            d.x -= length * (d.x / length).round();
            if d.norm_squared() < r2 {
                out.push((i, j));
            }
        }
    }
    out
}

/// Every unordered pair closer than `radius` in the periodic strip, found with the cell
/// list's gather ([`CellList::for_each_neighbour`]).
pub fn pairs_cell_list_periodic(
    positions: &[Vec2],
    radius: Real,
    x0: Real,
    length: Real,
) -> Vec<(usize, usize)> {
    let mut cells = CellList::default();
    cells.set_periodic(x0, length);
    let order = cells.build(positions, radius).to_vec();
    let sorted: Vec<Vec2> = order.iter().map(|&k| positions[k as usize]).collect();
    let mut out = Vec::new();
    for i in 0..sorted.len() {
        cells.for_each_neighbour(i, &sorted, radius * radius, |j, _, _| {
            let (p, q) = (order[i] as usize, order[j] as usize);
            if p < q {
                out.push((p, q));
            }
        });
    }
    out.sort_unstable();
    out
}

//! The build of a [`CellList`], stage by stage: the bounding box, each particle's (column,
//! row) key, the columns' counts cut into shares of whole columns, the sort into occupied
//! cells, and each cell's three neighbour ranges.

use rayon::prelude::*;

use super::{CHUNK, CellList, MAX_SHARES, resize_snug};
use crate::math::{Real, Vec2};

impl CellList {
    /// Sorts `positions` into cells of side `radius`. Returns the permutation to apply to every
    /// particle array (`sorted[k] = unsorted[order[k]]`); after the caller has applied it,
    /// [`CellList::neighbour_ranges`] is valid for the sorted positions.
    pub fn build(&mut self, positions: &[Vec2], radius: Real) -> &[u32] {
        let n = positions.len();
        self.cell = radius * (1.0 + 1e-9);
        let (lo, hi) = bounding_box(positions);
        self.assign_keys(positions, lo, hi);
        self.cut_shares(n);
        let cells = self.sort_into_cells(n);
        self.link_neighbourhoods(cells);
        &self.order
    }

    /// The columns, the origin and each particle's (column, row) key, in input order.
    fn assign_keys(&mut self, positions: &[Vec2], mut lo: Vec2, hi: Vec2) {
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
    }

    /// Per-share histograms of the keys' columns, the columns' running counts, and the
    /// share boundaries: whole columns, about n/shares particles each, one share a thread.
    /// The counting sort by column (stable), then by row within each column, and the listing
    /// of occupied cells then run share by share ([`sort_shares`], [`fill_cells`]).
    fn cut_shares(&mut self, n: usize) {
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
    }

    /// Sorts the keys by column, then by row within each column, and lists the occupied
    /// cells ([`sort_shares`], [`fill_cells`]); returns the number of occupied cells.
    fn sort_into_cells(&mut self, n: usize) -> usize {
        let columns = self.columns;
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
        cells
    }

    /// Each occupied cell's three neighbour ranges and, across a period, their x shifts.
    fn link_neighbourhoods(&mut self, cells: usize) {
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
    }
}

/// The smallest box holding every position (a zero box when there are none).
fn bounding_box(positions: &[Vec2]) -> (Vec2, Vec2) {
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
    if positions.is_empty() {
        lo = Vec2::zeros();
        hi = Vec2::zeros();
    }
    (lo, hi)
}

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

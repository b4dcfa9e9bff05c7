//! The test oracles: every pair closer than the radius, by brute force (O(N²)) and through
//! the cell list, plain and periodic, so that tests can compare the two.

use super::CellList;
use crate::math::{Real, Vec2};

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

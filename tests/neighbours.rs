//! The cell list against the O(N²) oracle.

mod common;

use proptest::prelude::*;
use talus::math::{Vec2, vec2};
use talus::sph::neighbours::{pairs_brute_force, pairs_cell_list};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn equals_brute_force_on_random_clouds(
        points in prop::collection::vec((-3.0f64..3.0, -1.0f64..1.0), 1..400),
        radius in 0.05f64..0.8,
    ) {
        let pos: Vec<Vec2> = points.iter().map(|&(x, z)| vec2(x, z)).collect();
        prop_assert_eq!(pairs_cell_list(&pos, radius), pairs_brute_force(&pos, radius));
    }
}

#[test]
fn pairs_1e9_inside_the_radius_are_found_and_1e9_outside_are_not() {
    // Pairs placed at exactly radius ± 1e-9 in many directions and at many offsets within a
    // cell, so that they straddle cell boundaries every way.
    let radius = 0.25;
    let mut pos = Vec::new();
    let mut expected_inside = 0;
    for k in 0..40 {
        let angle = k as f64 * 0.157;
        let dir = vec2(angle.cos(), angle.sin());
        let base = vec2(10.0 * k as f64 + 0.013 * k as f64, 0.37 * k as f64);
        pos.push(base);
        pos.push(base + dir * (radius - 1e-9));
        expected_inside += 1;
        let base2 = base + vec2(3.0, 0.0);
        pos.push(base2);
        pos.push(base2 + dir * (radius + 1e-9));
    }
    let brute = pairs_brute_force(&pos, radius);
    assert_eq!(
        brute.len(),
        expected_inside,
        "the oracle itself sees radius − 1e-9 inside, + 1e-9 outside"
    );
    assert_eq!(pairs_cell_list(&pos, radius), brute);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// In a periodic strip the gather finds exactly the minimum-image pairs, across the ends
    /// too (a period of three to twelve radii).
    #[test]
    fn periodic_gather_equals_minimum_image_brute_force(
        points in prop::collection::vec((0.0f64..1.0, -1.0f64..1.0), 1..300),
        radius in 0.02f64..0.33,
    ) {
        let length = 1.0;
        let pos: Vec<Vec2> = points.iter().map(|&(x, z)| vec2(x * length, z)).collect();
        prop_assert_eq!(
            talus::sph::neighbours::pairs_cell_list_periodic(&pos, radius, 0.0, length),
            talus::sph::neighbours::pairs_brute_force_periodic(&pos, radius, length)
        );
    }
}

/// Every unordered pair (i < j, unsorted indices) the marked gather visits.
fn pairs_listed(positions: &[Vec2], radius: f64) -> Vec<(usize, usize)> {
    let mut cells = talus::sph::neighbours::CellList::default();
    let order = cells.build(positions, radius).to_vec();
    let sorted: Vec<Vec2> = order.iter().map(|&k| positions[k as usize]).collect();
    cells.list_neighbours(&sorted, radius * radius);
    let mut out = Vec::new();
    for i in 0..sorted.len() {
        cells.for_each_listed(i, &sorted, |j, _, _| {
            let (p, q) = (order[i] as usize, order[j] as usize);
            if p < q {
                out.push((p, q));
            }
        });
    }
    out.sort_unstable();
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The neighbours marked as bits, and the filtered ranges of more than LISTED_RANGE
    /// candidates (reached by the dense clouds at the larger radii), are the oracle's pairs.
    #[test]
    fn marked_gather_equals_brute_force_on_random_clouds(
        points in prop::collection::vec((-1.0f64..1.0, -0.3f64..0.3), 1..400),
        radius in 0.05f64..0.6,
    ) {
        let pos: Vec<Vec2> = points.iter().map(|&(x, z)| vec2(x, z)).collect();
        prop_assert_eq!(pairs_listed(&pos, radius), pairs_brute_force(&pos, radius));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// The build is cut into one share of whole columns per thread: with 1, 3 and 7 threads it
    /// gives the same order (a stable sort by column, then row) and the oracle's pairs, also
    /// when a share holds no particle (clouds narrower than the shares).
    #[test]
    fn the_build_is_the_same_in_any_number_of_shares(
        points in prop::collection::vec((-3.0f64..3.0, -1.0f64..1.0), 1..400),
        radius in 0.05f64..0.8,
    ) {
        let pos: Vec<Vec2> = points.iter().map(|&(x, z)| vec2(x, z)).collect();
        let built = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                let mut cells = talus::sph::neighbours::CellList::default();
                let order = cells.build(&pos, radius).to_vec();
                (order, pairs_cell_list(&pos, radius), pairs_listed(&pos, radius))
            })
        };
        let one = built(1);
        let brute = pairs_brute_force(&pos, radius);
        prop_assert_eq!(&one.1, &brute);
        prop_assert_eq!(&one.2, &brute);
        for threads in [3, 7] {
            prop_assert_eq!(&built(threads), &one);
        }
    }
}

#[test]
fn the_solver_holds_at_most_300_bytes_a_particle() {
    // The project's memory bound, on the bench's two cases at 10 000 particles, built and
    // after a few steps (the cell arrays are sized then). Before the release cloud was shrunk after its
    // pushes and the cell arrays grown snugly, the granular block held 294 B from the lattice
    // and 300.6 B flowing at 20 000 particles.
    for (case, toml) in [
        ("dam break", talus::bench::dam_break_scenario(10_000)),
        ("granular", talus::bench::granular_scenario(10_000)),
    ] {
        let mut scene = common::scene(&toml);
        let solver = &mut scene.solver;
        let n = solver.particles().len();
        assert_eq!(
            solver.particles().heap_bytes(),
            n * 52,
            "{case}: 52 B a particle"
        );
        solver.evaluate();
        for _ in 0..5 {
            solver.step(f64::INFINITY).expect("the bench case steps");
        }
        let per = solver.heap_bytes() as f64 / n as f64;
        assert!(per <= 300.0, "{case}: {per:.1} B a particle");
    }
}

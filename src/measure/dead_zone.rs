//! The dead zone upstream of a structure: near-rest material resting on the bed against it.
//!
//! Definition (stated in `dead_zones.csv`): the bed upstream of the structure's face is cut
//! into bins one particle spacing Δx long along s, and each bin is read from the material
//! particles (at least `MATERIAL_NEIGHBOURS` neighbours) over it:
//! - **dead** when it holds a near-rest particle (speed below the rest speed) within 1.5 Δx
//!   of the bed, i.e. in the first two particle layers;
//! - **covered** when it holds no material particle within 1.5 Δx of the bed at all, moving
//!   or not, but near-rest material above that: the bed layer of a pile at rest is
//!   disordered, about one particle per Δx along s, so a bin of a pile at rest can lack one;
//! - otherwise **open**: its near-bed material moves, or nothing at rest lies over it.
//!
//! The dead zone is the run of dead and covered bins starting at the face and going upstream
//! until the first open bin, ending on its last dead bin: it is connected to the structure
//! through material at rest on the bed. Its length L is measured along the bed; its height is
//! the largest height above the bed, normal to it, of near-rest material in it, plus half a
//! spacing.

use super::flow::MATERIAL_NEIGHBOURS;
use crate::math::Real;
use crate::sph::Solver;

/// The dead zone at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DeadZone {
    /// Length along the bed from the face upstream (m); 0 without a dead zone.
    pub length: Real,
    /// Chainage of its upstream end (m); the face's chainage without a dead zone.
    pub s_upstream: Real,
    /// Largest height of near-rest material in it, normal to the bed (m).
    pub height: Real,
    /// Near-rest mass in it (kg/m).
    pub mass: Real,
}

/// What the material over one bin of the bed says about the dead zone.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Bin {
    /// A near-rest material particle lies within 1.5 Δx of the bed.
    rest_at_bed: bool,
    /// A moving material particle lies within 1.5 Δx of the bed.
    moving_at_bed: bool,
    /// Top of the near-rest material, normal to the bed, plus half a spacing (m).
    top: Real,
    /// Near-rest mass over the bin, at any height (kg/m); positive when any lies over it.
    mass: Real,
}

impl Bin {
    fn is_dead(&self) -> bool {
        self.rest_at_bed
    }

    fn is_covered(&self) -> bool {
        !self.rest_at_bed && !self.moving_at_bed && self.mass > 0.0
    }
}

/// The number of bins, counted from the face, that the dead zone spans: dead and covered bins
/// up to the first open one, ending on the last dead bin.
fn zone_bins(bins: &[Bin]) -> usize {
    bins.iter()
        .take_while(|b| b.is_dead() || b.is_covered())
        .enumerate()
        .filter(|(_, b)| b.is_dead())
        .last()
        .map_or(0, |(k, _)| k + 1)
}

/// The dead zone against a face whose foot stands at chainage `s_face`, with material slower
/// than `rest_speed` (m/s) counted as near rest. Reads the solver only.
pub fn dead_zone(solver: &Solver, s_face: Real, rest_speed: Real) -> DeadZone {
    let p = solver.particles();
    let rates = solver.rates();
    let profile = solver.walls().profile();
    let dx = solver.numerics().dx;
    let (s0, _) = profile.s_range();
    let nbins = ((s_face - s0) / dx).floor().max(0.0) as usize;
    let none = DeadZone {
        s_upstream: s_face,
        ..DeadZone::default()
    };
    if nbins == 0 {
        return none;
    }
    // Bin 0 at the face, counting upstream.
    let mut bins = vec![Bin::default(); nbins];
    let v2 = rest_speed * rest_speed;
    for i in 0..p.len() {
        let x = p.x[i];
        if x.x >= s_face {
            continue;
        }
        if rates
            .get(i)
            .is_none_or(|r| r.neighbours < MATERIAL_NEIGHBOURS)
        {
            continue;
        }
        let k = ((s_face - x.x) / dx) as usize;
        if k >= nbins {
            continue;
        }
        let Some(z) = profile.z_at(x.x) else { continue };
        let eta = (x.y - z) * profile.slope_at(x.x).cos();
        let at_bed = eta < 1.5 * dx;
        let bin = &mut bins[k];
        if p.u[i].norm_squared() >= v2 {
            bin.moving_at_bed |= at_bed;
            continue;
        }
        bin.rest_at_bed |= at_bed;
        bin.top = bin.top.max(eta + 0.5 * dx);
        bin.mass += p.m[i];
    }
    let run = zone_bins(&bins);
    if run == 0 {
        return none;
    }
    let s_upstream = s_face - run as Real * dx;
    DeadZone {
        length: profile.ground_length_to(s_face) - profile.ground_length_to(s_upstream),
        s_upstream,
        height: bins[..run].iter().map(|b| b.top).fold(0.0, Real::max),
        mass: bins[..run].iter().map(|b| b.mass).sum(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEAD: Bin = Bin {
        rest_at_bed: true,
        moving_at_bed: false,
        top: 0.01,
        mass: 1.0,
    };
    /// A bin of a pile at rest whose bed layer has no particle in it.
    const COVERED: Bin = Bin {
        rest_at_bed: false,
        moving_at_bed: false,
        top: 0.02,
        mass: 0.5,
    };
    const BARE: Bin = Bin {
        rest_at_bed: false,
        moving_at_bed: false,
        top: 0.0,
        mass: 0.0,
    };
    /// Material at rest above a bed layer that slides.
    const SLIDING: Bin = Bin {
        rest_at_bed: false,
        moving_at_bed: true,
        top: 0.02,
        mass: 0.5,
    };

    #[test]
    fn a_bin_of_a_pile_at_rest_without_a_bed_particle_does_not_end_the_zone() {
        // The 20 mm weir's pile of the flume: one bin's bed particle sits in its neighbour.
        assert_eq!(zone_bins(&[DEAD, DEAD, COVERED, DEAD, DEAD, BARE, DEAD]), 5);
        assert_eq!(zone_bins(&[DEAD, COVERED, COVERED, DEAD]), 4);
    }

    #[test]
    fn the_zone_ends_where_the_bed_is_bare_or_slides_and_on_a_dead_bin() {
        assert_eq!(zone_bins(&[DEAD, DEAD, BARE, DEAD]), 2);
        assert_eq!(zone_bins(&[DEAD, SLIDING, DEAD, DEAD]), 1);
        // A pile's covered tail upstream of its last bed contact is not counted.
        assert_eq!(zone_bins(&[DEAD, DEAD, COVERED, COVERED, BARE]), 2);
        // The face's own bin may be the covered one.
        assert_eq!(zone_bins(&[COVERED, DEAD, DEAD]), 3);
        // Nothing at rest on the bed at the face: no dead zone, whatever lies upstream.
        assert_eq!(zone_bins(&[BARE, DEAD, DEAD]), 0);
        assert_eq!(zone_bins(&[SLIDING, DEAD]), 0);
        assert_eq!(zone_bins(&[]), 0);
    }
}

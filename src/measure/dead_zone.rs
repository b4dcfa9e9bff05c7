//! The dead zone upstream of a structure: near-rest material resting on the bed against it.
//!
//! Definition (stated in `dead_zones.csv`): the bed upstream of the structure's face is cut
//! into bins one particle spacing Δx long along s. A bin is dead when it holds a near-rest
//! material particle (speed below the rest speed, at least `MATERIAL_NEIGHBOURS` neighbours)
//! within 1.5 Δx of the bed, i.e. in the first two particle layers. The dead zone is the run of
//! dead bins starting at the face and going upstream without a gap: it is connected to the
//! structure through the bed. Its length L is measured along the bed; its height is the
//! largest height above the bed, normal to it, of near-rest material in it, plus half a
//! spacing.

use super::flow::MATERIAL_NEIGHBOURS;
use crate::math::Real;
use crate::sph::Solver;

/// The dead zone at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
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

/// The dead zone against a face whose foot stands at chainage `s_face`, with material slower
/// than `rest_speed` (m/s) counted as near rest. Reads the solver only.
pub fn dead_zone(solver: &Solver, s_face: Real, rest_speed: Real) -> DeadZone {
    let p = solver.particles();
    let rates = solver.rates();
    let profile = solver.walls().profile();
    let dx = solver.numerics().dx;
    let (s0, _) = profile.s_range();
    let bins = ((s_face - s0) / dx).floor().max(0.0) as usize;
    if bins == 0 {
        return DeadZone {
            s_upstream: s_face,
            ..DeadZone::default()
        };
    }
    // Per bin (0 at the face, counting upstream): touches the bed, top of rest material, mass.
    let mut at_bed = vec![false; bins];
    let mut top = vec![0.0 as Real; bins];
    let mut mass = vec![0.0 as Real; bins];
    let v2 = rest_speed * rest_speed;
    for i in 0..p.len() {
        let x = p.x[i];
        if x.x >= s_face || p.u[i].norm_squared() >= v2 {
            continue;
        }
        if rates
            .get(i)
            .is_none_or(|r| r.neighbours < MATERIAL_NEIGHBOURS)
        {
            continue;
        }
        let k = ((s_face - x.x) / dx) as usize;
        if k >= bins {
            continue;
        }
        let Some(z) = profile.z_at(x.x) else { continue };
        let eta = (x.y - z) * profile.slope_at(x.x).cos();
        if eta < 1.5 * dx {
            at_bed[k] = true;
        }
        top[k] = top[k].max(eta + 0.5 * dx);
        mass[k] += p.m[i];
    }
    let run = at_bed.iter().take_while(|d| **d).count();
    if run == 0 {
        return DeadZone {
            s_upstream: s_face,
            ..DeadZone::default()
        };
    }
    let s_upstream = s_face - run as Real * dx;
    DeadZone {
        length: profile.ground_length_to(s_face) - profile.ground_length_to(s_upstream),
        s_upstream,
        height: top[..run].iter().copied().fold(0.0, Real::max),
        mass: mass[..run].iter().sum(),
    }
}

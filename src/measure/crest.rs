//! The flow at a structure's crest: how high it runs up the upstream face, and how much mass
//! has passed over the crest. The two design criteria of catching dams: a dam holds when the
//! run-up stays below its crest and little mass overtops it.
//!
//! Both are measured in the bed's frame at the foot of the upstream face (the frame the
//! structure is built in, `scenario::structures::weir_polygon`): t the downhill bed tangent
//! there, n the bed normal; a particle at x has the along-bed coordinate a = (x − foot)·t and
//! the height b = (x − foot)·n.

use super::flow::MATERIAL_NEIGHBOURS;
use crate::math::{Real, Vec2, vec2};
use crate::sph::Solver;

/// Where a structure stands, in its own frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrestSite {
    /// Chainage of the foot of the upstream face (m).
    pub s_face: Real,
    /// Height normal to the bed (m).
    pub height: Real,
    /// Length along the bed from the foot of the face to the downstream edge of the crest (m):
    /// the face's own run (height / tan of its angle) plus the crest width.
    pub footprint: Real,
}

/// The flow at one structure at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CrestFlow {
    /// Run-up height (m): the largest height b above the bed line through the foot, of a
    /// material particle's centre plus half a spacing, over the particles whose along-bed
    /// coordinate lies from one structure height upstream of the foot to the crest's downstream
    /// edge; 0 without material there. It exceeds the structure's height when the flow
    /// overtops.
    pub run_up: Real,
    /// Mass that has passed the crest (kg/m): the particles whose along-bed coordinate lies
    /// beyond the crest's downstream edge, and the mass that left through the profile's
    /// downstream end.
    pub mass_beyond: Real,
}

/// The flow at the structure at `site` now. Reads the solver; changes nothing.
pub fn crest_flow(solver: &Solver, site: &CrestSite) -> CrestFlow {
    let profile = solver.walls().profile();
    let z = profile.z_at(site.s_face).unwrap_or(profile.z[0]);
    let foot = vec2(site.s_face, z);
    let theta = profile.slope_at(site.s_face);
    // slope_at is the downhill inclination: the bed runs along (cos θ, −sin θ).
    let t = Vec2::new(theta.cos(), -theta.sin());
    let n = Vec2::new(-t.y, t.x);
    let p = solver.particles();
    let rates = solver.rates();
    let half = 0.5 * solver.numerics().dx;
    let mut flow = CrestFlow {
        run_up: 0.0,
        mass_beyond: solver.counts().outflow_downstream_mass,
    };
    for i in 0..p.len() {
        let d = p.x[i] - foot;
        let a = d.dot(&t);
        if a > site.footprint {
            flow.mass_beyond += p.m[i];
            continue;
        }
        let material = rates
            .get(i)
            .is_some_and(|r| r.neighbours >= MATERIAL_NEIGHBOURS);
        if material && a >= -site.height {
            flow.run_up = flow.run_up.max(d.dot(&n) + half);
        }
    }
    flow
}

//! The release blocks, as particles at rest on the profile, and the release's highest point.

use super::{Site, Source};
use crate::math::Real;
use crate::scenario::schema::Scenario;
use crate::scenario::{ScenarioError, release};
use crate::sph::inflow::Inflow;
use crate::sph::particles::Particles;

impl Site<'_> {
    /// The particles of every release block of `scenario`, under gravity `gravity` (m/s²);
    /// raises `z_hi` to the highest. A block must lie on the terrain and clear of the walls
    /// (its depth is checked in `admissible`).
    pub(super) fn release_blocks(
        &self,
        scenario: &Scenario,
        gravity: Real,
        z_hi: &mut Real,
        src: Source,
    ) -> Result<Particles, ScenarioError> {
        let (s0, s1) = self.range;
        let dx = self.dx;
        let mut particles = Particles::default();
        for (k, r) in scenario.releases.iter().enumerate() {
            let key = format!("release[{}]", k + 1);
            if r.s_start < s0 || r.s_end > s1 {
                return Err(src.invalid(format!(
                    "{key}: the release from s = {} m to s = {} m lies outside the terrain, which runs from s = {s0} m to s = {s1} m",
                    r.s_start, r.s_end
                )));
            }
            for f in self.footprints {
                let (skey, a, b) = (&f.key, f.s_start, f.s_end);
                if r.s_start < b && r.s_end > a {
                    return Err(src.invalid(format!(
                        "{key}: the release from s = {} m to s = {} m overlaps {skey}, which occupies s = {a} m to {b:.4} m: a release cannot lie inside a wall",
                        r.s_start, r.s_end
                    )));
                }
            }
            let first = particles.len();
            release::fill_block(
                self.profile,
                r.s_start,
                r.s_end,
                r.thickness,
                dx,
                &self.eos,
                gravity,
                &mut particles,
            );
            for i in first..particles.len() {
                let p = particles.x[i];
                if self.walls.inside_solid(p) || self.walls.signed_distance(p) < 0.25 * dx {
                    return Err(src.invalid(format!(
                        "{key}: the release block reaches into a wall at (s = {:.4} m, z = {:.4} m)",
                        p.x, p.y
                    )));
                }
                *z_hi = z_hi.max(p.y);
            }
        }
        Ok(particles)
    }
}

/// The highest point (s, z) (m) of the release blocks and of the inlet's stream.
pub(super) fn release_top(particles: &Particles, inflow: Option<&Inflow>) -> (Real, Real) {
    let mut release_top = particles
        .x
        .iter()
        .fold((Real::NAN, Real::NEG_INFINITY), |acc, p| {
            if p.y > acc.1 { (p.x, p.y) } else { acc }
        });
    if let Some(f) = inflow {
        let top = f.origin + f.normal * f.depth();
        if top.y > release_top.1 {
            release_top = (top.x, top.y);
        }
    }
    release_top
}

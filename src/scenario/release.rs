//! The release block as particles.

use crate::math::{Real, Vec2, vec2};
use crate::sph::eos::LinearEos;
use crate::sph::particles::Particles;
use crate::terrain::profile::Profile;

/// The columns along the bed and the layers through the depth of a block from `s_start` to
/// `s_end` (m), `thickness` (m) deep at spacing `dx` (m): each at least one. As reals, so that
/// an absurd spacing gives an absurd count rather than an overflow.
pub fn block_size(
    profile: &Profile,
    s_start: Real,
    s_end: Real,
    thickness: Real,
    dx: Real,
) -> (Real, Real) {
    let length = profile.ground_length_to(s_end) - profile.ground_length_to(s_start);
    (
        (length / dx).round().max(1.0),
        (thickness / dx).round().max(1.0),
    )
}

/// Fills the ground between chainages `s_start` and `s_end` with a layer `thickness` thick
/// (normal to the bed), in columns about `dx` apart along the ground and layers about `dx`
/// apart along the local bed normal. Each particle carries the mass of its cell
/// (ρ₀ · cell area, per metre of width) and starts at rest with the hydrostatic density of its
/// depth, P = ρ₀ g cos θ · depth, so that the block does not start with a pressure shock.
#[allow(clippy::too_many_arguments)]
pub fn fill_block(
    profile: &Profile,
    s_start: Real,
    s_end: Real,
    thickness: Real,
    dx: Real,
    eos: &LinearEos,
    gravity: Real,
    particles: &mut Particles,
) {
    let l0 = profile.ground_length_to(s_start);
    let l1 = profile.ground_length_to(s_end);
    let (columns, layers) = block_size(profile, s_start, s_end, thickness, dx);
    let (columns, layers) = (columns as usize, layers as usize);
    let ds = (l1 - l0) / columns as Real;
    let dn = thickness / layers as Real;
    let mass = eos.rho0 * ds * dn;
    for k in 0..columns {
        let (ground, t) = profile.point_at_ground_length(l0 + (k as Real + 0.5) * ds);
        let n = vec2(-t.y, t.x);
        let cos_theta = t.x.abs();
        for j in 0..layers {
            let up = (j as Real + 0.5) * dn;
            let depth = thickness - up;
            let rho = eos.density(eos.rho0 * gravity * cos_theta * depth);
            particles.push(ground + n * up, Vec2::zeros(), rho, mass);
        }
    }
}

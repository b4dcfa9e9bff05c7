//! The flow in a thin column normal to the bed at one chainage: what a probe or a station
//! sees.
//!
//! The column holds the particles whose chainage lies within a half width of s (a probe's is
//! one particle spacing: a strip two spacings wide, so that every particle layer has a
//! particle in it at every instant; a station's can be wider): all of them for a station,
//! which measures the mass that passes, or only the material ones (at least
//! [`MATERIAL_NEIGHBOURS`] neighbours within 2h) for a probe, whose depth is its highest
//! particle and must not be set by one splash. Each particle's height
//! above the bed is measured normal to the bed from the bed below the particle itself,
//! η = (z − z_bed(x)) cos θ with θ the slope at s, so that on a straight bed a bed-parallel
//! layer has one η across the strip; its velocity is split along the bed (downhill positive)
//! and normal to it.

use super::flow::MATERIAL_NEIGHBOURS;
use crate::math::{Real, Vec2};
use crate::sph::Solver;

/// One particle of a column.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColumnParticle {
    /// Height above the bed, normal to it (m).
    pub eta: Real,
    /// Velocity along the bed, downhill positive (m/s).
    pub u_along: Real,
    /// Velocity normal to the bed, away from it positive (m/s).
    pub u_normal: Real,
    /// Density (kg/m³).
    pub rho: Real,
    /// Mass (kg/m).
    pub m: Real,
}

/// Which particles of the strip a column holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Held {
    /// Every particle.
    All,
    /// Material particles only: at least [`MATERIAL_NEIGHBOURS`] neighbours within 2h.
    Material,
}

/// The particles `held` in the column at chainage `s`, lowest first. Reads the solver only.
pub fn column_at(solver: &Solver, s: Real, half_width: Real, held: Held) -> Vec<ColumnParticle> {
    let p = solver.particles();
    let rates = solver.rates();
    let profile = solver.walls().profile();
    let Some(z_bed) = profile.z_at(s) else {
        return Vec::new();
    };
    let theta = profile.slope_at(s);
    // slope_at is the downhill inclination: the bed runs along (cos θ, −sin θ).
    let along = Vec2::new(theta.cos(), -theta.sin());
    let normal = Vec2::new(theta.sin(), theta.cos());
    let mut out: Vec<ColumnParticle> = (0..p.len())
        .filter(|&i| {
            (p.x[i].x - s).abs() <= half_width
                && (held == Held::All
                    || rates
                        .get(i)
                        .is_some_and(|r| r.neighbours >= MATERIAL_NEIGHBOURS))
        })
        .map(|i| ColumnParticle {
            // Past an end of the profile the bed is continued along the slope at s.
            eta: (p.x[i].y
                - profile
                    .z_at(p.x[i].x)
                    .unwrap_or(z_bed - (p.x[i].x - s) * theta.tan()))
                * theta.cos(),
            u_along: p.u[i].dot(&along),
            u_normal: p.u[i].dot(&normal),
            rho: p.rho[i],
            m: p.m[i],
        })
        .filter(|c| c.eta > 0.0)
        .collect();
    out.sort_by(|a, b| a.eta.total_cmp(&b.eta));
    out
}

/// The approaching flow at a probe: depth, density, depth-averaged velocity, Froude number.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ApproachFlow {
    /// Flow depth normal to the bed (m): the highest particle centre plus half a spacing; 0
    /// without material.
    pub depth: Real,
    /// Mean particle density, mass-weighted (kg/m³); 0 without material.
    pub density: Real,
    /// Depth-averaged velocity along the bed, mass-weighted (m/s).
    pub velocity: Real,
    /// Froude number v/√(g h cos θ); 0 without material.
    pub froude: Real,
}

/// The approaching flow in the column at `s`.
pub fn approach_flow(solver: &Solver, s: Real) -> ApproachFlow {
    let col = column_at(solver, s, solver.numerics().dx, Held::Material);
    let Some(top) = col.last() else {
        return ApproachFlow::default();
    };
    let depth = top.eta + 0.5 * solver.numerics().dx;
    let mass: Real = col.iter().map(|c| c.m).sum();
    let density = col.iter().map(|c| c.m * c.rho).sum::<Real>() / mass;
    let velocity = col.iter().map(|c| c.m * c.u_along).sum::<Real>() / mass;
    let theta = solver.walls().profile().slope_at(s);
    let g = solver.numerics().gravity;
    ApproachFlow {
        depth,
        density,
        velocity,
        froude: velocity.abs() / (g * depth * theta.cos()).sqrt(),
    }
}

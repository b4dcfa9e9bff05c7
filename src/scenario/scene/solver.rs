//! The solver of a scene: its domain, then the solver with the scene's side walls, periodic
//! strip and inflow.

use super::InflowDerived;
use crate::math::{Real, Vec2, deg};
use crate::scenario::schema::Scenario;
use crate::sph::Numerics;
use crate::sph::inflow::Inflow;
use crate::sph::particles::Particles;
use crate::sph::rheology::RheologyConfig;
use crate::sph::solver::{Domain, Solver};
use crate::terrain::walls::Walls;

/// The box the particles must stay in: the chainage `range` (m), and from 50 h below the
/// lowest point `z_lo` (m) to the relief (at least a kernel support `support`) and 50 h above
/// the highest `z_hi` (m).
pub(super) fn domain(
    range: (Real, Real),
    z_lo: Real,
    z_hi: Real,
    support: Real,
    h: Real,
) -> Domain {
    let (s0, s1) = range;
    let relief = (z_hi - z_lo).max(support);
    Domain {
        x_min: s0,
        x_max: s1,
        z_min: z_lo - 50.0 * h,
        z_max: z_hi + relief + 50.0 * h,
    }
}

/// The solver of `scenario` for `particles` in `walls` and `domain`, with the channel's side
/// walls (whose friction angle defaults to the material's), the periodic strip `period`
/// (x₀, L, z) with gravity tilted by its slope, and the inlet, whose derived numbers it
/// returns; the error says why the rheology cannot be built.
pub(super) fn build(
    scenario: &mut Scenario,
    period: Option<(Real, Real, Real)>,
    (numerics, rheology): (Numerics, &RheologyConfig),
    walls: Walls,
    domain: Domain,
    particles: Particles,
    inflow: Option<Inflow>,
) -> Result<(Solver, Option<InflowDerived>), String> {
    let numerics_gravity = numerics.gravity;
    let mut solver = Solver::new(
        numerics,
        scenario.guards.clone(),
        scenario.material.density,
        rheology.build()?,
        walls,
        domain,
        particles,
    );
    if let Some(c) = scenario.channel.as_mut() {
        let angle = *c.wall_friction_angle.get_or_insert(match rheology {
            RheologyConfig::MohrCoulomb(m) => m.friction_angle,
            RheologyConfig::MuI(m) => m.static_angle,
            RheologyConfig::DruckerPrager(m) => m.friction_angle,
            RheologyConfig::MuIElastoplastic(m) => m.static_angle,
            _ => 20.0,
        });
        solver.set_side_walls(c.width, deg(angle).tan());
    }
    if let (Some((x0, length, _)), Some(p)) = (period, &scenario.periodic) {
        solver.set_periodic(x0, length);
        let theta = deg(p.slope);
        solver.set_gravity(Vec2::new(theta.sin(), -theta.cos()) * numerics_gravity);
    }
    let inflow_derived = inflow.map(|f| {
        let d = InflowDerived::of(&f);
        solver.set_inflow(f);
        d
    });
    Ok((solver, inflow_derived))
}

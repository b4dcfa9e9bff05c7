//! The inlet: an inflow's buffer on one straight segment of the profile, clear of the
//! structures.

use serde::{Deserialize, Serialize};

use super::{Site, Source};
use crate::math::{Real, Vec2};
use crate::scenario::ScenarioError;
use crate::scenario::schema::Scenario;
use crate::sph::inflow::Inflow;

/// The inlet as built.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InflowDerived {
    /// Mass flow rate per metre of width, as built (kg/(s·m)).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub mass_rate_kg_per_s_m: Real,
    /// Stream depth at the inlet, normal to the bed: whole particle rows (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub depth_m: Real,
    /// Particle rows across the depth.
    pub rows: usize,
    /// Speed along the bed in the inlet buffer, q/(ρ₀ depth) (m/s).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub speed_m_s: Real,
    /// Chainage of the buffer's upstream edge (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub s_m: Real,
    /// Buffer length along the bed (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub buffer_length_m: Real,
    /// Chainage of the buffer's downstream edge, where injected particles become free (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub s_end_m: Real,
}

impl InflowDerived {
    /// What the summary tells of the inlet `f`.
    pub(super) fn of(f: &Inflow) -> Self {
        Self {
            mass_rate_kg_per_s_m: f.mass_rate(),
            depth_m: f.depth(),
            rows: f.rows,
            speed_m_s: f.speed,
            s_m: f.origin.x,
            buffer_length_m: f.length(),
            s_end_m: f.origin.x + f.length() * f.along.x,
        }
    }
}

impl Site<'_> {
    /// The inlet of `scenario.inflow`, if any, under gravity `gravity` (m/s²): its chainage
    /// defaults to a particle spacing past the start; raises `z_hi` to a spacing above its
    /// stream.
    pub(super) fn inflow(
        &self,
        scenario: &mut Scenario,
        gravity: Real,
        z_hi: &mut Real,
        src: Source,
    ) -> Result<Option<Inflow>, ScenarioError> {
        let (s0, dx, support) = (self.range.0, self.dx, self.support);
        let inflow = scenario
            .inflow
            .as_mut()
            .map(|f| *f.s.get_or_insert(s0 + dx));
        let (Some(s_in), Some(f)) = (inflow, &scenario.inflow) else {
            return Ok(None);
        };
        let profile = self.profile;
        let rows = inlet_rows(f.thickness, dx);
        let k = profile.segment_at(s_in);
        let (a, b) = (profile.vertex(k), profile.vertex(k + 1));
        let along = (b - a).normalize();
        let length = ((support / dx).ceil() + 1.0) * dx;
        let s_buffer_end = s_in + length * along.x;
        if s_in < s0 || s_buffer_end > b.x {
            return Err(src.invalid(format!(
                "inflow: the inlet buffer from s = {s_in} m to s = {s_buffer_end:.4} m must lie on one straight segment of the profile, which here runs from s = {} m to s = {} m",
                a.x, b.x
            )));
        }
        for fp in self.footprints {
            let (skey, fa, fb) = (&fp.key, fp.s_start, fp.s_end);
            if s_in < fb && s_buffer_end > fa {
                return Err(src.invalid(format!(
                    "inflow: the inlet buffer from s = {s_in} m to s = {s_buffer_end:.4} m overlaps {skey}, which occupies s = {fa} m to {fb:.4} m"
                )));
            }
        }
        let z = profile.z_at(s_in).unwrap_or(a.y);
        let inlet = Inflow::new(
            Vec2::new(s_in, z),
            along,
            dx,
            rows,
            f.rate_per_width(),
            support,
            self.eos,
            Vec2::new(0.0, -gravity),
            f.until.unwrap_or(Real::INFINITY),
        );
        *z_hi = z_hi.max(z + inlet.depth() + dx);
        Ok(Some(inlet))
    }
}

/// The particle rows that carry an inlet `thickness` (m) deep at spacing `dx` (m): the nearest
/// whole number, at least one.
pub(super) fn inlet_rows(thickness: Real, dx: Real) -> usize {
    ((thickness / dx).round() as usize).max(1)
}

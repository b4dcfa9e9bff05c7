//! The inlet: an inflow's buffer on one straight segment of the profile, clear of the
//! structures.

use serde::{Deserialize, Serialize};

use super::{Site, Source};
use crate::math::{Real, Vec2};
use crate::scenario::ScenarioError;
use crate::scenario::hydrograph::HydrographReader;
use crate::scenario::schema::Scenario;
use crate::sph::inflow::{Hydrograph, Inflow};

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
    /// When a hydrograph feeds the inlet (`inflow.hydrograph`): what it carries. The fields
    /// above are then its peak's: the most rows, their depth, and the speed at t = 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hydrograph: Option<HydrographDerived>,
}

/// What an inflow hydrograph carries.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydrographDerived {
    /// Rows read.
    pub samples: usize,
    /// Its first and last time (s); nothing enters after the last.
    pub t_m: [Real; 2],
    /// Largest depth (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub peak_depth_m: Real,
    /// Largest speed (m/s).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub peak_speed_m_s: Real,
    /// First time the depth reaches half a particle row, the first row placed (s); NaN
    /// (`null`) if never.
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub first_row_s: Real,
    /// Volume per metre of width ∫ h u dt over the run (m³/m), trapezoidal between rows.
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub volume_m3_per_m: Real,
    /// The part of it that comes while the depth is below half a particle row, which no row
    /// carries (–), sampled at 10 000 instants.
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub unfed_fraction: Real,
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
            hydrograph: f.hydrograph().map(|h| hydrograph_derived(h, f.dx, f.until)),
        }
    }
}

/// What the hydrograph `h` carries until `until` (s) in rows of spacing `dx` (m).
fn hydrograph_derived(h: &Hydrograph, dx: Real, until: Real) -> HydrographDerived {
    let (t0, t1) = (h.t[0], h.t[h.t.len() - 1].min(until));
    let n = 10_000;
    let (mut all, mut unfed) = (0.0, 0.0);
    for k in 0..n {
        let t = t0 + (k as Real + 0.5) * (t1 - t0) / n as Real;
        let (depth, u) = h.at(t);
        all += depth * u;
        if depth < 0.5 * dx {
            unfed += depth * u;
        }
    }
    let (peak_depth, peak_speed) = h.peaks();
    HydrographDerived {
        samples: h.t.len(),
        t_m: [h.t[0], h.t[h.t.len() - 1]],
        peak_depth_m: peak_depth,
        peak_speed_m_s: peak_speed,
        first_row_s: h.arrival(0.5 * dx).unwrap_or(Real::NAN),
        volume_m3_per_m: h.volume(until),
        unfed_fraction: if all > 0.0 { unfed / all } else { 0.0 },
    }
}

/// The hydrograph of `inflow.hydrograph`, read, when the scenario has one.
pub(super) fn read_hydrograph(
    scenario: &Scenario,
    src: Source,
) -> Result<Option<Hydrograph>, ScenarioError> {
    let Some(f) = &scenario.inflow else {
        return Ok(None);
    };
    let Some(path) = &f.hydrograph else {
        return Ok(None);
    };
    let read = HydrographReader::read(path, f.station.as_deref())
        .map_err(|e| src.invalid(format!("inflow.hydrograph: {e}")))?;
    let Some(start) = f.hydrograph_start else {
        return Ok(Some(read));
    };
    let last = read.t[read.t.len() - 1];
    if start >= last {
        return Err(src.invalid(format!(
            "inflow.hydrograph_start = {start} s is at or after the last row of {} (t = {last} s): nothing would enter",
            path.display()
        )));
    }
    Ok(Some(read.started_at(start)))
}

impl Site<'_> {
    /// The inlet of `scenario.inflow`, if any, under gravity `gravity` (m/s²): its chainage
    /// defaults to a particle spacing past the start; raises `z_hi` to a spacing above its
    /// stream.
    pub(super) fn inflow(
        &self,
        scenario: &mut Scenario,
        hydrograph: Option<Hydrograph>,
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
        let rows = match &hydrograph {
            Some(h) => inlet_rows(h.peaks().0, dx),
            None => inlet_rows(f.thickness, dx),
        };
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
        let mut inlet = Inflow::new(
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
        if let Some(h) = hydrograph {
            inlet = inlet.with_hydrograph(h);
        }
        *z_hi = z_hi.max(z + inlet.depth() + dx);
        Ok(Some(inlet))
    }
}

/// The particle rows that carry an inlet `thickness` (m) deep at spacing `dx` (m): the nearest
/// whole number, at least one.
pub(super) fn inlet_rows(thickness: Real, dx: Real) -> usize {
    ((thickness / dx).round() as usize).max(1)
}

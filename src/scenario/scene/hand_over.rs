//! A hand-over (`model = "hand_over"`): the one scenario split into its two models' scenarios.
//!
//! The approach is the depth-averaged model over the whole profile, without the structures
//! and the cut, with a station at the slice's inlet that records the hydrograph there. The
//! slice is the vertical slice of the kept part, fed at its kept start by that hydrograph,
//! from just before the flow arrives there. Both read the same terrain with the same
//! simplification, so that the bed they run on is one.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::math::Real;
use crate::scenario::schema::{HAND_OVER_STATION, InflowConfig, Model, Scenario, Station};

/// The hand-over's numbers, in the slice's derived numerics and its summary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandOverDerived {
    /// The approach's run directory, relative to the slice's.
    pub approach_dir: String,
    /// Chainage range the depth-averaged model ran on (m): the whole profile.
    pub approach_m: [Real; 2],
    /// Chainage range the slice ran on (m): `terrain.keep`, as kept.
    pub slice_m: [Real; 2],
    /// Chainage of the hand-over (m): the station where the approach's hydrograph was
    /// recorded and the upstream edge of the slice's inlet.
    pub station_s_m: Real,
    /// Time of the approach's clock at which the slice's clock starts (s): the last output
    /// time before the flow reached the station. A time t of the slice is t + this of the
    /// approach.
    pub slice_start_s: Real,
    /// First output time of the approach with flow at the station (s, approach's clock).
    pub arrival_s: Real,
    /// How the approach ended (`completed`, …) and why.
    pub approach_status: String,
    /// Why the approach ended.
    pub approach_stop_reason: String,
    /// The approach's runout over the whole path, without the structures (m): where the flow
    /// would have gone with nothing in its way.
    pub approach_runout_s_m: Real,
}

/// The approach's run directory inside the hand-over's.
pub const APPROACH_DIR: &str = "approach";

/// Chainage of the hand-over for a scenario with `terrain.keep` (m): a particle spacing of
/// the slice below the kept start, where the slice's inlet would stand by default.
pub fn hand_over_s(scenario: &Scenario) -> Real {
    let from = scenario.terrain.keep.map_or(Real::NAN, |k| k[0]);
    let dx = scenario.numerics.as_ref().map_or(Real::NAN, |n| n.dx);
    from + dx
}

/// The approach's scenario: the depth-averaged model over the whole profile. It drops what
/// only the slice has (the cut, the end walls, the structures, `[numerics]`, the dead-zone
/// threshold, the dilation guard and the stations that take velocity profiles or stand in the
/// kept part), fixes
/// the profile's simplification to the slice's (a tenth of `numerics.dx`, unless set), and
/// adds the hand-over station.
pub fn approach_scenario(scenario: &Scenario) -> Scenario {
    let mut a = scenario.clone();
    let s = hand_over_s(scenario);
    a.model = Model::DepthAveraged;
    if let Some(n) = &scenario.numerics {
        a.terrain.simplify_tolerance.get_or_insert(0.1 * n.dx);
    }
    a.terrain.keep = None;
    a.terrain.upstream_wall = None;
    a.terrain.downstream_wall = None;
    a.structures.clear();
    a.numerics = None;
    a.measure.rest_speed = None;
    let defaults = crate::sph::GuardLimits::default();
    a.guards.dilation = defaults.dilation;
    a.guards.min_fill = defaults.min_fill;
    a.guards.max_dilated_fraction = defaults.max_dilated_fraction;
    a.stations.retain(|st| {
        st.s < s && st.times.is_empty() && st.window.is_none() && st.half_width.is_none()
    });
    a.stations.push(Station {
        name: Some(HAND_OVER_STATION.to_string()),
        s,
        times: Vec::new(),
        window: None,
        half_width: None,
    });
    a
}

/// The slice's scenario: the kept part, its releases replaced by an inlet at the hand-over
/// station fed by the approach's `hydrograph` file from the approach's time `start` (s), and
/// its end time on the slice's clock.
pub fn slice_scenario(scenario: &Scenario, hydrograph: &Path, start: Real) -> Scenario {
    let mut s = scenario.clone();
    s.model = Model::Slice;
    s.depth_averaged = None;
    if let Some(n) = &scenario.numerics {
        s.terrain.simplify_tolerance.get_or_insert(0.1 * n.dx);
    }
    s.releases.clear();
    s.inflow = Some(InflowConfig {
        mass_rate: None,
        total_mass_rate: None,
        width: None,
        thickness: Real::NAN,
        hydrograph: Some(hydrograph.to_path_buf()),
        station: Some(HAND_OVER_STATION.to_string()),
        s: Some(hand_over_s(scenario)),
        hydrograph_start: Some(start),
        until: None,
    });
    s.end.time -= start;
    s.end.min_time = (s.end.min_time - start).max(0.0);
    s
}

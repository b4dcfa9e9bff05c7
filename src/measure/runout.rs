//! Runout over a run.

use serde::{Deserialize, Serialize};

use super::flow::{FlowRecord, MATERIAL_NEIGHBOURS};
use crate::math::Real;
use crate::terrain::profile::Profile;

/// The farthest front over the run, and the speeds seen.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunoutTracker {
    /// Largest front chainage reached (m).
    pub runout: Real,
    /// Time it was reached (s).
    pub runout_time: Real,
    /// Largest particle speed seen (m/s).
    pub max_speed: Real,
    /// Time of that speed (s).
    pub max_speed_time: Real,
}

/// The runout result with its definition, for the summary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Runout {
    /// How runout is defined.
    pub definition: String,
    /// Runout chainage (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub runout_s_m: Real,
    /// Time the runout was reached (s).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub runout_time_s: Real,
    /// Ground elevation at the runout (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub runout_z_m: Real,
    /// Highest point of the release (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub release_top_s_m: Real,
    /// Elevation of the highest point of the release (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub release_top_z_m: Real,
    /// Travel angle α (degrees): tan α = Δz/Δs from the top of the release to the runout.
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub travel_angle_deg: Real,
    /// The runout at each pressure threshold (`output.pressure_thresholds_kpa`): how far the
    /// flow was still hitting with at least that pressure.
    #[serde(default)]
    pub pressure_runouts: Vec<PressureRunout>,
}

/// The runout at one pressure threshold: the largest chainage where the pressure envelope
/// ρ ū² (of the depth-averaged speed ū; see [`super::envelope::Envelopes`]) reaches it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PressureRunout {
    /// The threshold (kPa).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub threshold_kpa: Real,
    /// Largest bin centre chainage where the envelope reaches it (m); NaN (`null`) where it is
    /// reached nowhere.
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub runout_s_m: Real,
    /// Ground elevation there (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub runout_z_m: Real,
    /// Travel angle from the top of the release to it (degrees).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub travel_angle_deg: Real,
}

impl PressureRunout {
    /// The runout at `threshold_kpa` of `envelopes`, on `profile`, from the release top (s, z).
    pub fn of(
        envelopes: &super::envelope::Envelopes,
        threshold_kpa: Real,
        profile: &Profile,
        release_top: (Real, Real),
    ) -> Self {
        let s = envelopes
            .pressure_reach(threshold_kpa * 1e3)
            .unwrap_or(Real::NAN);
        let z = profile.z_at(s).unwrap_or(Real::NAN);
        let (s0, z0) = release_top;
        Self {
            threshold_kpa,
            runout_s_m: s,
            runout_z_m: z,
            travel_angle_deg: ((z0 - z) / (s - s0)).atan().to_degrees(),
        }
    }
}

impl RunoutTracker {
    /// A tracker that has seen nothing.
    pub fn new() -> Self {
        Self {
            runout: Real::NEG_INFINITY,
            ..Self::default()
        }
    }

    /// Takes one record into account.
    pub fn observe(&mut self, r: &FlowRecord) {
        if r.front > self.runout {
            self.runout = r.front;
            self.runout_time = r.time;
        }
        if r.max_speed > self.max_speed {
            self.max_speed = r.max_speed;
            self.max_speed_time = r.time;
        }
    }

    /// The runout with its travel angle, measured from the release top (s, z).
    pub fn result(&self, profile: &Profile, release_top: (Real, Real)) -> Runout {
        let z = profile.z_at(self.runout).unwrap_or(Real::NAN);
        let (s0, z0) = release_top;
        Runout {
            definition: format!(
                "largest chainage s reached at any output time by a particle with at least {MATERIAL_NEIGHBOURS} neighbours within 2h; travel angle tan α = (z_top − z_ground(runout)) / (runout − s_top) from the highest release particle"
            ),
            runout_s_m: self.runout,
            runout_time_s: self.runout_time,
            runout_z_m: z,
            release_top_s_m: s0,
            release_top_z_m: z0,
            travel_angle_deg: ((z0 - z) / (self.runout - s0)).atan().to_degrees(),
            pressure_runouts: Vec::new(),
        }
    }
}

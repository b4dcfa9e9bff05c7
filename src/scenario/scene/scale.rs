//! The scene's flow scale: the depth and speed a rheology derives its caps from.

use serde::{Deserialize, Serialize};

use super::{InflowDerived, ReleaseDerived};
use crate::math::Real;
use crate::sph::rheology::{FlowScale, MohrCoulombCaps};

/// The flow scale of a scene and what the rheology derived from it (`derived.flow_scale`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlowScaleDerived {
    /// Depth scale d (m): the thickest release block, or the inlet's stream if deeper.
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub depth_m: Real,
    /// What d is: `release[N] thickness` or `inflow depth`.
    pub depth_from: String,
    /// Drop Δz from the material's highest point to the profile's lowest point (m).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub drop_m: Real,
    /// Speed scale V = √(2 g Δz + u²) (m/s), u the inlet speed (its hydrograph's peak).
    #[serde(deserialize_with = "crate::math::real_from_json")]
    pub speed_m_s: Real,
    /// Mohr–Coulomb's v_c as it runs (m/s), for a Mohr–Coulomb material.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub critical_speed_m_s: Option<Real>,
    /// Mohr–Coulomb's ζ⁰_max as it runs (Pa·s), for a Mohr–Coulomb material.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub zeta_max_rest_pa_s: Option<Real>,
    /// Mohr–Coulomb's ζ¹_max as it runs (Pa·s), for a Mohr–Coulomb material.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub zeta_max_flow_pa_s: Option<Real>,
}

impl FlowScaleDerived {
    /// The scale for the rheology.
    pub fn scale(&self, density: Real, gravity: Real) -> FlowScale {
        FlowScale {
            depth: self.depth_m,
            speed: self.speed_m_s,
            density,
            gravity,
        }
    }

    /// Records the caps the rheology runs with.
    pub fn with_caps(mut self, caps: Option<MohrCoulombCaps>) -> Self {
        if let Some(c) = caps {
            self.critical_speed_m_s = Some(c.critical_speed);
            self.zeta_max_rest_pa_s = Some(c.zeta_max_rest);
            self.zeta_max_flow_pa_s = Some(c.zeta_max_flow);
        }
        self
    }
}

/// The flow scale of a scene with `releases` and `inflow`, its material's top at `z_top` and
/// its profile's lowest point at `z_lo` (m), under gravity `g` (m/s²); `None` without a
/// release or an inlet, or when the depth or drop is not a positive finite number.
pub(super) fn flow_scale(
    releases: &[ReleaseDerived],
    inflow: Option<&InflowDerived>,
    z_top: Real,
    z_lo: Real,
    g: Real,
) -> Option<FlowScaleDerived> {
    let mut depth = (0.0, String::new());
    for r in releases {
        if r.thickness_m > depth.0 {
            depth = (r.thickness_m, format!("{} thickness", r.release));
        }
    }
    let mut inlet_speed: Real = 0.0;
    if let Some(f) = inflow {
        let (d, u) = match &f.hydrograph {
            Some(h) => (h.peak_depth_m, h.peak_speed_m_s),
            None => (f.depth_m, f.speed_m_s),
        };
        if d > depth.0 {
            depth = (d, "inflow depth".to_string());
        }
        inlet_speed = u;
    }
    let drop = z_top - z_lo;
    let speed = (2.0 * g * drop.max(0.0) + inlet_speed * inlet_speed).sqrt();
    if !(depth.0 > 0.0 && depth.0.is_finite() && speed > 0.0 && speed.is_finite()) {
        return None;
    }
    Some(FlowScaleDerived {
        depth_m: depth.0,
        depth_from: depth.1,
        drop_m: drop,
        speed_m_s: speed,
        critical_speed_m_s: None,
        zeta_max_rest_pa_s: None,
        zeta_max_flow_pa_s: None,
    })
}

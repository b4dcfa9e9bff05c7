//! Herschel–Bulkley viscoplastic fluid, for muddy debris flows.

use serde::{Deserialize, Serialize};

use super::{LocalState, Rheology};
use crate::math::Real;

/// Herschel–Bulkley (1926) apparent viscosity, regularised by a cap:
///
/// ζ = min(τ_c/γ̇ + K γ̇^(n−1), ζ_max)
///
/// so that the shear stress is τ_c + K γ̇ⁿ where the material yields. n = 1 is a Bingham
/// fluid (Coussot 1997 for muddy debris flows); τ_c = 0 a power-law fluid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HerschelBulkley {
    /// Yield stress τ_c (Pa). Required.
    pub yield_stress: Real,
    /// Consistency K (Pa·sⁿ). Required.
    pub consistency: Real,
    /// Flow index n (dimensionless). Default 1 (Bingham).
    #[serde(default = "default_n")]
    pub flow_index: Real,
    /// Cap ζ_max (Pa·s), where γ̇ → 0. Default 100.
    #[serde(default = "default_cap")]
    pub zeta_max: Real,
}

fn default_n() -> Real {
    1.0
}
fn default_cap() -> Real {
    100.0
}

impl HerschelBulkley {
    pub(super) fn validate(&self) -> Result<(), String> {
        let key = "material.rheology";
        if !(self.yield_stress >= 0.0 && self.yield_stress.is_finite()) {
            return Err(format!(
                "{key}.yield_stress must be ≥ 0 Pa, got {}",
                self.yield_stress
            ));
        }
        for (name, v) in [
            ("consistency", self.consistency),
            ("flow_index", self.flow_index),
            ("zeta_max", self.zeta_max),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("{key}.{name} must be a positive number, got {v}"));
            }
        }
        Ok(())
    }
}

impl Rheology for HerschelBulkley {
    fn name(&self) -> &'static str {
        "herschel_bulkley"
    }
    fn apparent_viscosity(&self, s: &LocalState) -> Real {
        if s.shear_rate <= 0.0 {
            return self.zeta_max;
        }
        let g = s.shear_rate;
        (self.yield_stress / g + self.consistency * g.powf(self.flow_index - 1.0))
            .min(self.zeta_max)
    }
    fn max_viscosity(&self) -> Real {
        self.zeta_max
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stress_is_yield_plus_power_law_below_the_cap() {
        let m = HerschelBulkley {
            yield_stress: 50.0,
            consistency: 2.0,
            flow_index: 0.5,
            zeta_max: 1e6,
        };
        let g = 16.0;
        let zeta = m.apparent_viscosity(&LocalState {
            shear_rate: g,
            ..LocalState::default()
        });
        assert!((zeta * g - (50.0 + 2.0 * 4.0)).abs() < 1e-9);
    }
}

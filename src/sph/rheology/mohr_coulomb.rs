//! The founding paper's Mohr–Coulomb apparent viscosity.

use serde::{Deserialize, Serialize};

use super::{FlowScale, LocalState, Rheology};
use crate::math::Real;

/// Where the Mohr–Coulomb caps ζ⁰_max, ζ¹_max and the critical speed v_c come from, for
/// those of the three a scenario does not give (`material.rheology.caps`). There is no
/// default: Table 1 is right at one scale only, and the scene's caps are not yet verified
/// everywhere (a block accelerating on 40° lags the Coulomb block by 12 % with them).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Caps {
    /// Derived from the scene's own depth d and speed V by the paper's scaling, so that a
    /// scene and its copy in Froude similarity (lengths × λ, times and speeds × √λ) are the
    /// same in dimensionless form ([`MohrCoulomb::scene_caps`]).
    Scene,
    /// The founding paper's Table 1, sized for its 1–2 cm deep laboratory flume:
    /// v_c = 0.2 m/s, ζ⁰_max = 150 Pa·s, ζ¹_max = 0.5 Pa·s. At any other depth they are
    /// wrong (a 0.4 m deep flow capped at 0.5 Pa·s carries a thousandth of its friction).
    Lachamp2002Table1,
}

/// Table 1 of Lachamp et al. (2002): (v_c (m/s), ζ⁰_max (Pa·s), ζ¹_max (Pa·s)).
const TABLE1: (Real, Real, Real) = (0.2, 150.0, 0.5);

/// Table 1's v_c ≈ 10 % × v_max: the critical speed as a share of the flow's speed.
const CRITICAL_SHARE: Real = 0.1;

/// Table 1's ζ⁰_max/ζ¹_max = 150/0.5. Eq. 23 as printed, ρ g d²/v_c, gives 7–30 Pa·s for
/// the flume's d = 1–2 cm and v_c = 0.2 m/s, not the 150 Pa·s the paper ran with; the ratio
/// the paper ran with is kept instead, so that a dead zone is as stiff against the flow as
/// in the validated flume.
const REST_TO_FLOW: Real = 300.0;

/// Mohr–Coulomb apparent viscosity with two caps (Lachamp, Faug, Naaim, Laigle 2002, Eqs. 9
/// and 12, after Oger & Savage 1999):
///
/// ζ = min((P + σₐ) sin φ / |ε̇₁ − ε̇₂|, ζ⁰_max)   if |u| < v_c  (dead zone)
/// ζ = min((P + σₐ) sin φ / |ε̇₁ − ε̇₂|, ζ¹_max)   if |u| ≥ v_c  (flowing, plug)
///
/// P, σₐ and φ are taken non-negative (P < 0 counts as 0). Below the cap the deviatoric stress
/// of Eq. 10 has the magnitude ζ|ε̇₁ − ε̇₂| = (P + σₐ) sin φ: the material yields. At the cap it
/// is a very viscous fluid. The paper's Eq. 11 writes τ = σ₁₂ sin φ; since σ₁₂ = 2ζ ε̇₁₂
/// already carries the yield stress, the extra sin φ reads as a misprint, and the tensor form
/// of Eq. 10 is used instead.
///
/// v_c, ζ⁰_max and ζ¹_max are given, or come from [`Caps`], which a scenario then names: no
/// number sized for one depth is applied at another without a word.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MohrCoulomb {
    /// Internal friction angle φ (degrees). Default 27 (glass beads, Table 1).
    #[serde(default = "default_phi")]
    pub friction_angle: Real,
    /// Cohesion σₐ (Pa). Default 0 (Table 1).
    #[serde(default)]
    pub cohesion: Real,
    /// Where the caps and v_c not given below come from: `scene` or `lachamp2002_table1`.
    /// Required unless all three are given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub caps: Option<Caps>,
    /// Critical speed v_c (m/s) below which the dead-zone cap applies. Default: from `caps`
    /// (`scene`: V/10; `lachamp2002_table1`: 0.2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub critical_speed: Option<Real>,
    /// Dead-zone cap ζ⁰_max (Pa·s), for |u| < v_c. Default: from `caps` (`scene`: 300 ζ¹_max;
    /// `lachamp2002_table1`: 150).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub zeta_max_rest: Option<Real>,
    /// Flowing cap ζ¹_max (Pa·s), for |u| ≥ v_c. Default: from `caps` (`scene`: ρ g d²/V,
    /// Eq. 22; `lachamp2002_table1`: 0.5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub zeta_max_flow: Option<Real>,
}

fn default_phi() -> Real {
    27.0
}

/// φ = 27°, no cohesion, and nothing else: not valid until `caps` or the three numbers are
/// set.
impl Default for MohrCoulomb {
    fn default() -> Self {
        Self {
            friction_angle: default_phi(),
            cohesion: 0.0,
            caps: None,
            critical_speed: None,
            zeta_max_rest: None,
            zeta_max_flow: None,
        }
    }
}

/// The three numbers of a [`MohrCoulomb`] law as it runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MohrCoulombCaps {
    /// v_c (m/s).
    pub critical_speed: Real,
    /// ζ⁰_max (Pa·s).
    pub zeta_max_rest: Real,
    /// ζ¹_max (Pa·s).
    pub zeta_max_flow: Real,
}

impl MohrCoulomb {
    /// The caps of `caps = "scene"` for a flow of depth d and speed V, ρ and g
    /// (Lachamp et al. 2002, Eq. 22 and Table 1's rules):
    ///
    /// ζ¹_max = ρ g d²/V,   v_c = V/10,   ζ⁰_max = 300 ζ¹_max
    ///
    /// Under Froude similarity d × λ and V × √λ, so every cap scales as ρ √g d^{3/2} and v_c as
    /// √(g d), as the stresses and speeds of the flow do. For the paper's flume (d = 1 cm,
    /// V = 2 m/s, ρ = 1500 kg/m³) this gives ζ¹_max = 0.74 Pa·s against Table 1's 0.5.
    pub fn scene_caps(scale: &FlowScale) -> MohrCoulombCaps {
        let zeta_max_flow = scale.density * scale.gravity * scale.depth * scale.depth / scale.speed;
        MohrCoulombCaps {
            critical_speed: CRITICAL_SHARE * scale.speed,
            zeta_max_rest: REST_TO_FLOW * zeta_max_flow,
            zeta_max_flow,
        }
    }

    /// The law's caps: those given, the others from [`MohrCoulomb::caps`] (`scale` is needed
    /// for `caps = "scene"` only). `None` when `scene` caps are wanted without a scale.
    pub fn resolved_caps(&self, scale: Option<&FlowScale>) -> Option<MohrCoulombCaps> {
        let from = match self.caps {
            Some(Caps::Lachamp2002Table1) => Some(MohrCoulombCaps {
                critical_speed: TABLE1.0,
                zeta_max_rest: TABLE1.1,
                zeta_max_flow: TABLE1.2,
            }),
            Some(Caps::Scene) => scale.map(Self::scene_caps),
            None => None,
        };
        let given = (self.critical_speed, self.zeta_max_rest, self.zeta_max_flow);
        match (given, from) {
            ((Some(critical_speed), Some(zeta_max_rest), Some(zeta_max_flow)), _) => {
                Some(MohrCoulombCaps {
                    critical_speed,
                    zeta_max_rest,
                    zeta_max_flow,
                })
            }
            ((v, r, f), Some(c)) => Some(MohrCoulombCaps {
                critical_speed: v.unwrap_or(c.critical_speed),
                zeta_max_rest: r.unwrap_or(c.zeta_max_rest),
                zeta_max_flow: f.unwrap_or(c.zeta_max_flow),
            }),
            (_, None) => None,
        }
    }

    /// Fills in the caps not given, from [`MohrCoulomb::caps`] (`scale` for `scene`); the
    /// caps as they run, `None` when neither the keys nor `caps` give all three.
    pub fn fill_caps(&mut self, scale: &FlowScale) -> Option<MohrCoulombCaps> {
        let c = self.resolved_caps(Some(scale))?;
        self.critical_speed = Some(c.critical_speed);
        self.zeta_max_rest = Some(c.zeta_max_rest);
        self.zeta_max_flow = Some(c.zeta_max_flow);
        Some(c)
    }

    pub(super) fn validate(&self) -> Result<(), String> {
        let key = "material.rheology";
        if !(0.0..90.0).contains(&self.friction_angle) {
            return Err(format!(
                "{key}.friction_angle must be in [0, 90) degrees, got {}",
                self.friction_angle
            ));
        }
        let given = [self.critical_speed, self.zeta_max_rest, self.zeta_max_flow];
        if self.caps.is_none() && given.iter().any(Option::is_none) {
            return Err(format!(
                "{key}.caps is required unless critical_speed, zeta_max_rest and zeta_max_flow are all given: \"scene\" derives them from the scene's depth and drop (the same at every scale in Froude similarity), \"lachamp2002_table1\" is the founding paper's 1–2 cm flume (v_c = 0.2 m/s, ζ⁰_max = 150 Pa·s, ζ¹_max = 0.5 Pa·s)"
            ));
        }
        if !(self.cohesion >= 0.0 && self.cohesion.is_finite()) {
            return Err(format!("{key}.cohesion must be ≥ 0, got {}", self.cohesion));
        }
        if let Some(v) = self.critical_speed
            && !(v >= 0.0 && v.is_finite())
        {
            return Err(format!("{key}.critical_speed must be ≥ 0, got {v}"));
        }
        for (name, v) in [
            ("zeta_max_rest", self.zeta_max_rest),
            ("zeta_max_flow", self.zeta_max_flow),
        ] {
            if let Some(v) = v
                && !(v > 0.0 && v.is_finite())
            {
                return Err(format!("{key}.{name} must be > 0 Pa·s, got {v}"));
            }
        }
        Ok(())
    }
}

/// The law as it runs: [`MohrCoulomb`] with its caps resolved.
#[derive(Clone, Debug)]
pub struct MohrCoulombLaw {
    /// sin φ.
    sin_phi: Real,
    /// σₐ (Pa).
    cohesion: Real,
    /// The caps and v_c.
    caps: MohrCoulombCaps,
}

impl MohrCoulombLaw {
    /// The law of `m` with `caps`.
    pub fn new(m: &MohrCoulomb, caps: MohrCoulombCaps) -> Self {
        Self {
            sin_phi: m.friction_angle.to_radians().sin(),
            cohesion: m.cohesion,
            caps,
        }
    }
}

impl Rheology for MohrCoulombLaw {
    fn name(&self) -> &'static str {
        "mohr_coulomb"
    }

    fn apparent_viscosity(&self, s: &LocalState) -> Real {
        let zeta_max = if s.speed < self.caps.critical_speed {
            self.caps.zeta_max_rest
        } else {
            self.caps.zeta_max_flow
        };
        let yield_stress = (s.pressure.max(0.0) + self.cohesion) * self.sin_phi;
        if s.shear_rate * zeta_max <= yield_stress {
            zeta_max
        } else {
            yield_stress / s.shear_rate
        }
    }

    fn max_viscosity(&self) -> Real {
        self.caps.zeta_max_rest.max(self.caps.zeta_max_flow)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table1() -> MohrCoulombLaw {
        let m = MohrCoulomb {
            caps: Some(Caps::Lachamp2002Table1),
            ..MohrCoulomb::default()
        };
        MohrCoulombLaw::new(&m, m.resolved_caps(None).unwrap())
    }

    #[test]
    fn yields_at_mohr_coulomb_stress_and_caps_by_speed() {
        let m = table1();
        let state = |pressure, shear_rate, speed| LocalState {
            pressure,
            shear_rate,
            speed,
            density: 1500.0,
        };
        // Fast shear: ζ γ̇ equals P sin φ.
        let s = state(100.0, 1000.0, 1.0);
        assert!(
            (m.apparent_viscosity(&s) * 1000.0 - 100.0 * 27f64.to_radians().sin()).abs() < 1e-12
        );
        // At rest: the cap switches with the speed.
        assert_eq!(m.apparent_viscosity(&state(100.0, 0.0, 0.1)), 150.0);
        assert_eq!(m.apparent_viscosity(&state(100.0, 0.0, 0.3)), 0.5);
        // Tension counts as zero pressure.
        assert_eq!(m.apparent_viscosity(&state(-100.0, 1.0, 1.0)), 0.0);
    }

    #[test]
    fn scene_caps_scale_as_froude_similarity_says() {
        // d × λ and V × √λ: caps × λ^{3/2}, v_c × √λ.
        let at = |lambda: Real| {
            MohrCoulomb::scene_caps(&FlowScale {
                depth: 0.01 * lambda,
                speed: 2.0 * lambda.sqrt(),
                density: 1500.0,
                gravity: 9.81,
            })
        };
        let (a, b) = (at(1.0), at(100.0));
        assert!((b.zeta_max_flow / a.zeta_max_flow - 1000.0).abs() < 1e-9);
        assert!((b.zeta_max_rest / a.zeta_max_rest - 1000.0).abs() < 1e-9);
        assert!((b.critical_speed / a.critical_speed - 10.0).abs() < 1e-12);
        // The paper's flume: ρ g d²/V = 1500 · 9.81 · 1e-4/2.
        assert!((a.zeta_max_flow - 0.73575).abs() < 1e-12);
        assert!((a.critical_speed - 0.2).abs() < 1e-12);
    }

    #[test]
    fn given_values_win_over_the_caps_source() {
        let m = MohrCoulomb {
            caps: Some(Caps::Scene),
            zeta_max_rest: Some(40.0),
            ..MohrCoulomb::default()
        };
        assert!(MohrCoulomb::default().validate().is_err());
        assert_eq!(m.resolved_caps(None), None);
        let c = m
            .resolved_caps(Some(&FlowScale {
                depth: 0.01,
                speed: 2.0,
                density: 1500.0,
                gravity: 9.81,
            }))
            .unwrap();
        assert_eq!(c.zeta_max_rest, 40.0);
        assert!((c.critical_speed - 0.2).abs() < 1e-12);
    }
}

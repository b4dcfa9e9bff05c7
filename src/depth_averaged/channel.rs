//! The channel the depth-averaged flow runs in: its width W(ξ) and the earth-pressure
//! coefficient k of its depth-integrated pressure.
//!
//! In a rectangular channel of width W(ξ) a slice of the flow carries the mass λ dξ = ρ h W dξ
//! and the pressure force F = ½ k ρ g cos θ h² W across its section; the channel's banks push
//! back with ½ k ρ g cos θ h² dW/dξ, so that the momentum balance per unit mass is
//!
//!   du/dt = g sin θ − (1/λ) (∂F/∂ξ − ½ k ρ g cos θ h² ∂W/∂ξ) − τ_b/(ρh)
//!         = g sin θ − k g cos θ ∂h/∂ξ − τ_b/(ρh)
//!
//! (the one-dimensional equations of a flow in a channel, e.g. Hungr 1995's DAN with a
//! constant k). The width changes the depth a mass makes, h = λ/(ρW), not the form of the
//! balance.

use crate::math::Real;

/// The channel's width along the bed.
#[derive(Clone, Debug, PartialEq)]
pub enum Width {
    /// The same everywhere (m).
    Constant(Real),
    /// Linear in arc length between points (ξ (m), W (m)), ξ strictly ascending, at least two;
    /// the end values beyond the ends.
    Profile {
        /// Arc length of each point (m).
        xi: Vec<Real>,
        /// Width at each point (m).
        width: Vec<Real>,
    },
}

impl Default for Width {
    /// 1 m: every mass is then per metre of width, as in the slice.
    fn default() -> Self {
        Self::Constant(1.0)
    }
}

impl Width {
    /// The width W (m) and its rate ∂W/∂ξ (–) at arc length `xi`.
    pub fn at(&self, at: Real) -> (Real, Real) {
        match self {
            Self::Constant(w) => (*w, 0.0),
            Self::Profile { xi, width } => {
                let last = xi.len() - 1;
                if at <= xi[0] {
                    return (width[0], 0.0);
                }
                if at >= xi[last] {
                    return (width[last], 0.0);
                }
                let k = xi.partition_point(|v| *v <= at) - 1;
                let rate = (width[k + 1] - width[k]) / (xi[k + 1] - xi[k]);
                (width[k] + rate * (at - xi[k]), rate)
            }
        }
    }

    /// Whether it is the same everywhere.
    pub fn is_constant(&self) -> bool {
        matches!(self, Self::Constant(_))
    }

    /// What is wrong with it, if anything.
    pub fn check(&self) -> Result<(), String> {
        match self {
            Self::Constant(w) if *w > 0.0 && w.is_finite() => Ok(()),
            Self::Constant(w) => Err(format!("width {w} m: expected a positive number")),
            Self::Profile { xi, width } => {
                if xi.len() < 2 || xi.len() != width.len() {
                    return Err(format!(
                        "a width profile needs at least two points of (arc length, width), got {}",
                        xi.len().min(width.len())
                    ));
                }
                if let Some(k) = (1..xi.len())
                    .find(|&k| xi[k].partial_cmp(&xi[k - 1]) != Some(std::cmp::Ordering::Greater))
                {
                    return Err(format!(
                        "width point {} at {} m does not lie beyond point {} at {} m",
                        k + 1,
                        xi[k],
                        k,
                        xi[k - 1]
                    ));
                }
                if let Some(k) = width.iter().position(|w| !(*w > 0.0 && w.is_finite())) {
                    return Err(format!(
                        "width point {} is {} m wide: expected a positive number",
                        k + 1,
                        width[k]
                    ));
                }
                Ok(())
            }
        }
    }
}

/// The earth-pressure coefficient k of the depth-integrated pressure ½ k ρ g cos θ h².
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EarthPressure {
    /// The same k everywhere (–); 1 is the isotropic (hydrostatic) value AvaFrame uses.
    Constant(Real),
    /// Savage & Hutter (1989, 1991): a Mohr–Coulomb material of internal friction angle φ on
    /// a bed of friction angle δ ≤ φ is active where it stretches along the bed and passive
    /// where it is compressed,
    ///
    ///   k_act/pass = 2 (1 ∓ √(1 − cos²φ (1 + tan²δ)))/cos²φ − 1,  ∂u/∂ξ ≥ 0 / < 0.
    SavageHutter {
        /// k where the flow stretches, ∂u/∂ξ ≥ 0 (–).
        active: Real,
        /// k where it is compressed, ∂u/∂ξ < 0 (–).
        passive: Real,
    },
}

impl EarthPressure {
    /// Savage & Hutter's coefficients for the internal friction angle `phi_deg` and the bed
    /// friction angle `delta_deg` (degrees), or why there are none: δ > φ has no
    /// Mohr–Coulomb stress state (the square root's argument is negative).
    pub fn savage_hutter(phi_deg: Real, delta_deg: Real) -> Result<Self, String> {
        if !(phi_deg > 0.0 && phi_deg < 90.0) {
            return Err(format!(
                "internal friction angle {phi_deg}°: expected 0 < φ < 90"
            ));
        }
        let (phi, delta) = (phi_deg.to_radians(), delta_deg.to_radians());
        let c2 = phi.cos().powi(2);
        let root = 1.0 - c2 * (1.0 + delta.tan().powi(2));
        // δ = φ makes the argument zero up to rounding.
        if root < -1e-12 {
            return Err(format!(
                "the bed friction angle {delta_deg}° exceeds the internal friction angle {phi_deg}°: Savage and Hutter's k needs δ ≤ φ"
            ));
        }
        let root = root.max(0.0).sqrt();
        Ok(Self::SavageHutter {
            active: 2.0 * (1.0 - root) / c2 - 1.0,
            passive: 2.0 * (1.0 + root) / c2 - 1.0,
        })
    }

    /// k of a particle in the state `passive` (Savage and Hutter's; the constant otherwise).
    pub fn coefficient(&self, passive: bool) -> Real {
        match *self {
            Self::Constant(k) => k,
            Self::SavageHutter {
                active,
                passive: k_pass,
            } => {
                if passive {
                    k_pass
                } else {
                    active
                }
            }
        }
    }

    /// Whether k depends on the flow.
    pub fn depends_on_stretching(&self) -> bool {
        matches!(self, Self::SavageHutter { .. })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn savage_hutter_reduces_to_rankine_on_a_smooth_bed_and_meets_itself_at_delta_phi() {
        let phi: Real = 35.0;
        let s = phi.to_radians().sin();
        let Ok(EarthPressure::SavageHutter { active, passive }) =
            EarthPressure::savage_hutter(phi, 0.0)
        else {
            panic!("δ = 0 < φ has coefficients");
        };
        // Rankine's (1 ∓ sin φ)/(1 ± sin φ).
        assert!((active - (1.0 - s) / (1.0 + s)).abs() < 1e-12, "{active}");
        assert!((passive - (1.0 + s) / (1.0 - s)).abs() < 1e-12, "{passive}");
        // At δ = φ the root vanishes: both are 2/cos²φ − 1 = (1 + sin²φ)/cos²φ.
        let Ok(EarthPressure::SavageHutter { active, passive }) =
            EarthPressure::savage_hutter(phi, phi)
        else {
            panic!("δ = φ has coefficients");
        };
        let both = (1.0 + s * s) / (1.0 - s * s);
        // The root's argument is zero to a rounding of ~1e-16, whose square root moves k by
        // up to 2 · 1e-8/cos²φ.
        assert!((active - both).abs() < 1e-7 && (passive - both).abs() < 1e-7);
        assert!(EarthPressure::savage_hutter(30.0, 31.0).is_err());
        let k = EarthPressure::savage_hutter(35.0, 25.0).unwrap();
        assert!(k.coefficient(false) < 1.0 && k.coefficient(true) > 1.0);
    }

    #[test]
    fn a_width_profile_is_linear_between_its_points_and_constant_beyond() {
        let w = Width::Profile {
            xi: vec![10.0, 20.0, 40.0],
            width: vec![5.0, 15.0, 5.0],
        };
        assert_eq!(w.at(0.0), (5.0, 0.0));
        assert_eq!(w.at(15.0), (10.0, 1.0));
        assert_eq!(w.at(30.0), (10.0, -0.5));
        assert_eq!(w.at(50.0), (5.0, 0.0));
        assert!(w.check().is_ok());
        let bad = Width::Profile {
            xi: vec![10.0, 10.0],
            width: vec![5.0, 6.0],
        };
        assert!(bad.check().unwrap_err().contains("point 2"));
    }
}

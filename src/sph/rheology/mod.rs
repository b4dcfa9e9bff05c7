//! Rheologies: how a particle's apparent viscosity ζ follows from its local state.
//!
//! Every rheology but one is an apparent-viscosity model behind the [`Rheology`] trait: the
//! solver computes the strain rate, asks for ζ, and forms the deviatoric stress
//! τ = 2ζ (ε̇ − ½ tr(ε̇) I) of Lachamp et al. (2002), Eq. 10. The elastic–plastic
//! [`DruckerPrager`] and [`ElastoplasticMuI`] instead carry their deviatoric stress as a state
//! of each particle and hand the solver their [`Plasticity`]. A new rheology is a new file implementing the trait,
//! plus a variant of [`RheologyConfig`].

mod drucker_prager;
mod herschel_bulkley;
mod mohr_coulomb;
mod mu_i;
mod mu_i_elastoplastic;
mod newtonian;

pub use drucker_prager::DruckerPrager;
pub use herschel_bulkley::HerschelBulkley;
pub use mohr_coulomb::{Caps, MohrCoulomb, MohrCoulombCaps, MohrCoulombLaw};
pub use mu_i::MuI;
pub use mu_i_elastoplastic::ElastoplasticMuI;
pub use newtonian::Newtonian;

use serde::{Deserialize, Serialize};

use crate::math::Real;

/// What a rheology may depend on, for one particle.
#[derive(Clone, Copy, Debug, Default)]
pub struct LocalState {
    /// Pressure P from the equation of state (Pa); may be negative.
    pub pressure: Real,
    /// |ε̇₁ − ε̇₂| = √((ε̇xx − ε̇zz)² + 4 ε̇xz²), the shear rate γ̇ (1/s); for simple shear
    /// u(z) it equals |du/dz|.
    pub shear_rate: Real,
    /// Speed |u| (m/s).
    pub speed: Real,
    /// Density ρ (kg/m³).
    pub density: Real,
}

/// The depth and speed of a scene's flow, from which a rheology whose caps are not given
/// derives them (Mohr–Coulomb's `caps = "scene"`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlowScale {
    /// Depth scale d (m): the thickest release block or the inlet's stream.
    pub depth: Real,
    /// Speed scale V (m/s): √(2 g Δz + u²), the frictionless speed after the scene's drop Δz
    /// from the material's top to the profile's lowest point, u the inlet speed (0 without).
    pub speed: Real,
    /// Material density ρ (kg/m³).
    pub density: Real,
    /// Gravity g (m/s²).
    pub gravity: Real,
}

/// The friction μ of an elastic–plastic material's yield surface R ≤ μ (P + σₐ), R the
/// radius of Mohr's circle in the slice's plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum YieldFriction {
    /// μ = sin φ: Drucker–Prager matched to Mohr–Coulomb in plane strain ([`DruckerPrager`]).
    Coulomb {
        /// sin φ.
        sin_phi: Real,
    },
    /// μ = μ(I) = μ_s + (μ₂ − μ_s)/(1 + I₀/I), I = γ̇ d √(ρ_s/P), at the particle's shear rate
    /// γ̇ ([`ElastoplasticMuI`]).
    MuI {
        /// μ_s = tan of the static angle.
        mu_s: Real,
        /// μ₂ = tan of the limit angle.
        mu_2: Real,
        /// I₀.
        i0: Real,
        /// d √ρ_s (m·√(kg/m³)), so that I = γ̇ d √ρ_s/√P.
        d_sqrt_rho_s: Real,
    },
}

/// The elastic–plastic law of a rheology whose deviatoric stress is a particle state
/// ([`DruckerPrager`], [`ElastoplasticMuI`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plasticity {
    /// μ of the yield surface R = μ (P + σₐ).
    pub friction: YieldFriction,
    /// Cohesion σₐ (Pa).
    pub cohesion: Real,
    /// G/(ρ₀ c²), the shear modulus over the equation of state's areal bulk modulus: 1 − 2ν.
    pub shear_modulus_ratio: Real,
}

/// An apparent-viscosity rheology, or an elastic–plastic one ([`Rheology::plasticity`]).
pub trait Rheology: Send + Sync + std::fmt::Debug {
    /// Short name for outputs.
    fn name(&self) -> &'static str;
    /// Apparent viscosity ζ (Pa·s), never negative.
    fn apparent_viscosity(&self, state: &LocalState) -> Real;
    /// The largest ζ the model can return (Pa·s): it bounds the viscous time step.
    fn max_viscosity(&self) -> Real;
    /// True when ζ is always zero and there is no elastic–plastic stress: the solver then skips
    /// the strain-rate pass.
    fn is_inviscid(&self) -> bool {
        self.max_viscosity() == 0.0 && self.plasticity().is_none()
    }
    /// The elastic–plastic law, for a rheology whose deviatoric stress is a particle state
    /// rather than 2ζ ε̇′; `None` (the default) for an apparent-viscosity rheology.
    fn plasticity(&self) -> Option<Plasticity> {
        None
    }
}

/// The rheology of a scenario's material (`[material.rheology]`, selected by `kind`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum RheologyConfig {
    /// Mohr–Coulomb apparent viscosity with the dead-zone and plug caps (Lachamp et al. 2002,
    /// Eqs. 9 and 12).
    MohrCoulomb(MohrCoulomb),
    /// μ(I) rheology of dense granular flows (Jop, Forterre & Pouliquen 2006).
    MuI(MuI),
    /// Herschel–Bulkley viscoplastic fluid (Bingham for n = 1), for muddy debris flows.
    HerschelBulkley(HerschelBulkley),
    /// Elastic–perfectly-plastic with a Drucker–Prager surface matched to φ (Bui, Fukagawa,
    /// Sako & Ohno 2008).
    DruckerPrager(DruckerPrager),
    /// Elastic–plastic with the yield friction μ(I) at the particle's shear rate (Dunatunga &
    /// Kamrin 2015): μ(I)'s steady flows, an elastic solid below μ_s.
    MuIElastoplastic(ElastoplasticMuI),
    /// A Newtonian fluid of constant viscosity; `viscosity = 0` is the inviscid limit (only the
    /// artificial viscosity acts), used for verification.
    Newtonian(Newtonian),
}

impl RheologyConfig {
    /// The model as a trait object. Mohr–Coulomb's caps must be given or from Table 1, or
    /// filled in from the scene first ([`RheologyConfig::fill_from_scale`]); the error names
    /// the key when `caps = "scene"` had no scale to fill them from.
    pub fn build(&self) -> Result<Box<dyn Rheology>, String> {
        Ok(match self {
            Self::MohrCoulomb(m) => {
                let caps = m.resolved_caps(None).ok_or_else(|| {
                    "material.rheology.caps = \"scene\" derives the caps from a scene's release or inflow; give critical_speed, zeta_max_rest and zeta_max_flow, or caps = \"lachamp2002_table1\"".to_string()
                })?;
                Box::new(MohrCoulombLaw::new(m, caps))
            }
            Self::MuI(m) => Box::new(m.clone()),
            Self::HerschelBulkley(m) => Box::new(m.clone()),
            Self::DruckerPrager(m) => Box::new(m.clone()),
            Self::MuIElastoplastic(m) => Box::new(m.clone()),
            Self::Newtonian(n) => Box::new(n.clone()),
        })
    }

    /// Fills in what the rheology derives from the scene's flow scale; Mohr–Coulomb's caps as
    /// they run (given, from Table 1 or derived).
    pub fn fill_from_scale(&mut self, scale: &FlowScale) -> Option<MohrCoulombCaps> {
        match self {
            Self::MohrCoulomb(m) => m.fill_caps(scale),
            Self::MuI(_)
            | Self::HerschelBulkley(_)
            | Self::DruckerPrager(_)
            | Self::MuIElastoplastic(_)
            | Self::Newtonian(_) => None,
        }
    }

    /// The speed below which the model treats material as a dead zone (m/s), where it has one
    /// (Mohr–Coulomb: v_c, once resolved: given, from Table 1, or filled in from the scene).
    pub fn critical_speed(&self) -> Option<Real> {
        match self {
            Self::MohrCoulomb(m) => m.resolved_caps(None).map(|c| c.critical_speed),
            Self::MuI(_)
            | Self::HerschelBulkley(_)
            | Self::DruckerPrager(_)
            | Self::MuIElastoplastic(_)
            | Self::Newtonian(_) => None,
        }
    }

    /// Whether the model is elastic–plastic (its deviatoric stress a particle state), which
    /// sets some numerics defaults ([`crate::sph::Numerics::resolve_for`]).
    pub fn is_elastic_plastic(&self) -> bool {
        matches!(self, Self::DruckerPrager(_) | Self::MuIElastoplastic(_))
    }

    /// Whether the model is elastic–plastic with a yield that follows the shear rate
    /// (`mu_i_elastoplastic`), which sets further numerics defaults.
    pub fn is_rate_dependent_plastic(&self) -> bool {
        matches!(self, Self::MuIElastoplastic(_))
    }

    /// Checks every parameter; the error names the key.
    pub fn validate(&self) -> Result<(), String> {
        match self {
            Self::MohrCoulomb(m) => m.validate(),
            Self::MuI(m) => m.validate(),
            Self::HerschelBulkley(m) => m.validate(),
            Self::DruckerPrager(m) => m.validate(),
            Self::MuIElastoplastic(m) => m.validate(),
            Self::Newtonian(n) => n.validate(),
        }
    }
}

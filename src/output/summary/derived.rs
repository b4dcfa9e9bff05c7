//! Reading `summary.json`'s `derived` back into [`DerivedNumerics`].
//!
//! Its types are defined with the scene (`scenario::scene`, `sph::timestep`) and derive only
//! `Serialize`; these are serde's remote definitions of them for reading. The compiler checks
//! each against its type (a field added, renamed or retyped there fails to build here), and the
//! written JSON is still that of the types' own `Serialize`. Once those types derive
//! `Deserialize` themselves (with [`super::real`] on their numbers), this module can go.

use serde::{Deserialize, Deserializer};

use super::real;
use crate::math::Real;
use crate::scenario::scene::{DemProfile, DerivedNumerics, InflowDerived, TerrainCut};
use crate::sph::timestep::TimeStepLimits;

/// Reads `derived`.
pub(super) fn read<'de, D: Deserializer<'de>>(d: D) -> Result<DerivedNumerics, D::Error> {
    Derived::deserialize(d)
}

#[derive(Deserialize)]
#[serde(remote = "DerivedNumerics", deny_unknown_fields)]
struct Derived {
    #[serde(deserialize_with = "real")]
    h_m: Real,
    #[serde(deserialize_with = "real")]
    support_m: Real,
    #[serde(deserialize_with = "real")]
    particle_mass_kg_per_m: Real,
    particles: usize,
    #[serde(deserialize_with = "Limits::deserialize")]
    initial_time_step_limits_s: TimeStepLimits,
    wall_segments: usize,
    #[serde(default, deserialize_with = "dem_profile")]
    dem_profile: Option<DemProfile>,
    #[serde(default, deserialize_with = "inflow")]
    inflow: Option<InflowDerived>,
    #[serde(default, deserialize_with = "terrain_cut")]
    terrain_cut: Option<TerrainCut>,
}

/// An inviscid material's viscous limit is infinite: written as `null`.
#[derive(Deserialize)]
#[serde(remote = "TimeStepLimits", deny_unknown_fields)]
struct Limits {
    #[serde(deserialize_with = "real")]
    acoustic: Real,
    #[serde(deserialize_with = "real")]
    force: Real,
    #[serde(deserialize_with = "real")]
    viscous: Real,
}

#[derive(Deserialize)]
#[serde(remote = "DemProfile", deny_unknown_fields)]
struct Dem {
    dem: String,
    path: String,
    path_reversed: bool,
    #[serde(deserialize_with = "real")]
    spacing_m: Real,
    samples: usize,
    segments: usize,
    #[serde(deserialize_with = "real")]
    simplify_tolerance_m: Real,
    #[serde(deserialize_with = "real")]
    simplify_max_error_m: Real,
}

#[derive(Deserialize)]
#[serde(remote = "InflowDerived", deny_unknown_fields)]
struct Inflow {
    #[serde(deserialize_with = "real")]
    mass_rate_kg_per_s_m: Real,
    #[serde(deserialize_with = "real")]
    depth_m: Real,
    rows: usize,
    #[serde(deserialize_with = "real")]
    speed_m_s: Real,
    #[serde(deserialize_with = "real")]
    s_m: Real,
    #[serde(deserialize_with = "real")]
    buffer_length_m: Real,
    #[serde(deserialize_with = "real")]
    s_end_m: Real,
}

#[derive(Deserialize)]
#[serde(remote = "TerrainCut", deny_unknown_fields)]
struct Cut {
    profile_m: [Real; 2],
    kept_m: [Real; 2],
}

// An optional part is read through its remote definition in a newtype: serde reads an
// `Option` only of a type that is `Deserialize` itself.

fn dem_profile<'de, D: Deserializer<'de>>(d: D) -> Result<Option<DemProfile>, D::Error> {
    #[derive(Deserialize)]
    struct Part(#[serde(with = "Dem")] DemProfile);
    Ok(Option::<Part>::deserialize(d)?.map(|p| p.0))
}

fn inflow<'de, D: Deserializer<'de>>(d: D) -> Result<Option<InflowDerived>, D::Error> {
    #[derive(Deserialize)]
    struct Part(#[serde(with = "Inflow")] InflowDerived);
    Ok(Option::<Part>::deserialize(d)?.map(|p| p.0))
}

fn terrain_cut<'de, D: Deserializer<'de>>(d: D) -> Result<Option<TerrainCut>, D::Error> {
    #[derive(Deserialize)]
    struct Part(#[serde(with = "Cut")] TerrainCut);
    Ok(Option::<Part>::deserialize(d)?.map(|p| p.0))
}

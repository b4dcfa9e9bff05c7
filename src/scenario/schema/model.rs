//! Which model runs a scene (`model`), and the depth-averaged model's table
//! (`[depth_averaged]`).

use serde::{Deserialize, Serialize};

use super::Scenario;
use crate::math::Real;

/// The model a scenario asks for (`model`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Model {
    /// The model the scenario configures: the slice when it has `[numerics]` and no
    /// `[depth_averaged]`, the depth-averaged model when it has `[depth_averaged]` and no
    /// `[numerics]`. With both: the depth-averaged model for a scene without a structure (the
    /// cheaper model answers runout); the hand-over for a scene with a structure and
    /// `terrain.keep` and no `[inflow]` (the approach depth-averaged, the kept part in the
    /// slice); the slice for any other scene with a structure (what a structure sees needs
    /// it). Default.
    #[default]
    Auto,
    /// The vertical slice (the SPH solver of the founding paper, `[numerics]`).
    Slice,
    /// The depth-averaged SPH model along the bed (`[depth_averaged]`).
    DepthAveraged,
    /// Both, each where it is used: the depth-averaged model over the whole path records the
    /// hydrograph at `terrain.keep`'s start, which feeds the slice of the kept part from when
    /// the flow arrives there. Needs `[numerics]`, `[depth_averaged]`, a structure and
    /// `terrain.keep`, every release upstream of the kept part, and no `[inflow]` (the
    /// hand-over makes it).
    HandOver,
}

/// The model that runs, once `auto` is decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Runs {
    /// The vertical slice.
    Slice,
    /// The depth-averaged model.
    DepthAveraged,
    /// The depth-averaged approach handed over to the slice at the kept start.
    HandOver,
}

impl Runs {
    /// Its name, as the `model` key spells it.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Slice => "slice",
            Self::DepthAveraged => "depth_averaged",
            Self::HandOver => "hand_over",
        }
    }
}

/// The depth-averaged model (`[depth_averaged]`): particles along the bed's arc length, each
/// carrying a mass per metre of width, with the Savage–Hutter momentum balance and the bed's
/// friction (`[bed.friction]`: `none`, `coulomb` or `voellmy`). docs/model.md has the
/// equations.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepthAveragedConfig {
    /// Particle spacing along the bed at release (m). Required. A tenth of the release's
    /// length or finer resolves its depth profile; the closed-form checks converge at
    /// first order in it (docs/validation.md).
    pub dx: Real,
    /// Earth-pressure coefficient k of the depth-integrated pressure ½ k ρ g cos θ h² (–).
    /// Default 1, the isotropic (hydrostatic) value AvaFrame's com1DFA uses.
    #[serde(default = "one")]
    pub earth_pressure: Real,
    /// Internal friction angle φ of the material (degrees). Unset by default, when k is
    /// `earth_pressure`. Set, k is Savage & Hutter's active coefficient where the flow
    /// stretches along the bed and the passive one where it is compressed, from φ and the
    /// bed's friction angle δ (Coulomb's δ, Voellmy's arctan μ, Pouliquen's δ₁), which must
    /// not exceed φ; `earth_pressure` must then be left out. docs/model.md has the formula.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub internal_friction_angle: Option<Real>,
    /// With `internal_friction_angle`: the smoothing length of the stretching ∂u/∂ξ whose
    /// sign chooses the active or the passive k, over each particle's own (–). Default 4; at 1
    /// the sign follows the particles' noise (docs/model.md).
    #[serde(default = "default_stretching_smoothing")]
    pub stretching_smoothing: Real,
    /// With `internal_friction_angle`: the stretching rate, in units of √(g cos θ/h), beyond
    /// which a particle turns active or passive; within ± it a particle keeps its state (–).
    /// Default 0.05: without it a deposit at rest flips between the two and never rests.
    #[serde(default = "default_stretching_threshold")]
    pub stretching_threshold: Real,
    /// Basal cohesion c (Pa): a shear stress the bed resists whatever the normal stress, added
    /// to the friction's; it stops a layer thinner than c/(ρ g (sin θ − cos θ tan δ)) on a
    /// slope steeper than δ. Default 0.
    #[serde(default)]
    pub cohesion: Real,
    /// The channel's width (m): a number, the same everywhere, or a list of
    /// `[chainage s (m), width (m)]` points in ascending s, linear along the bed between them
    /// and the end values beyond. Default 1 m: every mass is then per metre of width, as in
    /// the slice. With a width, each particle carries the mass over the whole width and the
    /// mass figures of the run (its release, mass balance and `mass_kg_per_m` columns) are in
    /// kg over the width; the depth, speed, discharge per metre of width and pressure are as
    /// before.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<WidthKey>,
    /// Smoothing length over particle spacing, η = ℓ/(m/σ) (–). Default 1.5 (the kernel's
    /// support 2ℓ spans six particles).
    #[serde(default = "default_h_factor")]
    pub h_factor: Real,
    /// Largest smoothing length over the initial one (–): where particles scatter, at a
    /// thinning front, ℓ stops growing here. Default 50.
    #[serde(default = "default_max_smoothing_ratio")]
    pub max_smoothing_ratio: Real,
    /// Courant number C of the step Δt = C min ℓ/(|u| + √(k g h cos θ)) (–), in (0, 1].
    /// Default 0.4.
    #[serde(default = "default_courant")]
    pub courant: Real,
    /// Monaghan's artificial viscosity α (–), which spreads a shock over a few smoothing
    /// lengths. Default 0.5.
    #[serde(default = "default_artificial_viscosity")]
    pub artificial_viscosity: Real,
    /// Add the bed curvature's centrifugal part u² dθ/dξ to the normal stress. Default true.
    #[serde(default = "yes")]
    pub curvature: bool,
    /// Length of bed over which the curvature u² dθ/dξ is averaged (m). Default: twenty times
    /// the thickest release (20 m for a 1 m release), so that the flow feels the turns of the
    /// path and not those of a DEM's noise between samples: on avaWog the runout then agrees
    /// within 0.1 % on profiles sampled every 2.5 and 5 m (docs/validation.md). The runout
    /// still depends on it beyond that; docs/model.md says how much.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curvature_length: Option<Real>,
    /// Gravity g (m/s²). Default 9.81; with `[numerics]` too, both must agree.
    #[serde(default = "default_gravity")]
    pub gravity: Real,
    /// Flow depth below which a particle is not the front and a bin of the envelopes or a
    /// station counts as empty (m). Default: 1 % of the thickest release (1 cm for a 1 m
    /// release), so that it scales with the scene under Froude similarity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub front_depth: Option<Real>,
}

/// `depth_averaged.width` as written: one number or a list of `[s, W]` points.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum WidthKey {
    /// The same width everywhere (m).
    Constant(Real),
    /// `[chainage s (m), width (m)]` points in ascending s.
    Profile(Vec<[Real; 2]>),
}

impl<'de> Deserialize<'de> for WidthKey {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visit;
        const EXPECTED: &str = "a width in m, or a list of [chainage s (m), width (m)] points such as [[0.0, 30.0], [2000.0, 50.0]]";
        impl<'de> serde::de::Visitor<'de> for Visit {
            type Value = WidthKey;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(EXPECTED)
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<WidthKey, E> {
                Ok(WidthKey::Constant(v as Real))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<WidthKey, E> {
                Ok(WidthKey::Constant(v as Real))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<WidthKey, E> {
                Ok(WidthKey::Constant(v as Real))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<WidthKey, A::Error> {
                let mut points = Vec::new();
                while let Some(p) = seq.next_element::<[Real; 2]>()? {
                    points.push(p);
                }
                Ok(WidthKey::Profile(points))
            }
        }
        d.deserialize_any(Visit)
    }
}

fn default_stretching_smoothing() -> Real {
    4.0
}
fn default_stretching_threshold() -> Real {
    0.05
}
fn one() -> Real {
    1.0
}
fn yes() -> bool {
    true
}
fn default_h_factor() -> Real {
    1.5
}
fn default_max_smoothing_ratio() -> Real {
    50.0
}
fn default_courant() -> Real {
    0.4
}
fn default_artificial_viscosity() -> Real {
    0.5
}
fn default_gravity() -> Real {
    9.81
}

impl DepthAveragedConfig {
    /// The solver's parameters, for a material of density `density` (kg/m³).
    pub fn params(&self, density: Real) -> crate::depth_averaged::Params {
        crate::depth_averaged::Params {
            density,
            earth_pressure: self.earth_pressure,
            gravity: self.gravity,
            h_factor: self.h_factor,
            max_smoothing_ratio: self.max_smoothing_ratio,
            courant: self.courant,
            artificial_viscosity: self.artificial_viscosity,
            curvature: self.curvature,
            cohesion: self.cohesion,
            stretching_smoothing: self.stretching_smoothing,
            stretching_threshold: self.stretching_threshold,
        }
    }

    /// Checks the ranges; the message names the key.
    pub fn validate(&self) -> Result<(), String> {
        let key = "depth_averaged";
        for (name, v) in [
            ("dx", self.dx),
            ("earth_pressure", self.earth_pressure),
            ("stretching_smoothing", self.stretching_smoothing),
            ("stretching_threshold", self.stretching_threshold),
            ("h_factor", self.h_factor),
            ("gravity", self.gravity),
            ("curvature_length", self.curvature_length.unwrap_or(1.0)),
            ("front_depth", self.front_depth.unwrap_or(1.0)),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("{key}.{name} must be a positive number, got {v}"));
            }
        }
        if !(self.cohesion >= 0.0 && self.cohesion.is_finite()) {
            return Err(format!(
                "{key}.cohesion must be a number ≥ 0 Pa, got {}",
                self.cohesion
            ));
        }
        if let Some(phi) = self.internal_friction_angle {
            if !(phi > 0.0 && phi < 90.0) {
                return Err(format!(
                    "{key}.internal_friction_angle must be in (0, 90) degrees, got {phi}"
                ));
            }
            if self.earth_pressure != 1.0 {
                return Err(format!(
                    "{key}: set either earth_pressure (a constant k, here {}) or internal_friction_angle (Savage and Hutter's active/passive k), not both",
                    self.earth_pressure
                ));
            }
        }
        match &self.width {
            None => {}
            Some(WidthKey::Constant(w)) if !(*w > 0.0 && w.is_finite()) => {
                return Err(format!(
                    "{key}.width must be a positive number of m, got {w}"
                ));
            }
            Some(WidthKey::Constant(_)) => {}
            Some(WidthKey::Profile(points)) => {
                if points.len() < 2 {
                    return Err(format!(
                        "{key}.width: a list needs at least two [s, width] points, got {}",
                        points.len()
                    ));
                }
                for (k, [s, w]) in points.iter().enumerate() {
                    if !s.is_finite()
                        || (k > 0
                            && s.partial_cmp(&points[k - 1][0])
                                != Some(std::cmp::Ordering::Greater))
                    {
                        return Err(format!(
                            "{key}.width[{}]: s = {s} m must be finite and beyond the point before it",
                            k + 1
                        ));
                    }
                    if !(*w > 0.0 && w.is_finite()) {
                        return Err(format!(
                            "{key}.width[{}]: width {w} m must be a positive number",
                            k + 1
                        ));
                    }
                }
            }
        }
        if !(self.max_smoothing_ratio >= 1.0 && self.max_smoothing_ratio.is_finite()) {
            return Err(format!(
                "{key}.max_smoothing_ratio must be a number ≥ 1, got {}",
                self.max_smoothing_ratio
            ));
        }
        if !(self.courant > 0.0 && self.courant <= 1.0) {
            return Err(format!(
                "{key}.courant must be in (0, 1], got {}",
                self.courant
            ));
        }
        if !(self.artificial_viscosity >= 0.0 && self.artificial_viscosity.is_finite()) {
            return Err(format!(
                "{key}.artificial_viscosity must be a number ≥ 0, got {}",
                self.artificial_viscosity
            ));
        }
        Ok(())
    }
}

impl Scenario {
    /// The model that runs this scenario, `auto` decided (see [`Model::Auto`]), or why none
    /// can: the model asked for is not configured.
    pub fn runs(&self) -> Result<Runs, String> {
        let slice = self.numerics.is_some();
        let averaged = self.depth_averaged.is_some();
        match self.model {
            Model::Slice if slice => Ok(Runs::Slice),
            Model::Slice => Err(
                "model = \"slice\" needs a [numerics] table (numerics.dx and numerics.sound_speed)"
                    .into(),
            ),
            Model::DepthAveraged if averaged => Ok(Runs::DepthAveraged),
            Model::DepthAveraged => Err(
                "model = \"depth_averaged\" needs a [depth_averaged] table (depth_averaged.dx)"
                    .into(),
            ),
            Model::HandOver if slice && averaged => Ok(Runs::HandOver),
            Model::HandOver => Err(
                "model = \"hand_over\" needs a [numerics] table (the slice at the structure) and a [depth_averaged] table (the approach)"
                    .into(),
            ),
            Model::Auto => match (slice, averaged) {
                (true, false) => Ok(Runs::Slice),
                (false, true) => Ok(Runs::DepthAveraged),
                (true, true) if self.structures.is_empty() => Ok(Runs::DepthAveraged),
                (true, true) if self.terrain.keep.is_some() && self.inflow.is_none() => {
                    Ok(Runs::HandOver)
                }
                (true, true) => Ok(Runs::Slice),
                (false, false) => Err(
                    "expected a [numerics] table (the vertical slice) or a [depth_averaged] table (the depth-averaged model)"
                        .into(),
                ),
            },
        }
    }

    /// The particle spacing of the model that runs (m): `numerics.dx` or
    /// `depth_averaged.dx` (the slice's for a hand-over); NaN when neither is given (refused
    /// by validation).
    pub fn spacing(&self) -> Real {
        match (self.runs(), &self.numerics, &self.depth_averaged) {
            (Ok(Runs::DepthAveraged), _, Some(d)) => d.dx,
            (_, Some(n), _) => n.dx,
            (_, None, Some(d)) => d.dx,
            (_, None, None) => Real::NAN,
        }
    }
}

impl Scenario {
    /// The slice's `[numerics]`, or why the slice cannot run.
    pub fn slice_numerics(&self) -> Result<&crate::sph::Numerics, String> {
        self.numerics.as_ref().ok_or_else(|| {
            "the slice needs a [numerics] table (numerics.dx and numerics.sound_speed)".to_string()
        })
    }

    /// The slice's `material.rheology`, or why the slice cannot run.
    pub fn slice_rheology(&self) -> Result<&crate::sph::rheology::RheologyConfig, String> {
        self.material
            .rheology
            .as_ref()
            .ok_or_else(|| "material.rheology: required by the slice model".to_string())
    }
}

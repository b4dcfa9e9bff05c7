//! Every numerical tuning parameter of the solver, with its unit and default
//! (the `[numerics]` table of a scenario).

use serde::{Deserialize, Serialize};

use crate::math::Real;

/// Numerical parameters (the scenario's `[numerics]` table).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Numerics {
    /// Initial particle spacing Δx (m). Required. Table 1: 1.5e-3.
    pub dx: Real,
    /// Smoothing length over spacing, h/Δx. Default 1.2 (Lachamp et al., Sect. 2.2.1).
    #[serde(default = "default_h_factor")]
    pub h_factor: Real,
    /// Numerical speed of sound c (m/s) of the equation of state (Eq. 15); about ten times the
    /// largest flow speed keeps density within about 1 %. Required. Table 1: 20.
    pub sound_speed: Real,
    /// Acoustic (CFL) time-step factor C in Δt ≤ C h/(c + |u|max), at most 0.5. Default 0.25.
    #[serde(default = "default_quarter")]
    pub cfl: Real,
    /// Force time-step factor C in Δt ≤ C √(h/|a|max), at most 0.5. Default 0.25.
    #[serde(default = "default_quarter")]
    pub force_factor: Real,
    /// Viscous time-step factor C in Δt ≤ C h² ρ/ζmax. Default 0.125.
    #[serde(default = "default_viscous_factor")]
    pub viscous_factor: Real,
    /// How the explicit viscous limit Δt ≤ C h² ρ/ζ is met. Default `limit_step`.
    #[serde(default)]
    pub viscous_step: ViscousStep,
    /// Monaghan's artificial viscosity (Eqs. 7–8).
    #[serde(default)]
    pub artificial_viscosity: ArtificialViscosity,
    /// Gravitational acceleration g (m/s²), acting along −z. Default 9.81.
    #[serde(default = "default_gravity")]
    pub gravity: Real,
    /// The wall force. Default `virtual_lattice`.
    #[serde(default)]
    pub wall_force: WallForce,
    /// How the virtual lattice continues the pressure along a wall. Default `hydrostatic`;
    /// `measured` for an elastic–plastic material (`drucker_prager`), whose block slides on its
    /// bed as a block and feels the hydrostatic increment's push uphill all along it
    /// ([`Numerics::resolve_for`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_pressure_along: Option<WallPressureAlong>,
    /// Optional Lennard-Jones repulsion of Eq. 16 added to the wall force (Monaghan 1994).
    /// Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_repulsion: Option<LennardJones>,
    /// Whether the equation of state may give negative pressure (tension). Default false
    /// for an apparent-viscosity material: cohesionless granular matter carries no tension,
    /// and in a weakly compressible scheme a splash loses density through the continuity
    /// equation, so with tension it would pull itself together (the tensile instability) and
    /// gain energy it never had. Without tension, density is held at ρ₀ or above (below ρ₀ it
    /// carries no pressure either way). True for the elastic–plastic μ(I) material
    /// (`mu_i_elastoplastic`), with the density diffusion that keeps its pressure from ringing
    /// through zero ([`Numerics::resolve_for`]): without both its sheared layer dilates and
    /// loses its friction.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tension: Option<bool>,
    /// Whether the velocity gradient is corrected to first order (Bonet & Lok 1999):
    /// ∇u = G M⁻¹ with G = Σ Vᵦ (uᵦ − uₐ) ⊗ ∇ₐW and M = Σ Vᵦ (xᵦ − xₐ) ⊗ ∇ₐW, so that a
    /// linear velocity field is differentiated exactly also where the kernel is cut by a wall
    /// or a free surface (where det M < 1/4 the uncorrected G is kept). Default false (the
    /// founding paper's plain SPH gradient).
    #[serde(default)]
    pub gradient_correction: bool,
    /// Every this many steps, density is re-initialised by a Shepard-normalised kernel sum
    /// (Colagrossi & Landrini 2003), removing the drift of the continuity equation at free
    /// surfaces and in stretching flows; 0 never does. Default 20; 0 for an elastic–plastic
    /// material (`drucker_prager`), which the filter's pressure jumps keep shaking where
    /// nothing but the artificial viscosity damps them ([`Numerics::resolve_for`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_filter_interval: Option<u32>,
    /// δ of the density diffusion term added to the continuity equation (Molteni & Colagrossi
    /// 2009, with the hydrostatic part taken out as Fourtakas et al. 2019 take it out):
    /// dρₐ/dt += δ h c Σᵦ 2 (ρᵦ − ρₐ − ρ₀ g·(xᵦ − xₐ)/c²) (xᵦ − xₐ)·∇ₐWₐᵦ Vᵦ/|xᵦ − xₐ|².
    /// It smooths the particle-scale pressure noise of weakly compressible SPH, which a yield
    /// or a bed friction that counts tension as zero rectifies into extra friction. An
    /// elastic–plastic material is diffused only where it flows (pairs on the yield surface,
    /// weighted by the lesser γ̇/√(g/h), at most 1), so that a deposit at rest stays at rest
    /// (dimensionless, in [0, 1]). Default 0 (none); 1 for `mu_i_elastoplastic` ([`Numerics::resolve_for`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_diffusion: Option<Real>,
    /// The guard of last resort: a particle that ends a step behind a wall, or closer to it than
    /// this fraction of Δx, is put back at that distance and loses its velocity into the wall;
    /// each time is counted. Default 0.1.
    #[serde(default = "default_guard")]
    pub guard_distance: Real,
}

fn default_h_factor() -> Real {
    1.2
}
fn default_quarter() -> Real {
    0.25
}
fn default_viscous_factor() -> Real {
    0.125
}
fn default_gravity() -> Real {
    9.81
}
fn default_filter() -> u32 {
    20
}
fn default_guard() -> Real {
    0.1
}

/// Monaghan's artificial viscosity, Lachamp et al. (2002) Eqs. 7–8:
/// Πₐᵦ = (−a c μₐᵦ + b μₐᵦ²)/ρ̄ₐᵦ when uₐᵦ·rₐᵦ < 0, else 0;
/// μₐᵦ = h uₐᵦ·rₐᵦ/(rₐᵦ² + η²), ρ̄ₐᵦ the mass-weighted mean density.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArtificialViscosity {
    /// Linear coefficient a (dimensionless). Default 0.01 (the paper, after Monaghan 1994);
    /// 0.1 for an elastic–plastic material (`drucker_prager`), whose elastic ringing nothing
    /// else damps ([`Numerics::resolve_for`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<Real>,
    /// Quadratic coefficient b (dimensionless). Default 0.
    #[serde(default)]
    pub beta: Real,
    /// η/h, the regularisation of μₐᵦ. Default 0.1.
    #[serde(default = "default_eta")]
    pub eta_factor: Real,
}

fn default_alpha() -> Real {
    0.01
}

/// The linear coefficient a of an elastic–plastic material.
const ELASTIC_PLASTIC_ALPHA: Real = 0.1;

/// The density diffusion δ of an elastic–plastic μ(I) material, with tension: its steady
/// strip on 25° is within 9.1 % of Bagnold's profile at h/10 with 1, 32 % with 0.1, and
/// dilates and runs away without tension and diffusion.
const RATE_DEPENDENT_DIFFUSION: Real = 1.0;

impl ArtificialViscosity {
    /// The linear coefficient a: as given or resolved, else the default 0.01.
    pub fn alpha(&self) -> Real {
        self.alpha.unwrap_or_else(default_alpha)
    }
}
fn default_eta() -> Real {
    0.1
}

impl Default for ArtificialViscosity {
    fn default() -> Self {
        Self {
            alpha: None,
            beta: 0.0,
            eta_factor: default_eta(),
        }
    }
}

/// How a step meets the explicit viscous limit Δt ≤ C h² ρ/ζmax (`viscous_factor` C).
///
/// A dead-zone cap such as the founding paper's ζ⁰_max = 150 Pa·s makes that limit three to
/// five times tighter than the acoustic one (DESIGN.md §2), although the particles it binds
/// hardly move: the cap only stands in for the rigid, unyielded material of the
/// Mohr–Coulomb model (Lachamp et al. 2002, Sect. 2.3), and any cap large enough that the
/// creep it allows stays far below the critical speed makes the same dead zone.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ViscousStep {
    /// The step is cut to the viscous limit: the material model exactly as written.
    #[default]
    LimitStep,
    /// The step is set by the acoustic and force limits alone (Δtₐ), and in each step any
    /// apparent viscosity above what that step carries, ζ_step = ρ C h²/Δtₐ, is lowered to
    /// it. Where it binds this changes the model: a dead zone capped at ζ⁰_max creeps
    /// ζ⁰_max/ζ_step times faster (the run reports ζ_step and counts the particle-steps it
    /// lowered). Use it where that creep stays well below the critical speed and the result
    /// is shown not to depend on it (validation/README.md, the dead-zone sweep).
    CapViscosity,
}

/// How the virtual lattice's pressure varies along a wall (`numerics.wall_pressure_along`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WallPressureAlong {
    /// Hydrostatically, Pᵦ − Pₐ ⊇ ρₐ g·t̂ t, as in a pool at rest. Right for a fluid at rest
    /// against a sloping or vertical wall; for a layer sliding down a slope, whose pressure
    /// does not vary along it, it pushes the bed layer uphill with ρ g sin θ of the rows'
    /// pressure, and the bed's Coulomb friction on that push slows a granular block on 40°
    /// by 12 % (docs/model.md).
    #[default]
    Hydrostatic,
    /// With the particle's own pressure gradient, measured from its neighbours (the
    /// renormalised SPH gradient, exact for a linear field): Pᵦ − Pₐ ⊇ ρₐ t γ·t̂,
    /// γ = ∇Pₐ/ρₐ. In a pool at rest that is the hydrostatic increment; in a sliding layer
    /// it is what the layer's own pressure does. It costs a second pass over the neighbours
    /// of the particles a wall reaches.
    Measured,
}

/// How a wall pushes the particles near it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WallForce {
    /// Lachamp et al. (2002), Eq. 21: fₐ = Pₐ/√(mₐ/ρₐ) nₐ, a force per unit volume on each
    /// particle within r₀ = Δx of a wall. It cancels the missing kernel support of a particle
    /// one layer from the wall only.
    Lachamp,
    /// The compatibility condition of Eq. 17 applied to the particles the wall cuts away: the
    /// particle lattice is continued behind each wall segment by rows of virtual particles
    /// (spacing Δx, at depths ½Δx, 1½Δx, … while within 2h), with the particle's own
    /// density, the wall's velocity (zero), and its pressure extrapolated hydrostatically,
    /// Pᵦ = Pₐ + ρₐ g·(xᵦ − xₐ) (after Adami, Hu & Adams 2012, less their −aₐ term, which
    /// would feed the particle's own acceleration back into its wall force; along a wall the
    /// increment is scaled down where the particle carries less than the top layer's
    /// pressure, and below zero pressure the rows pull as real neighbours do). Each row enters the
    /// momentum (Eq. 4) and continuity (Eq. 5) sums in closed form, integrated along the
    /// segment, so a particle feels exactly what the missing neighbours would have supplied
    /// for a lattice-aligned state: every particle within 2h is held, not only the first
    /// layer, and a particle landing on the bed is slowed by the density it builds up.
    /// Rows are counted only from segments whose flow side the particle is on.
    #[default]
    VirtualLattice,
}

/// Monaghan's (1994) wall repulsion, Lachamp et al. (2002) Eq. 16, an acceleration:
/// f(r) = D [(r₀/r)^p₁ − (r₀/r)^p₂] r/r², for r ≤ r₀ = Δx.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LennardJones {
    /// Strength D = k g H (m²/s²), with 1 ≤ k ≤ 10 and H the initial flow height. Required.
    pub strength: Real,
    /// Exponent p₁. Default 4.
    #[serde(default = "default_p1")]
    pub p1: i32,
    /// Exponent p₂. Default 2.
    #[serde(default = "default_p2")]
    pub p2: i32,
}

fn default_p1() -> i32 {
    4
}
fn default_p2() -> i32 {
    2
}

impl Numerics {
    /// A parameter set with the given spacing (m) and speed of sound (m/s), defaults elsewhere.
    pub fn new(dx: Real, sound_speed: Real) -> Self {
        Self {
            dx,
            h_factor: default_h_factor(),
            sound_speed,
            cfl: default_quarter(),
            force_factor: default_quarter(),
            viscous_factor: default_viscous_factor(),
            viscous_step: ViscousStep::default(),
            artificial_viscosity: ArtificialViscosity::default(),
            gravity: default_gravity(),
            wall_force: WallForce::default(),
            wall_pressure_along: None,
            wall_repulsion: None,
            tension: None,
            gradient_correction: false,
            density_filter_interval: None,
            density_diffusion: None,
            guard_distance: default_guard(),
        }
    }

    /// Fills in the defaults that depend on the material: an elastic–plastic one (`plastic`)
    /// gets `wall_pressure_along = "measured"`, `density_filter_interval = 0` and
    /// `artificial_viscosity.alpha = 0.1`, every other `"hydrostatic"`, 20 and 0.01; one whose
    /// yield follows its shear rate (`rate_dependent`, `mu_i_elastoplastic`) also
    /// `tension = true` and `density_diffusion = 1`, every other false and 0. A value given is
    /// kept.
    pub fn resolve_for(&mut self, plastic: bool, rate_dependent: bool) {
        self.artificial_viscosity.alpha.get_or_insert(if plastic {
            ELASTIC_PLASTIC_ALPHA
        } else {
            default_alpha()
        });
        self.wall_pressure_along.get_or_insert(if plastic {
            WallPressureAlong::Measured
        } else {
            WallPressureAlong::Hydrostatic
        });
        self.density_filter_interval
            .get_or_insert(if plastic { 0 } else { default_filter() });
        let dense = plastic && rate_dependent;
        self.tension.get_or_insert(dense);
        self.density_diffusion
            .get_or_insert(if dense { RATE_DEPENDENT_DIFFUSION } else { 0.0 });
    }

    /// Whether the equation of state carries tension: as given or resolved, else false.
    pub fn tension(&self) -> bool {
        self.tension.unwrap_or(false)
    }

    /// δ of the density diffusion: as given or resolved, else 0.
    pub fn density_diffusion(&self) -> Real {
        self.density_diffusion.unwrap_or(0.0)
    }

    /// The wall's pressure along it: as given or resolved, else the default `hydrostatic`.
    pub fn wall_pressure_along(&self) -> WallPressureAlong {
        self.wall_pressure_along.unwrap_or_default()
    }

    /// The density filter's interval: as given or resolved, else the default 20.
    pub fn density_filter_interval(&self) -> u32 {
        self.density_filter_interval.unwrap_or_else(default_filter)
    }

    /// Smoothing length h (m).
    pub fn h(&self) -> Real {
        self.h_factor * self.dx
    }

    /// Checks every field; the error names the key.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("dx", self.dx),
            ("h_factor", self.h_factor),
            ("sound_speed", self.sound_speed),
            ("cfl", self.cfl),
            ("force_factor", self.force_factor),
            ("viscous_factor", self.viscous_factor),
        ];
        for (key, v) in positive {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("numerics.{key} must be a positive number, got {v}"));
            }
        }
        // Fewer than about 1 h/Δx leaves a particle a handful of neighbours and the kernel sums
        // far from their continuous values; beyond 3 each particle has hundreds and the wall
        // model's lattice rows no longer fit the support.
        if !(1.0..=3.0).contains(&self.h_factor) {
            return Err(format!(
                "numerics.h_factor must be in [1, 3] (h/Δx; 1.2 to 1.5 is usual), got {}",
                self.h_factor
            ));
        }
        // The wall guard relies on a step's travel staying below the kernel support (see
        // `Solver::integrate`): C_cfl h + C_force² h < 2h with room to spare.
        for (key, v) in [("cfl", self.cfl), ("force_factor", self.force_factor)] {
            if v > 0.5 {
                return Err(format!("numerics.{key} must be at most 0.5, got {v}"));
            }
        }
        let av = &self.artificial_viscosity;
        for (key, v) in [
            ("alpha", av.alpha()),
            ("beta", av.beta),
            ("eta_factor", av.eta_factor),
        ] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(format!(
                    "numerics.artificial_viscosity.{key} must be ≥ 0, got {v}"
                ));
            }
        }
        if !(self.gravity >= 0.0 && self.gravity.is_finite()) {
            return Err(format!(
                "numerics.gravity must be ≥ 0 m/s², got {}",
                self.gravity
            ));
        }
        // δ h c Δt/h² of the explicit diffusion grows with δ; 1 is the largest measured here.
        if !(0.0..=1.0).contains(&self.density_diffusion()) {
            return Err(format!(
                "numerics.density_diffusion must be in [0, 1] (0.1 is usual), got {}",
                self.density_diffusion()
            ));
        }
        if !(0.0..0.5).contains(&self.guard_distance) {
            return Err(format!(
                "numerics.guard_distance must be in [0, 0.5) (a fraction of dx), got {}",
                self.guard_distance
            ));
        }
        if let Some(lj) = &self.wall_repulsion
            && (!(lj.strength > 0.0 && lj.strength.is_finite()) || lj.p1 <= lj.p2 || lj.p2 < 1)
        {
            return Err(format!(
                "numerics.wall_repulsion needs strength > 0 and p1 > p2 ≥ 1, got strength = {}, p1 = {}, p2 = {}",
                lj.strength, lj.p1, lj.p2
            ));
        }
        Ok(())
    }
}

/// Limits beyond which a run stops with a diagnosis (the scenario's `[guards]` table).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuardLimits {
    /// Largest admissible compression ρ/ρ₀ − 1 of any particle (fraction); beyond it the run
    /// stops. A weakly compressible flow stays near (|u|/c)², about 1 % at c = 10 |u|max, but
    /// an impact (a particle hitting a wall, a surge hitting a dam) compresses by |u|/c, the
    /// water-hammer ratio, about 10 %; the default is twice that. (Expansion is not limited:
    /// without tension a particle below ρ₀ carries no pressure.) Default 0.2.
    #[serde(default = "default_density_band")]
    pub max_density_deviation: Real,
    /// Largest share of the particles that may leave the domain through its top or bottom
    /// (escapes, always numerical) before the run stops (fraction). Outflow through an open
    /// end of the profile is expected and only counted. Default 0.001.
    #[serde(default = "default_escape")]
    pub max_escaped_fraction: Real,
    /// Most time steps a run may take. The scene is refused before it runs when the end time
    /// over its first step, `end.time`/Δt₀, already exceeds it (a density or a viscous factor
    /// off by orders of magnitude makes steps of 1e-30 s), and a run stops when it takes
    /// more. Default 100 000 000 (about a day at 10 000 particles on two cores).
    #[serde(default = "default_max_steps")]
    pub max_steps: u64,
    /// Smallest admissible time step as a fraction of the first step Δt₀ (fraction). A step
    /// a thousand times below Δt₀ means speeds a thousand times the sound speed or
    /// accelerations a million times gravity: the state has blown up, and the run stops with
    /// the limit that bound and the particle that set it. Default 0.001.
    #[serde(default = "default_min_step_ratio")]
    pub min_step_ratio: Real,
    /// Most particles a scene may place: the release blocks, and the inlet over its feeding
    /// time, estimated before any is allocated. Default 5 000 000 (about 2.5 GB of solver
    /// state at the measured 500 bytes a particle).
    #[serde(default = "default_max_particles")]
    pub max_particles: u64,
    /// Most output times a run may write, `end.time`/`output.interval` (a row of every table
    /// at each). Default 1 000 000.
    #[serde(default = "default_max_output_times")]
    pub max_output_times: u64,
    /// Lowest fill an interior particle may have before it counts as dilated (–): the kernel
    /// sum of its neighbours' rest volumes, 1 in the packing of the release (the measure
    /// module `fill` has the definition). A dense granular flow's solid fraction falls from
    /// about 0.6 at rest to about 0.5 at the end of the dense regime (GDR MiDi 2004), a fill of
    /// about 0.83; below 0.8 the material has opened up beyond a dense flow. Slice runs only.
    /// Default 0.8.
    #[serde(default = "default_min_fill")]
    pub min_fill: Real,
    /// Largest share of the interior's mass that may be dilated at an output time before the
    /// dilation guard acts (–). Default 0.25.
    #[serde(default = "default_max_dilated_fraction")]
    pub max_dilated_fraction: Real,
    /// What the dilation guard does when more than `max_dilated_fraction` of the interior is
    /// below `min_fill`: `"warn"` (the summary's `dilation` says when and where, and the run
    /// goes on), `"stop"` (the run stops with that diagnosis, keeping what it wrote) or
    /// `"off"`. Default `"warn"`.
    #[serde(default)]
    pub dilation: DilationGuard,
}

/// What the dilation guard does (`guards.dilation`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DilationGuard {
    /// Say when and where in the summary; the run goes on. Default.
    #[default]
    Warn,
    /// Stop the run with the diagnosis.
    Stop,
    /// Do not measure.
    Off,
}

fn default_density_band() -> Real {
    0.2
}
fn default_escape() -> Real {
    0.001
}
fn default_max_steps() -> u64 {
    100_000_000
}
fn default_min_step_ratio() -> Real {
    0.001
}
fn default_max_particles() -> u64 {
    5_000_000
}
fn default_max_output_times() -> u64 {
    1_000_000
}
fn default_min_fill() -> Real {
    0.8
}
fn default_max_dilated_fraction() -> Real {
    0.25
}

impl Default for GuardLimits {
    fn default() -> Self {
        Self {
            max_density_deviation: default_density_band(),
            max_escaped_fraction: default_escape(),
            max_steps: default_max_steps(),
            min_step_ratio: default_min_step_ratio(),
            max_particles: default_max_particles(),
            max_output_times: default_max_output_times(),
            min_fill: default_min_fill(),
            max_dilated_fraction: default_max_dilated_fraction(),
            dilation: DilationGuard::default(),
        }
    }
}

impl GuardLimits {
    /// Checks every field; the error names the key.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.max_density_deviation > 0.0 && self.max_density_deviation < 1.0) {
            return Err(format!(
                "guards.max_density_deviation must be in (0, 1), got {}",
                self.max_density_deviation
            ));
        }
        if !(0.0..=1.0).contains(&self.max_escaped_fraction) {
            return Err(format!(
                "guards.max_escaped_fraction must be in [0, 1], got {}",
                self.max_escaped_fraction
            ));
        }
        if !(self.min_fill > 0.0 && self.min_fill <= 1.0) {
            return Err(format!(
                "guards.min_fill must be in (0, 1], got {}",
                self.min_fill
            ));
        }
        if !(0.0..1.0).contains(&self.max_dilated_fraction) {
            return Err(format!(
                "guards.max_dilated_fraction must be in [0, 1), got {}",
                self.max_dilated_fraction
            ));
        }
        if !(self.min_step_ratio > 0.0 && self.min_step_ratio < 1.0) {
            return Err(format!(
                "guards.min_step_ratio must be in (0, 1), got {}",
                self.min_step_ratio
            ));
        }
        for (key, v) in [
            ("max_steps", self.max_steps),
            ("max_particles", self.max_particles),
            ("max_output_times", self.max_output_times),
        ] {
            if v == 0 {
                return Err(format!("guards.{key} must be at least 1, got 0"));
            }
        }
        Ok(())
    }
}

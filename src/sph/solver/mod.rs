//! The step loop.
//!
//! One step, with every per-particle computation a gather over that particle's neighbours in
//! a fixed order, so that any number of threads gives bitwise the same result:
//!
//! 1. sort the particles by neighbour cell (counting sort) and permute every array;
//! 2. pass 1: continuity (Eq. 5) and, unless inviscid, the velocity gradient → ε̇ → ζ
//!    (rheology) → deviatoric stress (Eq. 10); the wall geometry of each particle;
//! 3. time step from the acoustic, force (last step's accelerations) and viscous limits;
//! 4. density update ρ ← ρ + Δt dρ/dt, then pressure from the equation of state (Eq. 15);
//! 5. pass 2: momentum (Eq. 4 with Eq. 10, artificial viscosity Eqs. 7–8), gravity and the
//!    wall force, with the new pressure;
//! 6. kick (with wall friction) and drift; then the guard, the finite-value and density checks,
//!    and the domain check.
//!
//! Density is advanced before the momentum and positions after it, each with the other's
//! latest value: a symplectic (Störmer–Verlet-like) splitting. Advancing density and velocity
//! from the same old state (forward Euler in (ρ, u)) amplifies every acoustic mode by
//! √(1 + (ω Δt)²) per step, which the weak artificial viscosity (a = 0.01) cannot damp.
//!
//! Each stage lives in a file of its own, with the `impl Solver` block that runs it: `sort`
//! (1), `wall_contacts` and `gradient_pass` (2), `time_step` (3), `density_update` and
//! `density_filter` (4), `force_pass` (5), `integrate` and `check` (6); `state` is what a checkpoint holds. This file holds the
//! solver's state, its construction and accessors, and the step that runs the stages in turn.

use serde::Serialize;

use crate::math::{Real, Vec2, vec2};
use crate::sph::boundary::WallModel;
use crate::sph::eos::LinearEos;
use crate::sph::inflow::Inflow;
use crate::sph::kernel::{CubicSpline, GradientTable};
use crate::sph::neighbours::CellList;
use crate::sph::params::{GuardLimits, Numerics};
use crate::sph::particles::{Particles, PermuteScratch};
use crate::sph::rheology::{Plasticity, Rheology, YieldFriction};
use crate::sph::timestep::TimeStepLimits;
use crate::terrain::walls::{BedFriction, Walls};

mod check;
mod density_filter;
mod density_update;
mod force_pass;
mod gradient_pass;
mod integrate;
mod sort;
mod state;
mod time_step;
mod wall_contacts;

pub use check::{GuardCounts, SolverError};
pub use gradient_pass::Stress;
pub use state::{RestoreError, SolverState};
pub use wall_contacts::WallContacts;

/// Smallest number of particles handed to one parallel task.
const MIN_CHUNK: usize = 256;

/// Per-particle rates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rates {
    /// Acceleration du/dt, gravity and walls included (m/s²).
    pub acc: Vec2,
    /// Wall acceleration alone (m/s²).
    pub wall_acc: Vec2,
    /// ∇P/ρ from the neighbours, which the virtual lattice continues along the wall with
    /// `numerics.wall_pressure_along = "measured"` (m/s²); zero otherwise, and for a particle
    /// no wall reaches.
    pub pressure_gradient: Vec2,
    /// dρ/dt, walls included (kg/m³/s).
    pub drho: Real,
    /// Neighbours within 2h, itself excluded.
    pub neighbours: u32,
}

/// The box a particle must stay in; leaving through an open profile end is outflow, leaving
/// through the top or bottom an escape.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Domain {
    /// First chainage (m).
    pub x_min: Real,
    /// Last chainage (m).
    pub x_max: Real,
    /// Floor (m).
    pub z_min: Real,
    /// Ceiling (m).
    pub z_max: Real,
}

/// What one step did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    /// Step length (s).
    pub dt: Real,
    /// The limits it was chosen from.
    pub limits: TimeStepLimits,
}

/// One stage of [`Solver::step`], in the order a step runs them (see [`Solver::run_stage`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// The cell-linked neighbour list, rebuilt by counting sort, the particles reordered by
    /// cell, and each particle's neighbours marked among its candidates.
    Neighbours,
    /// The wall geometry within 2h of each particle.
    Walls,
    /// Pass 1: pressure, dρ/dt and the velocity gradient → ε̇ → ζ → τ.
    VelocityGradient,
    /// Pass 2: σ/ρ², then du/dt with artificial viscosity, gravity and the wall force.
    Forces,
    /// Kick, friction, drift, wall guard and the per-particle checks.
    Integration,
}

/// The SPH solver for one scene. It knows nothing about files.
#[derive(Debug)]
pub struct Solver {
    numerics: Numerics,
    guards: GuardLimits,
    kernel: CubicSpline,
    grad_table: GradientTable,
    eos: LinearEos,
    rheology: Box<dyn Rheology>,
    walls: Walls,
    wall_model: WallModel,
    /// The tangential reaction (none, Coulomb at δ, or no slip) of each wall owner.
    wall_friction: Vec<BedFriction>,
    domain: Domain,
    gravity: Vec2,
    particles: Particles,
    initial_count: u64,
    pressure: Vec<Real>,
    stress: Vec<Stress>,
    /// σ/ρ² per particle: (xx, xz, zz) (m⁵/(kg s²)… i.e. Pa·m⁶/kg²).
    sigma_over_rho2: Vec<[Real; 3]>,
    /// −P/ρ² per particle, in place of σ/ρ² when the material is inviscid (τ = 0).
    minus_p_over_rho2: Vec<Real>,
    rates: Vec<Rates>,
    wall_contacts: WallContacts,
    flags: Vec<u8>,
    cells: CellList,
    scratch: PermuteScratch,
    time: Real,
    steps: u64,
    counts: GuardCounts,
    last: Option<StepReport>,
    /// Largest acceleration of the last step (m/s²), for the force limit of the next.
    last_max_acc: Real,
    /// Largest kinematic viscosity ζ/ρ the current step allows (m²/s): C h²/Δtₐ under
    /// `ViscousStep::CapViscosity`, ∞ otherwise.
    nu_cap: Real,
    /// Scratch reals, one per particle: the reordering's buffer for ρ and m, then the density
    /// filter's output (8 bytes a particle less than a buffer each).
    scratch_real: Vec<Real>,
    inflow: Option<Inflow>,
    /// A periodic strip (x₀, L): x wraps into [x₀, x₀ + L).
    period: Option<(Real, Real)>,
    /// Side walls of a channel: (width W (m), friction coefficient μ_w).
    side_walls: Option<(Real, Real)>,
    /// Smallest admissible step (s): below it the state has blown up and the step fails.
    smallest_step: Real,
    /// The elastic–plastic law and its 2G (Pa), for a rheology whose deviatoric stress is a
    /// particle state.
    plastic: Option<(Plasticity, Real)>,
    /// That state: the deviatoric stress (sxx = −szz, sxz) of each particle (Pa), in particle
    /// order; empty for an apparent-viscosity rheology.
    deviatoric: Vec<[Real; 2]>,
    /// Its Jaumann rate from pass 1 (Pa/s); the reordering's buffer between steps.
    deviatoric_rate: Vec<[Real; 2]>,
    /// The density diffusion's weight in [0, 1] of each particle of a diffused elastic–plastic
    /// material: how much it flowed in the last step (written after pass 1 for the next), in
    /// particle order; empty when nothing is diffused.
    flowing: Vec<Real>,
    /// The weights being written, and the reordering's buffer.
    flowing_next: Vec<Real>,
    /// The fastest wave (m/s), for the acoustic limit: c, or the longitudinal elastic wave
    /// √((K + G)/ρ₀) = c √(1 + G/K) of an elastic–plastic material.
    wave_speed: Real,
}

impl Solver {
    /// A solver for `particles` in a scene bounded by `walls` and `domain`.
    pub fn new(
        numerics: Numerics,
        guards: GuardLimits,
        rho0: Real,
        rheology: Box<dyn Rheology>,
        walls: Walls,
        domain: Domain,
        particles: Particles,
    ) -> Self {
        let mut numerics = numerics;
        let plasticity = rheology.plasticity();
        numerics.resolve_for(
            plasticity.is_some(),
            plasticity.is_some_and(|p| matches!(p.friction, YieldFriction::MuI { .. })),
        );
        let kernel = CubicSpline::new(numerics.h());
        let wall_model = WallModel {
            force: numerics.wall_force,
            along: numerics.wall_pressure_along(),
            repulsion: numerics.wall_repulsion,
            dx: numerics.dx,
            hydrostatic_scale: numerics.gravity.max(1e-12) * 0.5 * numerics.dx,
            alpha: numerics.artificial_viscosity.alpha(),
            c: numerics.sound_speed,
            h: numerics.h(),
            eta2: (numerics.artificial_viscosity.eta_factor * numerics.h()).powi(2),
        };
        let last_max_acc = numerics.gravity;
        let plastic = rheology.plasticity().map(|p| {
            let two_g = 2.0 * p.shear_modulus_ratio * rho0 * numerics.sound_speed.powi(2);
            (p, two_g)
        });
        let wave_speed = numerics.sound_speed
            * plastic.map_or(1.0, |(p, _)| (1.0 + p.shear_modulus_ratio).sqrt());
        let wall_friction = walls.owners.iter().map(|o| o.friction).collect();
        let mut particles = particles;
        particles.shrink_to_fit();
        let n = particles.len();
        let mut solver = Self {
            gravity: vec2(0.0, -numerics.gravity),
            eos: LinearEos {
                rho0,
                c: numerics.sound_speed,
                tension: numerics.tension(),
            },
            numerics,
            guards,
            grad_table: GradientTable::new(&kernel),
            kernel,
            rheology,
            walls,
            wall_model,
            wall_friction,
            domain,
            particles,
            initial_count: n as u64,
            pressure: Vec::with_capacity(n),
            stress: Vec::with_capacity(n),
            sigma_over_rho2: Vec::new(),
            minus_p_over_rho2: Vec::new(),
            rates: Vec::with_capacity(n),
            wall_contacts: WallContacts::default(),
            flags: Vec::with_capacity(n),
            cells: CellList::default(),
            scratch: PermuteScratch::default(),
            time: 0.0,
            steps: 0,
            counts: GuardCounts::default(),
            last: None,
            last_max_acc,
            nu_cap: Real::INFINITY,
            scratch_real: Vec::new(),
            inflow: None,
            period: None,
            side_walls: None,
            smallest_step: 0.0,
            plastic,
            deviatoric: Vec::new(),
            deviatoric_rate: Vec::new(),
            flowing: Vec::new(),
            flowing_next: Vec::new(),
            wave_speed,
        };
        solver.smallest_step = solver.guards.min_step_ratio * solver.initial_limits().dt();
        solver
    }

    /// The smallest admissible time step (s): `guards.min_step_ratio` times the first step's
    /// limit ([`Solver::initial_limits`]).
    pub fn smallest_step(&self) -> Real {
        self.smallest_step
    }

    /// Side-wall friction of a channel `width` (m) wide, with wall friction coefficient
    /// `mu_w` (Jop, Forterre & Pouliquen 2005; DESIGN.md §3): each particle is decelerated
    /// by 2 μ_w P/(ρ W) against its velocity, never reversing it.
    pub fn set_side_walls(&mut self, width: Real, mu_w: Real) {
        self.side_walls = Some((width, mu_w));
    }

    /// Makes the scene a periodic strip in x from `x0`, `length` long: a particle leaving one
    /// end enters at the other, and neighbours see across the ends. The walls must extend a
    /// kernel support beyond both ends. Call before the first step.
    pub fn set_periodic(&mut self, x0: Real, length: Real) {
        self.period = Some((x0, length));
        self.cells.set_periodic(x0, length);
    }

    /// The period (x₀, L) of a periodic strip.
    pub fn period(&self) -> Option<(Real, Real)> {
        self.period
    }

    /// Sets the gravity vector (m/s²); a periodic strip on a slope θ has a flat bed and
    /// gravity g (sin θ, −cos θ).
    pub fn set_gravity(&mut self, g: Vec2) {
        self.gravity = g;
    }

    /// Adds an inflow and fills its buffer; returns the particles placed. Call before the
    /// first step.
    pub fn set_inflow(&mut self, mut inflow: Inflow) -> usize {
        let placed = inflow.fill(&mut self.particles);
        self.counts.injected += placed as u64;
        self.counts.injected_mass += placed as Real * inflow.particle_mass();
        self.inflow = Some(inflow);
        placed
    }

    /// The inflow, if the scene has one.
    pub fn inflow(&self) -> Option<&Inflow> {
        self.inflow.as_ref()
    }

    /// The particles (sorted by cell; use `id` to follow one).
    pub fn particles(&self) -> &Particles {
        &self.particles
    }
    /// The particles, to set an initial state (a velocity field) before the first step.
    pub fn particles_mut(&mut self) -> &mut Particles {
        &mut self.particles
    }
    /// Pressure of each particle at the last evaluation (Pa).
    pub fn pressure(&self) -> &[Real] {
        &self.pressure
    }
    /// Stress state of each particle at the last evaluation.
    pub fn stress(&self) -> &[Stress] {
        &self.stress
    }
    /// Rates of each particle at the last evaluation (wall forces, neighbour counts).
    pub fn rates(&self) -> &[Rates] {
        &self.rates
    }
    /// The wall geometry around each particle, as found at the start of the last step (before
    /// the particles that left the domain at its end were removed).
    pub fn wall_contacts(&self) -> &WallContacts {
        &self.wall_contacts
    }

    /// The walls.
    pub fn walls(&self) -> &Walls {
        &self.walls
    }
    /// The wall model.
    pub fn wall_model(&self) -> &WallModel {
        &self.wall_model
    }
    /// Gravity (m/s²).
    pub fn gravity(&self) -> Vec2 {
        self.gravity
    }
    /// The kernel.
    pub fn kernel(&self) -> &CubicSpline {
        &self.kernel
    }
    /// The equation of state.
    pub fn eos(&self) -> &LinearEos {
        &self.eos
    }
    /// The numerical parameters.
    pub fn numerics(&self) -> &Numerics {
        &self.numerics
    }
    /// The domain.
    pub fn domain(&self) -> &Domain {
        &self.domain
    }
    /// The rheology.
    pub fn rheology(&self) -> &dyn Rheology {
        self.rheology.as_ref()
    }
    /// Simulated time (s).
    pub fn time(&self) -> Real {
        self.time
    }
    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// Guard and outflow counts so far.
    pub fn counts(&self) -> &GuardCounts {
        &self.counts
    }
    /// The last step taken.
    pub fn last_step(&self) -> Option<StepReport> {
        self.last
    }
    /// Particles at the start.
    pub fn initial_count(&self) -> u64 {
        self.initial_count
    }
    /// Heap bytes held by the solver's particle data and neighbour structure.
    pub fn heap_bytes(&self) -> usize {
        self.particles.heap_bytes()
            + self.pressure.capacity() * 8
            + self.stress.capacity() * std::mem::size_of::<Stress>()
            + self.sigma_over_rho2.capacity() * 24
            + self.minus_p_over_rho2.capacity() * 8
            + self.rates.capacity() * std::mem::size_of::<Rates>()
            + self.wall_contacts.heap_bytes()
            + self.flags.capacity()
            + self.cells.heap_bytes()
            + self.scratch.heap_bytes()
            + self.scratch_real.capacity() * 8
            + (self.deviatoric.capacity() + self.deviatoric_rate.capacity()) * 16
            + (self.flowing.capacity() + self.flowing_next.capacity()) * 8
    }

    /// The deviatoric stress state (sxx = −szz, sxz) of each particle (Pa), in particle order,
    /// for an elastic–plastic rheology; empty for an apparent-viscosity one.
    pub fn deviatoric_stress(&self) -> &[[Real; 2]] {
        &self.deviatoric
    }

    /// The fastest wave speed the acoustic limit is taken at (m/s).
    pub fn wave_speed(&self) -> Real {
        self.wave_speed
    }

    /// Evaluates stress and rates for the current state without advancing it (the particle
    /// order may change).
    pub fn evaluate(&mut self) {
        self.sort();
        let max_speed = self.update_pressure();
        self.find_wall_contacts();
        self.nu_cap = self.viscosity_cap(max_speed, self.last_max_acc);
        self.pass_density_and_stress();
        self.update_stress_over_rho2();
        self.pass_momentum();
    }

    /// Runs one stage of [`Solver::step`] alone on the current state, for the per-stage
    /// benchmarks (`benches/step.rs`). A stage reads what the stages before it left; run
    /// alone, [`Stage::Integration`] advances by the last step's length and skips the
    /// removal and diagnosis that follow it in a step. A run uses [`Solver::step`].
    pub fn run_stage(&mut self, stage: Stage) {
        match stage {
            Stage::Neighbours => self.sort(),
            Stage::Walls => self.find_wall_contacts(),
            Stage::VelocityGradient => {
                self.update_pressure();
                self.pass_density_and_stress();
            }
            Stage::Forces => {
                self.update_stress_over_rho2();
                self.pass_momentum();
            }
            Stage::Integration => self.integrate(self.last.map_or(0.0, |s| s.dt)),
        }
    }

    /// Advances one step, at most `dt_max` long (s).
    ///
    /// After the sort, a step is six parallel regions (pressure, walls, pass 1, state update,
    /// pass 2, integration), each reduction done inside the region whose data it reads: with two
    /// threads, an idle worker falls asleep after about 20 µs without work and waking it
    /// costs the next region tens of µs, so short regions of their own, or serial stretches
    /// between regions, cost more than their work.
    pub fn step(&mut self, dt_max: Real) -> Result<StepReport, SolverError> {
        self.sort();
        let max_speed = self.update_pressure();
        self.find_wall_contacts();
        self.nu_cap = self.viscosity_cap(max_speed, self.last_max_acc);
        let pass = self.pass_density_and_stress();
        self.counts.viscosity_capped += pass.capped;
        let limits = TimeStepLimits::with_wave_speed(
            &self.numerics,
            self.wave_speed,
            max_speed,
            self.last_max_acc,
            pass.max_nu,
        );
        self.check_step(&limits)?;
        let dt = limits.dt().min(dt_max);
        let every = self.numerics.density_filter_interval() as u64;
        let filter = every > 0 && (self.steps + 1).is_multiple_of(every);
        if filter || self.plastic.is_some() {
            self.advance_density(dt);
            if filter {
                self.filter_density();
            }
            self.update_pressure();
            self.advance_deviatoric(dt);
            self.update_stress_over_rho2();
        } else {
            self.advance_density_and_stress(dt);
        }
        self.last_max_acc = self.pass_momentum();
        let report = StepReport { dt, limits };
        self.integrate(dt);
        self.time += dt;
        self.steps += 1;
        self.last = Some(report);
        self.check_and_remove(dt)?;
        if let Some(f) = self.inflow.as_mut()
            && f.active(self.time - dt)
        {
            let placed = f.advance(dt, self.time, &mut self.particles);
            self.counts.injected += placed as u64;
            self.counts.injected_mass += placed as Real * f.particle_mass();
        }
        Ok(report)
    }
}

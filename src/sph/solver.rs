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

use rayon::prelude::*;
use serde::Serialize;

use crate::math::{Real, Vec2, vec2};
use crate::sph::boundary::{self, WallContact, WallModel};
use crate::sph::eos::LinearEos;
use crate::sph::inflow::Inflow;
use crate::sph::kernel::{CubicSpline, GradientTable};
use crate::sph::neighbours::CellList;
use crate::sph::params::{GuardLimits, Numerics, ViscousStep};
use crate::sph::particles::{Particles, PermuteScratch, retain};
use crate::sph::rheology::{LocalState, Rheology};
use crate::sph::timestep::TimeStepLimits;
use crate::terrain::walls::{BedFriction, Walls};

/// Smallest number of particles handed to one parallel task.
const MIN_CHUNK: usize = 256;

/// Per-particle stress state from pass 1.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stress {
    /// Apparent viscosity ζ (Pa·s).
    pub zeta: Real,
    /// Shear rate |ε̇₁ − ε̇₂| (1/s).
    pub shear_rate: Real,
    /// Deviatoric stress τxx = −τzz (Pa).
    pub tau_xx: Real,
    /// Deviatoric stress τxz (Pa).
    pub tau_xz: Real,
}

/// What pass 1 finds besides its per-particle output.
#[derive(Clone, Copy, Debug)]
struct PassOne {
    /// Largest ζ/ρ (m²/s), for the viscous step limit.
    max_nu: Real,
    /// Particles whose ζ reached the viscosity cap ρ ν_cap.
    capped: u64,
}

/// σ/ρ² (xx, xz, zz) with σ = −P I + τ (Eq. 10).
#[inline(always)]
fn sigma_over_rho2(p: Real, t: &Stress, rho: Real) -> [Real; 3] {
    let inv = 1.0 / (rho * rho);
    [(-p + t.tau_xx) * inv, t.tau_xz * inv, (-p - t.tau_xx) * inv]
}

/// −P/ρ², the σ/ρ² of an inviscid material.
#[inline(always)]
fn minus_p_over_rho2(p: Real, rho: Real) -> Real {
    -p / (rho * rho)
}

/// Per-particle rates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rates {
    /// Acceleration du/dt, gravity and walls included (m/s²).
    pub acc: Vec2,
    /// Wall acceleration alone (m/s²).
    pub wall_acc: Vec2,
    /// dρ/dt, walls included (kg/m³/s).
    pub drho: Real,
    /// Neighbours within 2h, itself excluded.
    pub neighbours: u32,
}

/// Particles per block of [`WallContacts`].
const WALL_BLOCK: usize = 1024;
/// The slot of a particle that no wall is within reach of.
const NO_WALL: u32 = u32::MAX;

/// The wall geometry of the particles that have a wall within 2h, stored for those alone: in
/// a flow on a bed most particles have none, and a [`WallContact`] is 128 bytes. Particles
/// are taken in fixed blocks, each with its own list, so that the lists are filled in
/// parallel, in particle order whatever the threads, and keep their capacity from step to
/// step.
#[derive(Clone, Debug, Default)]
pub struct WallContacts {
    blocks: Vec<Vec<WallContact>>,
    /// Per particle: its index in its block's list, or [`NO_WALL`].
    slot: Vec<u32>,
}

impl WallContacts {
    /// The walls around particle `i` ([`WallContact::NONE`] when none is within 2h).
    #[inline]
    pub fn get(&self, i: usize) -> &WallContact {
        match self.slot.get(i) {
            Some(&k) if k != NO_WALL => &self.blocks[i / WALL_BLOCK][k as usize],
            _ => &WallContact::NONE,
        }
    }

    /// How many particles have a wall within 2h.
    pub fn len(&self) -> usize {
        self.blocks.iter().map(Vec::len).sum()
    }

    /// Whether no particle has a wall within 2h.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn heap_bytes(&self) -> usize {
        self.slot.capacity() * 4
            + self.blocks.capacity() * std::mem::size_of::<Vec<WallContact>>()
            + self
                .blocks
                .iter()
                .map(|b| b.capacity() * std::mem::size_of::<WallContact>())
                .sum::<usize>()
    }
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

/// Counts of everything that left the domain or triggered a guard.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct GuardCounts {
    /// Times the wall guard put a particle back in front of a wall.
    pub wall_guard: u64,
    /// Particles that left through the downstream end of the profile.
    pub outflow_downstream: u64,
    /// Particles that left through the upstream end of the profile.
    pub outflow_upstream: u64,
    /// Particles that left through the top or bottom of the domain.
    pub escaped: u64,
    /// Mass that left through either end (kg/m).
    pub outflow_mass: Real,
    /// Mass that escaped (kg/m).
    pub escaped_mass: Real,
    /// Particles that entered through the inflow, the initial buffer included.
    pub injected: u64,
    /// Mass that entered through the inflow (kg/m).
    pub injected_mass: Real,
    /// Particle-steps whose apparent viscosity was lowered to what the step carries
    /// (`numerics.viscous_step = "cap_viscosity"`).
    pub viscosity_capped: u64,
}

/// Why a run stopped early.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SolverError {
    /// A quantity became NaN or infinite.
    #[error(
        "step {step}, t = {time:.6} s: particle {id} at (s = {x:.4} m, z = {z:.4} m) has a non-finite {quantity}; the last time step was {dt:.3e} s"
    )]
    NonFinite {
        step: u64,
        time: Real,
        id: u32,
        x: Real,
        z: Real,
        quantity: &'static str,
        dt: Real,
    },
    /// A density left its admissible band.
    #[error(
        "step {step}, t = {time:.6} s: particle {id} at (s = {x:.4} m, z = {z:.4} m) has density {rho:.2} kg/m³, {deviation:+.1} % from ρ₀ = {rho0} kg/m³, beyond the admissible compression of {band:.1} % (guards.max_density_deviation); the flow is too fast for the speed of sound or particles are being crushed against a wall"
    )]
    DensityOutOfBand {
        step: u64,
        time: Real,
        id: u32,
        x: Real,
        z: Real,
        rho: Real,
        rho0: Real,
        deviation: Real,
        band: Real,
    },
    /// Too many particles escaped through the top or bottom.
    #[error(
        "step {step}, t = {time:.6} s: {escaped} of {total} particles ({share:.3} %) left the domain through its top or bottom, more than guards.max_escaped_fraction allows ({limit:.3} %); the last was particle {id} at (s = {x:.4} m, z = {z:.4} m) moving at ({ux:.3}, {uz:.3}) m/s"
    )]
    Escaped {
        step: u64,
        time: Real,
        escaped: u64,
        total: u64,
        share: Real,
        limit: Real,
        id: u32,
        x: Real,
        z: Real,
        ux: Real,
        uz: Real,
    },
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

// Per-particle flags set in the parallel integration and read serially after it.
const GUARDED: u8 = 1;
const NON_FINITE: u8 = 2;
const OUT_OF_BAND: u8 = 4;
const LEFT_DOWNSTREAM: u8 = 8;
const LEFT_UPSTREAM: u8 = 16;
const ESCAPED: u8 = 32;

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
    /// tan δ (or ∞ for no slip, NaN for none) of each wall owner.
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
        let kernel = CubicSpline::new(numerics.h());
        let wall_model = WallModel {
            force: numerics.wall_force,
            repulsion: numerics.wall_repulsion,
            dx: numerics.dx,
            hydrostatic_scale: numerics.gravity.max(1e-12) * 0.5 * numerics.dx,
            alpha: numerics.artificial_viscosity.alpha,
            c: numerics.sound_speed,
            h: numerics.h(),
            eta2: (numerics.artificial_viscosity.eta_factor * numerics.h()).powi(2),
        };
        let last_max_acc = numerics.gravity;
        let wall_friction = walls.owners.iter().map(|o| o.friction).collect();
        let mut particles = particles;
        particles.shrink_to_fit();
        let n = particles.len();
        Self {
            gravity: vec2(0.0, -numerics.gravity),
            eos: LinearEos {
                rho0,
                c: numerics.sound_speed,
                tension: numerics.tension,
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
        }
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
    }

    /// The time-step limits for the current state, before any step has been taken: the
    /// acoustic limit at rest, the force limit under gravity alone, the viscous limit at the
    /// rheology's largest viscosity (lowered to what the step carries under
    /// `ViscousStep::CapViscosity`).
    pub fn initial_limits(&self) -> TimeStepLimits {
        let nu = self.rheology.max_viscosity() / self.eos.rho0;
        let nu_cap = self.viscosity_cap(0.0, self.numerics.gravity);
        TimeStepLimits::new(&self.numerics, 0.0, self.numerics.gravity, nu.min(nu_cap))
    }

    /// The largest kinematic viscosity ζ/ρ (m²/s) the last step allowed: C h²/Δtₐ with Δtₐ
    /// the acoustic and force limits' step, under `numerics.viscous_step = "cap_viscosity"`;
    /// ∞ otherwise (and before the first step).
    pub fn viscosity_cap_last(&self) -> Real {
        self.nu_cap
    }

    /// C h²/Δtₐ (m²/s) for the largest speed (m/s) and acceleration (m/s²) under
    /// `ViscousStep::CapViscosity`, with Δtₐ the smaller of the acoustic and force limits;
    /// ∞ under `ViscousStep::LimitStep`. Explicit diffusion at this kinematic viscosity is
    /// stable at Δtₐ, so capping ζ/ρ here leaves the step to the other two limits.
    fn viscosity_cap(&self, max_speed: Real, max_acc: Real) -> Real {
        match self.numerics.viscous_step {
            ViscousStep::LimitStep => Real::INFINITY,
            ViscousStep::CapViscosity => {
                let l = TimeStepLimits::new(&self.numerics, max_speed, max_acc, 0.0);
                let h = self.numerics.h();
                self.numerics.viscous_factor * h * h / l.acoustic.min(l.force)
            }
        }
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
        let limits = TimeStepLimits::new(&self.numerics, max_speed, self.last_max_acc, pass.max_nu);
        let dt = limits.dt().min(dt_max);
        let every = self.numerics.density_filter_interval as u64;
        if every > 0 && (self.steps + 1).is_multiple_of(every) {
            self.advance_density(dt);
            self.filter_density();
            self.update_pressure();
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
            let placed = f.advance(dt, &mut self.particles);
            self.counts.injected += placed as u64;
            self.counts.injected_mass += placed as Real * f.particle_mass();
        }
        Ok(report)
    }

    /// The cell list, the particles reordered by cell, and each particle's neighbours marked.
    fn sort(&mut self) {
        let support = self.kernel.support();
        let order = self.cells.build(&self.particles.x, support);
        self.particles
            .permute(order, &mut self.scratch, &mut self.scratch_real);
        self.cells
            .list_neighbours(&self.particles.x, support * support);
    }

    /// P from ρ (the equation of state); returns the largest particle speed (m/s), found in
    /// the same pass.
    fn update_pressure(&mut self) -> Real {
        let n = self.particles.len();
        let eos = self.eos;
        self.pressure.resize(n, 0.0);
        self.pressure
            .par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .zip(self.particles.rho.par_iter())
            .zip(self.particles.u.par_iter())
            .map(|((p, &rho), u)| {
                *p = eos.pressure(rho);
                u.norm_squared()
            })
            .reduce(|| 0.0, Real::max)
            .sqrt()
    }

    /// Without tension a particle below ρ₀ carries no pressure; its density is held at ρ₀
    /// (the same state for the momentum and energy equations), so that a particle that left
    /// the bulk keeps a sane volume m/ρ and resists at once when it is pressed again, rather
    /// than letting itself be squeezed against a wall until its deficit is filled.
    fn density_floor(&self) -> Real {
        if self.eos.tension {
            Real::NEG_INFINITY
        } else {
            self.eos.rho0
        }
    }

    /// ρ ← max(ρ + Δt dρ/dt, floor) ([`Solver::density_floor`]).
    fn advance_density(&mut self, dt: Real) {
        let (rates, floor) = (&self.rates, self.density_floor());
        self.particles
            .rho
            .par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .zip(rates.par_iter())
            .for_each(|(rho, r)| *rho = (*rho + dt * r.drho).max(floor));
    }

    /// [`Solver::advance_density`], then P and σ/ρ² from the new ρ
    /// ([`Solver::update_pressure`], [`Solver::update_stress_over_rho2`]), in one pass.
    fn advance_density_and_stress(&mut self, dt: Real) {
        let n = self.particles.len();
        let (eos, floor) = (self.eos, self.density_floor());
        let (rates, stress) = (&self.rates, &self.stress);
        self.pressure.resize(n, 0.0);
        let state = self
            .particles
            .rho
            .par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .zip(self.pressure.par_iter_mut())
            .enumerate()
            .map(move |(i, (rho, p))| {
                *rho = (*rho + dt * rates[i].drho).max(floor);
                *p = eos.pressure(*rho);
                (i, *rho, *p)
            });
        if self.rheology.is_inviscid() {
            self.minus_p_over_rho2.resize(n, 0.0);
            let out = &mut self.minus_p_over_rho2;
            state
                .zip(out.par_iter_mut())
                .for_each(|((_, rho, p), s)| *s = minus_p_over_rho2(p, rho));
        } else {
            self.sigma_over_rho2.resize(n, [0.0; 3]);
            let out = &mut self.sigma_over_rho2;
            state
                .zip(out.par_iter_mut())
                .for_each(|((i, rho, p), sig)| *sig = sigma_over_rho2(p, &stress[i], rho));
        }
    }

    /// The walls within 2h of each particle, for the two passes and the integration.
    fn find_wall_contacts(&mut self) {
        let n = self.particles.len();
        let (walls, model, kernel, g) = (&self.walls, &self.wall_model, &self.kernel, self.gravity);
        let x = &self.particles.x;
        let WallContacts { blocks, slot } = &mut self.wall_contacts;
        blocks.resize_with(n.div_ceil(WALL_BLOCK), Vec::new);
        slot.resize(n, NO_WALL);
        blocks
            .par_iter_mut()
            .zip(slot.par_chunks_mut(WALL_BLOCK))
            .enumerate()
            .for_each(|(b, (found, slots))| {
                found.clear();
                for (k, s) in slots.iter_mut().enumerate() {
                    let contact = model.contact(walls, kernel, x[b * WALL_BLOCK + k], g);
                    *s = if contact.touches() {
                        found.push(contact);
                        (found.len() - 1) as u32
                    } else {
                        NO_WALL
                    };
                }
            });
    }

    /// Pass 1: dρ/dt (Eq. 5, walls included, from the contacts found just before), neighbour
    /// counts and, unless the material is inviscid, ε̇ → ζ → τ; returns the largest ζ/ρ and
    /// the count of capped viscosities, found in the same pass.
    fn pass_density_and_stress(&mut self) -> PassOne {
        if self.rheology.is_inviscid() {
            self.pass_density_and_stress_impl::<false>()
        } else {
            self.pass_density_and_stress_impl::<true>()
        }
    }

    fn pass_density_and_stress_impl<const VISCOUS: bool>(&mut self) -> PassOne {
        let n = self.particles.len();
        self.stress.resize(n, Stress::default());
        self.rates.resize(n, Rates::default());
        let (cells, particles, pressure) = (&self.cells, &self.particles, &self.pressure);
        let grad_table = &self.grad_table;
        let (wall_model, contacts) = (&self.wall_model, &self.wall_contacts);
        let rheology = self.rheology.as_ref();
        let correct = self.numerics.gradient_correction;
        let nu_cap = self.nu_cap;
        let (max_nu, capped) = self
            .stress
            .par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .zip(self.rates.par_iter_mut())
            .enumerate()
            .map(|(i, (stress, rates))| {
                let (ui, rhoi) = (particles.u[i], particles.rho[i]);
                let mut drho = 0.0;
                let mut count = 0u32;
                // (∇u)ₐ = Σᵦ (mᵦ/ρᵦ)(uᵦ − uₐ) ⊗ ∇ₐWₐᵦ
                let (mut gxx, mut gxz, mut gzx, mut gzz) = (0.0, 0.0, 0.0, 0.0);
                let (mut mxx, mut mxz, mut mzx, mut mzz) = (0.0, 0.0, 0.0, 0.0);
                cells.for_each_listed(i, &particles.x, |j, r, r2| {
                    count += 1;
                    let gw = r * grad_table.factor(r2);
                    let mj = particles.m[j];
                    let uji = particles.u[j] - ui;
                    // Eq. 5: dρₐ/dt = Σᵦ mᵦ (uₐ − uᵦ)·∇ₐWₐᵦ
                    drho -= mj * uji.dot(&gw);
                    if VISCOUS {
                        let vj = mj / particles.rho[j];
                        let du = uji * vj;
                        gxx += du.x * gw.x;
                        gxz += du.x * gw.y;
                        gzx += du.y * gw.x;
                        gzz += du.y * gw.y;
                        if correct {
                            // xᵦ − xₐ = −r
                            mxx -= vj * r.x * gw.x;
                            mxz -= vj * r.x * gw.y;
                            mzx -= vj * r.y * gw.x;
                            mzz -= vj * r.y * gw.y;
                        }
                    }
                });
                drho += wall_model.density_rate(contacts.get(i), ui, rhoi);
                *rates = Rates {
                    drho,
                    neighbours: count,
                    ..Rates::default()
                };
                if VISCOUS && correct {
                    // Bonet & Lok (1999): ∇u = G M⁻¹.
                    let det = mxx * mzz - mxz * mzx;
                    if det > 0.25 {
                        let (ixx, ixz, izx, izz) = (mzz / det, -mxz / det, -mzx / det, mxx / det);
                        (gxx, gxz, gzx, gzz) = (
                            gxx * ixx + gxz * izx,
                            gxx * ixz + gxz * izz,
                            gzx * ixx + gzz * izx,
                            gzx * ixz + gzz * izz,
                        );
                    }
                }
                if VISCOUS {
                    // ε̇ = ½(∇u + ∇uᵀ); |ε̇₁ − ε̇₂| = √((ε̇xx − ε̇zz)² + 4 ε̇xz²)
                    let exz = 0.5 * (gxz + gzx);
                    let shear_rate = ((gxx - gzz).powi(2) + 4.0 * exz * exz).sqrt();
                    let zeta = rheology
                        .apparent_viscosity(&LocalState {
                            pressure: pressure[i],
                            shear_rate,
                            speed: ui.norm(),
                            density: rhoi,
                        })
                        .min(rhoi * nu_cap);
                    // τ = 2ζ(ε̇ − ½ tr(ε̇) I): τxx = ζ (ε̇xx − ε̇zz), τxz = 2ζ ε̇xz
                    *stress = Stress {
                        zeta,
                        shear_rate,
                        tau_xx: zeta * (gxx - gzz),
                        tau_xz: 2.0 * zeta * exz,
                    };
                }
                // The time-step limit's ν and the capped count (zero for an inviscid material).
                let nu = stress.zeta / rhoi;
                (
                    nu,
                    u64::from(nu_cap.is_finite() && stress.zeta >= rhoi * nu_cap),
                )
            })
            .reduce(|| (0.0, 0), |a, b| (a.0.max(b.0), a.1 + b.1));
        PassOne { max_nu, capped }
    }

    /// Density re-initialisation: a kernel average of the excess density ρ − ρ₀ (that is, of
    /// pressure), after the Shepard filter of Colagrossi & Landrini (2003):
    ///
    /// ρₐ ← ρ₀ + [Σᵦ Vᵦ Wₐᵦ (ρᵦ − ρ₀) + (Pₐ Ψₐ + ρₐ Hₐ)/c²] / max(1, Σᵦ Vᵦ Wₐᵦ + Ψₐ),
    ///
    /// over the particle itself and its neighbours, Vᵦ = mᵦ/ρᵦ, with the walls' virtual
    /// particles (kernel share Ψ, hydrostatic head H) at the extrapolated pressure. Where the
    /// support is empty — a free surface — the missing share counts as zero excess (P = 0),
    /// so an isolated particle, which no neighbour can decompress, loses the pressure it
    /// carried instead of keeping it as a loaded spring. The continuity equation lets density
    /// drift where the velocity divergence is mis-estimated (free surfaces, stretching flows);
    /// this removes the drift.
    fn filter_density(&mut self) {
        let (kernel, cells, particles, contacts) = (
            &self.kernel,
            &self.cells,
            &self.particles,
            &self.wall_contacts,
        );
        let eos = self.eos;
        let (rho0, c2) = (eos.rho0, eos.c * eos.c);
        let floor = if eos.tension {
            Real::NEG_INFINITY
        } else {
            rho0
        };
        self.scratch_real.resize(particles.len(), 0.0);
        self.scratch_real
            .par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .enumerate()
            .for_each(|(i, out)| {
                // The particle itself, then its neighbours.
                let self_vw = particles.m[i] / particles.rho[i] * kernel.w(0.0);
                let (mut excess, mut share) = (self_vw * (particles.rho[i] - rho0), self_vw);
                cells.for_each_listed(i, &particles.x, |j, _, r2| {
                    let vw = particles.m[j] / particles.rho[j] * kernel.w(r2.sqrt());
                    excess += vw * (particles.rho[j] - rho0);
                    share += vw;
                });
                let wall = contacts.get(i);
                let rho = particles.rho[i];
                excess +=
                    (eos.pressure(rho) * wall.virtual_fraction + rho * wall.virtual_head) / c2;
                share += wall.virtual_fraction;
                *out = (rho0 + excess / share.max(1.0)).max(floor);
            });
        self.particles.rho.copy_from_slice(&self.scratch_real);
    }

    /// σ/ρ² with σ = −P I + τ (Eq. 10), from the current pressure and density; for an
    /// inviscid material, whose σ is −P I, the one number −P/ρ².
    fn update_stress_over_rho2(&mut self) {
        let n = self.particles.len();
        let (stress, pressure, rho) = (&self.stress, &self.pressure, &self.particles.rho);
        if self.rheology.is_inviscid() {
            self.minus_p_over_rho2.resize(n, 0.0);
            self.minus_p_over_rho2
                .par_iter_mut()
                .with_min_len(MIN_CHUNK)
                .enumerate()
                .for_each(|(i, s)| *s = minus_p_over_rho2(pressure[i], rho[i]));
            return;
        }
        self.sigma_over_rho2.resize(n, [0.0; 3]);
        self.sigma_over_rho2
            .par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .enumerate()
            .for_each(|(i, sig)| *sig = sigma_over_rho2(pressure[i], &stress[i], rho[i]));
    }

    /// Pass 2: du/dt (Eq. 4 with Eq. 10 and Eqs. 7–8), gravity and the wall force; returns
    /// the largest |du/dt| (m/s²), for the next step's force limit.
    fn pass_momentum(&mut self) -> Real {
        if self.rheology.is_inviscid() {
            self.pass_momentum_impl::<false>()
        } else {
            self.pass_momentum_impl::<true>()
        }
    }

    fn pass_momentum_impl<const VISCOUS: bool>(&mut self) -> Real {
        let (kernel, cells, particles, pressure, sig, iso) = (
            &self.kernel,
            &self.cells,
            &self.particles,
            &self.pressure,
            &self.sigma_over_rho2,
            &self.minus_p_over_rho2,
        );
        let (wall_model, gravity) = (&self.wall_model, self.gravity);
        let grad_table = &self.grad_table;
        let contacts = &self.wall_contacts;
        let h = kernel.h;
        let c = self.numerics.sound_speed;
        let av = self.numerics.artificial_viscosity;
        let eta2 = (av.eta_factor * h).powi(2);
        let (minus_ac, beta_h) = (-av.alpha * c, av.beta * h);
        self.rates
            .par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .enumerate()
            .map(|(i, out)| {
                let (ui, rhoi, mi) = (particles.u[i], particles.rho[i], particles.m[i]);
                let (si, isoi) = if VISCOUS {
                    (sig[i], 0.0)
                } else {
                    ([0.0; 3], iso[i])
                };
                let mut acc = Vec2::zeros();
                cells.for_each_listed(i, &particles.x, |j, r, r2| {
                    let gw = r * grad_table.factor(r2);
                    let mj = particles.m[j];
                    let vr = (ui - particles.u[j]).dot(&r);
                    // Eqs. 7–8, Π = μ(−a c + b μ)/ρ̄ with μ = h v/(r² + η²), v = uₐᵦ·rₐᵦ
                    // when the pair approaches (v < 0), else Π = 0, and ρ̄ = (mₐρₐ + mᵦρᵦ)/
                    // (mₐ + mᵦ), written with one division: Π = h v (mₐ + mᵦ)(−a c d + b h v)
                    // /(d² (mₐρₐ + mᵦρᵦ)), d = r² + η². It is computed for every pair with
                    // v = 0 for a receding one (Π = 0): whether a pair approaches is a coin
                    // toss in a flow, and the branch cost more than the arithmetic.
                    let v = vr.min(0.0);
                    let d = r2 + eta2;
                    let pi = h * v * (mi + mj) * (minus_ac * d + beta_h * v)
                        / (d * d * (mi * rhoi + mj * particles.rho[j]));
                    // Eq. 4: Σᵦ mᵦ (σₐ/ρₐ² + σᵦ/ρᵦ² − Πₐᵦ I)·∇ₐWₐᵦ
                    if VISCOUS {
                        let sj = sig[j];
                        let sxx = si[0] + sj[0] - pi;
                        let sxz = si[1] + sj[1];
                        let szz = si[2] + sj[2] - pi;
                        acc.x += mj * (sxx * gw.x + sxz * gw.y);
                        acc.y += mj * (sxz * gw.x + szz * gw.y);
                    } else {
                        acc += gw * (mj * (isoi + iso[j] - pi));
                    }
                });
                let wall_acc = wall_model.acceleration(contacts.get(i), ui, pressure[i], rhoi, mi);
                out.wall_acc = wall_acc;
                out.acc = acc + gravity + wall_acc;
                out.acc.norm_squared()
            })
            .reduce(|| 0.0, Real::max)
            .sqrt()
    }

    fn integrate(&mut self, dt: Real) {
        let n = self.particles.len();
        self.flags.clear();
        self.flags.resize(n, 0);
        let (walls, rates, friction) = (&self.walls, &self.rates, &self.wall_friction);
        let contacts = &self.wall_contacts;
        let min_gap = self.numerics.guard_distance * self.numerics.dx;
        let dx = self.numerics.dx;
        let (rho0, band) = (self.eos.rho0, self.guards.max_density_deviation);
        let domain = self.domain;
        let period = self.period;
        let side_walls = self.side_walls;
        let pressure = &self.pressure;
        let inlet = self.inflow.as_ref().filter(|f| f.active(self.time));
        let Particles { x, u, rho, .. } = &mut self.particles;
        x.par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .zip(u.par_iter_mut())
            .zip(rho.par_iter())
            .zip(self.flags.par_iter_mut())
            .enumerate()
            .for_each(|(i, (((x, u), rho), flag))| {
                let (r, wall) = (&rates[i], contacts.get(i));
                // Kick, with the wall's tangential reaction; the inflow buffer moves as
                // prescribed.
                let buffered = inlet.is_some_and(|f| f.in_buffer(*x));
                let mut v = *u + r.acc * dt;
                if let Some((width, mu_w)) = side_walls
                    && !buffered
                {
                    // Side walls: a deceleration 2 μ_w P/(ρ W) against u, never reversing it.
                    let decel = 2.0 * mu_w * pressure[i].max(0.0) / (*rho * width);
                    let speed = v.norm();
                    if speed > 0.0 {
                        v *= (1.0 - decel * dt / speed).max(0.0);
                    }
                }
                if buffered {
                    v = inlet.map_or(v, |f| f.velocity());
                } else if wall.touches() {
                    match friction[wall.owner as usize] {
                        BedFriction::None => {}
                        BedFriction::Coulomb { angle } => {
                            v = boundary::coulomb_friction(
                                v,
                                r.wall_acc,
                                angle.to_radians().tan(),
                                dt,
                            )
                        }
                        BedFriction::NoSlip => {
                            if wall.distance < dx {
                                v = boundary::no_slip(v, r.wall_acc);
                            }
                        }
                    }
                }
                // Drift and density.
                let mut p = *x + v * dt;
                // A particle farther than 2h from every wall at the start of the step cannot
                // reach one: the acoustic and force limits keep a step's travel below
                // C h + C² h = 0.31 h (defaults), so only wall neighbours are guarded.
                if wall.touches()
                    && !buffered
                    && let Some((p_new, v_new)) = boundary::guard(walls, p, v, min_gap)
                {
                    p = p_new;
                    v = v_new;
                    *flag |= GUARDED;
                }
                if let Some((x0, length)) = period {
                    p.x = x0 + (p.x - x0).rem_euclid(length);
                }
                *x = p;
                *u = v;
                if !(p.x.is_finite()
                    && p.y.is_finite()
                    && v.x.is_finite()
                    && v.y.is_finite()
                    && rho.is_finite()
                    && *rho > 0.0)
                {
                    *flag |= NON_FINITE;
                } else if *rho / rho0 - 1.0 > band {
                    *flag |= OUT_OF_BAND;
                }
                if p.x > domain.x_max {
                    *flag |= LEFT_DOWNSTREAM;
                } else if p.x < domain.x_min {
                    *flag |= LEFT_UPSTREAM;
                } else if p.y > domain.z_max || p.y < domain.z_min {
                    *flag |= ESCAPED;
                }
            });
    }

    fn check_and_remove(&mut self, dt: Real) -> Result<(), SolverError> {
        let mut leaving = false;
        let mut last_escape = None;
        for (i, &f) in self.flags.iter().enumerate() {
            if f == 0 {
                continue;
            }
            let (id, p) = (self.particles.id[i], self.particles.x[i]);
            if f & NON_FINITE != 0 {
                let quantity =
                    if !(self.particles.rho[i].is_finite() && self.particles.rho[i] > 0.0) {
                        "or non-positive density"
                    } else if !(p.x.is_finite() && p.y.is_finite()) {
                        "position"
                    } else {
                        "velocity"
                    };
                return Err(SolverError::NonFinite {
                    step: self.steps,
                    time: self.time,
                    id,
                    x: p.x,
                    z: p.y,
                    quantity,
                    dt,
                });
            }
            if f & OUT_OF_BAND != 0 {
                let rho = self.particles.rho[i];
                return Err(SolverError::DensityOutOfBand {
                    step: self.steps,
                    time: self.time,
                    id,
                    x: p.x,
                    z: p.y,
                    rho,
                    rho0: self.eos.rho0,
                    deviation: 100.0 * (rho / self.eos.rho0 - 1.0),
                    band: 100.0 * self.guards.max_density_deviation,
                });
            }
            if f & GUARDED != 0 {
                self.counts.wall_guard += 1;
            }
            let m = self.particles.m[i];
            if f & LEFT_DOWNSTREAM != 0 {
                self.counts.outflow_downstream += 1;
                self.counts.outflow_mass += m;
                leaving = true;
            } else if f & LEFT_UPSTREAM != 0 {
                self.counts.outflow_upstream += 1;
                self.counts.outflow_mass += m;
                leaving = true;
            } else if f & ESCAPED != 0 {
                self.counts.escaped += 1;
                self.counts.escaped_mass += m;
                leaving = true;
                last_escape = Some(i);
            }
        }
        if let Some(i) = last_escape {
            let total = self.initial_count + self.counts.injected;
            let share = self.counts.escaped as Real / total.max(1) as Real;
            if share > self.guards.max_escaped_fraction {
                let (p, v) = (self.particles.x[i], self.particles.u[i]);
                return Err(SolverError::Escaped {
                    step: self.steps,
                    time: self.time,
                    escaped: self.counts.escaped,
                    total,
                    share: 100.0 * share,
                    limit: 100.0 * self.guards.max_escaped_fraction,
                    id: self.particles.id[i],
                    x: p.x,
                    z: p.y,
                    ux: v.x,
                    uz: v.y,
                });
            }
        }
        if leaving {
            let keep: Vec<bool> = self
                .flags
                .iter()
                .map(|f| f & (LEFT_DOWNSTREAM | LEFT_UPSTREAM | ESCAPED) == 0)
                .collect();
            self.particles.retain(&keep);
            retain(&mut self.pressure, &keep);
            retain(&mut self.stress, &keep);
            retain(&mut self.sigma_over_rho2, &keep);
            retain(&mut self.minus_p_over_rho2, &keep);
            retain(&mut self.rates, &keep);
        }
        Ok(())
    }
}

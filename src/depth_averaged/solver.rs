//! The thickness-integrated SPH step along the bed.
//!
//! Each particle i sits at arc length ξᵢ on the bed, moves along it at uᵢ and carries the mass
//! mᵢ (kg) over the channel's width W(ξ) (1 m by default, so that the mass is per metre of
//! width, as in the slice). Its line density, areal density and depth are kernel sums
//!
//!   λᵢ = Σⱼ mⱼ W(ξᵢ − ξⱼ, ℓᵢ)   (kg/m),   σᵢ = λᵢ/W(ξᵢ)   (kg/m²),   hᵢ = σᵢ/ρ,
//!
//! with a smoothing length that follows the particle spacing, ℓᵢ = η mᵢ/λᵢ. The Savage–Hutter
//! momentum balance along the bed (Savage & Hutter 1991; with the curvature of Gray, Wieland &
//! Hutter 1999), in a channel of width W (the [`super::channel`] module),
//!
//!   du/dt = g sin θ − (1/λ) (∂F/∂ξ − ½ k ρ g cos θ h² ∂W/∂ξ) − τ_b/(ρh),
//!   F = ½ k ρ g cos θ h² W,   σₙ = ρ h (g cos θ − u² dθ/dξ),
//!
//! is the 1D SPH equation of a barotropic fluid of density λ and pressure F = ½ k g cos θ σ² W/ρ
//! (N), with the banks' reaction beside it:
//!
//!   duᵢ/dt = g sin θᵢ − Σⱼ mⱼ (Fᵢ/λᵢ² + Fⱼ/λⱼ² + Πᵢⱼ) ∂W(ξᵢ − ξⱼ, ℓᵢⱼ)/∂ξᵢ
//!            + Fᵢ (∂W/∂ξ)ᵢ/(Wᵢ λᵢ),
//!
//! ℓᵢⱼ = ½(ℓᵢ + ℓⱼ) and Πᵢⱼ Monaghan's artificial viscosity, so that, in a channel of constant
//! width, momentum is exchanged in equal and opposite pairs. k is a constant or Savage &
//! Hutter's active/passive pair, chosen per particle by the sign of the SPH stretching
//! ∂u/∂ξ beyond a threshold (a particle keeps its state within it). The basal shear is applied after the explicit part, implicitly:
//! the velocity-squared part of Voellmy as u ← u/(1 + Δt (g/ξ)|u|/h), the dry part and the
//! cohesion c as a deceleration μ σₙ/σ + c/σ that can stop a particle but never reverse it (a
//! particle at rest stays at rest while the driving force is below the resistance), so that
//! neither sets the step. The step is Δt = C min ℓᵢ/(|uᵢ| + cᵢ), cᵢ = √(kᵢ g cos θ hᵢ): no
//! sound speed.
//!
//! Every sum is a gather over the particles in arc-length order, so a step gives the same bits
//! at any number of threads.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::bed::Bed;
use super::channel::{EarthPressure, Width};
use super::friction::BasalFriction;
use crate::math::Real;

/// Tuning of the depth-averaged model, each with its unit and default.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// Bulk density ρ of the flowing material (kg/m³). Default 300 (dense snow).
    pub density: Real,
    /// Earth-pressure coefficient k of the depth-integrated pressure ½ k ρ g cos θ h²
    /// (dimensionless). Default 1, the isotropic (hydrostatic) value AvaFrame uses.
    pub earth_pressure: Real,
    /// Gravity g (m/s²). Default 9.81.
    pub gravity: Real,
    /// Smoothing length over particle spacing, η = ℓ/(m/σ) (dimensionless). Default 1.5 (the
    /// kernel's support 2ℓ spans six particles).
    pub h_factor: Real,
    /// Largest smoothing length over the initial spacing (dimensionless): where particles
    /// scatter (a thinning front) ℓ stops growing here. Default 50.
    pub max_smoothing_ratio: Real,
    /// Courant number C of the step Δt = C min ℓ/(|u| + c) (dimensionless). Default 0.4.
    pub courant: Real,
    /// Monaghan's artificial viscosity α (dimensionless), which spreads a shock (a surge
    /// meeting a deposit) over a few smoothing lengths. Default 0.5.
    pub artificial_viscosity: Real,
    /// Add the bed curvature's centrifugal part −u² dθ/dξ to the normal stress. Default true.
    pub curvature: bool,
    /// Basal cohesion c (Pa): a shear stress the bed resists with whatever the normal stress,
    /// added to the friction's τ_b; like the dry friction it stops a particle but never
    /// reverses it. Default 0.
    pub cohesion: Real,
    /// The smoothing length of the stretching ∂u/∂ξ whose sign chooses Savage and Hutter's
    /// active or passive k, over each particle's own (dimensionless). Default 4. At 1 the sign
    /// follows the particles' noise: a fifth of a spreading parabolic cap's particles turn
    /// passive and its depth misses the similarity solution by 15 % RMS; at 4 by 0.6 %
    /// (docs/validation.md).
    pub stretching_smoothing: Real,
    /// The stretching rate, in units of √(g cos θ/h), beyond which a particle turns active or
    /// passive; between ±it a particle keeps its state (dimensionless). Default 0.05. Without
    /// it a deposit at rest, whose stretching is noise about zero, flips between the two and
    /// never comes to rest.
    pub stretching_threshold: Real,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            density: 300.0,
            earth_pressure: 1.0,
            gravity: 9.81,
            h_factor: 1.5,
            max_smoothing_ratio: 50.0,
            courant: 0.4,
            artificial_viscosity: 0.5,
            curvature: true,
            cohesion: 0.0,
            stretching_smoothing: 4.0,
            stretching_threshold: 0.05,
        }
    }
}

/// The 1D Wendland C2 kernel with support 2ℓ, W = (3/(4ℓ)) (1 − q/2)⁴ (2q + 1), q = |ξ|/ℓ
/// (Wendland 1995; ∫W dξ = 1).
pub(crate) fn kernel(r: Real, ell: Real) -> Real {
    let q = r.abs() / (2.0 * ell);
    if q >= 1.0 {
        return 0.0;
    }
    3.0 / (4.0 * ell) * (1.0 - q).powi(4) * (4.0 * q + 1.0)
}

/// dW/dξ of `kernel` at ξ = `r`.
fn kernel_gradient(r: Real, ell: Real) -> Real {
    let support = 2.0 * ell;
    let q = r.abs() / support;
    if q >= 1.0 || r == 0.0 {
        return 0.0;
    }
    -30.0 * q * (1.0 - q).powi(3) / (support * support) * r.signum()
}

/// The particles: structure of arrays, in no particular order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Column {
    /// Arc length along the bed (m).
    pub xi: Vec<Real>,
    /// Speed along the bed (m/s), positive downhill.
    pub u: Vec<Real>,
    /// Mass (kg) over the channel's width: per metre of width with the default width of 1 m.
    pub m: Vec<Real>,
    /// Smoothing length (m).
    pub ell: Vec<Real>,
    /// Areal density σ = ρh at the last step (kg/m²).
    pub sigma: Vec<Real>,
    /// Savage and Hutter's state of each particle: passive (compressed) or active; all active
    /// at the start, and without Savage and Hutter's k.
    pub passive: Vec<bool>,
}

impl Column {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.xi.len()
    }

    /// No particles.
    pub fn is_empty(&self) -> bool {
        self.xi.is_empty()
    }
}

/// What one step did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthAveragedStep {
    /// The step taken (s).
    pub dt: Real,
    /// Particles whose normal stress the curvature made negative (a convex bend taken fast):
    /// their normal stress, and so their friction, was set to zero.
    pub lift_off: usize,
}

/// The depth-averaged model of one scene.
#[derive(Clone, Debug)]
pub struct DepthAveraged {
    bed: Bed,
    friction: BasalFriction,
    params: Params,
    /// The channel's width W(ξ).
    width: Width,
    /// The earth-pressure coefficient k.
    earth: EarthPressure,
    column: Column,
    /// Largest smoothing length (m).
    ell_max: Real,
    time: Real,
    steps: u64,
    /// Mass that left over either end of the bed (kg over the width; kg/m at the default).
    outflow_mass: Real,
}

impl DepthAveraged {
    /// A model on `bed` with the material of depth `depth(ξ)` (m) between arc lengths `from`
    /// and `to` (m) at rest, in particles of spacing `dx` (m).
    pub fn new(
        bed: Bed,
        friction: BasalFriction,
        params: Params,
        (from, to): (Real, Real),
        dx: Real,
        depth: impl Fn(Real) -> Real,
    ) -> Self {
        let n = ((to - from) / dx).round().max(1.0) as usize;
        let spacing = (to - from) / n as Real;
        let mut column = Column::default();
        for k in 0..n {
            let xi = from + (k as Real + 0.5) * spacing;
            let h = depth(xi);
            if h > 0.0 {
                column.xi.push(xi);
                column.u.push(0.0);
                column.m.push(params.density * h * spacing);
                column.ell.push(params.h_factor * spacing);
                column.sigma.push(params.density * h);
                column.passive.push(false);
            }
        }
        let mut model = Self {
            bed,
            friction,
            params,
            width: Width::default(),
            earth: EarthPressure::Constant(params.earth_pressure),
            column,
            ell_max: params.max_smoothing_ratio * params.h_factor * spacing,
            time: 0.0,
            steps: 0,
            outflow_mass: 0.0,
        };
        // Settle σ and ℓ on each other before the first step.
        for _ in 0..4 {
            let order = model.order();
            let width = model.widths();
            model.update_density(&order, &width);
        }
        model
    }

    /// The model in a channel of `width`: each particle's mass becomes its depth's over the
    /// width there, ρ h W(ξ) Δξ. The default is 1 m, every mass per metre of width.
    pub fn with_width(mut self, width: Width) -> Self {
        if width == Width::default() {
            return self;
        }
        for k in 0..self.column.len() {
            self.column.m[k] *= width.at(self.column.xi[k]).0;
        }
        let constant = width.is_constant();
        self.width = width;
        // σ = λ/W and ℓ = η m/λ do not change when every mass is scaled alike.
        if constant {
            return self;
        }
        for _ in 0..4 {
            let order = self.order();
            let width = self.widths();
            self.update_density(&order, &width);
        }
        self
    }

    /// The model with the earth-pressure coefficient `earth` in place of the constant
    /// `Params::earth_pressure`.
    pub fn with_earth_pressure(mut self, earth: EarthPressure) -> Self {
        self.earth = earth;
        self
    }

    /// The channel's width.
    pub fn width(&self) -> &Width {
        &self.width
    }

    /// The earth-pressure coefficient.
    pub fn earth_pressure(&self) -> EarthPressure {
        self.earth
    }

    /// Sets every particle's speed to `u(ξ)` (m/s).
    pub fn set_speed(&mut self, u: impl Fn(Real) -> Real) {
        for k in 0..self.column.len() {
            self.column.u[k] = u(self.column.xi[k]);
        }
    }

    /// The particles.
    pub fn column(&self) -> &Column {
        &self.column
    }

    /// The bed.
    pub fn bed(&self) -> &Bed {
        &self.bed
    }

    /// Simulated time (s).
    pub fn time(&self) -> Real {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Mass in the domain (kg over the width; kg/m at the default width).
    pub fn mass(&self) -> Real {
        self.column.m.iter().sum()
    }

    /// Mass that left over either end of the bed (kg over the width; kg/m at the default
    /// width).
    pub fn outflow_mass(&self) -> Real {
        self.outflow_mass
    }

    /// The flow depth at arc length `xi` (m): the kernel sum of the particles' volumes, each
    /// with its own smoothing length, over the width there.
    pub fn depth_at(&self, xi: Real) -> Real {
        let c = &self.column;
        (0..c.len())
            .map(|j| c.m[j] * kernel(xi - c.xi[j], c.ell[j]))
            .sum::<Real>()
            / self.params.density
            / self.width.at(xi).0
    }

    /// Particle indices in arc-length order (ties by index).
    fn order(&self) -> Vec<usize> {
        let mut order: Vec<usize> = (0..self.column.len()).collect();
        order.sort_by(|&a, &b| {
            self.column.xi[a]
                .total_cmp(&self.column.xi[b])
                .then(a.cmp(&b))
        });
        order
    }

    /// For the particle at position `k` of `order`: the positions of `order` within reach
    /// 2 `reach` of it, in order.
    fn window(&self, order: &[usize], k: usize, reach: Real) -> std::ops::Range<usize> {
        let x = self.column.xi[order[k]];
        let mut lo = k;
        while lo > 0 && x - self.column.xi[order[lo - 1]] < 2.0 * reach {
            lo -= 1;
        }
        let mut hi = k + 1;
        while hi < order.len() && self.column.xi[order[hi]] - x < 2.0 * reach {
            hi += 1;
        }
        lo..hi
    }

    /// The channel's width and its rate at each particle, by index.
    fn widths(&self) -> Vec<(Real, Real)> {
        self.column.xi.iter().map(|&x| self.width.at(x)).collect()
    }

    /// The line density λᵢ = Σⱼ mⱼ W(ξᵢ − ξⱼ, ℓᵢ) (kg per metre of bed) with the current ℓᵢ,
    /// σᵢ = λᵢ/W(ξᵢ) with `width` from `widths`, then ℓᵢ = η mᵢ/λᵢ (bounded by
    /// `ell_max`) for the next sum.
    fn update_density(&mut self, order: &[usize], width: &[(Real, Real)]) {
        let c = &self.column;
        let eta = self.params.h_factor;
        let new: Vec<(Real, Real)> = (0..order.len())
            .into_par_iter()
            .map(|k| {
                let i = order[k];
                let lambda: Real = self
                    .window(order, k, c.ell[i])
                    .map(|w| {
                        let j = order[w];
                        c.m[j] * kernel(c.xi[i] - c.xi[j], c.ell[i])
                    })
                    .sum();
                let sigma = lambda / width[i].0;
                (sigma, (eta * c.m[i] / lambda).min(self.ell_max))
            })
            .collect();
        for (k, (sigma, ell)) in new.into_iter().enumerate() {
            let i = order[k];
            self.column.sigma[i] = sigma;
            self.column.ell[i] = ell;
        }
    }

    /// Advances the model by one step of at most `dt_max` (s).
    pub fn step(&mut self, dt_max: Real) -> DepthAveragedStep {
        let p = self.params;
        let g = p.gravity;
        let order = self.order();
        // Widths and inclinations at the particles, which do not move until the drift.
        let width = self.widths();
        self.update_density(&order, &width);
        let c = &self.column;
        let n = c.len();
        let angles: Vec<(Real, Real)> = c.xi.iter().map(|&x| self.bed.angle(x)).collect();
        let lambda: Vec<Real> = (0..n).map(|i| c.sigma[i] * width[i].0).collect();
        if self.earth.depends_on_stretching() {
            // A particle turns passive when it is compressed faster than the threshold and
            // active when it stretches faster: between, it keeps its state, so that a deposit
            // at rest, whose stretching is noise about zero, does not flip between the two.
            let stretching = self.stretching(&order, &lambda);
            let threshold = p.stretching_threshold;
            let states: Vec<bool> = (0..n)
                .map(|i| {
                    let theta = angles[i].0;
                    let h = self.column.sigma[i] / p.density;
                    let rate = threshold * (g * theta.cos().max(0.0) / h).sqrt();
                    if stretching[i] < -rate {
                        true
                    } else if stretching[i] > rate {
                        false
                    } else {
                        self.column.passive[i]
                    }
                })
                .collect();
            self.column.passive = states;
        }
        let c = &self.column;
        // Per particle: inclination, its rate, the pressure force across the section
        // F = ½ k g cos θ σ² W/ρ (N) and the wave speed c = √(k g cos θ h) (m/s).
        let local: Vec<(Real, Real, Real, Real)> = (0..n)
            .map(|i| {
                let (theta, dtheta) = angles[i];
                let gn = self.earth.coefficient(c.passive[i]) * g * theta.cos();
                let pressure = 0.5 * gn * c.sigma[i] * c.sigma[i] / p.density * width[i].0;
                (
                    theta,
                    dtheta,
                    pressure,
                    (gn * c.sigma[i] / p.density).sqrt(),
                )
            })
            .collect();
        let reach = c.ell.iter().copied().fold(0.0, Real::max);
        let accel: Vec<Real> = (0..n)
            .into_par_iter()
            .map(|k| {
                let i = order[k];
                let (theta, _, pi, ci) = local[i];
                let mut a = g * theta.sin();
                // A pair interacts within ℓᵢ + ℓⱼ ≤ ℓᵢ + ℓ_max.
                for w in self.window(&order, k, 0.5 * (c.ell[i] + reach)) {
                    let j = order[w];
                    if j == i {
                        continue;
                    }
                    let r = c.xi[i] - c.xi[j];
                    let ell = 0.5 * (c.ell[i] + c.ell[j]);
                    let grad = kernel_gradient(r, ell);
                    if grad == 0.0 {
                        continue;
                    }
                    let (pj, cj) = (local[j].2, local[j].3);
                    let mut term = pi / (lambda[i] * lambda[i]) + pj / (lambda[j] * lambda[j]);
                    let approach = (c.u[i] - c.u[j]) * r;
                    if approach < 0.0 {
                        let mu = ell * approach / (r * r + 0.01 * ell * ell);
                        let line = 0.5 * (lambda[i] + lambda[j]);
                        term += -p.artificial_viscosity * 0.5 * (ci + cj) * mu / line;
                    }
                    a -= c.m[j] * term * grad;
                }
                // The banks' reaction ½ k ρ g cos θ h² ∂W/∂ξ per λ (channel module).
                let rate = width[i].1;
                if rate != 0.0 {
                    a += pi * rate / (width[i].0 * lambda[i]);
                }
                a
            })
            .collect();
        let mut dt = dt_max;
        for (i, l) in local.iter().enumerate() {
            let speed = c.u[i].abs() + l.3;
            if speed > 0.0 {
                dt = dt.min(p.courant * c.ell[i] / speed);
            }
        }
        // The explicit part, then the basal shear implicitly (module docs).
        let turbulent = self.friction.turbulent_coefficient(g);
        // A law that depends on neither depth nor speed is read once a step.
        let constant = (!self.friction.depends_on_speed())
            .then(|| self.friction.dry_coefficient(0.0, 0.0, 0.0));
        let mut lift_off = 0;
        let mut by_index = vec![0.0; n];
        for (k, a) in accel.into_iter().enumerate() {
            by_index[order[k]] = a;
        }
        for i in 0..n {
            let (theta, dtheta, _, _) = local[i];
            let h = self.column.sigma[i] / p.density;
            let mut u = self.column.u[i] + dt * by_index[i];
            if turbulent > 0.0 {
                u /= 1.0 + dt * turbulent * u.abs() / h;
            }
            let mut normal = g * theta.cos();
            if p.curvature {
                normal -= u * u * dtheta;
            }
            if normal < 0.0 {
                normal = 0.0;
                lift_off += 1;
            }
            let g_n = g * theta.cos();
            // A particle lifting off the bed has no contact for the cohesion to act on.
            let cohesion = if normal > 0.0 {
                p.cohesion / self.column.sigma[i]
            } else {
                0.0
            };
            let slowed =
                |mu: Real| u.signum() * (u.abs() - dt * mu * normal - dt * cohesion).max(0.0);
            let mut next =
                slowed(constant.unwrap_or_else(|| self.friction.dry_coefficient(h, u, g_n)));
            if constant.is_none() {
                // Backward Euler in the speed: μ read at the speed it leaves. The iteration
                // contracts by Δt g cos θ ∂μ/∂u, a few hundredths at the Courant step.
                for _ in 0..4 {
                    next = slowed(self.friction.dry_coefficient(h, next, g_n));
                }
            }
            u = next;
            self.column.u[i] = u;
            self.column.xi[i] += dt * u;
        }
        self.remove_outflow();
        self.time += dt;
        self.steps += 1;
        DepthAveragedStep { dt, lift_off }
    }

    /// The rate of stretching along the bed at each particle, ∂u/∂ξ (1/s), by the SPH sum
    /// Σⱼ (mⱼ/λⱼ)(uⱼ − uᵢ) ∂W(ξᵢ − ξⱼ, s ℓᵢ)/∂ξᵢ with the smoothing `stretching_smoothing` s,
    /// indexed by particle.
    fn stretching(&self, order: &[usize], lambda: &[Real]) -> Vec<Real> {
        let c = &self.column;
        let by_order: Vec<Real> = (0..order.len())
            .into_par_iter()
            .map(|k| {
                let i = order[k];
                let ell = self.params.stretching_smoothing * c.ell[i];
                self.window(order, k, ell)
                    .map(|w| {
                        let j = order[w];
                        c.m[j] / lambda[j]
                            * (c.u[j] - c.u[i])
                            * kernel_gradient(c.xi[i] - c.xi[j], ell)
                    })
                    .sum()
            })
            .collect();
        let mut out = vec![0.0; order.len()];
        for (k, v) in by_order.into_iter().enumerate() {
            out[order[k]] = v;
        }
        out
    }

    /// Removes the particles beyond either end of the bed, adding their mass to the outflow.
    fn remove_outflow(&mut self) {
        let length = self.bed.length();
        let c = &mut self.column;
        let keep: Vec<bool> = c.xi.iter().map(|x| (0.0..=length).contains(x)).collect();
        if keep.iter().all(|k| *k) {
            return;
        }
        self.outflow_mass +=
            c.m.iter()
                .zip(&keep)
                .filter(|(_, k)| !**k)
                .map(|(m, _)| m)
                .sum::<Real>();
        for v in [&mut c.xi, &mut c.u, &mut c.m, &mut c.ell, &mut c.sigma] {
            let mut it = keep.iter();
            v.retain(|_| *it.next().unwrap_or(&true));
        }
        let mut it = keep.iter();
        c.passive.retain(|_| *it.next().unwrap_or(&true));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_kernel_has_unit_integral_and_its_gradient_is_its_derivative() {
        let ell = 0.3;
        let n = 20_000;
        let dx = 4.0 * ell / n as Real;
        let integral: Real = (0..n)
            .map(|k| kernel(-2.0 * ell + (k as Real + 0.5) * dx, ell) * dx)
            .sum();
        assert!((integral - 1.0).abs() < 1e-8, "{integral}");
        for r in [-0.5, -0.1, 0.05, 0.2, 0.55] {
            let e = 1e-6;
            let fd = (kernel(r + e, ell) - kernel(r - e, ell)) / (2.0 * e);
            assert!((fd - kernel_gradient(r, ell)).abs() < 1e-6, "{r}");
        }
    }
}

//! Measurements of the depth-averaged model: the flow depth and the depth-averaged speed at
//! points along the bed, one row of its time series, and its envelopes. Nothing here changes
//! the model.

use crate::depth_averaged::DepthAveraged;
use crate::depth_averaged::solver::kernel;
use crate::math::Real;
use crate::measure::envelope::Envelopes;

/// The flow at one point of the bed.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointFlow {
    /// Flow depth normal to the bed, the kernel sum Σ mⱼ W(ξ − ξⱼ, ℓⱼ)/(ρ W(ξ)) over the
    /// channel's width W(ξ) (m).
    pub depth: Real,
    /// Depth-averaged speed along the bed, Σ mⱼ uⱼ W / Σ mⱼ W (m/s); 0 where no mass is.
    pub speed: Real,
}

/// The flow at the arc lengths `xi` (m, ascending) of `model`, each particle scattered to the
/// points within its support, in index order (the same sums at any number of threads).
pub fn flow_at(model: &DepthAveraged, xi: &[Real], density: Real) -> Vec<PointFlow> {
    let c = model.column();
    let mut mass = vec![0.0; xi.len()];
    let mut momentum = vec![0.0; xi.len()];
    for j in 0..c.len() {
        let reach = 2.0 * c.ell[j];
        let lo = xi.partition_point(|x| *x <= c.xi[j] - reach);
        let hi = xi.partition_point(|x| *x < c.xi[j] + reach);
        for k in lo..hi {
            let w = c.m[j] * kernel(xi[k] - c.xi[j], c.ell[j]);
            mass[k] += w;
            momentum[k] += w * c.u[j];
        }
    }
    mass.iter()
        .zip(&momentum)
        .zip(xi)
        .map(|((&m, &p), &x)| PointFlow {
            depth: m / density / model.width().at(x).0,
            speed: if m > 0.0 { p / m } else { 0.0 },
        })
        .collect()
}

/// One row of the depth-averaged time series.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthAveragedRecord {
    /// Simulated time (s).
    pub time: Real,
    /// Steps so far.
    pub steps: u64,
    /// Particles in the domain.
    pub particles: usize,
    /// Mass in the domain (kg/m; kg over the channel's width when one is set).
    pub mass: Real,
    /// Mass that left over an end of the profile (kg/m; kg over the width when one is set).
    pub outflow: Real,
    /// Front chainage (m): the largest s of a particle whose own depth σ/ρ is at least the
    /// front depth; NaN when none is.
    pub front: Real,
    /// Largest particle depth σ/ρ (m).
    pub max_depth: Real,
    /// Largest particle speed |u| among the particles at least the front depth deep (m/s).
    pub max_speed: Real,
    /// Kinetic energy Σ ½ m u² (J/m; J over the width when one is set).
    pub kinetic_energy: Real,
    /// Potential energy of the bed points Σ m g z_bed(ξ) (J/m; J over the width when one is
    /// set).
    pub potential_energy: Real,
}

impl DepthAveragedRecord {
    /// The row of `model` now, with the front depth `front_depth` (m).
    pub fn of(model: &DepthAveraged, density: Real, gravity: Real, front_depth: Real) -> Self {
        let c = model.column();
        let bed = model.bed();
        let mut front_xi = Real::NEG_INFINITY;
        let (mut max_depth, mut max_speed, mut kinetic, mut potential) = (0.0, 0.0, 0.0, 0.0);
        for i in 0..c.len() {
            let h = c.sigma[i] / density;
            max_depth = Real::max(max_depth, h);
            if h >= front_depth {
                front_xi = front_xi.max(c.xi[i]);
                max_speed = Real::max(max_speed, c.u[i].abs());
            }
            kinetic += 0.5 * c.m[i] * c.u[i] * c.u[i];
            potential += c.m[i] * gravity * bed.point(c.xi[i]).1;
        }
        let front = if front_xi.is_finite() {
            bed.point(front_xi).0
        } else {
            Real::NAN
        };
        Self {
            time: model.time(),
            steps: model.steps(),
            particles: c.len(),
            mass: model.mass(),
            outflow: model.outflow_mass(),
            front,
            max_depth,
            max_speed,
            kinetic_energy: kinetic,
            potential_energy: potential,
        }
    }
}

/// The envelopes of a depth-averaged run: at the centres of the bins of an [`Envelopes`]
/// (chainage s), the flow depth and the depth-averaged speed of the kernel sums; a bin
/// shallower than the front depth counts as empty.
pub struct EnvelopeSampler {
    /// Arc length of each bin centre (m), ascending.
    xi: Vec<Real>,
    /// Depth below which a bin counts as empty (m).
    front_depth: Real,
}

impl EnvelopeSampler {
    /// A sampler for the bins of `envelopes` on `model`'s bed.
    pub fn new(envelopes: &Envelopes, model: &DepthAveraged, front_depth: Real) -> Self {
        let bed = model.bed();
        let xi = (0..envelopes.max_depth.len())
            .map(|k| bed.xi_at_s(envelopes.s(k)))
            .collect();
        Self { xi, front_depth }
    }

    /// Takes the model's state into `envelopes`.
    pub fn observe(&self, envelopes: &mut Envelopes, model: &DepthAveraged) {
        let rho = envelopes.density;
        for (k, f) in flow_at(model, &self.xi, rho).into_iter().enumerate() {
            if f.depth < self.front_depth {
                continue;
            }
            let speed = f.speed.abs();
            envelopes.max_depth[k] = envelopes.max_depth[k].max(f.depth);
            envelopes.max_mean_speed[k] = envelopes.max_mean_speed[k].max(speed);
            envelopes.max_speed[k] = envelopes.max_speed[k].max(speed);
            envelopes.max_pressure[k] = envelopes.max_pressure[k].max(rho * speed * speed);
        }
    }
}

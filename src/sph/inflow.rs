//! A constant mass flow rate entering the domain: an inlet buffer on a straight stretch of
//! bed, the way a hopper feeds a flume.
//!
//! The buffer holds `columns` columns of `rows` particles each, normal to the bed, moving at
//! the prescribed speed V along the bed. Each time the newest column has moved one particle
//! spacing, a new column is placed behind it, one spacing back: new particles never overlap
//! old ones, and they enter at the speed and the hydrostatic density of the stream they join,
//! so the inlet makes no shock. A particle carried past the buffer's downstream edge becomes
//! free. The buffer is as long as the kernel support plus a spacing, so that the first free
//! particle sees a full kernel of inflowing neighbours.
//!
//! Mass rate per metre of width: q = ρ₀ · rows · Δx · V (kg/(s·m)), so V = q/(ρ₀ rows Δx).

use serde::{Deserialize, Serialize};

use crate::math::{Real, Vec2};
use crate::sph::eos::LinearEos;
use crate::sph::particles::Particles;

/// A hydrograph at the inlet: depth and speed over time, linear between its rows and zero
/// outside them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Hydrograph {
    /// Times (s), strictly increasing.
    pub t: Vec<Real>,
    /// Flow depth normal to the bed (m), ≥ 0.
    pub depth: Vec<Real>,
    /// Depth-averaged speed along the bed, downhill (m/s), ≥ 0.
    pub speed: Vec<Real>,
}

impl Hydrograph {
    /// Depth and speed at time `t` (s): linear between rows, zero outside them.
    pub fn at(&self, t: Real) -> (Real, Real) {
        let n = self.t.len();
        if n == 0 || t < self.t[0] || t > self.t[n - 1] {
            return (0.0, 0.0);
        }
        let k = self.t.partition_point(|x| *x <= t).clamp(1, n - 1);
        let (t0, t1) = (self.t[k - 1], self.t[k]);
        let w = (t - t0) / (t1 - t0);
        let lerp = |v: &[Real]| v[k - 1] + w * (v[k] - v[k - 1]);
        (lerp(&self.depth), lerp(&self.speed))
    }

    /// ∫ h u dt over [0, `until`] (m³ per metre of width): the volume per metre of width
    /// the hydrograph carries, by the trapezoidal rule between rows.
    pub fn volume(&self, until: Real) -> Real {
        let mut v = 0.0;
        for k in 1..self.t.len() {
            let (a, b) = (self.t[k - 1], self.t[k].min(until));
            if b <= a {
                break;
            }
            let q = |t: Real| {
                let (h, u) = self.at(t);
                h * u
            };
            v += 0.5 * (q(a) + q(b)) * (b - a);
        }
        v
    }

    /// The largest depth (m) and speed (m/s).
    pub fn peaks(&self) -> (Real, Real) {
        let max = |v: &[Real]| v.iter().copied().fold(0.0, Real::max);
        (max(&self.depth), max(&self.speed))
    }

    /// The first time the depth is at least `depth` (m), if ever (s).
    pub fn arrival(&self, depth: Real) -> Option<Real> {
        (0..self.t.len())
            .find(|&k| self.depth[k] >= depth)
            .map(|k| self.t[k])
    }

    /// The hydrograph on a clock started at its time `start` (s): each time less `start`, the
    /// rows before it dropped and the value at `start` put first, so that
    /// `shifted.at(t) == self.at(start + t)` for every t ≥ 0 (up to rounding of the times).
    pub fn started_at(&self, start: Real) -> Self {
        let mut shifted = Self {
            t: Vec::with_capacity(self.t.len() + 1),
            depth: Vec::with_capacity(self.t.len() + 1),
            speed: Vec::with_capacity(self.t.len() + 1),
        };
        let first = self.t.partition_point(|t| *t <= start);
        if first > 0 && first < self.t.len() && self.t[first - 1] < start {
            let (h, u) = self.at(start);
            shifted.t.push(0.0);
            shifted.depth.push(h);
            shifted.speed.push(u);
        }
        let from = if first > 0 && self.t[first - 1] == start {
            first - 1
        } else {
            first
        };
        for k in from..self.t.len() {
            shifted.t.push(self.t[k] - start);
            shifted.depth.push(self.depth[k]);
            shifted.speed.push(self.speed[k]);
        }
        shifted
    }
}

/// The inlet of a constant mass flow rate.
#[derive(Clone, Debug, PartialEq)]
pub struct Inflow {
    /// Bed point at the buffer's upstream edge (m).
    pub origin: Vec2,
    /// Unit vector along the bed, downhill.
    pub along: Vec2,
    /// Unit normal of the bed, into the flow.
    pub normal: Vec2,
    /// Particle spacing Δx (m).
    pub dx: Real,
    /// Particles across the stream depth.
    pub rows: usize,
    /// Columns in the buffer.
    pub columns: usize,
    /// Speed along the bed in the buffer, V (m/s).
    pub speed: Real,
    /// Density ρ₀ (kg/m³) and sound speed, for the hydrostatic density of new particles.
    pub eos: LinearEos,
    /// Gravity (m/s²).
    pub gravity: Vec2,
    /// Simulated time after which nothing more enters and the buffer is released (s).
    pub until: Real,
    /// Distance of the newest column from the buffer's upstream edge (m).
    newest: Real,
    /// The depth and speed over time, in place of a constant rate; `rows` is then the most
    /// rows its deepest flow takes.
    hydrograph: Option<Hydrograph>,
}

impl Inflow {
    /// An inlet at `origin` on a bed running along `along`, carrying `mass_rate` (kg/(s·m))
    /// in `rows` particle rows of spacing `dx`, for a kernel support `support`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        origin: Vec2,
        along: Vec2,
        dx: Real,
        rows: usize,
        mass_rate: Real,
        support: Real,
        eos: LinearEos,
        gravity: Vec2,
        until: Real,
    ) -> Self {
        let along = along.normalize();
        let normal = Vec2::new(-along.y, along.x);
        let rows = rows.max(1);
        Self {
            origin,
            along,
            normal,
            dx,
            rows,
            columns: (support / dx).ceil() as usize + 1,
            speed: mass_rate / (eos.rho0 * rows as Real * dx),
            eos,
            gravity,
            until,
            newest: 0.5 * dx,
            hydrograph: None,
        }
    }

    /// The inlet fed by `hydrograph` instead of a constant rate, from time 0 (s): each new
    /// column takes the rows nearest the depth h(t) (none below half a row), and the buffer
    /// moves at the speed that carries the hydrograph's discharge q = h u in them, q/(rows Δx)
    /// (u itself where no row is). Nothing enters after its last row.
    pub fn with_hydrograph(mut self, hydrograph: Hydrograph) -> Self {
        let (depth, _) = hydrograph.peaks();
        self.rows = ((depth / self.dx).round() as usize).max(1);
        let end = hydrograph.t.last().copied().unwrap_or(0.0);
        self.until = self.until.min(end);
        self.hydrograph = Some(hydrograph);
        self.speed = self.speed_at(0.0);
        self
    }

    /// The hydrograph feeding it, if any.
    pub fn hydrograph(&self) -> Option<&Hydrograph> {
        self.hydrograph.as_ref()
    }

    /// Rows of a column placed at time `t` (s): all of them for a constant rate, those nearest
    /// the hydrograph's depth otherwise (possibly none).
    pub fn rows_at(&self, t: Real) -> usize {
        match &self.hydrograph {
            None => self.rows,
            Some(h) => ((h.at(t).0 / self.dx).round() as usize).min(self.rows),
        }
    }

    /// The buffer's speed at time `t` (s).
    pub fn speed_at(&self, t: Real) -> Real {
        let Some(h) = &self.hydrograph else {
            return self.speed;
        };
        let (depth, u) = h.at(t);
        match self.rows_at(t) {
            0 => u,
            rows => depth * u / (rows as Real * self.dx),
        }
    }

    /// Sets the buffer's speed to that of time `t` (s), to continue a run from a checkpoint.
    pub fn set_time(&mut self, t: Real) {
        self.speed = self.speed_at(t);
    }

    /// Distance of the newest column from the buffer's upstream edge (m): what the inlet
    /// carries from one step to the next.
    pub fn newest(&self) -> Real {
        self.newest
    }

    /// Sets [`Inflow::newest`], to continue a run from a checkpoint.
    pub fn set_newest(&mut self, newest: Real) {
        self.newest = newest;
    }

    /// The stream depth at the inlet, rows · Δx (m).
    pub fn depth(&self) -> Real {
        self.rows as Real * self.dx
    }

    /// The buffer length along the bed (m).
    pub fn length(&self) -> Real {
        self.columns as Real * self.dx
    }

    /// Mass rate per metre of width, ρ₀ rows Δx V (kg/(s·m)).
    pub fn mass_rate(&self) -> Real {
        self.eos.rho0 * self.depth() * self.speed
    }

    /// Mass of one particle, ρ₀ Δx² (kg/m).
    pub fn particle_mass(&self) -> Real {
        self.eos.rho0 * self.dx * self.dx
    }

    /// True while the inlet feeds the domain.
    pub fn active(&self, time: Real) -> bool {
        time < self.until
    }

    /// The prescribed velocity in the buffer (m/s).
    pub fn velocity(&self) -> Vec2 {
        self.along * self.speed
    }

    /// True when `x` lies in the buffer: within its length along the bed and within a spacing
    /// above the stream's depth.
    pub fn in_buffer(&self, x: Vec2) -> bool {
        let d = x - self.origin;
        let (xi, eta) = (d.dot(&self.along), d.dot(&self.normal));
        xi >= 0.0 && xi < self.length() && eta > 0.0 && eta < self.depth() + self.dx
    }

    /// Fills the buffer at the start; returns the particles placed.
    pub fn fill(&mut self, particles: &mut Particles) -> usize {
        let rows = self.rows_at(0.0);
        for c in 0..self.columns {
            self.place_column((c as Real + 0.5) * self.dx, rows, particles);
        }
        self.newest = 0.5 * self.dx;
        self.columns * rows
    }

    /// Moves the newest column on by V Δt and places the columns that now fit behind it, with
    /// the rows of `time` (s), the time at the step's end; then takes the speed of `time`.
    /// Returns the particles placed.
    pub fn advance(&mut self, dt: Real, time: Real, particles: &mut Particles) -> usize {
        self.newest += self.speed * dt;
        let rows = self.rows_at(time);
        let mut placed = 0;
        while self.newest >= 1.5 * self.dx {
            self.newest -= self.dx;
            self.place_column(self.newest, rows, particles);
            placed += rows;
        }
        self.speed = self.speed_at(time);
        placed
    }

    fn place_column(&self, xi: Real, rows: usize, particles: &mut Particles) {
        let depth = rows as Real * self.dx;
        // Hydrostatic in the stream: P = ρ₀ (−g·n)(depth − η), ρ from the equation of state.
        let g_n = -self.gravity.dot(&self.normal);
        for k in 0..rows {
            let eta = (k as Real + 0.5) * self.dx;
            let x = self.origin + self.along * xi + self.normal * eta;
            let p = self.eos.rho0 * g_n * (depth - eta);
            let rho = self.eos.density(p.max(0.0));
            particles.push(x, self.velocity(), rho, self.particle_mass());
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_hydrograph_started_later_reads_the_same_values_on_its_own_clock() {
        use super::Hydrograph;
        let h = Hydrograph {
            t: vec![0.0, 1.0, 3.0, 4.0],
            depth: vec![0.0, 0.5, 1.5, 0.0],
            speed: vec![0.0, 2.0, 6.0, 0.0],
        };
        for start in [0.0, 0.25, 1.0, 2.5] {
            let s = h.started_at(start);
            assert_eq!(s.t[0], 0.0, "start {start}: its clock starts at 0");
            assert!(
                s.t.windows(2).all(|w| w[0] < w[1]),
                "start {start}: {:?}",
                s.t
            );
            for k in 0..=40 {
                let t = k as f64 * 0.1;
                let (a, b) = (s.at(t), h.at(start + t));
                assert!(
                    (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12,
                    "start {start}, t {t}: {a:?} against {b:?}"
                );
            }
        }
        // Before its first row a hydrograph is zero; started there, it keeps its rows.
        assert_eq!(h.started_at(0.0), h);
    }

    use super::*;

    fn inlet() -> Inflow {
        let eos = LinearEos {
            rho0: 1500.0,
            c: 20.0,
            tension: false,
        };
        Inflow::new(
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, -0.5),
            0.002,
            5,
            7.0,
            0.0048,
            eos,
            Vec2::new(0.0, -9.81),
            Real::INFINITY,
        )
    }

    #[test]
    fn the_buffer_carries_the_prescribed_mass_rate() {
        let mut f = inlet();
        assert!((f.mass_rate() - 7.0).abs() < 1e-12);
        let mut p = Particles::default();
        f.fill(&mut p);
        let n0 = p.len();
        // Over 1 s the inlet places q·1 s of mass, to within one column.
        let dt = 1e-4;
        for _ in 0..10_000 {
            f.advance(dt, 0.0, &mut p);
        }
        let placed = (p.len() - n0) as Real * f.particle_mass();
        let column = f.rows as Real * f.particle_mass();
        assert!((placed - 7.0).abs() <= column, "placed {placed} kg/m");
    }

    #[test]
    fn a_new_column_lands_one_spacing_behind_the_last() {
        let mut f = inlet();
        let mut p = Particles::default();
        f.fill(&mut p);
        let before = p.len();
        // Just enough to place one column.
        f.advance(1.0001 * f.dx / f.speed, 0.0, &mut p);
        assert_eq!(p.len() - before, f.rows);
        let d = p.x[before] - f.origin;
        let xi = d.dot(&f.along);
        assert!(xi > 0.0 && xi < f.dx, "new column at ξ = {xi}");
        assert!(f.in_buffer(p.x[before]));
    }
}

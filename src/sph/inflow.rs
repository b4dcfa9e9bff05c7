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

use crate::math::{Real, Vec2};
use crate::sph::eos::LinearEos;
use crate::sph::particles::Particles;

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
        }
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
        for c in 0..self.columns {
            self.place_column((c as Real + 0.5) * self.dx, particles);
        }
        self.newest = 0.5 * self.dx;
        self.columns * self.rows
    }

    /// Moves the newest column on by V Δt and places the columns that now fit behind it;
    /// returns the particles placed.
    pub fn advance(&mut self, dt: Real, particles: &mut Particles) -> usize {
        self.newest += self.speed * dt;
        let mut placed = 0;
        while self.newest >= 1.5 * self.dx {
            self.newest -= self.dx;
            self.place_column(self.newest, particles);
            placed += self.rows;
        }
        placed
    }

    fn place_column(&self, xi: Real, particles: &mut Particles) {
        let depth = self.depth();
        // Hydrostatic in the stream: P = ρ₀ (−g·n)(depth − η), ρ from the equation of state.
        let g_n = -self.gravity.dot(&self.normal);
        for k in 0..self.rows {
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
            f.advance(dt, &mut p);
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
        f.advance(1.0001 * f.dx / f.speed, &mut p);
        assert_eq!(p.len() - before, f.rows);
        let d = p.x[before] - f.origin;
        let xi = d.dot(&f.along);
        assert!(xi > 0.0 && xi < f.dx, "new column at ξ = {xi}");
        assert!(f.in_buffer(p.x[before]));
    }
}

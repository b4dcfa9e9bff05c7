//! Wall forces, wall friction and the guard that keeps particles out of the solid.

use crate::math::{Mat2, Real, Vec2};
use crate::sph::kernel::CubicSpline;
use crate::sph::params::{LennardJones, WallForce, WallPressureAlong};
use crate::terrain::walls::{Segment, Walls};

/// The geometry of the walls around one particle, found once per step; the wall force then
/// follows from the particle's pressure in closed form.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallContact {
    /// Virtual lattice: G = Σ_rows Δx ∫ ∇ₐW dl (1/m), so that the rows' mass-weighted gradient
    /// sum is ρₐ Δx ∫ … = ρₐ G.
    pub lattice: Vec2,
    /// Virtual lattice, hydrostatic part across the walls: Σ_rows Δx ∫ (−D g·n) ∇ₐW dl over
    /// the virtual points y at distance D (m/s²).
    pub lattice_hydrostatic: Vec2,
    /// Virtual lattice, hydrostatic part along the walls: Σ_rows Δx ∫ (t g·t) ∇ₐW dl, t the
    /// coordinate along the wall from the particle's foot (m/s²).
    pub lattice_hydrostatic_along: Vec2,
    /// Virtual lattice, along the walls for a measured gradient: Σ_rows Δx ∫ t ∇ₐW dl ⊗ t̂,
    /// t̂ the wall's direction (dimensionless), so that rows whose pressure rises along the
    /// wall as ρₐ t γ·t̂ push −this · γ. Zero unless `wall_pressure_along = "measured"`.
    pub lattice_along: Mat2,
    /// Virtual lattice: Ψ = Σ_rows Δx ∫ W dl, the share of the kernel support the wall
    /// cuts away (dimensionless).
    pub virtual_fraction: Real,
    /// Virtual lattice: Σ_rows Δx ∫ (−D g·n) W dl (m²/s²), so that the virtual particles'
    /// kernel-weighted hydrostatic pressure is Pₐ Ψ + ρₐ · this.
    pub virtual_head: Real,
    /// Eq. 21 directions: the merged unit normals of the walls within r₀ = Δx (see
    /// `merge_contacts`).
    pub contact_normals: Vec2,
    /// Eq. 16 repulsion, merged (m/s²).
    pub repulsion: Vec2,
    /// Distance to the closest wall within the kernel support (m); infinite when none.
    pub distance: Real,
    /// Unit vector from the closest wall point to the particle.
    pub normal: Vec2,
    /// Owner of the closest wall.
    pub owner: u16,
}

impl WallContact {
    /// No wall within reach.
    pub const NONE: Self = Self {
        lattice: Vec2::new(0.0, 0.0),
        lattice_hydrostatic: Vec2::new(0.0, 0.0),
        lattice_hydrostatic_along: Vec2::new(0.0, 0.0),
        lattice_along: Mat2::new(0.0, 0.0, 0.0, 0.0),
        virtual_fraction: 0.0,
        virtual_head: 0.0,
        contact_normals: Vec2::new(0.0, 0.0),
        repulsion: Vec2::new(0.0, 0.0),
        distance: Real::INFINITY,
        normal: Vec2::new(0.0, 0.0),
        owner: 0,
    };

    /// Whether any wall is within the kernel support.
    pub fn touches(&self) -> bool {
        self.distance.is_finite()
    }
}

/// The wall model of a run.
#[derive(Clone, Copy, Debug)]
pub struct WallModel {
    /// Which pressure-compatible force.
    pub force: WallForce,
    /// How the virtual lattice continues the pressure along a wall.
    pub along: WallPressureAlong,
    /// Optional Lennard-Jones repulsion (Eq. 16).
    pub repulsion: Option<LennardJones>,
    /// Particle spacing Δx (m): the range r₀ of Eqs. 16 and 21, and the spacing of the
    /// virtual lattice.
    pub dx: Real,
    /// g Δx/2 (m²/s²): the hydrostatic pressure of the top particle layer, per unit density.
    pub hydrostatic_scale: Real,
    /// Artificial viscosity coefficient a of Eqs. 7–8 (dimensionless), for the walls' share.
    pub alpha: Real,
    /// Speed of sound c (m/s) of Eqs. 7–8.
    pub c: Real,
    /// Smoothing length h (m) of Eqs. 7–8.
    pub h: Real,
    /// η² (m²) of Eqs. 7–8, which keeps the viscosity finite as particles meet.
    pub eta2: Real,
}

/// Up to this many contacts within r₀ are merged per particle; more never occur for walls
/// that meet at angles above a few degrees.
const MAX_CONTACTS: usize = 8;

impl WallModel {
    /// The wall geometry around a particle at `x`, under gravity `g` (m/s²).
    #[inline]
    pub fn contact(&self, walls: &Walls, kernel: &CubicSpline, x: Vec2, g: Vec2) -> WallContact {
        self.contact_where(walls, kernel, x, g, |_| true)
    }

    /// The wall geometry of the walls whose owner passes `keep` alone: with
    /// [`WallModel::acceleration`], the share of one wall in the force on a particle (the
    /// lattice terms add over walls).
    #[inline]
    pub fn contact_where(
        &self,
        walls: &Walls,
        kernel: &CubicSpline,
        x: Vec2,
        g: Vec2,
        keep: impl Fn(u16) -> bool,
    ) -> WallContact {
        let near = walls.near(x);
        if near.is_empty() {
            return WallContact::NONE;
        }
        let support = kernel.support();
        let dx = self.dx;
        let mut out = WallContact::NONE;
        // Contacts within r₀: (distance, unit normal from the wall to the particle).
        let mut contacts = [(Real::INFINITY, Vec2::zeros()); MAX_CONTACTS];
        let mut n_contacts = 0;
        for &k in near {
            let seg = &walls.segments[k as usize];
            if !keep(seg.owner) {
                continue;
            }
            let v = x - seg.a;
            let tp = v.dot(&seg.t);
            let dn = v.dot(&seg.n);
            if dn.abs() >= support {
                continue;
            }
            let closest = seg.a + seg.t * tp.clamp(0.0, seg.len);
            let dist = (x - closest).norm();
            if dist >= support {
                continue;
            }
            if dist < out.distance {
                out.distance = dist;
                out.owner = seg.owner;
                out.normal = if dist > 1e-12 * dx {
                    (x - closest) / dist
                } else {
                    seg.n
                };
            }
            if self.force == WallForce::VirtualLattice && dn > 0.0 {
                self.add_lattice_rows(kernel, seg, tp, dn, g, &mut out);
            }
            if dist < dx && n_contacts < MAX_CONTACTS {
                let normal = if dist > 1e-12 * dx {
                    (x - closest) / dist
                } else {
                    seg.n
                };
                contacts[n_contacts] = (dist, normal);
                n_contacts += 1;
            }
        }
        if n_contacts > 0 {
            let contacts = &mut contacts[..n_contacts];
            contacts.sort_by(|a, b| a.0.total_cmp(&b.0));
            if self.force == WallForce::Lachamp {
                out.contact_normals = merge_contacts(contacts.iter().map(|c| (1.0, c.1)));
            }
            if let Some(lj) = &self.repulsion {
                // Eq. 16: D [(r₀/r)^p₁ − (r₀/r)^p₂] / r, r kept above 1 % of r₀.
                out.repulsion = merge_contacts(contacts.iter().map(|&(dist, n)| {
                    let r = dist.max(0.01 * dx);
                    let q = dx / r;
                    (lj.strength * (q.powi(lj.p1) - q.powi(lj.p2)) / r, n)
                }));
            }
        }
        out
    }

    /// Rows of virtual particles behind segment `seg` (the virtual-lattice wall force): their
    /// kernel-gradient sums, hydrostatic parts and kernel fraction, added to `out`. `tp` and
    /// `dn` are the particle's coordinates along the segment and from it (m).
    #[inline(always)]
    fn add_lattice_rows(
        &self,
        kernel: &CubicSpline,
        seg: &Segment,
        tp: Real,
        dn: Real,
        g: Vec2,
        out: &mut WallContact,
    ) {
        let (support, dx) = (kernel.support(), self.dx);
        // Rows of virtual particles continue the lattice behind the wall, at depths
        // (k + ½)Δx. Along a row, with t the coordinate from the foot of the
        // perpendicular and D the row's distance: ∇ₐW = F (D n − t t̂), F = W'(r)/r.
        let (g_n, g_t) = (g.dot(&seg.n), g.dot(&seg.t));
        let (t0, t1) = (-tp - seg.extend[0], seg.len - tp + seg.extend[1]);
        let mut depth = 0.5 * dx;
        while dn + depth < support {
            let d_row = dn + depth;
            let (i0, i2) = kernel.row_moments(d_row, t0, t1);
            let (w0, w1) = (
                kernel.w((d_row * d_row + t0 * t0).sqrt()),
                kernel.w((d_row * d_row + t1 * t1).sqrt()),
            );
            // Δx ∫ ∇ₐW dt and Δx ∫ t ∇ₐW dt.
            let grad = (seg.n * (d_row * i0) + seg.t * (w0 - w1)) * dx;
            let grad_t = (seg.n * (d_row * (w1 - w0)) - seg.t * i2) * dx;
            out.lattice += grad;
            // Pᵦ − Pₐ = ρ g·(y − xₐ), g·(y − xₐ) = −D (g·n) + t (g·t)
            out.lattice_hydrostatic += grad * (-d_row * g_n);
            if self.along == WallPressureAlong::Measured {
                out.lattice_along += grad_t * seg.t.transpose();
            } else {
                out.lattice_hydrostatic_along += grad_t * g_t;
            }
            let w_row = dx * kernel.line_integral(d_row, t0, t1);
            out.virtual_fraction += w_row;
            out.virtual_head += w_row * (-d_row * g_n);
            depth += dx;
        }
    }

    /// The wall acceleration (m/s²) on a particle with this wall geometry, velocity `u`
    /// (m/s), pressure `p` (Pa), density `rho` (kg/m³) and mass `m` (kg/m); `gamma` is its
    /// pressure gradient over its density, ∇P/ρ (m/s²), from [`pressure_gradient`], read with
    /// `wall_pressure_along = "measured"` only.
    #[inline]
    pub fn acceleration(
        &self,
        c: &WallContact,
        u: Vec2,
        p: Real,
        rho: Real,
        m: Real,
        gamma: Vec2,
    ) -> Vec2 {
        if !c.touches() {
            return Vec2::zeros();
        }
        let mut acc = c.repulsion;
        if self.force == WallForce::VirtualLattice && self.alpha > 0.0 {
            // The artificial viscosity (Eqs. 7–8) of the virtual particles, which are at
            // rest: evaluated for the particle's mirror image across the closest wall
            // (relative velocity 2uₙ n at separation 2d n) and spread over the virtual rows as
            // the pressure is, −Σ_rows mᵦ Πₐᵦ ∇ₐW = −Π ρₐ G. It acts only on approach, so an
            // impact on a wall loses energy as it would against real particles.
            let un = u.dot(&c.normal);
            if un < 0.0 {
                let d = c.distance;
                let mu = self.h * 4.0 * un * d / (4.0 * d * d + self.eta2);
                let pi = -self.alpha * self.c * mu / rho;
                acc -= c.lattice * (pi * rho);
            }
        }
        match self.force {
            // −Σ_rows mᵦ (Pₐ/ρₐ² + Pᵦ/ρᵦ²) ∇ₐW with mᵦ = ρₐΔx², ρᵦ = ρₐ and the pressure
            // extrapolated hydrostatically, Pᵦ = Pₐ + s ρₐ g·(xᵦ − xₐ) (after Adami, Hu &
            // Adams 2012): −(2Pₐ/ρₐ) G − G_across − s G_along. Across a wall the increment
            // depends on the distance to it alone, so it is a potential force and holds a
            // particle resting on the bed. Along a wall it is only trusted where the particle
            // carries at least the hydrostatic pressure of the top particle layer,
            // s = min(1, Pₐ/(ρₐ g Δx/2)): at rest that is every particle, but a film or a splash
            // at P ≈ 0 sliding down a wall is not in hydrostatic balance, and holding it up
            // would feed it energy. With `wall_pressure_along = "measured"` the increment along
            // the wall is the particle's own gradient instead, s ρₐ t γ·t̂, γ = ∇Pₐ/ρₐ: in a pool
            // at rest the same, in a layer sliding down a slope (whose pressure does not vary
            // along it) nothing, where the hydrostatic increment pushes the bed layer uphill.
            //
            // A particle at a wall is taken to carry at least the pressure of the top particle
            // layer, ρ g Δx/2: a lone particle landing on the bed, or the thin tail of a flow,
            // has no neighbours to give it pressure, and would otherwise sink until the guard
            // caught it; in any flow deeper than one layer this floor never binds. Under
            // tension (negative P, water only) the mirror particles pull as the particle's own
            // neighbours do, with no floor: a positive floor there would push where the
            // density equation books no compression, feeding energy into the particles where
            // a free surface meets a wall until the column blows up.
            WallForce::VirtualLattice => {
                let p_wall = if p < 0.0 {
                    p
                } else {
                    p.max(rho * self.hydrostatic_scale)
                };
                let s = (p / (rho * self.hydrostatic_scale)).clamp(0.0, 1.0);
                let along = match self.along {
                    WallPressureAlong::Hydrostatic => c.lattice_hydrostatic_along,
                    WallPressureAlong::Measured => c.lattice_along * gamma,
                };
                acc -= c.lattice * (2.0 * p_wall / rho) + c.lattice_hydrostatic + along * s
            }
            // Eq. 21 as an acceleration: fₐ/ρₐ = Pₐ/(ρₐ √(mₐ/ρₐ)) along each merged normal,
            // P taken non-negative as in the paper.
            WallForce::Lachamp => {
                acc += c.contact_normals * (p.max(0.0) / (rho * (m / rho).sqrt()))
            }
        }
        acc
    }

    /// The walls' contribution to dρ/dt (kg/m³/s) for a particle moving at `u`.
    ///
    /// A virtual particle mirrors the real one (same density and pressure), so it is
    /// compressed as much as the real one when they approach: the pair's compression is
    /// booked on the real particle, dρ/dt = Σ_rows 2 mᵦ uₐ·∇ₐW = 2ρₐ uₐ·G (for a flat wall this
    /// is a mirror particle's relative velocity 2uₙ). With the force −(2Pₐ/ρₐ)G the power of
    /// the wall force, −2mPₐ uₐ·G/ρₐ, then equals minus the rate of elastic energy
    /// m (Pₐ/ρₐ²) dρ/dt: the walls neither create nor destroy energy.
    #[inline]
    pub fn density_rate(&self, c: &WallContact, u: Vec2, rho: Real) -> Real {
        match self.force {
            WallForce::VirtualLattice => 2.0 * rho * u.dot(&c.lattice),
            WallForce::Lachamp => 0.0,
        }
    }
}

/// A particle's pressure gradient over its density, γ = ∇Pₐ/ρₐ (m/s²), from its neighbours'
/// sums `num` = Σᵦ Vᵦ (Pᵦ − Pₐ) ∇ₐW and `moment` = Σᵦ Vᵦ ∇ₐW ⊗ (xᵦ − xₐ): the renormalised
/// gradient M⁻¹ num (Randles & Libersky 1996), exact for a linear pressure field however a
/// wall truncates the kernel. Zero where M is too near singular to invert.
#[inline]
pub fn pressure_gradient(num: Vec2, moment: Mat2, rho: Real) -> Vec2 {
    // M is the identity for a full, regular support and about half of it where a wall cuts
    // the support in two; a determinant below 1 % of the identity's means the neighbours
    // span one direction only.
    if moment.determinant().abs() < 1e-2 {
        return Vec2::zeros();
    }
    moment
        .try_inverse()
        .map_or(Vec2::zeros(), |inv| inv * num / rho)
}

/// Merges pushes (magnitude, unit normal), nearest wall first, so that two walls pushing the
/// same way (a vertex shared by two segments, a slight bend) push once, while walls at an
/// angle (the foot of a weir) each hold their own direction: each push adds only what the sum
/// so far lacks along its own normal.
fn merge_contacts(pushes: impl Iterator<Item = (Real, Vec2)>) -> Vec2 {
    let mut sum = Vec2::zeros();
    for (f, normal) in pushes {
        let deficit = f - sum.dot(&normal);
        if deficit > 0.0 {
            sum += normal * deficit;
        }
    }
    sum
}

/// Friction of a wall on the particle's velocity after the kick: the tangential velocity
/// (relative to the wall acceleration's direction) is reduced by at most tan δ |a_wall| Δt,
/// never reversed.
#[inline]
pub fn coulomb_friction(u: Vec2, wall_acc: Vec2, tan_delta: Real, dt: Real) -> Vec2 {
    let Some((an, _, ut)) = split_at_wall(u, wall_acc) else {
        return u;
    };
    let speed_t = ut.norm();
    if speed_t == 0.0 {
        return u;
    }
    let dv = (tan_delta * an * dt).min(speed_t);
    u - ut * (dv / speed_t)
}

/// The velocity-squared part of Voellmy's friction on a particle at the bed: the tangential
/// velocity (relative to the wall acceleration's direction) decelerated at c u_t², implicitly,
/// u_t ← u_t/(1 + c |u_t| Δt), so that it slows a fast particle without reversing it.
#[inline]
pub fn turbulent_friction(u: Vec2, wall_acc: Vec2, c: Real, dt: Real) -> Vec2 {
    let Some((_, un, ut)) = split_at_wall(u, wall_acc) else {
        return u;
    };
    un + ut / (1.0 + c * ut.norm() * dt)
}

/// `u` split along the wall acceleration's direction: (|a_wall|, normal part, tangential
/// part); none where the wall pushes nothing.
#[inline]
fn split_at_wall(u: Vec2, wall_acc: Vec2) -> Option<(Real, Vec2, Vec2)> {
    let an = wall_acc.norm();
    if an == 0.0 {
        return None;
    }
    let n = wall_acc / an;
    let un = n * u.dot(&n);
    Some((an, un, u - un))
}

/// No slip: removes the tangential velocity (relative to the wall direction `normal`).
#[inline]
pub fn no_slip(u: Vec2, normal: Vec2) -> Vec2 {
    let n2 = normal.norm_squared();
    if n2 == 0.0 {
        return u;
    }
    normal * (u.dot(&normal) / n2)
}

/// The guard of last resort. If `x` is inside the solid, or closer to a wall than `min_gap`,
/// returns the corrected position (at `min_gap` from the closest wall point, on the open side)
/// and velocity (its component into the wall removed).
pub fn guard(walls: &Walls, x: Vec2, u: Vec2, min_gap: Real) -> Option<(Vec2, Vec2)> {
    let near = walls.closest_near(x);
    let inside = walls.inside_solid(x);
    let closest = match near {
        Some(c) if inside || c.distance < min_gap => c,
        None if inside => walls.closest_brute_force(x)?,
        _ => return None,
    };
    let seg = &walls.segments[closest.segment as usize];
    let mut normal = if closest.distance > 1e-12 * min_gap.max(1e-300) {
        let d = (x - closest.point) / closest.distance;
        if inside { -d } else { d }
    } else {
        seg.n
    };
    let mut target = closest.point + normal * min_gap;
    if walls.inside_solid(target) {
        // A corner where the point-to-particle direction is not the open side: use the
        // segment's own normal.
        normal = seg.n;
        target = closest.point + normal * min_gap;
    }
    let un = u.dot(&normal);
    let u_new = if un < 0.0 { u - normal * un } else { u };
    Some((target, u_new))
}

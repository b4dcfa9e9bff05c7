//! The material's fill: how densely its particles fill the space they occupy, against the
//! packing they were released in.
//!
//! A granular material without tension in its equation of state (the founding paper's Eq. 15,
//! P = c² (ρ − ρ₀), clamped at P ≥ 0)
//! can dilate without limit: a sheared layer opens up to fills of 0.3–0.6 and runs thin and
//! fast, while a dense granular flow dilates by a few per cent (its solid fraction falls from
//! about 0.6 at rest to about 0.5 at the end of the dense regime, GDR MiDi 2004). The
//! continuity density cannot show it (without tension it is floored at ρ₀), so the fill is
//! read from where the particles are, by the kernel sum of their rest volumes,
//!
//!   fᵢ = Σⱼ (mⱼ/ρ₀) W(xᵢ − xⱼ, h)   (j = i included; 1 in a lattice at rest),
//!
//! at the particles whose kernel support is full: those no wall touches and whose sum of
//! kernel gradients is small against their fill, |Σⱼ (mⱼ/ρ₀) ∇W| h < 0.1 fᵢ (at a free surface
//! of a lattice it is about 0.5, in the interior zero; 0.1 is a fixed part of the definition,
//! not a tunable: it only decides which particles are looked at). A thin layer has no such particles
//! (its support reaches the bed or the surface everywhere); its fill is then not measured.
//!
//! Its dilated share is judged only over an interior of at least as many particles as one
//! kernel support holds, π (2h)² / (m/ρ₀) (about 18 at h = 1.2 Δx): a few particles below the
//! fill, where a flow is just entering or thinning out, are not an opened-up material but one
//! support's noise. Below that the share is 0 and its range empty; the median is still given.

use crate::math::{Real, Vec2};
use crate::sph::kernel::CubicSpline;
use crate::sph::neighbours::CellList;

/// Largest |Σ V₀ ∇W| h / f of a particle counted as interior (–).
const INTERIOR_GRADIENT: Real = 0.1;

/// The fill of the interior of the material at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fill {
    /// Particles whose kernel support is full (the interior).
    pub interior: usize,
    /// Mass-weighted median fill of the interior (–); NaN without an interior.
    pub median: Real,
    /// Share of the interior's mass whose fill is below the admissible one (–); 0 without an
    /// interior, or with one of fewer particles than one kernel support holds (not judged).
    pub dilated_fraction: Real,
    /// Chainage range (m) of the dilated interior particles, (NaN, NaN) when there are none.
    pub dilated_s: (Real, Real),
}

/// The fill of the solver's particles now, with `min_fill` the admissible one (–).
pub fn of_solver(solver: &crate::sph::Solver, min_fill: Real) -> Fill {
    let p = solver.particles();
    let contacts = solver.wall_contacts();
    let near_wall: Vec<bool> = (0..p.len()).map(|i| contacts.get(i).touches()).collect();
    fill(
        &p.x,
        &p.m,
        &near_wall,
        solver.kernel(),
        solver.eos().rho0,
        min_fill,
        solver.period(),
    )
}

/// The fill of the particles at `x` (m), of masses `m` (kg/m), with `near_wall[i]` true where
/// a wall reaches into particle i's support, for a material packed at `rho0` (kg/m³) and the
/// kernel `kernel`; a fill below `min_fill` counts as dilated. `period` is the periodic strip
/// (x₀, L), if the domain has one. Sums run in a fixed order: the same at any number of
/// threads.
pub fn fill(
    x: &[Vec2],
    m: &[Real],
    near_wall: &[bool],
    kernel: &CubicSpline,
    rho0: Real,
    min_fill: Real,
    period: Option<(Real, Real)>,
) -> Fill {
    let n = x.len();
    let mut cells = CellList::default();
    if let Some((x0, l)) = period {
        cells.set_periodic(x0, l);
    }
    let radius = kernel.support();
    let order: Vec<usize> = cells.build(x, radius).iter().map(|&k| k as usize).collect();
    let sorted: Vec<Vec2> = order.iter().map(|&k| x[k]).collect();
    let r2 = radius * radius;
    let h = kernel.h;
    // (fill, mass, s) of each interior particle.
    let mut interior: Vec<(Real, Real, Real)> = Vec::new();
    for k in 0..n {
        let i = order[k];
        if near_wall[i] {
            continue;
        }
        let mut f = m[i] / rho0 * kernel.w(0.0);
        let mut g = Vec2::zeros();
        cells.for_each_neighbour(k, &sorted, r2, |j, rij, d2| {
            let v = m[order[j]] / rho0;
            f += v * kernel.w(d2.sqrt());
            g += kernel.grad(rij) * v;
        });
        if g.norm() * h < INTERIOR_GRADIENT * f {
            interior.push((f, m[i], x[i].x));
        }
    }
    if interior.is_empty() {
        return Fill {
            interior: 0,
            median: Real::NAN,
            dilated_fraction: 0.0,
            dilated_s: (Real::NAN, Real::NAN),
        };
    }
    // Folds from +0: an empty sum of floats is −0.
    let total: Real = interior.iter().fold(0.0, |a, p| a + p.1);
    let support_particles =
        std::f64::consts::PI * (2.0 * h) * (2.0 * h) / (total / rho0 / interior.len() as Real);
    let judged = interior.len() as Real >= support_particles;
    let dilated: Vec<&(Real, Real, Real)> = interior
        .iter()
        .filter(|p| judged && p.0 < min_fill)
        .collect();
    let dilated_mass: Real = dilated.iter().fold(0.0, |a, p| a + p.1);
    let dilated_s = dilated
        .iter()
        .fold((Real::NAN, Real::NAN), |(a, b), p| (a.min(p.2), b.max(p.2)));
    let mut by_fill = interior.clone();
    by_fill.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut below = 0.0;
    let mut median = by_fill[by_fill.len() - 1].0;
    for p in &by_fill {
        below += p.1;
        if below >= 0.5 * total {
            median = p.0;
            break;
        }
    }
    Fill {
        interior: interior.len(),
        median,
        dilated_fraction: dilated_mass / total,
        dilated_s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A block of `nx` × `nz` particles at spacing `dx` packed at ρ₀ = 1000 / `stretch`² (so
    /// that at spacing dx × `stretch` its fill is 1/stretch²), on no wall.
    fn block(nx: usize, nz: usize, dx: Real, stretch: Real) -> (Vec<Vec2>, Vec<Real>) {
        let spacing = dx * stretch;
        let mut x = Vec::new();
        for a in 0..nx {
            for b in 0..nz {
                x.push(Vec2::new(
                    (a as Real + 0.5) * spacing,
                    (b as Real + 0.5) * spacing,
                ));
            }
        }
        let m = vec![1000.0 * dx * dx; x.len()];
        (x, m)
    }

    #[test]
    fn a_lattice_at_rest_fills_its_interior_and_a_stretched_one_is_dilated() {
        let dx = 0.01;
        let kernel = CubicSpline::new(1.2 * dx);
        let (x, m) = block(30, 20, dx, 1.0);
        let walls = vec![false; x.len()];
        let f = fill(&x, &m, &walls, &kernel, 1000.0, 0.8, None);
        // The interior is the block less the particles within 2h = 2.4 dx of its edges:
        // (30 − 6) × (20 − 6) = 336 of them at least; the surface rows are not in it.
        assert!(f.interior >= 336 && f.interior < 600, "{}", f.interior);
        // The cubic spline's lattice sum at h = 1.2 Δx is 1 within 0.5 %.
        assert!((f.median - 1.0).abs() < 5e-3, "{}", f.median);
        assert_eq!(f.dilated_fraction, 0.0);
        assert!(f.dilated_s.0.is_nan());
        // Spaced 1.25 times wider in both directions: a fill of 0.64 everywhere inside.
        let (x, m) = block(30, 20, dx, 1.25);
        let f = fill(&x, &m, &walls, &kernel, 1000.0, 0.8, None);
        assert!((f.median - 0.64).abs() < 0.02, "{}", f.median);
        assert_eq!(f.dilated_fraction, 1.0);
        assert!(f.dilated_s.0 > 0.0 && f.dilated_s.1 < 30.0 * 1.25 * dx);
        // Every particle near a wall: nothing is measured.
        let f = fill(&x, &m, &vec![true; x.len()], &kernel, 1000.0, 0.8, None);
        assert_eq!(f.interior, 0);
        assert!(f.median.is_nan() && f.dilated_fraction == 0.0);
        // A dilated block of 5 × 5: its interior (the 3 × 3 particles no missing neighbour is
        // within 2h of, fewer than the 18 of one support) is measured but not judged.
        let (x, m) = block(5, 5, dx, 1.25);
        let f = fill(&x, &m, &vec![false; x.len()], &kernel, 1000.0, 0.8, None);
        assert!(
            f.interior > 0 && (f.interior as Real) < 18.0,
            "{}",
            f.interior
        );
        assert!(f.median < 0.8 && f.dilated_fraction == 0.0 && f.dilated_s.0.is_nan());
        // A dilated block of 8 × 8: an interior of 6 × 6 = 36, two supports' worth: judged.
        let (x, m) = block(8, 8, dx, 1.25);
        let f = fill(&x, &m, &vec![false; x.len()], &kernel, 1000.0, 0.8, None);
        assert!(f.interior as Real >= 18.0, "{}", f.interior);
        assert_eq!(f.dilated_fraction, 1.0);
    }
}

//! The smoothing kernel.

use crate::math::{Real, Vec2};

/// Monaghan's cubic spline in two dimensions.
///
/// Lachamp et al. (2002), Eq. 1 (after Monaghan 1989), with s = r/h and C = 10/(7π):
///
/// W(s) = C/h² · { 1 − 3/2 s² + 3/4 s³   (0 ≤ s ≤ 1)
///                 ¼ (2 − s)³            (1 ≤ s ≤ 2)
///                 0                     (s ≥ 2) }
///
/// Its support radius is exactly 2h.
#[derive(Clone, Copy, Debug)]
pub struct CubicSpline {
    /// Smoothing length h (m).
    pub h: Real,
    /// C/h² (1/m²).
    norm: Real,
    inv_h: Real,
}

impl CubicSpline {
    /// A kernel of smoothing length `h` (m).
    pub fn new(h: Real) -> Self {
        Self {
            h,
            norm: 10.0 / (7.0 * std::f64::consts::PI * h * h),
            inv_h: 1.0 / h,
        }
    }

    /// Support radius 2h (m).
    #[inline]
    pub fn support(&self) -> Real {
        2.0 * self.h
    }

    /// W(r) (1/m²).
    #[inline]
    pub fn w(&self, r: Real) -> Real {
        let s = r * self.inv_h;
        if s < 1.0 {
            self.norm * (1.0 - 1.5 * s * s + 0.75 * s * s * s)
        } else if s < 2.0 {
            let t = 2.0 - s;
            self.norm * 0.25 * t * t * t
        } else {
            0.0
        }
    }

    /// dW/dr (1/m³); negative inside the support.
    #[inline]
    pub fn dw_dr(&self, r: Real) -> Real {
        let s = r * self.inv_h;
        let f = self.norm * self.inv_h;
        if s < 1.0 {
            f * (-3.0 * s + 2.25 * s * s)
        } else if s < 2.0 {
            let t = 2.0 - s;
            -f * 0.75 * t * t
        } else {
            0.0
        }
    }

    /// (dW/dr)/r (1/m⁴), the factor F such that ∇ₐWₐᵦ = F · (xₐ − xᵦ). Finite at r = 0.
    #[inline]
    pub fn grad_factor(&self, r: Real) -> Real {
        let s = r * self.inv_h;
        let f = self.norm * self.inv_h * self.inv_h;
        if s < 1.0 {
            f * (-3.0 + 2.25 * s)
        } else if s < 2.0 {
            let t = 2.0 - s;
            -f * 0.75 * t * t / s
        } else {
            0.0
        }
    }

    /// ∇ₐW(xₐ − xᵦ) for the separation `r_ab` = xₐ − xᵦ.
    #[inline]
    pub fn grad(&self, r_ab: Vec2) -> Vec2 {
        r_ab * self.grad_factor(r_ab.norm())
    }

    /// ∫ W dl along the straight line at perpendicular distance `d` from the evaluation point,
    /// between the line coordinates `t0 < t1` measured from the foot of the perpendicular
    /// (1/m).
    pub fn line_integral(&self, d: Real, t0: Real, t1: Real) -> Real {
        self.integrate_along_line(d, t0, t1, |r| self.w(r))
    }

    /// The sum over a row of virtual particles of spacing Δx at perpendicular distance `d`
    /// behind the evaluation point, between line coordinates `t0 < t1`, of ∇ₐW per unit row
    /// length, as (normal, tangential) components: the normal one along the direction from
    /// the row to the point, ∫ (dW/dr) d/r dt (negative: it points towards the row), the
    /// tangential one along +t, ∫ (dW/dr)(−t)/r dt = W(r(t0)) − W(r(t1)) (1/m²).
    pub fn row_gradient(&self, d: Real, t0: Real, t1: Real) -> (Real, Real) {
        let normal = d * self.integrate_along_line(d, t0, t1, |r| self.grad_factor(r));
        let at = |t: Real| self.w((d * d + t * t).sqrt());
        (normal, at(t0) - at(t1))
    }

    /// Moments along a row at perpendicular distance `d`, for t in [t0, t1]:
    /// (∫ F dt, ∫ t² F dt) with F = (dW/dr)/r, the kernel gradient factor.
    pub fn row_moments(&self, d: Real, t0: Real, t1: Real) -> (Real, Real) {
        let d2 = d * d;
        (
            self.integrate_along_line(d, t0, t1, |r| self.grad_factor(r)),
            self.integrate_along_line(d, t0, t1, |r| (r * r - d2) * self.grad_factor(r)),
        )
    }

    /// ∫ f(r) dt along a line at perpendicular distance `d`, for t in [t0, t1], clipped at the
    /// support r = 2h: Gauss quadrature on pieces split where the kernel is not smooth (r = h
    /// and the foot of the perpendicular, where |t|³ is not smooth as d → 0).
    fn integrate_along_line(&self, d: Real, t0: Real, t1: Real, f: impl Fn(Real) -> Real) -> Real {
        let h = self.h;
        let d = d.abs();
        if d >= 2.0 * h || t1 <= t0 {
            return 0.0;
        }
        let t_max = (4.0 * h * h - d * d).sqrt();
        let (a, b) = (t0.max(-t_max), t1.min(t_max));
        if b <= a {
            return 0.0;
        }
        let mut cuts = [a, b, b, b, b];
        let mut n = 1;
        let t_h = if d < h {
            (h * h - d * d).sqrt()
        } else {
            Real::INFINITY
        };
        for c in [-t_h, 0.0, t_h] {
            if c > a && c < b {
                cuts[n] = c;
                n += 1;
            }
        }
        cuts[n] = b;
        // 6-point Gauss–Legendre nodes and weights on [−1, 1].
        const X: [Real; 3] = [
            0.238_619_186_083_196_9,
            0.661_209_386_466_264_5,
            0.932_469_514_203_152,
        ];
        const WT: [Real; 3] = [
            0.467_913_934_572_691,
            0.360_761_573_048_138_6,
            0.171_324_492_379_170_3,
        ];
        let mut sum = 0.0;
        for k in 0..n {
            let (lo, hi) = (cuts[k], cuts[k + 1]);
            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            let mut s = 0.0;
            for q in 0..3 {
                for sign in [-1.0, 1.0] {
                    let t = mid + sign * half * X[q];
                    s += WT[q] * f((d * d + t * t).sqrt());
                }
            }
            sum += s * half;
        }
        sum
    }
}

/// The kernel gradient factor F = (dW/dr)/r tabulated against u = r²/(2h)², u in [0, 1),
/// read by linear interpolation: a neighbour pair needs neither the square root of r² nor
/// a division, the two slowest operations of a pass (measured on a flowing 20 000-particle
/// dam break, one thread: 2.42 → 2.75 M particle-steps/s). Table of `GRADIENT_TABLE_SIZE`
/// intervals; its error against [`CubicSpline::grad_factor`] is bounded in the unit tests.
#[derive(Clone, Debug)]
pub struct GradientTable {
    /// Intervals per unit u: table size over (2h)² (1/m²).
    per_r2: Real,
    /// (F(uₖ), F(uₖ₊₁) − F(uₖ)) at uₖ = k/size.
    table: Vec<(Real, Real)>,
}

/// Intervals of [`GradientTable`].
pub const GRADIENT_TABLE_SIZE: usize = 4096;

impl GradientTable {
    /// The table of `kernel`.
    pub fn new(kernel: &CubicSpline) -> Self {
        let n = GRADIENT_TABLE_SIZE;
        let support2 = kernel.support() * kernel.support();
        let at = |k: usize| kernel.grad_factor((k as Real / n as Real * support2).sqrt());
        Self {
            per_r2: n as Real / support2,
            table: (0..=n).map(|k| (at(k), at(k + 1) - at(k))).collect(),
        }
    }

    /// F(r) for a neighbour at squared distance `r2` < (2h)² (1/m⁴).
    #[inline(always)]
    pub fn factor(&self, r2: Real) -> Real {
        let u = r2 * self.per_r2;
        let k = (u as usize).min(GRADIENT_TABLE_SIZE);
        let (f, df) = self.table[k];
        f + df * (u - k as Real)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Linear interpolation over an interval Δu errs by at most Δu²/8 · max|F''(u)|. With
    /// f = F(0)/(−3): on the inner piece F = f(−3 + 4.5√u) (s = 2√u), |F''(u)| = 1.125 f
    /// u^(−3/2); on the outer one F = −1.5 f (u^(−1/2) − 2 + u^(1/2)), |F''| ≤ 33 f. With
    /// Δu = 1/4096 the bound is 6.7e-5 f from r = 0.1h (u = 0.0025) and 5.4e-7 f from
    /// r = 0.5h (u = 1/16), against |F(0)| = 3f. Pairs nearer than half a spacing (0.4h) are
    /// rare, since pressure keeps particles apart.
    #[test]
    fn gradient_table_matches_the_exact_factor_within_its_interpolation_bound() {
        let k = CubicSpline::new(0.012);
        let table = GradientTable::new(&k);
        let f = -k.grad_factor(0.0) / 3.0;
        let (mut worst_near, mut worst_far) = (0.0f64, 0.0f64);
        for i in 0..200_000 {
            let r = 2.0 * k.h * (i as f64 + 0.5) / 200_000.0;
            let error = (table.factor(r * r) - k.grad_factor(r)).abs() / f;
            if r >= 0.5 * k.h {
                worst_far = worst_far.max(error);
            } else if r >= 0.1 * k.h {
                worst_near = worst_near.max(error);
            }
        }
        eprintln!("table error / f: {worst_near:.2e} in [0.1h, 0.5h), {worst_far:.2e} beyond");
        assert!(
            worst_near <= 6.7e-5,
            "r in [0.1h, 0.5h): {worst_near:.2e} f"
        );
        assert!(worst_far <= 5.4e-7, "r ≥ 0.5h: {worst_far:.2e} f");
    }

    #[test]
    fn line_integral_of_whole_line_through_centre() {
        // ∫ W dl through the centre = 2 C h ∫₀² w(q) dq = 2 · 10/(7π h) · 3/4.
        let k = CubicSpline::new(0.7);
        let exact = 15.0 / (7.0 * std::f64::consts::PI * 0.7);
        assert!((k.line_integral(0.0, -10.0, 10.0) - exact).abs() < 1e-12 * exact.max(1.0));
    }

    #[test]
    fn line_integral_matches_fine_riemann_sum() {
        let k = CubicSpline::new(1.0);
        for &(d, t0, t1) in &[
            (0.3, -0.5, 1.7),
            (1.2, -3.0, 0.2),
            (0.99, 0.0, 5.0),
            (1.9, -1.0, 1.0),
        ] {
            let n = 200_000;
            let dt = (t1 - t0) / n as f64;
            let riemann: f64 = (0..n)
                .map(|i| {
                    let t = t0 + (i as f64 + 0.5) * dt;
                    k.w((d * d + t * t).sqrt()) * dt
                })
                .sum();
            // The midpoint rule's own error is O(dt²) ≈ 1e-11 here. The wall force needs the
            // integral to about 1e-4 relative (it cancels the pair sum of a wall particle to
            // that order); 6-point Gauss on each smooth piece gives better than 1e-6.
            let exact = k.line_integral(d, t0, t1);
            let err = (exact - riemann).abs() / riemann;
            assert!(err < 1e-6, "d={d} t0={t0} t1={t1}: relative error {err:e}");
        }
    }
}

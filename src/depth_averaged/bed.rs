//! The bed of the depth-averaged model: the profile's polyline (Eq. 24) parametrised by its
//! arc length ξ, with the inclination θ(ξ) and the curvature dθ/dξ the model needs.
//!
//! A polyline's inclination jumps at each vertex and its curvature is a delta there. The model
//! reads θ instead as piecewise linear between the segments' midpoints (constant before the
//! first and after the last), so that the curvature is finite: on each vertex's half-segments
//! either side, dθ/dξ is the turn at the vertex over the distance between the midpoints.

use crate::math::Real;
use crate::terrain::profile::Profile;

/// The bed as the depth-averaged model sees it.
#[derive(Clone, Debug, PartialEq)]
pub struct Bed {
    /// Arc length of each vertex from the first (m).
    xi: Vec<Real>,
    /// Chainage of each vertex (m).
    s: Vec<Real>,
    /// Elevation of each vertex (m).
    z: Vec<Real>,
    /// Arc length of each segment's midpoint (m).
    xi_mid: Vec<Real>,
    /// Inclination of each segment (rad), positive downhill (z falling as s grows).
    theta: Vec<Real>,
    /// Length of the bed over which the curvature is averaged (m); 0: the turn between
    /// midpoints.
    curvature_length: Real,
}

impl Bed {
    /// The bed of `profile`.
    pub fn new(profile: &Profile) -> Self {
        let n = profile.s.len();
        let mut xi = vec![0.0; n];
        let mut xi_mid = Vec::with_capacity(n.saturating_sub(1));
        let mut theta = Vec::with_capacity(n.saturating_sub(1));
        for k in 1..n {
            let (ds, dz) = (
                profile.s[k] - profile.s[k - 1],
                profile.z[k] - profile.z[k - 1],
            );
            let length = ds.hypot(dz);
            xi[k] = xi[k - 1] + length;
            xi_mid.push(xi[k - 1] + 0.5 * length);
            theta.push((-dz).atan2(ds));
        }
        Self {
            xi,
            s: profile.s.clone(),
            z: profile.z.clone(),
            xi_mid,
            theta,
            curvature_length: 0.0,
        }
    }

    /// The bed with its curvature averaged over `length` (m) of bed: dθ/dξ is then
    /// (θ(ξ + L/2) − θ(ξ − L/2))/L of the segments' own inclinations, the exact derivative of
    /// θ's moving average over L. A profile sampled from a DEM turns at every sample by the
    /// DEM's noise; a depth-averaged flow, whose theory holds where the bed's radius of
    /// curvature is large against its depth, should not feel turns shorter than a few depths.
    pub fn with_curvature_length(mut self, length: Real) -> Self {
        self.curvature_length = length.max(0.0);
        self
    }

    /// The inclination of the segment holding arc length `xi` (rad), the end segments'
    /// beyond the ends.
    fn segment_angle(&self, xi: Real) -> Real {
        self.theta[self.segment(xi)]
    }

    /// Arc length of the whole bed (m).
    pub fn length(&self) -> Real {
        self.xi.last().copied().unwrap_or(0.0)
    }

    /// The segment holding arc length `xi` (the first or last beyond the ends).
    fn segment(&self, xi: Real) -> usize {
        let k = self.xi.partition_point(|v| *v <= xi);
        k.clamp(1, self.xi.len() - 1) - 1
    }

    /// The point of the bed at arc length `xi`: chainage and elevation (m), extended along
    /// the end segments beyond the ends.
    pub fn point(&self, xi: Real) -> (Real, Real) {
        let k = self.segment(xi);
        let t = (xi - self.xi[k]) / (self.xi[k + 1] - self.xi[k]);
        (
            self.s[k] + t * (self.s[k + 1] - self.s[k]),
            self.z[k] + t * (self.z[k + 1] - self.z[k]),
        )
    }

    /// The arc length of the bed point at chainage `s` (m), extended beyond the ends.
    pub fn xi_at_s(&self, s: Real) -> Real {
        let k = self
            .s
            .partition_point(|v| *v <= s)
            .clamp(1, self.s.len() - 1)
            - 1;
        let t = (s - self.s[k]) / (self.s[k + 1] - self.s[k]);
        self.xi[k] + t * (self.xi[k + 1] - self.xi[k])
    }

    /// The inclination θ at arc length `xi` (rad) and its derivative dθ/dξ (1/m): linear
    /// between segment midpoints (module docs).
    pub fn angle(&self, xi: Real) -> (Real, Real) {
        let (theta, rate) = self.angle_between_midpoints(xi);
        let l = self.curvature_length;
        if l > 0.0 {
            let turn = self.segment_angle(xi + 0.5 * l) - self.segment_angle(xi - 0.5 * l);
            return (theta, turn / l);
        }
        (theta, rate)
    }

    /// θ linear between the segments' midpoints, and its rate (module docs).
    fn angle_between_midpoints(&self, xi: Real) -> (Real, Real) {
        let m = &self.xi_mid;
        if xi <= m[0] {
            return (self.theta[0], 0.0);
        }
        let last = m.len() - 1;
        if xi >= m[last] {
            return (self.theta[last], 0.0);
        }
        let k = m.partition_point(|v| *v <= xi) - 1;
        let slope = (self.theta[k + 1] - self.theta[k]) / (m[k + 1] - m[k]);
        (self.theta[k] + slope * (xi - m[k]), slope)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bend() -> Bed {
        // 30° down for 2 m of chainage, then flat for 2 m.
        let drop = 2.0 * (30.0 as Real).to_radians().tan();
        Bed::new(&Profile::new(&[(0.0, drop), (2.0, 0.0), (4.0, 0.0)], "t").unwrap())
    }

    #[test]
    fn arc_length_points_and_chainage_agree() {
        let b = bend();
        let l1 = 2.0 / (30.0 as Real).to_radians().cos();
        assert!((b.length() - (l1 + 2.0)).abs() < 1e-12);
        let (s, z) = b.point(l1 + 1.0);
        assert!((s - 3.0).abs() < 1e-12 && z.abs() < 1e-12);
        assert!((b.xi_at_s(3.0) - (l1 + 1.0)).abs() < 1e-12);
    }

    #[test]
    fn the_angle_turns_linearly_between_midpoints() {
        let b = bend();
        let l1 = 2.0 / (30.0 as Real).to_radians().cos();
        let (a, da) = b.angle(0.1);
        assert!((a - (30.0 as Real).to_radians()).abs() < 1e-12 && da == 0.0);
        let (a, _) = b.angle(l1 + 1.5);
        assert!(a.abs() < 1e-12);
        // Half way between the midpoints, half the turn; the rate is the turn over the span.
        let (mid_a, mid_b) = (0.5 * l1, l1 + 1.0);
        let (a, da) = b.angle(0.5 * (mid_a + mid_b));
        assert!((a - (15.0 as Real).to_radians()).abs() < 1e-12);
        assert!((da + (30.0 as Real).to_radians() / (mid_b - mid_a)).abs() < 1e-12);
    }
}

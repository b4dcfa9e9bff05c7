//! The terrain profile z(s).

use std::path::Path;

use super::TerrainError;
use crate::math::{Real, Vec2, vec2};

/// A terrain profile: elevation z (m) at chainage s (m), linear between vertices.
///
/// Chainage s is the horizontal distance along the flow path from its first (top) vertex,
/// growing downhill; in the 2D simulation plane it is the x coordinate.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    /// Chainage of each vertex (m), strictly increasing.
    pub s: Vec<Real>,
    /// Elevation of each vertex (m).
    pub z: Vec<Real>,
}

impl Profile {
    /// A profile from (s, z) vertices; `origin` names where they came from, for messages.
    pub fn new(points: &[(Real, Real)], origin: &str) -> Result<Self, TerrainError> {
        if points.len() < 2 {
            return Err(TerrainError::TooFewPoints {
                origin: origin.into(),
                found: points.len(),
            });
        }
        for (k, &(s, z)) in points.iter().enumerate() {
            for v in [s, z] {
                if !v.is_finite() {
                    return Err(TerrainError::NotFinite {
                        origin: origin.into(),
                        at: format!("point {}", k + 1),
                        value: v,
                    });
                }
            }
            if k > 0 && s <= points[k - 1].0 {
                return Err(TerrainError::NotMonotonic {
                    origin: origin.into(),
                    at: format!("point {}", k + 1),
                    previous: points[k - 1].0,
                    s,
                });
            }
        }
        Ok(Self {
            s: points.iter().map(|p| p.0).collect(),
            z: points.iter().map(|p| p.1).collect(),
        })
    }

    /// Reads a profile CSV: a header line naming the columns, then one vertex per line. The
    /// chainage column is `s_m` (or `s`), the elevation column `z_m` (or `z`); other columns
    /// (x_m, y_m, slope_deg, …, as in the AvaFrame-derived profiles) are ignored.
    pub fn from_csv(path: &Path) -> Result<Self, TerrainError> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|cause| TerrainError::Io {
            path: path.to_path_buf(),
            cause,
        })?;
        Self::from_csv_text(&text, &origin)
    }

    /// A profile CSV's text, as `from_csv` reads it; `origin` names it in messages.
    pub fn from_csv_text(text: &str, origin: &str) -> Result<Self, TerrainError> {
        let origin = origin.to_string();
        let rows =
            super::columns::read_two(text, &origin, ("s", &["s_m", "s"]), ("z", &["z_m", "z"]))?;
        let points: Vec<(Real, Real)> = rows.iter().map(|r| (r.1, r.2)).collect();
        let lines: Vec<u64> = rows.iter().map(|r| r.0).collect();
        Self::new(&points, &origin).map_err(|e| match e {
            // Name the file line rather than the point number.
            TerrainError::NotMonotonic {
                previous, s, at, ..
            } => TerrainError::NotMonotonic {
                origin: origin.clone(),
                at: point_line(&at, &lines),
                previous,
                s,
            },
            TerrainError::NotFinite { at, value, .. } => TerrainError::NotFinite {
                origin: origin.clone(),
                at: point_line(&at, &lines),
                value,
            },
            other => other,
        })
    }

    /// First and last chainage (m).
    pub fn s_range(&self) -> (Real, Real) {
        (self.s[0], self.s[self.s.len() - 1])
    }

    /// The part of the profile between chainages `from` and `to` (m), which must lie inside
    /// it with `from < to`: the vertices strictly between them, and end vertices on the
    /// profile at `from` and `to` (a vertex there is kept as it is). Chainage is unchanged.
    pub fn clipped(&self, from: Real, to: Real) -> Self {
        let (a, b) = self.s_range();
        debug_assert!(a <= from && from < to && to <= b);
        // A vertex at a kept end keeps its elevation exactly.
        let at = |s: Real| match self.s.iter().position(|&v| v == s) {
            Some(k) => self.z[k],
            None => self.z_at(s).unwrap_or(self.z[self.segment_at(s)]),
        };
        let mut s = vec![from];
        let mut z = vec![at(from)];
        for (&sk, &zk) in self.s.iter().zip(&self.z) {
            if sk > from && sk < to {
                s.push(sk);
                z.push(zk);
            }
        }
        s.push(to);
        z.push(at(to));
        Self { s, z }
    }

    /// Number of segments.
    pub fn segments(&self) -> usize {
        self.s.len() - 1
    }

    /// Vertex `k` as a point.
    pub fn vertex(&self, k: usize) -> Vec2 {
        vec2(self.s[k], self.z[k])
    }

    /// Index of the segment holding chainage `s` (clamped to the ends).
    pub fn segment_at(&self, s: Real) -> usize {
        let k = self.s.partition_point(|&v| v <= s);
        k.saturating_sub(1).min(self.segments() - 1)
    }

    /// Elevation at chainage s, Lachamp et al. (2002), Eq. 24:
    /// z = (zᵢ₊₁ − zᵢ)/(xᵢ₊₁ − xᵢ) · (x − xᵢ) + zᵢ.
    /// `None` outside the profile.
    pub fn z_at(&self, s: Real) -> Option<Real> {
        let (a, b) = self.s_range();
        if !(a..=b).contains(&s) {
            return None;
        }
        let i = self.segment_at(s);
        let (xi, xj, zi, zj) = (self.s[i], self.s[i + 1], self.z[i], self.z[i + 1]);
        Some((zj - zi) / (xj - xi) * (s - xi) + zi)
    }

    /// Inclination of the segment at chainage s (rad), positive where the ground falls
    /// downhill.
    pub fn slope_at(&self, s: Real) -> Real {
        let i = self.segment_at(s);
        (self.z[i] - self.z[i + 1]).atan2(self.s[i + 1] - self.s[i])
    }

    /// Distance along the ground from the first vertex to chainage s (m).
    pub fn ground_length_to(&self, s: Real) -> Real {
        let mut len = 0.0;
        for i in 0..self.segments() {
            let (a, b) = (self.vertex(i), self.vertex(i + 1));
            if s >= b.x {
                len += (b - a).norm();
            } else {
                let z = self.z_at(s).unwrap_or(a.y);
                len += (vec2(s, z) - a).norm();
                break;
            }
        }
        len
    }

    /// The point on the ground at ground distance `l` from the first vertex, with the unit
    /// tangent (downhill) of its segment. Clamped to the ends.
    pub fn point_at_ground_length(&self, l: Real) -> (Vec2, Vec2) {
        let mut left = l.max(0.0);
        for i in 0..self.segments() {
            let (a, b) = (self.vertex(i), self.vertex(i + 1));
            let seg = (b - a).norm();
            let t = (b - a) / seg;
            if left <= seg || i + 1 == self.segments() {
                return (a + t * left.min(seg), t);
            }
            left -= seg;
        }
        unreachable!("a profile has at least one segment")
    }
}

fn point_line(at: &str, lines: &[u64]) -> String {
    at.strip_prefix("point ")
        .and_then(|k| k.parse::<usize>().ok())
        .and_then(|k| lines.get(k - 1))
        .map(|l| format!("line {l}"))
        .unwrap_or_else(|| at.to_string())
}

//! Where a chainage lies on the map: the flow path in the DEM's coordinates, so that results
//! along s go back to the engineer's map.

use serde::{Deserialize, Serialize};

use super::TerrainError;
use crate::math::Real;

/// The flow path in map coordinates, as chainage s against map (x, y), linear between
/// vertices: the path's own vertices (oriented downhill) for a DEM profile, the rows of a
/// profile CSV that has `x_m` and `y_m` columns.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MapPath {
    /// EPSG code of the coordinates' reference system, when the DEM, the path or
    /// `terrain.epsg` names one.
    pub epsg: Option<u32>,
    /// Chainage of each vertex (m), increasing.
    pub s: Vec<Real>,
    /// Map x (easting) of each vertex (m in a projected CRS).
    pub x: Vec<Real>,
    /// Map y (northing) of each vertex.
    pub y: Vec<Real>,
}

impl MapPath {
    /// A path through `vertices` (x, y) in map coordinates, in order downhill: chainage is the
    /// horizontal distance along it from the first vertex, as the profile's is.
    pub fn along(vertices: &[(Real, Real)], epsg: Option<u32>) -> Self {
        let mut s = Vec::with_capacity(vertices.len());
        let mut run = 0.0;
        for (k, v) in vertices.iter().enumerate() {
            if k > 0 {
                let p = vertices[k - 1];
                run += (v.0 - p.0).hypot(v.1 - p.1);
            }
            s.push(run);
        }
        Self {
            epsg,
            s,
            x: vertices.iter().map(|v| v.0).collect(),
            y: vertices.iter().map(|v| v.1).collect(),
        }
    }

    /// The map path of a profile CSV that has map columns (`x_m` or `x`, and `y_m` or `y`,
    /// as the AvaFrame-derived profiles do) beside its chainage; `None` when it has none.
    pub fn from_profile_csv(text: &str, origin: &str) -> Result<Option<Self>, TerrainError> {
        let header = text
            .lines()
            .find(|l| !l.trim_start().starts_with('#'))
            .unwrap_or("");
        let has = |names: &[&str]| {
            header
                .split(',')
                .any(|h| names.iter().any(|n| h.trim().eq_ignore_ascii_case(n)))
        };
        if !(has(&["x_m", "x"]) && has(&["y_m", "y"])) {
            return Ok(None);
        }
        let s_column = ("s", &["s_m", "s"][..]);
        let xs = super::columns::read_two(text, origin, s_column, ("x", &["x_m", "x"]))?;
        let ys = super::columns::read_two(text, origin, s_column, ("y", &["y_m", "y"]))?;
        for (line, _, v) in xs.iter().chain(&ys) {
            if !v.is_finite() {
                return Err(TerrainError::NotFinite {
                    origin: origin.into(),
                    at: format!("line {line}"),
                    value: *v,
                });
            }
        }
        Ok(Some(Self {
            epsg: None,
            s: xs.iter().map(|r| r.1).collect(),
            x: xs.iter().map(|r| r.2).collect(),
            y: ys.iter().map(|r| r.2).collect(),
        }))
    }

    /// Map (x, y) at chainage `s`, linear between vertices; `None` outside the path (or for a
    /// NaN chainage). A chainage past an end by rounding only (10⁻⁹ of the length: the
    /// profile's length and the path's are summed in different orders) is at that end.
    pub fn at(&self, s: Real) -> Option<(Real, Real)> {
        let (first, last) = (*self.s.first()?, *self.s.last()?);
        let slack = 1e-9 * (last - first).abs().max(1.0);
        if !(s >= first - slack && s <= last + slack) {
            return None;
        }
        let s = s.clamp(first, last);
        // The first vertex at or beyond s (the path's vertices increase in s).
        let k = self
            .s
            .partition_point(|&v| v < s)
            .max(1)
            .min(self.s.len() - 1);
        let (s0, s1) = (self.s[k - 1], self.s[k]);
        let t = if s1 > s0 { (s - s0) / (s1 - s0) } else { 0.0 };
        Some((
            self.x[k - 1] + t * (self.x[k] - self.x[k - 1]),
            self.y[k - 1] + t * (self.y[k] - self.y[k - 1]),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chainage_runs_along_the_vertices_and_interpolates_between_them() {
        // A 3-4-5 leg then 5 m due north: vertices at s = 0, 5, 10.
        let m = MapPath::along(
            &[(100.0, 200.0), (103.0, 204.0), (103.0, 209.0)],
            Some(31287),
        );
        assert_eq!(m.s, vec![0.0, 5.0, 10.0]);
        assert_eq!(m.at(0.0), Some((100.0, 200.0)));
        assert_eq!(m.at(2.5), Some((101.5, 202.0)));
        assert_eq!(m.at(5.0), Some((103.0, 204.0)));
        assert_eq!(m.at(7.0), Some((103.0, 206.0)));
        assert_eq!(m.at(10.0), Some((103.0, 209.0)));
        assert_eq!(m.at(10.5), None);
        assert_eq!(m.at(-0.1), None);
        assert_eq!(m.at(Real::NAN), None);
    }

    #[test]
    fn a_profile_csv_with_map_columns_gives_its_map_path() {
        let text = "# a comment\ns_m,x_m,y_m,z_m\n0,10,20,100\n5,13,24,97\n";
        let m = MapPath::from_profile_csv(text, "p.csv").unwrap().unwrap();
        assert_eq!(m.at(2.5), Some((11.5, 22.0)));
        let plain = "s_m,z_m\n0,100\n5,97\n";
        assert_eq!(MapPath::from_profile_csv(plain, "p.csv").unwrap(), None);
        let bad = "s_m,x_m,y_m,z_m\n0,10,twenty,100\n";
        let e = MapPath::from_profile_csv(bad, "p.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("p.csv") && e.contains("twenty"), "{e}");
    }
}

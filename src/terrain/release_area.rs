//! Release areas drawn in a GIS: the polygon of a GeoJSON file, the chainages where the flow
//! path crosses it, and its area on the map and on the slope.

use std::path::Path;

use geo::{Area, Contains, Point, Polygon};

use super::TerrainError;
use super::extract::Sample;
use super::grid::Grid;
use crate::math::Real;

/// A release polygon and its attributes.
#[derive(Clone, Debug, PartialEq)]
pub struct ReleasePolygon {
    /// The polygon in map coordinates (outer ring and holes).
    pub polygon: Polygon<Real>,
    /// Its `thickness` property (m), when it has one: the release thickness normal to the
    /// slope, as AvaFrame's release shapefiles give it.
    pub thickness: Option<Real>,
    /// The file, for messages.
    pub origin: String,
}

impl ReleasePolygon {
    /// Reads the release polygon of a GeoJSON file: the first Polygon whose `layer` property is
    /// `REL`, else the first Polygon.
    pub fn read(file: &Path) -> Result<Self, TerrainError> {
        let origin = file.display().to_string();
        let err = |line: u64, message: String| TerrainError::Csv {
            origin: origin.clone(),
            line,
            message,
        };
        let text = std::fs::read_to_string(file).map_err(|cause| TerrainError::Io {
            path: file.to_path_buf(),
            cause,
        })?;
        // serde_json first, for the line of a syntax error; then the GeoJSON structure.
        let value: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| err(e.line() as u64, format!("not valid JSON: {e}")))?;
        let features: Vec<geojson::Feature> = match serde_json::from_value(value) {
            Ok(geojson::GeoJson::FeatureCollection(fc)) => fc.features,
            Ok(geojson::GeoJson::Feature(f)) => vec![f],
            Ok(geojson::GeoJson::Geometry(_)) => Vec::new(),
            Err(e) => return Err(err(0, format!("not GeoJSON: {e}"))),
        };
        let is_polygon = |f: &&geojson::Feature| {
            matches!(
                f.geometry.as_ref().map(|g| &g.value),
                Some(geojson::GeometryValue::Polygon { .. })
            )
        };
        let feature = features
            .iter()
            .filter(is_polygon)
            .find(|f| f.property("layer").and_then(|l| l.as_str()) == Some("REL"))
            .or_else(|| features.iter().find(is_polygon))
            .ok_or_else(|| {
                err(
                    0,
                    "expected a GeoJSON Feature or FeatureCollection with a Polygon".into(),
                )
            })?;
        let Some(geojson::GeometryValue::Polygon { coordinates }) =
            feature.geometry.as_ref().map(|g| &g.value)
        else {
            unreachable!("chosen among polygons")
        };
        let ring = |r: &Vec<geojson::Position>| -> Result<geo::LineString<Real>, TerrainError> {
            r.iter()
                .map(|p| match p.as_slice() {
                    [x, y, ..] if x.is_finite() && y.is_finite() => Ok(geo::Coord { x: *x, y: *y }),
                    other => Err(err(
                        0,
                        format!("a Polygon vertex is not a pair of finite numbers: {other:?}"),
                    )),
                })
                .collect::<Result<Vec<_>, _>>()
                .map(geo::LineString::new)
        };
        let outer = ring(
            coordinates
                .first()
                .ok_or_else(|| err(0, "the Polygon has no ring".into()))?,
        )?;
        let holes = coordinates[1..]
            .iter()
            .map(ring)
            .collect::<Result<Vec<_>, _>>()?;
        let thickness = match feature.property("thickness") {
            None | Some(serde_json::Value::Null) => None,
            Some(v) => match v.as_f64() {
                Some(t) if t > 0.0 && t.is_finite() => Some(t),
                _ => {
                    return Err(err(
                        0,
                        format!(
                            "the release polygon's `thickness` is {v}: expected a positive number of metres"
                        ),
                    ));
                }
            },
        };
        Ok(Self {
            polygon: Polygon::new(outer, holes),
            thickness,
            origin,
        })
    }

    /// The first and last chainage of `samples` that lie inside the polygon (m).
    pub fn s_range(&self, samples: &[Sample]) -> Result<(Real, Real), TerrainError> {
        let inside: Vec<Real> = samples
            .iter()
            .filter(|p| self.polygon.contains(&Point::new(p.x, p.y)))
            .map(|p| p.s)
            .collect();
        match (inside.first(), inside.last()) {
            (Some(&a), Some(&b)) if b > a => Ok((a, b)),
            _ => Err(TerrainError::Csv {
                origin: self.origin.clone(),
                line: 0,
                message: "the flow path does not cross the release polygon: no release s-range"
                    .into(),
            }),
        }
    }

    /// Its area on the map, projected on the horizontal (m²).
    pub fn planimetric_area(&self) -> Real {
        self.polygon.unsigned_area()
    }

    /// Its area on the slope of `grid` (m²): the planimetric area times the mean of 1/cos θ over
    /// the cells whose centres lie inside, θ each cell's slope from central differences of its
    /// neighbours (one-sided at the grid's edge and beside nodata). A release thickness is
    /// measured normal to the slope, so volume = this area × thickness, as com1DFA reckons it.
    /// `None` when no cell centre lies inside (a polygon smaller than a cell).
    pub fn inclined_area(&self, grid: &Grid) -> Option<Real> {
        let (mut sum, mut n) = (0.0, 0usize);
        let rect = geo::BoundingRect::bounding_rect(&self.polygon)?;
        let col = |x: Real| ((x - grid.x0) / grid.cell).clamp(0.0, (grid.cols - 1) as Real);
        let row = |y: Real| ((y - grid.y0) / grid.cell).clamp(0.0, (grid.rows - 1) as Real);
        let (c0, c1) = (
            col(rect.min().x).floor() as usize,
            col(rect.max().x).ceil() as usize,
        );
        let (r0, r1) = (
            row(rect.min().y).floor() as usize,
            row(rect.max().y).ceil() as usize,
        );
        for r in r0..=r1 {
            for c in c0..=c1 {
                let (x, y) = (
                    grid.x0 + c as Real * grid.cell,
                    grid.y0 + r as Real * grid.cell,
                );
                if !self.polygon.contains(&Point::new(x, y)) {
                    continue;
                }
                if let Some(secant) = secant(grid, c, r) {
                    sum += secant;
                    n += 1;
                }
            }
        }
        (n > 0).then(|| self.planimetric_area() * sum / n as Real)
    }
}

/// 1/cos θ = √(1 + |∇z|²) at cell (c, r), ∇z by differences between its neighbours (a
/// one-sided difference where one is missing); `None` at a nodata cell.
fn secant(grid: &Grid, c: usize, r: usize) -> Option<Real> {
    let z = |c: usize, r: usize| Some(grid.at(c, r)).filter(|v| !v.is_nan());
    let here = z(c, r)?;
    let diff = |lo: Option<Real>, hi: Option<Real>| match (lo, hi) {
        (Some(a), Some(b)) => Some((b - a) / (2.0 * grid.cell)),
        (Some(a), None) => Some((here - a) / grid.cell),
        (None, Some(b)) => Some((b - here) / grid.cell),
        (None, None) => None,
    };
    let west = c.checked_sub(1).and_then(|c| z(c, r));
    let east = (c + 1 < grid.cols).then(|| z(c + 1, r)).flatten();
    let south = r.checked_sub(1).and_then(|r| z(c, r));
    let north = (r + 1 < grid.rows).then(|| z(c, r + 1)).flatten();
    let gx = diff(west, east).unwrap_or(0.0);
    let gy = diff(south, north).unwrap_or(0.0);
    Some((1.0 + gx * gx + gy * gy).sqrt())
}

/// The first and last chainage of `samples` inside the release polygon of `file` (m).
pub fn s_range(file: &Path, samples: &[Sample]) -> Result<(Real, Real), TerrainError> {
    ReleasePolygon::read(file)?.s_range(samples)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plane z = −x tan 30° on 5 m cells: every cell's secant is 1/cos 30°, so the inclined
    /// area of any polygon over it is its planimetric area over cos 30°.
    #[test]
    fn the_inclined_area_of_a_plane_is_the_planimetric_over_the_cosine() {
        let (cols, rows, cell) = (40, 30, 5.0);
        let tan = 30f64.to_radians().tan();
        let z = (0..rows)
            .flat_map(|_| (0..cols).map(move |c| -(c as Real) * cell * tan))
            .collect();
        let grid = Grid {
            x0: 1000.0,
            y0: 2000.0,
            cell,
            cols,
            rows,
            z,
            epsg: None,
            origin: "plane".into(),
        };
        let ring = geo::LineString::from(vec![
            (1020.0, 2010.0),
            (1150.0, 2020.0),
            (1120.0, 2120.0),
            (1030.0, 2100.0),
            (1020.0, 2010.0),
        ]);
        let release = ReleasePolygon {
            polygon: Polygon::new(ring, vec![]),
            thickness: Some(1.0),
            origin: "test".into(),
        };
        let a = release.planimetric_area();
        let inclined = release.inclined_area(&grid).unwrap();
        assert!((inclined - a / 30f64.to_radians().cos()).abs() < 1e-9 * a);
    }

    #[test]
    fn a_thickness_that_is_not_a_positive_number_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("rel.geojson");
        let poly = |t: &str| {
            format!(
                r#"{{"type":"Feature","properties":{{"thickness":{t}}},"geometry":{{"type":"Polygon","coordinates":[[[0,0],[1,0],[1,1],[0,0]]]}}}}"#
            )
        };
        std::fs::write(&file, poly("1.5")).unwrap();
        assert_eq!(ReleasePolygon::read(&file).unwrap().thickness, Some(1.5));
        std::fs::write(&file, poly("null")).unwrap();
        assert_eq!(ReleasePolygon::read(&file).unwrap().thickness, None);
        for bad in ["-1", "\"thick\"", "0"] {
            std::fs::write(&file, poly(bad)).unwrap();
            let e = ReleasePolygon::read(&file).unwrap_err().to_string();
            assert!(e.contains("rel.geojson") && e.contains("thickness"), "{e}");
        }
    }
}

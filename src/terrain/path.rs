//! Flow paths drawn in a GIS: a CSV of x,y vertices or a GeoJSON LineString.

use std::path::Path;

use super::TerrainError;
use crate::math::Real;

/// A flow path in map coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct FlowPath {
    /// Vertices (x, y) (map units, m), in file order.
    pub vertices: Vec<(Real, Real)>,
    /// EPSG code of the CRS, when the file names one.
    pub epsg: Option<u32>,
    /// Where the path came from, for messages.
    pub origin: String,
}

/// Reads a path by its extension: `.csv` (columns `x_m,y_m` or `x,y`) or `.geojson`/`.json`
/// (a LineString geometry, a Feature holding one, or the first LineString of a
/// FeatureCollection; the CRS from an old-style `crs` member naming an EPSG code).
pub fn read(path: &Path) -> Result<FlowPath, TerrainError> {
    let origin = path.display().to_string();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let text = if ext == "shp" {
        String::new() // binary: read by the shapefile reader
    } else {
        std::fs::read_to_string(path).map_err(|cause| TerrainError::Io {
            path: path.to_path_buf(),
            cause,
        })?
    };
    let p = match ext.as_str() {
        "csv" => parse_csv(&text, &origin)?,
        "geojson" | "json" => parse_geojson(&text, &origin)?,
        "shp" => read_shapefile(path, &origin)?,
        other => {
            return Err(TerrainError::Csv {
                origin,
                line: 0,
                message: format!(
                    "unsupported path format `.{other}`: expected a .csv of x,y vertices, a .geojson LineString or a .shp polyline"
                ),
            });
        }
    };
    if p.vertices.len() < 2 {
        return Err(TerrainError::TooFewPoints {
            origin: p.origin,
            found: p.vertices.len(),
        });
    }
    // The CSV reader names the line; a vertex of a shapefile (raw doubles) is named here.
    if let Some((k, &(x, y))) = p
        .vertices
        .iter()
        .enumerate()
        .find(|(_, (x, y))| !(x.is_finite() && y.is_finite()))
    {
        return Err(TerrainError::NotFinite {
            origin: p.origin,
            at: format!("vertex {}", k + 1),
            value: if x.is_finite() { y } else { x },
        });
    }
    Ok(p)
}

/// The first part of the first polyline of a shapefile (pure Rust, the `shapefile` crate);
/// Z and M polylines give their x, y. The CRS of an ESRI `.prj` (WKT without an EPSG
/// authority) stays unknown.
/// The `.shx` index beside it is not read: the records follow each other in the `.shp`.
fn read_shapefile(path: &Path, origin: &str) -> Result<FlowPath, TerrainError> {
    use shapefile::Shape;
    let io = |cause| TerrainError::Io {
        path: path.to_path_buf(),
        cause,
    };
    let bytes = std::fs::read(path).map_err(io)?;
    check_shp_counts(&bytes, origin)?;
    let shapes = shapefile::ShapeReader::new(std::io::Cursor::new(bytes))
        .and_then(|r| r.read())
        .map_err(|e| match e {
            shapefile::Error::IoError(cause) => io(cause),
            other => TerrainError::Raster {
                origin: origin.into(),
                message: format!("not a readable shapefile: {other}"),
            },
        })?;
    let first = shapes.iter().find_map(|s| match s {
        Shape::Polyline(p) => p
            .parts()
            .first()
            .map(|pt| pt.iter().map(|q| (q.x, q.y)).collect::<Vec<_>>()),
        Shape::PolylineZ(p) => p
            .parts()
            .first()
            .map(|pt| pt.iter().map(|q| (q.x, q.y)).collect()),
        Shape::PolylineM(p) => p
            .parts()
            .first()
            .map(|pt| pt.iter().map(|q| (q.x, q.y)).collect()),
        _ => None,
    });
    let vertices = first.ok_or_else(|| TerrainError::Raster {
        origin: origin.into(),
        message: "expected a polyline shapefile, found no polyline".into(),
    })?;
    Ok(FlowPath {
        vertices,
        epsg: None,
        origin: origin.into(),
    })
}

/// The point and part counts of a shapefile's records against the bytes each record holds,
/// before the `shapefile` crate reserves room for as many as a header says: a point takes at
/// least 16 bytes and a part 4, after 44 bytes of shape type, bounding box and counts (ESRI
/// Shapefile Technical Description, 1998, Table 6 and after).
fn check_shp_counts(bytes: &[u8], origin: &str) -> Result<(), TerrainError> {
    let word = |at: usize, big: bool| -> Option<u64> {
        let b: [u8; 4] = bytes.get(at..at.checked_add(4)?)?.try_into().ok()?;
        Some(u64::from(if big {
            u32::from_be_bytes(b)
        } else {
            u32::from_le_bytes(b)
        }))
    };
    // The file's length in its header, in 16-bit words; the crate reads records up to it.
    let end = word(24, true).map_or(0, |w| (2 * w).min(bytes.len() as u64)) as usize;
    let (mut at, mut record) = (100usize, 0);
    while at + 8 <= end {
        record += 1;
        let len = word(at + 4, true).map_or(0, |w| 2 * w);
        let content = at + 8;
        let counts = match word(content, false) {
            // Polyline, polygon, multipatch (plain, Z, M): counts of parts and points.
            Some(3 | 5 | 13 | 15 | 23 | 25 | 31) => {
                word(content + 36, false).zip(word(content + 40, false))
            }
            // Multipoint: a count of points.
            Some(8 | 18 | 28) => word(content + 36, false).map(|n| (0, n)),
            _ => None,
        };
        let err = |message: String| TerrainError::Raster {
            origin: origin.into(),
            message: format!("record {record} {message}"),
        };
        if let Some((parts, points)) = counts {
            let need = 44 + 4 * parts + 16 * points;
            if need > len {
                return Err(err(format!(
                    "counts {points} points in {parts} parts, at least {need} bytes, but its header gives it {len} bytes"
                )));
            }
            // Each part starts at the index of its first point: from 0, growing, within the
            // points (the crate sizes each part from them).
            let mut previous = 0;
            for k in 0..parts as usize {
                let start = word(content + 44 + 4 * k, false).unwrap_or(u64::MAX);
                if (k == 0 && start != 0) || start < previous || start > points {
                    return Err(err(format!(
                        "part {}: starts at point index {start}, expected {} of its {points} points",
                        k + 1,
                        if k == 0 {
                            "0, the first".to_string()
                        } else {
                            format!("from {previous} to {points}")
                        }
                    )));
                }
                previous = start;
            }
        }
        at = content.saturating_add(len as usize);
    }
    Ok(())
}

fn parse_csv(text: &str, origin: &str) -> Result<FlowPath, TerrainError> {
    let rows = super::columns::read_two(text, origin, ("x", &["x_m", "x"]), ("y", &["y_m", "y"]))?;
    let mut vertices = Vec::with_capacity(rows.len());
    for (line, x, y) in rows {
        if !(x.is_finite() && y.is_finite()) {
            return Err(TerrainError::NotFinite {
                origin: origin.into(),
                at: format!("line {line}"),
                value: if x.is_finite() { y } else { x },
            });
        }
        vertices.push((x, y));
    }
    Ok(FlowPath {
        vertices,
        epsg: None,
        origin: origin.into(),
    })
}

fn parse_geojson(text: &str, origin: &str) -> Result<FlowPath, TerrainError> {
    let err = |message: String| TerrainError::Csv {
        origin: origin.into(),
        line: 0,
        message,
    };
    // serde_json first, for the line of a syntax error and the (pre-2016) `crs` member; then
    // the GeoJSON structure through the geojson crate.
    let v: serde_json::Value = serde_json::from_str(text).map_err(|e| TerrainError::Csv {
        origin: origin.into(),
        line: e.line() as u64,
        message: format!("not valid JSON: {e}"),
    })?;
    let epsg = v
        .pointer("/crs/properties/name")
        .and_then(|n| n.as_str())
        .and_then(|n| n.rsplit(':').next())
        .and_then(|c| c.parse::<u32>().ok());
    let geometries: Vec<geojson::Geometry> = match serde_json::from_value(v) {
        Ok(geojson::GeoJson::Geometry(g)) => vec![g],
        Ok(geojson::GeoJson::Feature(f)) => f.geometry.into_iter().collect(),
        Ok(geojson::GeoJson::FeatureCollection(fc)) => {
            fc.features.into_iter().filter_map(|f| f.geometry).collect()
        }
        Err(e) => return Err(err(format!("not GeoJSON: {e}"))),
    };
    let coords = geometries
        .into_iter()
        .find_map(|g| match g.value {
            geojson::GeometryValue::LineString { coordinates } => Some(coordinates),
            _ => None,
        })
        .ok_or_else(|| {
            err(
                "expected a LineString, a Feature holding one, or a FeatureCollection with one"
                    .into(),
            )
        })?;
    let mut vertices = Vec::new();
    for (k, c) in coords.iter().enumerate() {
        match c.as_slice() {
            [x, y, ..] if x.is_finite() && y.is_finite() => vertices.push((*x, *y)),
            other => {
                return Err(err(format!(
                    "LineString vertex {} is not a pair of finite numbers: {other:?}",
                    k + 1
                )));
            }
        }
    }
    Ok(FlowPath {
        vertices,
        epsg,
        origin: origin.into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_geojson_path_gives_its_first_line_string_and_its_crs() {
        let text = r#"{"type": "FeatureCollection",
            "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::31287"}},
            "features": [
              {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
                "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 0]]]}},
              {"type": "Feature", "properties": {"name": "path"}, "geometry":
                {"type": "LineString", "coordinates": [[10.5, 20.0, 3.0], [11.5, 19.0]]}}
            ]}"#;
        let p = parse_geojson(text, "p.geojson").unwrap();
        assert_eq!(p.vertices, vec![(10.5, 20.0), (11.5, 19.0)]);
        assert_eq!(p.epsg, Some(31287));
        let bare = r#"{"type": "LineString", "coordinates": [[0, 0], [3, 4]]}"#;
        assert_eq!(parse_geojson(bare, "b").unwrap().epsg, None);
    }

    #[test]
    fn a_geojson_without_a_line_string_or_with_a_bad_vertex_is_named() {
        let polygon = r#"{"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 0]]]}"#;
        let e = parse_geojson(polygon, "poly.geojson")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("poly.geojson") && e.contains("expected a LineString"),
            "{e}"
        );
        let short = r#"{"type": "LineString", "coordinates": [[0, 0], [3]]}"#;
        let e = parse_geojson(short, "s.geojson").unwrap_err().to_string();
        assert!(e.contains("s.geojson") && e.contains("vertex 2"), "{e}");
        let e = parse_geojson("{\n\"type\": ", "j.geojson")
            .unwrap_err()
            .to_string();
        assert!(e.contains("j.geojson") && e.contains("line 2"), "{e}");
    }
}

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
    Ok(p)
}

/// The first part of the first polyline of a shapefile (pure Rust, the `shapefile` crate);
/// Z and M polylines give their x, y. The CRS of an ESRI `.prj` (WKT without an EPSG
/// authority) stays unknown.
fn read_shapefile(path: &Path, origin: &str) -> Result<FlowPath, TerrainError> {
    use shapefile::Shape;
    let shapes = shapefile::read_shapes(path).map_err(|e| match e {
        shapefile::Error::IoError(cause) => TerrainError::Io {
            path: path.to_path_buf(),
            cause,
        },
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
    fn line_of(g: &serde_json::Value) -> Option<&Vec<serde_json::Value>> {
        (g.get("type")?.as_str()? == "LineString").then(|| g.get("coordinates")?.as_array())?
    }
    let coords = match v.get("type").and_then(|t| t.as_str()) {
        Some("LineString") => line_of(&v),
        Some("Feature") => v.get("geometry").and_then(line_of),
        Some("FeatureCollection") => v
            .get("features")
            .and_then(|f| f.as_array())
            .and_then(|fs| fs.iter().find_map(|f| f.get("geometry").and_then(line_of))),
        _ => None,
    }
    .ok_or_else(|| {
        err("expected a LineString, a Feature holding one, or a FeatureCollection with one".into())
    })?;
    let mut vertices = Vec::new();
    for (k, c) in coords.iter().enumerate() {
        let xy = c
            .as_array()
            .filter(|a| a.len() >= 2)
            .and_then(|a| Some((a[0].as_f64()?, a[1].as_f64()?)));
        vertices.push(xy.ok_or_else(|| {
            err(format!(
                "LineString vertex {} is not a pair of numbers: {c}",
                k + 1
            ))
        })?);
    }
    Ok(FlowPath {
        vertices,
        epsg,
        origin: origin.into(),
    })
}

//! Release areas drawn in a GIS: the chainages where the flow path crosses a release polygon.

use std::path::Path;

use geo::{Contains, Coord, LineString, Point, Polygon};

use super::TerrainError;
use super::extract::Sample;
use crate::math::Real;

/// Reads the release polygon of a GeoJSON file — the first Polygon whose `layer` property is
/// `REL`, else the first Polygon (its outer ring and holes) — and returns the first and last
/// chainage of `samples` that lie inside it (m).
pub fn s_range(file: &Path, samples: &[Sample]) -> Result<(Real, Real), TerrainError> {
    let origin = file.display().to_string();
    let err = |message: String| TerrainError::Csv {
        origin: origin.clone(),
        line: 0,
        message,
    };
    let text = std::fs::read_to_string(file).map_err(|cause| TerrainError::Io {
        path: file.to_path_buf(),
        cause,
    })?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| TerrainError::Csv {
        origin: origin.clone(),
        line: e.line() as u64,
        message: format!("not valid JSON: {e}"),
    })?;
    let features: Vec<&serde_json::Value> = match v.get("type").and_then(|t| t.as_str()) {
        Some("FeatureCollection") => v
            .get("features")
            .and_then(|f| f.as_array())
            .map(|a| a.iter().collect())
            .unwrap_or_default(),
        Some("Feature") => vec![&v],
        _ => vec![],
    };
    let is_polygon = |f: &serde_json::Value| {
        f.pointer("/geometry/type").and_then(|t| t.as_str()) == Some("Polygon")
    };
    let feature = features
        .iter()
        .copied()
        .filter(|f| is_polygon(f))
        .find(|f| f.pointer("/properties/layer").and_then(|l| l.as_str()) == Some("REL"))
        .or_else(|| features.iter().copied().find(|f| is_polygon(f)))
        .ok_or_else(|| {
            err("expected a GeoJSON Feature or FeatureCollection with a Polygon".into())
        })?;
    let rings = feature
        .pointer("/geometry/coordinates")
        .and_then(|c| c.as_array())
        .ok_or_else(|| err("the Polygon has no coordinates".into()))?;
    let ring = |r: &serde_json::Value| -> Result<LineString<Real>, TerrainError> {
        let pts = r
            .as_array()
            .ok_or_else(|| err("a Polygon ring is not an array".into()))?
            .iter()
            .map(|c| {
                let a = c.as_array().filter(|a| a.len() >= 2);
                a.and_then(|a| {
                    Some(Coord {
                        x: a[0].as_f64()?,
                        y: a[1].as_f64()?,
                    })
                })
                .ok_or_else(|| err(format!("a Polygon vertex is not a pair of numbers: {c}")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(LineString::new(pts))
    };
    let outer = ring(
        rings
            .first()
            .ok_or_else(|| err("the Polygon has no ring".into()))?,
    )?;
    let holes = rings[1..].iter().map(ring).collect::<Result<Vec<_>, _>>()?;
    let poly = Polygon::new(outer, holes);
    let inside: Vec<Real> = samples
        .iter()
        .filter(|p| poly.contains(&Point::new(p.x, p.y)))
        .map(|p| p.s)
        .collect();
    match (inside.first(), inside.last()) {
        (Some(&a), Some(&b)) if b > a => Ok((a, b)),
        _ => Err(err(
            "the flow path does not cross the release polygon: no release s-range".into(),
        )),
    }
}

//! `along_path.geojson`: the run on the map, for a GIS. Written when the terrain has map
//! coordinates (a DEM and a path, or a profile CSV with x_m and y_m columns).
//!
//! A FeatureCollection of
//! - one LineString, `kind = "affected_path"`: the path from the first to the last chainage
//!   bin material reached, a vertex at each bin centre with the ground elevation as its third
//!   coordinate; its properties hold, vertex by vertex, the bins' chainage and envelopes
//!   (arrays in vertex order);
//! - one Point per bin of that stretch, `kind = "envelope"`, with the same values as
//!   properties, so that a GIS can colour the path by pressure, speed or depth;
//! - one Point each for the runout, the release top, each pressure runout reached and each
//!   structure, `kind` as in `summary.json`'s `map.points`.
//!
//! Values: `s_m` chainage (m), `max_pressure_kpa` the largest ρ ū² (kPa), `max_mean_speed_m_s`
//! the largest depth-averaged speed, `max_speed_m_s` the largest particle speed (m/s),
//! `max_depth_m` the largest flow depth normal to the bed (m): the definitions of
//! `envelopes.csv`. Coordinates are in the DEM's reference system, named in the legacy `crs`
//! member (which QGIS and GDAL read) when it is known; RFC 7946 readers that assume WGS 84
//! must be told the EPSG code.

use std::path::Path;

use geojson::{Feature, FeatureCollection, Geometry, GeometryValue, JsonObject};
use serde_json::{Value, json};

use super::OutputError;
use super::summary::MapPoints;
use crate::math::Real;
use crate::measure::envelope::Envelopes;
use crate::terrain::map::MapPath;
use crate::terrain::profile::Profile;

/// The file's name in the run directory.
pub const FILE: &str = "along_path.geojson";

/// Writes the run's envelopes `e` and its map `points` on `profile`, placed by `map`.
pub fn write(
    path: &Path,
    e: &Envelopes,
    profile: &Profile,
    map: &MapPath,
    points: &MapPoints,
) -> Result<(), OutputError> {
    let reached: Vec<usize> = (0..e.max_depth.len())
        .filter(|&k| e.max_depth[k] > 0.0)
        .collect();
    let mut features = Vec::new();
    if let (Some(&first), Some(&last)) = (reached.first(), reached.last()) {
        let bins: Vec<(usize, [Real; 3])> = (first..=last)
            .filter_map(|k| {
                let s = e.s(k);
                let (x, y) = map.at(s)?;
                Some((k, [x, y, profile.z_at(s)?]))
            })
            .collect();
        let column = |f: &dyn Fn(usize) -> Real| -> Value {
            Value::from(bins.iter().map(|&(k, _)| f(k)).collect::<Vec<_>>())
        };
        let mut line = JsonObject::new();
        line.insert("kind".into(), json!("affected_path"));
        line.insert("s_m".into(), column(&|k| e.s(k)));
        line.insert(
            "max_pressure_kpa".into(),
            column(&|k| e.max_pressure[k] / 1e3),
        );
        line.insert(
            "max_mean_speed_m_s".into(),
            column(&|k| e.max_mean_speed[k]),
        );
        line.insert("max_speed_m_s".into(), column(&|k| e.max_speed[k]));
        line.insert("max_depth_m".into(), column(&|k| e.max_depth[k]));
        if bins.len() >= 2 {
            features.push(feature(
                GeometryValue::new_line_string(bins.iter().map(|b| b.1)),
                line,
            ));
        }
        for &(k, at) in &bins {
            let mut p = JsonObject::new();
            p.insert("kind".into(), json!("envelope"));
            p.insert("s_m".into(), json!(e.s(k)));
            p.insert("max_pressure_kpa".into(), json!(e.max_pressure[k] / 1e3));
            p.insert("max_mean_speed_m_s".into(), json!(e.max_mean_speed[k]));
            p.insert("max_speed_m_s".into(), json!(e.max_speed[k]));
            p.insert("max_depth_m".into(), json!(e.max_depth[k]));
            features.push(feature(GeometryValue::new_point(at), p));
        }
    }
    for point in &points.points {
        let mut p = JsonObject::new();
        p.insert("kind".into(), json!(point.kind));
        p.insert("name".into(), json!(point.name));
        p.insert("s_m".into(), json!(point.s_m));
        p.insert("z_m".into(), json!(point.z_m));
        features.push(feature(
            GeometryValue::new_point([point.x_m, point.y_m, point.z_m]),
            p,
        ));
    }
    let mut collection = FeatureCollection::new(features);
    let mut members = JsonObject::new();
    members.insert("name".into(), json!("talus run along the flow path"));
    if let Some(epsg) = map.epsg {
        members.insert(
            "crs".into(),
            json!({ "type": "name", "properties": { "name": format!("urn:ogc:def:crs:EPSG::{epsg}") } }),
        );
    }
    collection.foreign_members = Some(members);
    let text = serde_json::to_string_pretty(&collection).map_err(|e| OutputError {
        path: path.to_path_buf(),
        cause: std::io::Error::other(e),
    })?;
    super::atomic::write(path, text + "\n")
}

/// A feature of `geometry` with `properties`.
fn feature(geometry: GeometryValue, properties: JsonObject) -> Feature {
    Feature {
        bbox: None,
        geometry: Some(Geometry::new(geometry)),
        id: None,
        properties: Some(properties),
        foreign_members: None,
    }
}

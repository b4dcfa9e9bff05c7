//! The particle snapshots and the walls of a run, as the report draws them.

use std::path::Path;

use super::{ReportError, read_text};
use crate::math::Real;

/// Particle positions (s, z) and speeds of one snapshot.
pub(super) type Snapshot = (Vec<(Real, Real)>, Vec<Real>);

/// The walls of the run's scene as polylines (s, z), rebuilt from the resolved scenario; none
/// when it cannot be rebuilt (the report then draws the flow alone).
pub(super) fn wall_lines(resolved: &Path) -> Vec<Vec<(Real, Real)>> {
    let Ok(scenario) = crate::scenario::Scenario::load(resolved) else {
        return Vec::new();
    };
    let walls = match crate::scenario::Scene::build(scenario, resolved) {
        Ok(scene) => scene.solver.walls().clone(),
        Err(_) => return Vec::new(),
    };
    walls
        .segments
        .iter()
        .map(|s| vec![(s.a.x, s.a.y), (s.b.x, s.b.y)])
        .collect()
}

/// The snapshots listed in `particles.pvd`: (time, file).
pub(super) fn snapshot_list(dir: &Path) -> Result<Vec<(Real, String)>, ReportError> {
    let path = dir.join("particles.pvd");
    if !path.exists() {
        return Ok(Vec::new());
    }
    let text = read_text(&path)?;
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        if !line.contains("<DataSet") {
            continue;
        }
        let attr = |name: &str| {
            line.split(&format!("{name}=\""))
                .nth(1)
                .and_then(|r| r.split('"').next())
        };
        match (attr("timestep").and_then(|t| t.parse().ok()), attr("file")) {
            (Some(t), Some(f)) => out.push((t, f.to_string())),
            _ => {
                return Err(ReportError::Malformed {
                    path,
                    line: k + 1,
                    message: "expected a DataSet with `timestep` and `file`".into(),
                });
            }
        }
    }
    Ok(out)
}

/// Up to `n` snapshots spread over the run, the last included.
pub(super) fn chosen(all: &[(Real, String)], n: usize) -> Vec<(Real, String)> {
    if all.len() <= n {
        return all.to_vec();
    }
    (1..=n)
        .map(|k| all[(k * (all.len() - 1)) / n].clone())
        .collect()
}

/// Reads a talus `.vtp` snapshot: positions and speeds.
pub(super) fn read_snapshot(path: &Path) -> Result<Snapshot, ReportError> {
    let bytes = std::fs::read(path).map_err(|e| ReportError::Read {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut data = crate::output::vtk::read_vtp(&bytes, &["speed"]).map_err(|message| {
        ReportError::Malformed {
            path: path.to_path_buf(),
            line: 0,
            message,
        }
    })?;
    let speed = data.arrays.pop().map(|a| a.1).unwrap_or_default();
    Ok((data.points, speed))
}

//! Particle snapshots as VTK PolyData (`.vtp`, ASCII) and a ParaView collection (`.pvd`).
//!
//! Points are written as (s, 0, z) so that z is up in ParaView. Point data: `id`, `velocity`
//! (m/s, as (u_s, 0, u_z)), `speed` (m/s), `density` (kg/m³), `pressure` (Pa),
//! `viscosity` (apparent viscosity ζ, Pa·s), `shear_rate` (1/s), `neighbours`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::OutputError;
use crate::math::Real;
use crate::sph::Solver;

/// Writes snapshots and keeps the collection file up to date after each one, so that a run
/// that stops leaves a collection of every snapshot written so far.
pub struct SnapshotWriter {
    dir: PathBuf,
    pvd: PathBuf,
    entries: Vec<(Real, String)>,
}

impl SnapshotWriter {
    /// Snapshots go to `dir/snapshots/`, the collection to `dir/particles.pvd`.
    pub fn new(dir: &Path) -> Result<Self, OutputError> {
        let snaps = dir.join("snapshots");
        std::fs::create_dir_all(&snaps).map_err(OutputError::at(&snaps))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            pvd: dir.join("particles.pvd"),
            entries: Vec::new(),
        })
    }

    /// Continues the snapshots of a run from a checkpoint: `entries` are the snapshots written
    /// until then, (time (s), file relative to `dir`). Later snapshots of the stopped run are
    /// removed (the continued run writes them again) and the collection is written anew.
    pub fn continued(dir: &Path, entries: Vec<(Real, String)>) -> Result<Self, OutputError> {
        let mut w = Self::new(dir)?;
        let snaps = dir.join("snapshots");
        let listing = std::fs::read_dir(&snaps).map_err(OutputError::at(&snaps))?;
        for entry in listing {
            let entry = entry.map_err(OutputError::at(&snaps))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            let later = name
                .strip_prefix("particles_")
                .and_then(|n| n.strip_suffix(".vtp"))
                .and_then(|n| n.parse::<usize>().ok())
                .is_some_and(|k| k >= entries.len());
            if later {
                let path = entry.path();
                std::fs::remove_file(&path).map_err(OutputError::at(&path))?;
            }
        }
        w.entries = entries;
        w.write_collection()?;
        Ok(w)
    }

    /// The snapshots written so far: (time (s), file relative to the run directory).
    pub fn entries(&self) -> &[(Real, String)] {
        &self.entries
    }

    /// Writes the solver's particles as the next snapshot.
    pub fn write(&mut self, solver: &Solver) -> Result<PathBuf, OutputError> {
        let name = format!("snapshots/particles_{:05}.vtp", self.entries.len());
        let path = self.dir.join(&name);
        super::atomic::write(&path, vtp(solver))?;
        self.entries.push((solver.time(), name));
        self.write_collection()?;
        Ok(path)
    }

    /// `particles.pvd`: every snapshot so far.
    fn write_collection(&self) -> Result<(), OutputError> {
        let mut pvd = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for (t, file) in &self.entries {
            let _ = writeln!(
                pvd,
                "    <DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"{file}\"/>"
            );
        }
        pvd.push_str("  </Collection>\n</VTKFile>\n");
        super::atomic::write(&self.pvd, pvd)
    }
}

/// The VTK PolyData text of the solver's particles.
pub fn vtp(solver: &Solver) -> String {
    let p = solver.particles();
    let n = p.len();
    let mut s = String::with_capacity(200 * n + 1000);
    let _ = write!(
        s,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <PolyData>\n    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n"
    );
    points_and_verts(&mut s, p);
    s.push_str("      <PointData Scalars=\"speed\" Vectors=\"velocity\">\n");
    let pressure = solver.pressure();
    let stress = solver.stress();
    let rates = solver.rates();
    let get = |v: &[Real], i: usize| v.get(i).copied().unwrap_or(0.0);
    array(
        &mut s,
        "id",
        "UInt32",
        1,
        (0..n).map(|i| p.id[i].to_string()),
    );
    array(
        &mut s,
        "velocity",
        "Float64",
        3,
        (0..n).map(|i| format!("{} 0 {}", p.u[i].x, p.u[i].y)),
    );
    array(
        &mut s,
        "speed",
        "Float64",
        1,
        (0..n).map(|i| p.u[i].norm().to_string()),
    );
    array(
        &mut s,
        "density",
        "Float64",
        1,
        (0..n).map(|i| p.rho[i].to_string()),
    );
    array(
        &mut s,
        "pressure",
        "Float64",
        1,
        (0..n).map(|i| get(pressure, i).to_string()),
    );
    array(
        &mut s,
        "viscosity",
        "Float64",
        1,
        (0..n).map(|i| stress.get(i).map_or(0.0, |s| s.zeta).to_string()),
    );
    array(
        &mut s,
        "shear_rate",
        "Float64",
        1,
        (0..n).map(|i| stress.get(i).map_or(0.0, |s| s.shear_rate).to_string()),
    );
    array(
        &mut s,
        "neighbours",
        "UInt32",
        1,
        (0..n).map(|i| rates.get(i).map_or(0, |r| r.neighbours).to_string()),
    );
    s.push_str("      </PointData>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
    s
}

/// The points (s, 0, z) and one vertex per point.
fn points_and_verts(s: &mut String, p: &crate::sph::Particles) {
    for x in &p.x {
        let _ = writeln!(s, "{} 0 {}", x.x, x.y);
    }
    s.push_str("        </DataArray>\n      </Points>\n      <Verts>\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for i in 0..p.len() {
        let _ = writeln!(s, "{i}");
    }
    s.push_str("        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for i in 0..p.len() {
        let _ = writeln!(s, "{}", i + 1);
    }
    s.push_str("        </DataArray>\n      </Verts>\n");
}

/// One point-data array, a value (of `comps` components) a line.
fn array(s: &mut String, name: &str, ty: &str, comps: usize, values: impl Iterator<Item = String>) {
    let _ = writeln!(
        s,
        "        <DataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{comps}\" format=\"ascii\">"
    );
    for v in values {
        s.push_str(&v);
        s.push('\n');
    }
    s.push_str("        </DataArray>\n");
}

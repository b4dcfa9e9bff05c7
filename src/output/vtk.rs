//! Particle snapshots as VTK PolyData (`.vtp`) and a ParaView collection (`.pvd`).
//!
//! Points are written as (s, 0, z) so that z is up in ParaView. Point data: `id`, `velocity`
//! (m/s, as (u_s, 0, u_z)), `speed` (m/s), `density` (kg/m³), `pressure` (Pa),
//! `viscosity` (apparent viscosity ζ, Pa·s), `shear_rate` (1/s), `neighbours`.
//!
//! The arrays are binary, in VTK's raw appended form: an XML header names each array and its
//! byte offset into the `<AppendedData encoding="raw">` block after it, where each array is
//! its length in bytes (UInt64) and its little-endian values. Positions are Float64 (a
//! kilometre-long path keeps sub-millimetre positions); the fields are Float32, seven
//! significant digits, as much as a picture shows; 72 bytes a particle in all.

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

/// One array of a snapshot: name (empty for the points), VTK type, components, bytes.
struct Array {
    name: &'static str,
    ty: &'static str,
    components: usize,
    bytes: Vec<u8>,
}

fn f64s(v: impl Iterator<Item = Real>) -> Vec<u8> {
    v.flat_map(|x| x.to_le_bytes()).collect()
}

fn f32s(v: impl Iterator<Item = Real>) -> Vec<u8> {
    v.flat_map(|x| (x as f32).to_le_bytes()).collect()
}

fn u32s(v: impl Iterator<Item = u32>) -> Vec<u8> {
    v.flat_map(|x| x.to_le_bytes()).collect()
}

/// The VTK PolyData of the solver's particles (module docs).
pub fn vtp(solver: &Solver) -> Vec<u8> {
    let p = solver.particles();
    let n = p.len();
    let pressure = solver.pressure();
    let stress = solver.stress();
    let rates = solver.rates();
    let get = |v: &[Real], i: usize| v.get(i).copied().unwrap_or(0.0);
    let points = Array {
        name: "",
        ty: "Float64",
        components: 3,
        bytes: f64s(p.x.iter().flat_map(|x| [x.x, 0.0, x.y])),
    };
    // Connectivity and offsets of one vertex a point; Int32 holds any count the size checks
    // let through.
    let connectivity = Array {
        name: "connectivity",
        ty: "Int32",
        components: 1,
        bytes: u32s(0..n as u32),
    };
    let offsets = Array {
        name: "offsets",
        ty: "Int32",
        components: 1,
        bytes: u32s(1..=n as u32),
    };
    let scalar = |name, values: Vec<Real>| Array {
        name,
        ty: "Float32",
        components: 1,
        bytes: f32s(values.into_iter()),
    };
    let data = vec![
        Array {
            name: "id",
            ty: "UInt32",
            components: 1,
            bytes: u32s(p.id.iter().copied()),
        },
        Array {
            name: "velocity",
            ty: "Float32",
            components: 3,
            bytes: f32s(p.u.iter().flat_map(|u| [u.x, 0.0, u.y])),
        },
        scalar("speed", p.u.iter().map(|u| u.norm()).collect()),
        scalar("density", p.rho.clone()),
        scalar("pressure", (0..n).map(|i| get(pressure, i)).collect()),
        scalar(
            "viscosity",
            (0..n)
                .map(|i| stress.get(i).map_or(0.0, |s| s.zeta))
                .collect(),
        ),
        scalar(
            "shear_rate",
            (0..n)
                .map(|i| stress.get(i).map_or(0.0, |s| s.shear_rate))
                .collect(),
        ),
        Array {
            name: "neighbours",
            ty: "UInt32",
            components: 1,
            bytes: u32s((0..n).map(|i| rates.get(i).map_or(0, |r| r.neighbours))),
        },
    ];
    let mut offset = 0usize;
    let mut header = format!(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <PolyData>\n    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
    );
    let mut declare = |header: &mut String, a: &Array| {
        let name = if a.name.is_empty() {
            String::new()
        } else {
            format!(" Name=\"{}\"", a.name)
        };
        let _ = writeln!(
            header,
            "        <DataArray type=\"{}\"{name} NumberOfComponents=\"{}\" format=\"appended\" offset=\"{offset}\"/>",
            a.ty, a.components
        );
        offset += 8 + a.bytes.len();
    };
    header.push_str("      <Points>\n");
    declare(&mut header, &points);
    header.push_str("      </Points>\n      <Verts>\n");
    declare(&mut header, &connectivity);
    declare(&mut header, &offsets);
    header.push_str("      </Verts>\n      <PointData Scalars=\"speed\" Vectors=\"velocity\">\n");
    for a in &data {
        declare(&mut header, a);
    }
    header.push_str(
        "      </PointData>\n    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _",
    );
    let mut out = header.into_bytes();
    for a in [&points, &connectivity, &offsets].into_iter().chain(&data) {
        out.extend_from_slice(&(a.bytes.len() as u64).to_le_bytes());
        out.extend_from_slice(&a.bytes);
    }
    out.extend_from_slice(b"\n  </AppendedData>\n</VTKFile>\n");
    out
}

/// A snapshot read back: its points (s, z) and, per point, the named arrays asked for.
#[derive(Clone, Debug, PartialEq)]
pub struct SnapshotData {
    /// Number of points the header declares.
    pub points_declared: usize,
    /// Positions (s, z) (m).
    pub points: Vec<(Real, Real)>,
    /// The arrays asked for, by name, one value a point (the first component).
    pub arrays: Vec<(String, Vec<Real>)>,
}

/// Reads a talus `.vtp` (this module's binary form, or the ASCII form earlier versions wrote):
/// the points and the one-component arrays `names`. The error says what is wrong and where
/// (a byte offset or a line).
pub fn read_vtp(bytes: &[u8], names: &[&str]) -> Result<SnapshotData, String> {
    let marker = b"<AppendedData encoding=\"raw\">";
    let Some(at) = bytes.windows(marker.len()).position(|w| w == marker) else {
        return read_ascii(bytes, names);
    };
    let header = std::str::from_utf8(&bytes[..at]).map_err(|_| "the XML header is not UTF-8")?;
    let underscore = bytes[at..]
        .iter()
        .position(|b| *b == b'_')
        .ok_or("no `_` opens the appended data")?;
    let data = &bytes[at + underscore + 1..];
    let attr = |line: &str, key: &str| -> Option<String> {
        line.split(&format!("{key}=\""))
            .nth(1)
            .and_then(|r| r.split('"').next())
            .map(str::to_string)
    };
    let declared: usize = header
        .lines()
        .find(|l| l.contains("<Piece"))
        .and_then(|l| attr(l, "NumberOfPoints"))
        .and_then(|v| v.parse().ok())
        .ok_or("no <Piece NumberOfPoints=…> in the header")?;
    // An array's values as reals, from its declaration's type and offset.
    let values = |line: &str| -> Result<Vec<Real>, String> {
        let what = attr(line, "Name").unwrap_or_else(|| "points".into());
        let offset: usize = attr(line, "offset")
            .and_then(|v| v.parse().ok())
            .ok_or(format!("array `{what}`: no offset"))?;
        let size = |k: usize| -> Result<usize, String> {
            let b = data.get(k..k + 8).ok_or(format!(
                "array `{what}`: the file ends before its length at offset {k}"
            ))?;
            let mut le = [0u8; 8];
            le.copy_from_slice(b);
            usize::try_from(u64::from_le_bytes(le)).map_err(|e| e.to_string())
        };
        let len = size(offset)?;
        let raw = data.get(offset + 8..offset + 8 + len).ok_or(format!(
            "array `{what}`: expected {len} bytes at offset {}, the file ends before",
            offset + 8
        ))?;
        let ty = attr(line, "type").unwrap_or_default();
        Ok(match ty.as_str() {
            "Float64" => raw
                .chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
                .collect(),
            "Float32" => raw
                .chunks_exact(4)
                .map(|c| f32::from_le_bytes(c.try_into().unwrap_or([0; 4])) as Real)
                .collect(),
            "UInt32" | "Int32" => raw
                .chunks_exact(4)
                .map(|c| u32::from_le_bytes(c.try_into().unwrap_or([0; 4])) as Real)
                .collect(),
            other => {
                return Err(format!(
                    "array `{what}`: type `{other}` is not one talus writes"
                ));
            }
        })
    };
    let mut points = None;
    let mut arrays = Vec::new();
    for line in header
        .lines()
        .filter(|l| l.trim_start().starts_with("<DataArray"))
    {
        match attr(line, "Name") {
            None => {
                let xyz = values(line)?;
                points = Some(
                    xyz.chunks_exact(3)
                        .map(|c| (c[0], c[2]))
                        .collect::<Vec<_>>(),
                );
            }
            Some(name) if names.contains(&name.as_str()) => {
                let components: usize = attr(line, "NumberOfComponents")
                    .and_then(|v| v.parse().ok())
                    .unwrap_or(1);
                let v = values(line)?;
                arrays.push((name, v.into_iter().step_by(components.max(1)).collect()));
            }
            Some(_) => {}
        }
    }
    let points = points.ok_or("no points array")?;
    check(declared, points, arrays, names)
}

/// Every array asked for is there and has one value a point.
fn check(
    declared: usize,
    points: Vec<(Real, Real)>,
    arrays: Vec<(String, Vec<Real>)>,
    names: &[&str],
) -> Result<SnapshotData, String> {
    if points.len() != declared {
        return Err(format!(
            "{} points where the header declares {declared}",
            points.len()
        ));
    }
    for name in names {
        match arrays.iter().find(|a| a.0 == *name) {
            None => return Err(format!("no `{name}` array")),
            Some(a) if a.1.len() != declared => {
                return Err(format!(
                    "array `{name}` has {} values for {declared} points",
                    a.1.len()
                ));
            }
            Some(_) => {}
        }
    }
    Ok(SnapshotData {
        points_declared: declared,
        points,
        arrays,
    })
}

/// The ASCII form of earlier versions: one value (or `s 0 z` point) a line.
fn read_ascii(bytes: &[u8], names: &[&str]) -> Result<SnapshotData, String> {
    let text = std::str::from_utf8(bytes).map_err(|_| "neither binary talus VTK nor text")?;
    let mut declared = None;
    let mut points = Vec::new();
    let mut arrays: Vec<(String, Vec<Real>)> = Vec::new();
    // The array being read: None, the points, or the index of a named array.
    let mut block: Option<Option<usize>> = None;
    for (k, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.starts_with("<Piece") {
            declared = l
                .split("NumberOfPoints=\"")
                .nth(1)
                .and_then(|r| r.split('"').next())
                .and_then(|v| v.parse().ok());
        }
        if l.starts_with("<DataArray") {
            let name = l.split("Name=\"").nth(1).and_then(|r| r.split('"').next());
            block = match name {
                None if l.contains("NumberOfComponents=\"3\"") => Some(None),
                Some(n) if names.contains(&n) => {
                    arrays.push((n.to_string(), Vec::new()));
                    Some(Some(arrays.len() - 1))
                }
                _ => None,
            };
            continue;
        }
        if l.starts_with("</DataArray") {
            block = None;
            continue;
        }
        let bad = |what: &str| format!("line {}: expected {what}", k + 1);
        match block {
            Some(None) => {
                let v: Vec<Real> = l
                    .split_whitespace()
                    .filter_map(|c| c.parse().ok())
                    .collect();
                if v.len() != 3 {
                    return Err(bad("a point `s 0 z`"));
                }
                points.push((v[0], v[2]));
            }
            Some(Some(a)) => {
                let v = l
                    .split_whitespace()
                    .next()
                    .and_then(|c| c.parse().ok())
                    .ok_or_else(|| bad("a number"))?;
                arrays[a].1.push(v);
            }
            None => {}
        }
    }
    let declared = declared.ok_or("no <Piece NumberOfPoints=…>")?;
    check(declared, points, arrays, names)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{Scenario, Scene};

    fn solver() -> Solver {
        let path = Path::new("tiny.toml");
        let text = include_str!("../../tests/scenes/tiny.toml");
        let scene = Scene::build(Scenario::parse(text, path).unwrap(), path).unwrap();
        let mut solver = scene.solver;
        for _ in 0..20 {
            solver.step(Real::INFINITY).unwrap();
        }
        solver
    }

    #[test]
    fn a_binary_snapshot_reads_back_its_positions_exactly_and_its_fields_to_float32() {
        let solver = solver();
        let bytes = vtp(&solver);
        let p = solver.particles();
        let n = p.len();
        assert!(n > 10);
        // 72 bytes a particle and a header of a few hundred bytes (module docs).
        assert!(bytes.len() < 72 * n + 2500, "{} bytes for {n}", bytes.len());
        let back = read_vtp(&bytes, &["speed", "id", "density"]).unwrap();
        assert_eq!(back.points_declared, n);
        for (i, (s, z)) in back.points.iter().enumerate() {
            assert_eq!((*s, *z), (p.x[i].x, p.x[i].y), "positions are Float64");
        }
        let array = |name: &str| &back.arrays.iter().find(|a| a.0 == name).unwrap().1;
        for i in 0..n {
            // Float32 keeps 24 bits: a relative error of at most 2⁻²⁴.
            let speed = p.u[i].norm();
            assert!((array("speed")[i] - speed).abs() <= speed * 6e-8, "{i}");
            assert!((array("density")[i] - p.rho[i]).abs() <= p.rho[i] * 6e-8);
            assert_eq!(array("id")[i], p.id[i] as Real);
        }
    }

    #[test]
    fn a_cut_snapshot_is_an_error_naming_the_array() {
        let bytes = vtp(&solver());
        let cut = &bytes[..bytes.len() / 2];
        let e = read_vtp(cut, &["speed"]).unwrap_err();
        assert!(e.contains("array `") && e.contains("ends"), "{e}");
        let e = read_vtp(&bytes, &["no_such"]).unwrap_err();
        assert_eq!(e, "no `no_such` array");
    }
}

//! From a DEM and a flow path to the profile z(s), and from a dense profile to few walls.

use geo::{Euclidean, InterpolateLine, Length, LineString, Simplify};

use super::TerrainError;
use super::grid::{Grid, SampleError};
use super::path::FlowPath;
use super::profile::Profile;
use crate::math::Real;

/// One sample of an extracted profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Chainage: horizontal distance along the path from its first (top) vertex (m).
    pub s: Real,
    /// Map x (m).
    pub x: Real,
    /// Map y (m).
    pub y: Real,
    /// DEM elevation, bilinear between cell centres (m).
    pub z: Real,
}

/// An extracted profile.
#[derive(Clone, Debug, PartialEq)]
pub struct Extracted {
    /// Samples at the chosen spacing, the last at the path's end.
    pub samples: Vec<Sample>,
    /// Whether the path was flipped so that it runs downhill.
    pub reversed: bool,
    /// Spacing used (m).
    pub spacing: Real,
    /// The path's vertices (x, y) in map coordinates, oriented downhill as the samples are.
    pub vertices: Vec<(Real, Real)>,
    /// EPSG code of the DEM's (or else the path's) reference system, when either names one.
    pub epsg: Option<u32>,
}

impl Extracted {
    /// Local inclination (degrees, positive where the ground falls downhill) at each sample,
    /// by centred differences (one-sided at the ends).
    pub fn slopes_deg(&self) -> Vec<Real> {
        let n = self.samples.len();
        (0..n)
            .map(|k| {
                let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
                let (p, q) = (&self.samples[a], &self.samples[b]);
                (p.z - q.z).atan2(q.s - p.s).to_degrees()
            })
            .collect()
    }

    /// The profile z(s) of every sample.
    pub fn profile(&self) -> Result<Profile, TerrainError> {
        let pts: Vec<(Real, Real)> = self.samples.iter().map(|p| (p.s, p.z)).collect();
        Profile::new(&pts, "extracted profile")
    }
}

/// Most samples along a path: 32 bytes each, 320 MB in all; a 10 km path every millimetre.
pub const MAX_SAMPLES: usize = 10_000_000;

/// Samples `grid` along `path` every `spacing` m (default: half a cell), bilinear between cell
/// centres. The path is oriented downhill: if its first vertex is lower than its last, it is
/// flipped (and `reversed` says so).
pub fn extract(
    grid: &Grid,
    path: &FlowPath,
    spacing: Option<Real>,
) -> Result<Extracted, TerrainError> {
    if let (Some(a), Some(b)) = (grid.epsg, path.epsg)
        && a != b
    {
        return Err(TerrainError::CrsMismatch {
            dem: grid.origin.clone(),
            dem_epsg: a,
            path: path.origin.clone(),
            path_epsg: b,
        });
    }
    let spacing = spacing.unwrap_or(0.5 * grid.cell);
    let mut line: LineString<Real> = path.vertices.clone().into();
    let length = Euclidean.length(&line);
    if length.is_nan() || length <= 0.0 {
        return Err(TerrainError::ZeroLength {
            origin: path.origin.clone(),
        });
    }
    let sample = |x: Real, y: Real, s: Real| {
        grid.bilinear(x, y).map_err(|e| TerrainError::PathOffGrid {
            path: path.origin.clone(),
            dem: grid.origin.clone(),
            s,
            x,
            y,
            reason: match e {
                SampleError::Outside => "leaves the DEM",
                SampleError::NoData => "crosses nodata cells",
            },
        })
    };
    let first = path.vertices[0];
    let last = path.vertices[path.vertices.len() - 1];
    let reversed = sample(first.0, first.1, 0.0)? < sample(last.0, last.1, length)?;
    if reversed {
        line.0.reverse();
    }
    let wanted = length / spacing;
    if !(spacing > 0.0 && wanted <= MAX_SAMPLES as Real) {
        return Err(TerrainError::TooManySamples {
            path: path.origin.clone(),
            length,
            spacing,
            samples: wanted,
            most: MAX_SAMPLES,
            fits: length / MAX_SAMPLES as Real,
        });
    }
    let n = wanted.floor() as usize;
    let mut samples = Vec::with_capacity(n + 2);
    for k in 0..=n + 1 {
        let s = if k <= n { k as Real * spacing } else { length };
        if k == n + 1 && length - n as Real * spacing < 1e-9 * length {
            break;
        }
        let p =
            Euclidean
                .point_at_distance_from_start(&line, s)
                .ok_or(TerrainError::ZeroLength {
                    origin: path.origin.clone(),
                })?;
        samples.push(Sample {
            s,
            x: p.x(),
            y: p.y(),
            z: sample(p.x(), p.y(), s)?,
        });
    }
    Ok(Extracted {
        samples,
        reversed,
        spacing,
        vertices: line.0.iter().map(|c| (c.x, c.y)).collect(),
        epsg: grid.epsg.or(path.epsg),
    })
}

/// A profile simplified for walls, with what the simplification cost.
#[derive(Clone, Debug, PartialEq)]
pub struct Simplified {
    /// The simplified profile.
    pub profile: Profile,
    /// Largest |z(s) − z_simplified(s)| over the original vertices (m).
    pub max_elevation_error: Real,
    /// Segments before simplification.
    pub segments_before: usize,
}

/// Ramer–Douglas–Peucker simplification (geo) of a profile with tolerance `tolerance` (m),
/// measured perpendicular to the simplified profile; the largest vertical error is reported.
pub fn simplify(profile: &Profile, tolerance: Real) -> Result<Simplified, TerrainError> {
    let line: LineString<Real> = profile
        .s
        .iter()
        .zip(&profile.z)
        .map(|(&s, &z)| (s, z))
        .collect::<Vec<_>>()
        .into();
    let simple = line.simplify(tolerance);
    let pts: Vec<(Real, Real)> = simple.0.iter().map(|c| (c.x, c.y)).collect();
    let out = Profile::new(&pts, "simplified profile")?;
    let max_elevation_error = profile
        .s
        .iter()
        .zip(&profile.z)
        .map(|(&s, &z)| (out.z_at(s).unwrap_or(z) - z).abs())
        .fold(0.0, Real::max);
    Ok(Simplified {
        profile: out,
        max_elevation_error,
        segments_before: profile.segments(),
    })
}

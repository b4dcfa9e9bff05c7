//! Terrain: the profile z(s) and the wall segments built from it and from the structures.
//!
//! - [`profile`]: the piecewise-linear profile of Lachamp et al. (2002), Eq. 24, from inline
//!   points or a CSV file.
//! - [`grid`], [`ascii_grid`], [`geotiff`]: DEM rasters (ESRI ASCII grid, GeoTIFF) in one
//!   grid type; `gdal` (feature `gdal`): every raster GDAL reads.
//! - [`path`]: flow paths (CSV of x,y vertices, GeoJSON LineString).
//! - [`extract`]: DEM + path → profile (bilinear between cell centres), and its simplification.
//! - [`release_area`]: the s-range where the path crosses a release polygon.
//! - [`walls`]: tagged wall segments (terrain, structures, end walls), the solid they bound, a
//!   binned index and exact distance queries.

pub mod ascii_grid;
mod columns;
pub mod extract;
#[cfg(feature = "gdal")]
pub mod gdal;
pub mod geotiff;
pub mod grid;
pub mod map;
pub mod path;
pub mod profile;
pub mod release_area;
pub mod walls;

use std::path::{Path, PathBuf};

/// Reads a DEM raster by its extension: `.asc` (ESRI ASCII grid) and `.tif` (GeoTIFF) in pure
/// Rust; with the `gdal` feature, any other raster GDAL reads.
pub fn read_dem(path: &Path) -> Result<grid::Grid, TerrainError> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .as_deref()
    {
        Some("asc") => ascii_grid::read(path),
        Some("tif") | Some("tiff") => geotiff::read(path),
        #[cfg(feature = "gdal")]
        _ => gdal::read(path),
        #[cfg(not(feature = "gdal"))]
        other => Err(TerrainError::Csv {
            origin: path.display().to_string(),
            line: 0,
            message: format!(
                "unsupported DEM format `{}`: expected an ESRI ASCII grid (.asc) or a GeoTIFF (.tif)",
                other.unwrap_or("")
            ),
        }),
    }
}

/// Everything that can be wrong with terrain input.
#[derive(Debug, thiserror::Error)]
pub enum TerrainError {
    /// A file could not be read.
    #[error("cannot read {path}: {cause}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why it could not be read.
        // Not named `source`: the message carries it, and a source would print it again in
        // `{:#}` chains.
        cause: std::io::Error,
    },
    /// A text input (CSV, JSON, ASCII grid, a command-line value) is malformed, or a file
    /// format is not supported.
    #[error("{origin}, line {line}: {message}")]
    Csv {
        /// The input named in the message: a file path or a command-line option.
        origin: String,
        /// Line number, from 1; 0 where the fault is not on one line.
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// The profile has too few points.
    #[error("{origin}: a profile needs at least 2 points, found {found}")]
    TooFewPoints {
        /// The input named in the message.
        origin: String,
        /// How many points it has.
        found: usize,
    },
    /// The chainage does not grow strictly.
    #[error(
        "{origin}, {at}: chainage s must grow strictly downhill, but s = {s} m follows s = {previous} m"
    )]
    NotMonotonic {
        /// The input named in the message.
        origin: String,
        /// Where in it: `point k`, or `line k` of a file.
        at: String,
        /// Chainage of the point before (m).
        previous: f64,
        /// Chainage of this point (m).
        s: f64,
    },
    /// A raster cannot be read.
    #[error("{origin}: {message}")]
    Raster {
        /// The file: a raster, or a shapefile.
        origin: String,
        /// What is wrong.
        message: String,
    },
    /// The path leaves the DEM or crosses nodata.
    #[error(
        "{path}: at chainage s = {s:.2} m, map coordinate ({x:.3}, {y:.3}), the path {reason} of {dem}"
    )]
    PathOffGrid {
        /// The flow path file.
        path: String,
        /// The DEM file.
        dem: String,
        /// Chainage of the sample along the path (m).
        s: f64,
        /// Map x of the sample (m).
        x: f64,
        /// Map y of the sample (m).
        y: f64,
        /// What the path does there: leaves the DEM or crosses nodata cells.
        reason: &'static str,
    },
    /// Sampling the path would take more samples than the reader takes.
    #[error(
        "{path}: sampling its {length:.6e} m every {spacing:.3e} m takes {samples:.3e} samples, more than the {most} a profile takes; a spacing of at least {fits:.3e} m fits (terrain.spacing, or --spacing of talus profile)"
    )]
    TooManySamples {
        /// The path file.
        path: String,
        /// The path's length (m).
        length: f64,
        /// The spacing asked for (m).
        spacing: f64,
        /// The samples it would take.
        samples: f64,
        /// The most a profile takes.
        most: usize,
        /// The smallest spacing that fits (m).
        fits: f64,
    },
    /// The path has no length.
    #[error("{origin}: the path has zero length")]
    ZeroLength {
        /// The flow path file.
        origin: String,
    },
    /// The DEM and the path name different coordinate systems.
    #[error("{dem} is in EPSG:{dem_epsg} but {path} is in EPSG:{path_epsg}: reproject one of them")]
    CrsMismatch {
        /// The DEM file.
        dem: String,
        /// EPSG code of the DEM's coordinate system.
        dem_epsg: u32,
        /// The flow path file.
        path: String,
        /// EPSG code of the path's coordinate system.
        path_epsg: u32,
    },
    /// A coordinate is NaN or infinite.
    #[error("{origin}, {at}: coordinate is not a finite number ({value})")]
    NotFinite {
        /// The input named in the message.
        origin: String,
        /// Where in it: `point k`, or `line k` of a file.
        at: String,
        /// The offending value.
        value: f64,
    },
}

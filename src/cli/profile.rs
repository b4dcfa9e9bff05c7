//! `talus profile`: a DEM sampled along a flow path, written as the profile z(s) in CSV and,
//! optionally, an SVG plot.

use std::path::{Path, PathBuf};

use talus::terrain::extract::Extracted;

use super::exit::CliError;

/// Arguments of `talus profile`.
#[derive(clap::Args)]
pub struct ProfileArgs {
    /// DEM raster, by its extension: ESRI ASCII grid (.asc) or GeoTIFF (.tif, .tiff); with
    /// the `gdal` feature, any other raster GDAL reads.
    ///
    /// The ESRI ASCII grid and the GeoTIFF are read in pure Rust. A GeoTIFF must hold one band
    /// of integer or float samples (striped or tiled; uncompressed, deflate or LZW),
    /// georeferenced by ModelPixelScale and ModelTiepoint or by ModelTransformation, north-up
    /// with square pixels; its nodata is read from GDAL_NODATA and its EPSG code from the
    /// GeoKey directory. Built with the `gdal` cargo feature, a file of any other extension is
    /// opened by GDAL (band 1, north-up square pixels). Elevations and map units in m.
    #[arg(long)]
    pub dem: PathBuf,
    /// Flow path, by its extension: CSV of x_m,y_m vertices (.csv), GeoJSON LineString
    /// (.geojson, .json) or ESRI shapefile polyline (.shp).
    ///
    /// The CSV has the columns `x_m,y_m` (or `x,y`), one vertex a row, `#` lines skipped. The
    /// GeoJSON is a LineString, a Feature holding one, or a FeatureCollection (its first
    /// LineString); its EPSG code is read from an old-style `crs` member (when the DEM names
    /// one too, the two must match). The shapefile gives the first part of its first
    /// polyline (Z and M polylines too, by their x and y; its .prj is not read). Map
    /// coordinates in m. A path that runs uphill is flipped so that s grows downhill.
    #[arg(long)]
    pub path: PathBuf,
    /// Sampling spacing along the path (m). Default: half a DEM cell.
    #[arg(long, value_parser = super::positive)]
    pub spacing: Option<f64>,
    /// Output CSV: columns s_m, x_m, y_m, z_m, slope_deg, each defined in a `#` line.
    #[arg(short, long, default_value = "profile.csv")]
    pub out: PathBuf,
    /// Also write an SVG plot of the profile.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// Reads the DEM and the path, samples the profile and writes it (and its plot).
pub fn profile(args: ProfileArgs) -> Result<(), CliError> {
    let ProfileArgs {
        dem,
        path,
        spacing,
        out,
        plot,
    } = args;
    let grid = talus::terrain::read_dem(&dem)?;
    let line = talus::terrain::path::read(&path)?;
    let ex = talus::terrain::extract::extract(&grid, &line, spacing)?;
    if ex.reversed {
        eprintln!(
            "note: {} runs uphill; it was flipped so that s grows downhill",
            path.display()
        );
    }
    talus::output::profile::write_csv(
        &out,
        &ex,
        &dem.display().to_string(),
        &path.display().to_string(),
    )?;
    say_written(&ex, &out);
    if let Some(p) = plot {
        let title = format!("{} along {}", dem.display(), path.display());
        talus::output::profile::write_svg(&p, &ex, &title)?;
        eprintln!("plot: {}", p.display());
    }
    Ok(())
}

/// One line on stderr: how many samples, how far apart, over what length and heights.
fn say_written(ex: &Extracted, out: &Path) {
    let last = ex.samples.last().map_or(0.0, |p| p.s);
    eprintln!(
        "{} samples every {} m over {:.1} m of path, z {:.1} m to {:.1} m: {}",
        ex.samples.len(),
        ex.spacing,
        last,
        ex.samples[0].z,
        ex.samples[ex.samples.len() - 1].z,
        out.display()
    );
}

//! Every raster GDAL reads, through the system library (cargo feature `gdal`).

use std::path::Path;

use super::TerrainError;
use super::grid::Grid;
use crate::math::Real;

/// Reads band 1 of any raster GDAL opens: north-up square pixels (the geotransform may not
/// rotate), nodata to NaN, the EPSG code of the dataset's spatial reference when it has one.
pub fn read(path: &Path) -> Result<Grid, TerrainError> {
    let origin = path.display().to_string();
    let err = |message: String| TerrainError::Raster {
        origin: origin.clone(),
        message,
    };
    if !path.exists() {
        return Err(TerrainError::Io {
            path: path.to_path_buf(),
            cause: std::io::Error::from(std::io::ErrorKind::NotFound),
        });
    }
    let ds = gdal::Dataset::open(path).map_err(|e| err(format!("GDAL cannot open it: {e}")))?;
    let t = ds
        .geo_transform()
        .map_err(|e| err(format!("no geotransform: {e}")))?;
    if t[2] != 0.0 || t[4] != 0.0 {
        return Err(err(
            "the geotransform is rotated: only north-up rasters are supported".into(),
        ));
    }
    let (sx, sy) = (t[1], -t[5]);
    if !(sx > 0.0 && sy > 0.0) || ((sx - sy) / sx).abs() > 1e-9 {
        return Err(err(format!(
            "expected square, north-up pixels, found {sx} × {sy}"
        )));
    }
    let band = ds
        .rasterband(1)
        .map_err(|e| err(format!("no band 1: {e}")))?;
    let (cols, rows) = band.size();
    if cols < 2 || rows < 2 {
        return Err(err(format!(
            "expected at least 2 × 2 pixels, found {cols} × {rows}"
        )));
    }
    let nodata = band.no_data_value();
    let buf = band
        .read_as::<f64>((0, 0), (cols, rows), (cols, rows), None)
        .map_err(|e| err(format!("cannot read band 1: {e}")))?;
    let values = buf.data();
    let z = Grid::south_first(values, cols, rows, nodata);
    let epsg = ds
        .spatial_ref()
        .ok()
        .and_then(|s| s.auth_code().ok())
        .and_then(|c| u32::try_from(c).ok());
    Ok(Grid {
        // GDAL's geotransform is corner-based whatever the file's registration.
        x0: t[0] + 0.5 * sx,
        y0: t[3] - (rows as Real - 0.5) * sy,
        cell: sx,
        cols,
        rows,
        z,
        epsg,
        origin,
    })
}

//! GeoTIFF reader, pure Rust (the `tiff` crate).

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use tiff::decoder::{Decoder, DecodingResult};
use tiff::tags::Tag;

use super::TerrainError;
use super::grid::Grid;
use crate::math::Real;

// GeoTIFF tags and keys (GeoTIFF 1.0 / OGC 19-008).
const MODEL_PIXEL_SCALE: u16 = 33550;
const MODEL_TIEPOINT: u16 = 33922;
const MODEL_TRANSFORMATION: u16 = 34264;
const GEO_KEY_DIRECTORY: u16 = 34735;
const GDAL_NODATA: u16 = 42113;
const GT_RASTER_TYPE: u16 = 1025;
const GEOGRAPHIC_TYPE: u16 = 2048;
const PROJECTED_CS_TYPE: u16 = 3072;
const RASTER_PIXEL_IS_POINT: u16 = 2;

/// Reads a single-band GeoTIFF: georeferencing from ModelPixelScale + ModelTiepoint or from
/// ModelTransformation (no rotation), PixelIsArea (the tiepoint is a pixel corner, the
/// default) or PixelIsPoint (a pixel centre), nodata from GDAL_NODATA, the EPSG code from the
/// GeoKey directory (projected, else geographic); integer or float samples, striped or tiled,
/// uncompressed, deflate or LZW.
pub fn read(path: &Path) -> Result<Grid, TerrainError> {
    let origin = path.display().to_string();
    let err = |message: String| TerrainError::Raster {
        origin: origin.clone(),
        message,
    };
    let file = File::open(path).map_err(|cause| TerrainError::Io {
        path: path.to_path_buf(),
        cause,
    })?;
    let mut dec =
        Decoder::new(BufReader::new(file)).map_err(|e| err(format!("not a readable TIFF: {e}")))?;
    let (w, h) = dec.dimensions().map_err(|e| err(e.to_string()))?;
    let (cols, rows) = (w as usize, h as usize);
    if cols < 2 || rows < 2 {
        return Err(err(format!(
            "expected at least 2 × 2 pixels, found {cols} × {rows}"
        )));
    }
    let spp = dec
        .find_tag_unsigned::<u16>(Tag::SamplesPerPixel)
        .ok()
        .flatten()
        .unwrap_or(1);
    if spp != 1 {
        return Err(err(format!(
            "expected one band (an elevation), found {spp} samples per pixel"
        )));
    }
    let (point, epsg) = geo_keys(&mut dec);
    let (x_ref, y_ref, sx, sy) = georeference(&mut dec, &err)?;
    if !(sx > 0.0 && sy > 0.0) || ((sx - sy) / sx).abs() > 1e-9 {
        return Err(err(format!(
            "expected square, north-up pixels, found {sx} × {sy}"
        )));
    }
    let nodata = dec
        .get_tag_ascii_string(Tag::Unknown(GDAL_NODATA))
        .ok()
        .and_then(|s| s.trim().trim_end_matches('\0').parse::<Real>().ok());
    let values = samples(&mut dec, &err)?;
    if values.len() != cols * rows {
        return Err(err(format!(
            "expected {} samples, decoded {}",
            cols * rows,
            values.len()
        )));
    }
    let z = Grid::south_first(&values, cols, rows, nodata);
    let half = if point { 0.0 } else { 0.5 };
    Ok(Grid {
        x0: x_ref + half * sx,
        y0: y_ref - (rows as Real - 1.0 + half) * sy,
        cell: sx,
        cols,
        rows,
        z,
        epsg,
        origin,
    })
}

type TiffDecoder = Decoder<BufReader<File>>;

/// From the GeoKey directory: whether pixels are points (PixelIsPoint) rather than areas, and
/// the EPSG code (projected, else geographic; none when absent or user-defined).
fn geo_keys(dec: &mut TiffDecoder) -> (bool, Option<u32>) {
    let keys = dec.get_tag_u16_vec(Tag::Unknown(GEO_KEY_DIRECTORY)).ok();
    let key = |id: u16| -> Option<u16> {
        let k = keys.as_ref()?;
        let n = *k.get(3)? as usize;
        (0..n).find_map(|i| {
            let e = k.get(4 + 4 * i..8 + 4 * i)?;
            (e[0] == id && e[1] == 0).then_some(e[3])
        })
    };
    let point = key(GT_RASTER_TYPE) == Some(RASTER_PIXEL_IS_POINT);
    let epsg = key(PROJECTED_CS_TYPE)
        .or(key(GEOGRAPHIC_TYPE))
        .filter(|c| *c != 0 && *c != 32767)
        .map(u32::from);
    (point, epsg)
}

/// Map coordinates of pixel corner (0, 0) (or centre with PixelIsPoint) and the pixel sizes
/// (x, y), from ModelTransformation or ModelPixelScale + ModelTiepoint.
fn georeference(
    dec: &mut TiffDecoder,
    err: &impl Fn(String) -> TerrainError,
) -> Result<(Real, Real, Real, Real), TerrainError> {
    let f64_vec = |dec: &mut TiffDecoder, tag: u16| dec.get_tag_f64_vec(Tag::Unknown(tag)).ok();
    if let Some(t) = f64_vec(dec, MODEL_TRANSFORMATION) {
        if t.len() < 16 {
            return Err(err("ModelTransformation has fewer than 16 values".into()));
        }
        if t[1] != 0.0 || t[4] != 0.0 {
            return Err(err(
                "ModelTransformation is rotated: only north-up rasters are supported".into(),
            ));
        }
        return Ok((t[3], t[7], t[0], -t[5]));
    }
    let scale = f64_vec(dec, MODEL_PIXEL_SCALE).ok_or_else(|| {
        err("no ModelPixelScale nor ModelTransformation: the raster is not georeferenced".into())
    })?;
    let tie = f64_vec(dec, MODEL_TIEPOINT)
        .ok_or_else(|| err("ModelPixelScale without ModelTiepoint".into()))?;
    if scale.len() < 2 || tie.len() < 6 {
        return Err(err("ModelPixelScale or ModelTiepoint is too short".into()));
    }
    // Tiepoint (I, J, K, X, Y, Z): raster point (I, J) is map point (X, Y).
    Ok((
        tie[3] - tie[0] * scale[0],
        tie[4] + tie[1] * scale[1],
        scale[0],
        scale[1],
    ))
}

/// The image's samples as reals, row by row from the north.
fn samples(
    dec: &mut TiffDecoder,
    err: &impl Fn(String) -> TerrainError,
) -> Result<Vec<Real>, TerrainError> {
    Ok(
        match dec
            .read_image()
            .map_err(|e| err(format!("cannot decode the image: {e}")))?
        {
            DecodingResult::U8(v) => v.into_iter().map(Real::from).collect(),
            DecodingResult::U16(v) => v.into_iter().map(Real::from).collect(),
            DecodingResult::U32(v) => v.into_iter().map(Real::from).collect(),
            DecodingResult::U64(v) => v.into_iter().map(|x| x as Real).collect(),
            DecodingResult::I8(v) => v.into_iter().map(Real::from).collect(),
            DecodingResult::I16(v) => v.into_iter().map(Real::from).collect(),
            DecodingResult::I32(v) => v.into_iter().map(Real::from).collect(),
            DecodingResult::I64(v) => v.into_iter().map(|x| x as Real).collect(),
            DecodingResult::F16(v) => v.into_iter().map(|x| Real::from(f32::from(x))).collect(),
            DecodingResult::F32(v) => v.into_iter().map(Real::from).collect(),
            DecodingResult::F64(v) => v,
        },
    )
}

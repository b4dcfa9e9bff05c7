//! GeoTIFF reader, pure Rust (the `tiff` crate).

use std::fs::File;
use std::io::{BufReader, Read, Seek, SeekFrom};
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
    let io = |cause| TerrainError::Io {
        path: path.to_path_buf(),
        cause,
    };
    let mut file = File::open(path).map_err(io)?;
    let file_len = file.metadata().map_err(io)?.len();
    check_first_ifd(&mut file, file_len, &err)?;
    file.rewind().map_err(io)?;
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
    // The far corner too: a finite origin and size can still reach past the largest double.
    let far = (x_ref + cols as Real * sx, y_ref - rows as Real * sy);
    if ![x_ref, y_ref, sx, far.0, far.1]
        .iter()
        .all(|v| v.is_finite())
    {
        return Err(err(format!(
            "expected a finite georeference, found pixels of {sx} from ({x_ref}, {y_ref}) to {far:?}"
        )));
    }
    let nodata = dec
        .get_tag_ascii_string(Tag::Unknown(GDAL_NODATA))
        .ok()
        .and_then(|s| s.trim().trim_end_matches('\0').parse::<Real>().ok());
    check_decoded_size(&mut dec, file_len, &err)?;
    let values = samples(&mut dec, &err)?;
    if values.len() != cols * rows {
        return Err(err(format!(
            "expected {} samples, decoded {}",
            cols * rows,
            values.len()
        )));
    }
    // NaN is nodata (as in every grid); an infinity is no elevation.
    if let Some(k) = values
        .iter()
        .position(|v| v.is_infinite() && Some(*v) != nodata)
    {
        return Err(err(format!(
            "pixel at row {} from the north, column {}: expected an elevation or nodata, found {}",
            k / cols + 1,
            k % cols + 1,
            values[k]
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

/// Refuses a first image directory whose entries hold more values than the file: the decoder
/// reserves room for an entry's count of values (up to 256 MiB) before it reads them. Classic
/// TIFF (12-byte entries, 4-byte values inline) and BigTIFF (20-byte entries, 8 inline); a file
/// that is neither is left to the decoder's message.
fn check_first_ifd(
    file: &mut File,
    file_len: u64,
    err: &impl Fn(String) -> TerrainError,
) -> Result<(), TerrainError> {
    let mut head = [0u8; 16];
    if file.read_exact(&mut head).is_err() {
        return Ok(());
    }
    let big_endian = match &head[..2] {
        b"MM" => true,
        b"II" => false,
        _ => return Ok(()),
    };
    let uint = |b: &[u8]| {
        let fold = |acc: u64, &c: &u8| (acc << 8) | u64::from(c);
        if big_endian {
            b.iter().fold(0, fold)
        } else {
            b.iter().rev().fold(0, fold)
        }
    };
    // (offset of the directory, bytes of its count, of an entry's count and value field)
    let (ifd, count_len, field) = match uint(&head[2..4]) {
        42 => (uint(&head[4..8]), 2usize, 4usize),
        43 => (uint(&head[8..16]), 8, 8),
        _ => return Ok(()),
    };
    let entry_len = 4 + 2 * field;
    let mut read_at = |at: u64, buf: &mut [u8]| {
        file.seek(SeekFrom::Start(at)).is_ok() && file.read_exact(buf).is_ok()
    };
    let mut count = [0u8; 8];
    if !read_at(ifd, &mut count[..count_len]) {
        return Ok(());
    }
    let entries = uint(&count[..count_len]).min(file_len / entry_len as u64) as usize;
    let mut table = vec![0u8; entries * entry_len];
    if !read_at(ifd + count_len as u64, &mut table) {
        return Ok(());
    }
    for (k, e) in table.chunks_exact(entry_len).enumerate() {
        let (tag, kind) = (uint(&e[0..2]), uint(&e[2..4]));
        let size: u64 = match kind {
            1 | 2 | 6 | 7 => 1,
            3 | 8 => 2,
            4 | 9 | 11 | 13 => 4,
            5 | 10 | 12 | 16..=18 => 8,
            _ => continue,
        };
        let values = uint(&e[4..4 + field]);
        let bytes = values.saturating_mul(size);
        let offset = uint(&e[4 + field..]);
        if bytes > field as u64 && offset.saturating_add(bytes) > file_len {
            return Err(err(format!(
                "entry {} of the image directory (tag {tag}) holds {values} values of {size} bytes at offset {offset}, past the file's {file_len} bytes",
                k + 1
            )));
        }
    }
    Ok(())
}

/// The largest ratio of decoded to stored bytes of each compression this reader decodes:
/// none 1; PackBits 64 (a 2-byte run codes 128 bytes); LZW 4096 (a 9- to 12-bit code
/// emits at most a string of the 4096-entry table, rounded up); deflate 1032 (RFC 1951: a
/// 258-byte match in under 2 bits, zlib's stated limit). Other codes are refused by the
/// decoder.
fn largest_ratio(compression: u16) -> Option<u64> {
    match compression {
        1 => Some(1),
        32773 => Some(64),
        5 => Some(4096),
        8 | 32946 => Some(1032),
        _ => None,
    }
}

/// Refuses, before the decoder allocates the image, a header whose pixels need more bytes than
/// its strips or tiles (within the file's `file_len` bytes) can decode to: the decoder sizes its
/// buffer from the header's dimensions alone.
fn check_decoded_size(
    dec: &mut TiffDecoder,
    file_len: u64,
    err: &impl Fn(String) -> TerrainError,
) -> Result<(), TerrainError> {
    let need = dec
        .image_buffer_layout()
        .map_err(|e| err(format!("cannot decode the image: {e}")))?
        .len as u64;
    let counts = dec
        .get_tag_u64_vec(Tag::StripByteCounts)
        .or_else(|_| dec.get_tag_u64_vec(Tag::TileByteCounts))
        .map_err(|e| err(format!("no strip or tile byte counts: {e}")))?;
    let stored = counts
        .iter()
        .fold(0u64, |a, &c| a.saturating_add(c))
        .min(file_len);
    let compression = dec
        .find_tag_unsigned::<u16>(Tag::Compression)
        .ok()
        .flatten()
        .unwrap_or(1);
    // An unknown compression is the decoder's to refuse, with its own message.
    let Some(ratio) = largest_ratio(compression) else {
        return Ok(());
    };
    if need > stored.saturating_mul(ratio) {
        let (w, h) = dec.dimensions().unwrap_or((0, 0));
        return Err(err(format!(
            "the header's {w} × {h} pixels need {need} bytes, but its strips or tiles hold {stored} bytes, which compression {compression} decodes to at most {ratio} times over"
        )));
    }
    Ok(())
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

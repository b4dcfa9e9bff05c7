//! ESRI ASCII grid (`.asc`) reader.

use std::path::Path;

use super::TerrainError;
use super::grid::Grid;
use crate::math::Real;

/// Reads an ESRI ASCII grid: a header of `key value` lines (`ncols`, `nrows`, `xllcorner` or
/// `xllcenter`, `yllcorner` or `yllcenter`, `cellsize`, optional `nodata_value`; keys in any
/// case), then `nrows` rows of `ncols` values from the north. Corner registration is shifted by
/// half a cell to cell centres; nodata becomes NaN (`-9999` and `-9999.0` alike, compared as
/// numbers). A `.prj` beside the file is not read (its CRS, if any, stays unknown).
pub fn read(path: &Path) -> Result<Grid, TerrainError> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|cause| TerrainError::Io {
        path: path.to_path_buf(),
        cause,
    })?;
    parse(&text, &origin)
}

/// The header of an ESRI ASCII grid, each origin with true when corner-registered.
struct Header {
    ncols: usize,
    nrows: usize,
    cell: Real,
    nodata: Option<Real>,
    x: (Real, bool),
    y: (Real, bool),
}

/// Parses ESRI ASCII grid text; `origin` names it in messages.
pub fn parse(text: &str, origin: &str) -> Result<Grid, TerrainError> {
    let err = |line: usize, message: String| TerrainError::Csv {
        origin: origin.into(),
        line: line as u64,
        message,
    };
    let mut lines = text.lines().enumerate().peekable();
    let h = parse_header(&mut lines, &err)?;
    let (ncols, nrows) = (h.ncols, h.nrows);
    // A header with absurd sizes must not allocate before the body proves it: each value takes
    // at least two bytes (a digit and a separator), so the text bounds how many there can be.
    let room = text.len() / 2 + 1;
    if ncols
        .checked_mul(nrows)
        .is_none_or(|n| n > 400_000_000 || n > room)
    {
        return Err(err(
            1,
            format!(
                "the header's ncols × nrows = {ncols} × {nrows} cells do not fit: the file holds at most {room} values and this reader takes at most 4e8"
            ),
        ));
    }
    let mut z = vec![Real::NAN; ncols * nrows];
    let mut count = 0usize;
    let mut last_line = 0;
    for (k, line) in lines {
        let mut tokens = line.split_whitespace().peekable();
        while let Some(tok) = tokens.next() {
            let v: Real = tok
                .parse()
                .map_err(|_| err(k + 1, format!("expected a number, found `{tok}`")))?;
            if count >= ncols * nrows {
                return Err(err(
                    k + 1,
                    format!("more than nrows × ncols = {} values", ncols * nrows),
                ));
            }
            // Rows come from the north; the grid stores them from the south.
            let (row_from_north, col) = (count / ncols, count % ncols);
            // NaN is nodata (as in every grid); an infinity is no elevation.
            if v.is_infinite() && Some(v) != h.nodata {
                return Err(err(
                    k + 1,
                    format!(
                        "row {} from the north, column {}: expected an elevation or nodata, found `{tok}`",
                        row_from_north + 1,
                        col + 1
                    ),
                ));
            }
            let row = nrows - 1 - row_from_north;
            z[row * ncols + col] = if Some(v) == h.nodata { Real::NAN } else { v };
            count += 1;
            // A row ends at the end of a line (a writer may wrap a row over several lines, but
            // never starts the next row on the same line): a row boundary inside a line means
            // the header's ncols is not the file's.
            if count.is_multiple_of(ncols) && tokens.peek().is_some() {
                return Err(err(
                    k + 1,
                    format!(
                        "row {} ends inside this line: the header's ncols = {ncols} does not match the rows of the file",
                        count / ncols
                    ),
                ));
            }
        }
        last_line = k + 1;
    }
    if count != ncols * nrows {
        return Err(err(
            last_line,
            format!(
                "truncated: expected nrows × ncols = {nrows} × {ncols} = {} values, found {count} (row {} of {nrows} is incomplete)",
                ncols * nrows,
                count / ncols + 1
            ),
        ));
    }
    let half = 0.5 * h.cell;
    let ((xv, xcorner), (yv, ycorner)) = (h.x, h.y);
    Ok(Grid {
        x0: if xcorner { xv + half } else { xv },
        y0: if ycorner { yv + half } else { yv },
        cell: h.cell,
        cols: ncols,
        rows: nrows,
        z,
        epsg: None,
        origin: origin.into(),
    })
}

/// Reads the `key value` lines up to the first line that starts with a number.
fn parse_header<'a>(
    lines: &mut std::iter::Peekable<impl Iterator<Item = (usize, &'a str)>>,
    err: &impl Fn(usize, String) -> TerrainError,
) -> Result<Header, TerrainError> {
    let (mut ncols, mut nrows, mut cell, mut nodata) = (None, None, None, None);
    let (mut x, mut y) = (None, None);
    while let Some(&(k, line)) = lines.peek() {
        let mut it = line.split_whitespace();
        let Some(key) = it.next() else {
            lines.next();
            continue;
        };
        if !key.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
            break;
        }
        let value = it
            .next()
            .ok_or_else(|| err(k + 1, format!("header key `{key}` has no value")))?;
        let num = || {
            value.parse::<Real>().map_err(|_| {
                err(
                    k + 1,
                    format!("header `{key}`: expected a number, found `{value}`"),
                )
            })
        };
        // A size is a whole number of cells; a coordinate and the cell size are finite.
        let cells = || {
            let v = num()?;
            if v.fract() == 0.0 && (0.0..1e15).contains(&v) {
                Ok(v as usize)
            } else {
                Err(err(
                    k + 1,
                    format!("header `{key}`: expected a whole number of cells, found `{value}`"),
                ))
            }
        };
        let finite = || {
            let v = num()?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(err(
                    k + 1,
                    format!("header `{key}`: expected a finite number, found `{value}`"),
                ))
            }
        };
        match key.to_ascii_lowercase().as_str() {
            "ncols" => ncols = Some(cells()?),
            "nrows" => nrows = Some(cells()?),
            "xllcorner" => x = Some((finite()?, true)),
            "xllcenter" => x = Some((finite()?, false)),
            "yllcorner" => y = Some((finite()?, true)),
            "yllcenter" => y = Some((finite()?, false)),
            "cellsize" => cell = Some(finite()?),
            "nodata_value" => nodata = Some(num()?),
            other => return Err(err(k + 1, format!("unknown header key `{other}`"))),
        }
        lines.next();
    }
    let missing = |what: &str| err(1, format!("the header has no `{what}`"));
    let ncols = ncols.ok_or_else(|| missing("ncols"))?;
    let nrows = nrows.ok_or_else(|| missing("nrows"))?;
    let cell = cell.ok_or_else(|| missing("cellsize"))?;
    let x = x.ok_or_else(|| missing("xllcorner or xllcenter"))?;
    let y = y.ok_or_else(|| missing("yllcorner or yllcenter"))?;
    if ncols < 2 || nrows < 2 || cell <= 0.0 {
        return Err(err(
            1,
            format!(
                "expected at least 2 × 2 cells of positive size, found {ncols} × {nrows} cells of {cell}"
            ),
        ));
    }
    // The far corner too: an origin near the largest double plus the grid's extent overflows.
    let far = [(x.0, ncols), (y.0, nrows)].map(|(v, n)| v + (n as Real + 1.0) * cell);
    if !far.iter().all(|v| v.is_finite()) {
        return Err(err(
            1,
            format!(
                "the grid from ({:?}, {:?}) over {ncols} × {nrows} cells of {cell:?} reaches beyond the largest coordinate",
                x.0, y.0
            ),
        ));
    }
    Ok(Header {
        ncols,
        nrows,
        cell,
        nodata,
        x,
        y,
    })
}

//! An inflow hydrograph: the depth and speed of the flow entering at a cross-section over time,
//! from a CSV (a hydrograph from RAMMS, AvaFrame or r.avaflow at a cross-section, or a
//! depth-averaged run's `hydrographs.csv`).
//!
//! Columns `t_s`, `depth_m` and `speed_m_s` (other columns ignored; `#` lines are comments); a
//! `station` column, when the file has one, is filtered to the station asked for. Depth and
//! speed are linear between the rows, and zero before the first and after the last.

use std::path::{Path, PathBuf};

use crate::math::Real;
pub use crate::sph::inflow::Hydrograph;

/// Reads hydrograph files.
pub struct HydrographReader;

/// Most rows read from a hydrograph: a row a millisecond over three hours.
pub const MAX_ROWS: usize = 10_000_000;

/// Why a hydrograph could not be read.
#[derive(Debug, thiserror::Error)]
pub enum HydrographError {
    /// The file could not be read.
    #[error("cannot read the inflow hydrograph {path}: {cause}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        cause: std::io::Error,
    },
    /// The file does not hold a hydrograph.
    #[error("inflow hydrograph {path}, line {line}: {message}")]
    Malformed {
        /// The file.
        path: PathBuf,
        /// The line (from 1; 0 for the file as a whole).
        line: usize,
        /// What is wrong and what was expected.
        message: String,
    },
}

impl HydrographReader {
    /// Reads `path`, keeping the rows of `station` when given (the file must then have a
    /// `station` column).
    pub fn read(path: &Path, station: Option<&str>) -> Result<Hydrograph, HydrographError> {
        let text = std::fs::read_to_string(path).map_err(|cause| HydrographError::Io {
            path: path.to_path_buf(),
            cause,
        })?;
        Self::parse(&text, station, path)
    }

    /// Parses hydrograph text; `path` names it in messages.
    pub fn parse(
        text: &str,
        station: Option<&str>,
        path: &Path,
    ) -> Result<Hydrograph, HydrographError> {
        let bad = |line: usize, message: String| HydrographError::Malformed {
            path: path.to_path_buf(),
            line,
            message,
        };
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(k, l)| (k + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let Some((head_line, head)) = lines.next() else {
            return Err(bad(
                0,
                "no header: expected columns t_s, depth_m, speed_m_s".into(),
            ));
        };
        let names: Vec<&str> = head.split(',').map(str::trim).collect();
        let column = |name: &str| {
            names.iter().position(|n| *n == name).ok_or_else(|| {
                bad(
                    head_line,
                    format!(
                        "no `{name}` column; expected t_s, depth_m, speed_m_s, found {names:?}"
                    ),
                )
            })
        };
        let (kt, kh, ku) = (column("t_s")?, column("depth_m")?, column("speed_m_s")?);
        let ks = match station {
            Some(_) => Some(column("station")?),
            None => None,
        };
        let mut h = Hydrograph {
            t: Vec::new(),
            depth: Vec::new(),
            speed: Vec::new(),
        };
        for (line, row) in lines {
            let cells: Vec<&str> = row.split(',').map(str::trim).collect();
            if cells.len() != names.len() {
                return Err(bad(
                    line,
                    format!("{} cells, the header has {}", cells.len(), names.len()),
                ));
            }
            if let (Some(k), Some(want)) = (ks, station)
                && cells[k] != want
            {
                continue;
            }
            if h.t.len() == MAX_ROWS {
                return Err(bad(line, format!("more than {MAX_ROWS} rows")));
            }
            let number = |k: usize, what: &str| -> Result<Real, HydrographError> {
                cells[k]
                    .parse::<Real>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        bad(
                            line,
                            format!("{what} `{}` is not a finite number", cells[k]),
                        )
                    })
            };
            let (t, depth, speed) = (
                number(kt, "t_s")?,
                number(kh, "depth_m")?,
                number(ku, "speed_m_s")?,
            );
            if let Some(&last) = h.t.last()
                && t <= last
            {
                return Err(bad(
                    line,
                    format!("t_s = {t} s does not follow {last} s: times must increase"),
                ));
            }
            if depth < 0.0 {
                return Err(bad(line, format!("depth_m = {depth}: expected ≥ 0 m")));
            }
            if speed < 0.0 {
                return Err(bad(
                    line,
                    format!("speed_m_s = {speed}: expected ≥ 0 m/s (an inflow runs downhill)"),
                ));
            }
            h.t.push(t);
            h.depth.push(depth);
            h.speed.push(speed);
        }
        if h.t.len() < 2 {
            let which = station.map_or(String::new(), |s| format!(" of station `{s}`"));
            return Err(bad(
                0,
                format!("{} rows{which}: a hydrograph needs at least two", h.t.len()),
            ));
        }
        Ok(h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str =
        "# a test\nstation,t_s,depth_m,speed_m_s\na,0,0,0\nb,0,1,1\na,1,1,2\nb,1,1,1\na,3,0,0\n";

    #[test]
    fn it_reads_one_station_and_interpolates_between_rows() {
        let h = HydrographReader::parse(TEXT, Some("a"), Path::new("h.csv")).unwrap();
        assert_eq!(h.t, vec![0.0, 1.0, 3.0]);
        assert_eq!(h.at(0.5), (0.5, 1.0));
        assert_eq!(h.at(2.0), (0.5, 1.0));
        assert_eq!(h.at(4.0), (0.0, 0.0));
        // Trapezoids of h u = 0, 2, 0 at t = 0, 1, 3: 1 + 2 = 3 m³/m.
        assert!((h.volume(10.0) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn a_bad_row_is_named_by_its_line() {
        let bad = TEXT.replace("a,1,1,2", "a,1,-1,2");
        let e = HydrographReader::parse(&bad, Some("a"), Path::new("h.csv")).unwrap_err();
        assert!(e.to_string().contains("line 5"), "{e}");
        let back = TEXT.replace("a,3,0,0", "a,0.5,0,0");
        let e = HydrographReader::parse(&back, Some("a"), Path::new("h.csv")).unwrap_err();
        assert!(e.to_string().contains("times must increase"), "{e}");
        let e = HydrographReader::parse(TEXT, Some("c"), Path::new("h.csv")).unwrap_err();
        assert!(e.to_string().contains("station `c`"), "{e}");
    }
}

//! Output files, one module per file. Each file states what its columns or fields mean, and
//! each module holds those definitions.
//!
//! - [`timeseries`] writes `timeseries.csv`.
//! - [`structures`] writes `structures.csv`.
//! - [`face_pressure`] writes `face_pressure.csv`.
//! - [`probes`] writes `probes.csv`.
//! - [`dead_zones`] writes `dead_zones.csv`.
//! - [`crest`](mod@crest) writes `crest.csv`.
//! - [`velocity_profiles`] writes `velocity_profiles.csv`.
//! - [`depth_averaged`](mod@depth_averaged) writes a depth-averaged run's `timeseries.csv`,
//!   `hydrographs.csv`, `snapshots/column_NNNNN.csv` and `summary.json`.
//! - [`summary`] writes `summary.json` and reads it back.
//! - [`vtk`] writes particle snapshots `snapshots/particles_NNNNN.vtp` and the `particles.pvd`
//!   collection that ParaView opens.
//! - [`envelopes`] writes `envelopes.csv`.
//! - [`along_path`] writes `along_path.geojson`, the run on the map.
//! - [`profile`] writes `talus profile`'s CSV and SVG.
//! - [`table`] writes a CSV table row by row, as the four tables above it use.
//! - [`report`] draws the plots (SVG and PNG) and writes `report.html` from a run directory.
//! - [`resolved`] writes `scenario.resolved.toml`, the scenario with every default filled in.
//! - [`atomic`] writes a file whole or not at all (a temporary beside it, renamed when
//!   complete): every file above that is written in one go goes through it; the tables that
//!   grow with the run are written row by row instead (`FlushedFile`).

pub mod along_path;
pub mod atomic;
pub mod crest;
pub mod dead_zones;
pub mod depth_averaged;
pub mod envelopes;
pub mod face_pressure;
pub mod plot;
pub mod probes;
pub mod profile;
pub mod report;
pub mod resolved;
pub mod structures;
pub mod summary;
pub mod table;
pub mod timeseries;
pub mod velocity_profiles;
pub mod vtk;

use std::path::PathBuf;

/// A file could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {path}: {cause}")]
pub struct OutputError {
    /// The file.
    pub path: PathBuf,
    /// What went wrong (not named `source`: the message carries it, and a source would print
    /// it again in `{:#}` chains).
    pub cause: std::io::Error,
}

/// The tables a run grows row by row, by file name in the run directory; a checkpoint holds
/// the length of each that the run writes.
pub const TABLES: &[&str] = &[
    timeseries::FILE,
    structures::FILE,
    face_pressure::FILE,
    probes::FILE,
    dead_zones::FILE,
    crest::FILE,
    velocity_profiles::FILE,
];

/// The length in bytes of each growing table of a run at some instant, by file name.
pub type TableLengths = std::collections::BTreeMap<String, u64>;

/// Where the growing tables of a run go: its directory and, for a run continued from a
/// checkpoint, the length each table had then (rows written after it are cut off and written
/// again).
#[derive(Clone, Copy, Debug)]
pub struct Tables<'a> {
    /// The run directory.
    pub dir: &'a std::path::Path,
    /// The tables' lengths at the checkpoint; `None` for a new run.
    pub continued: Option<&'a TableLengths>,
}

impl<'a> Tables<'a> {
    /// New tables in `dir`.
    pub fn new(dir: &'a std::path::Path) -> Self {
        Self {
            dir,
            continued: None,
        }
    }
}

/// A file written line by line and flushed after each write, so that a run that stops keeps
/// every row it wrote. It grows under its own name, as the run goes, and is not written
/// through [`atomic`]: a run killed outright keeps the rows written until then, at most the
/// last of them cut short.
pub(crate) struct FlushedFile {
    path: PathBuf,
    out: std::io::BufWriter<std::fs::File>,
}

impl FlushedFile {
    /// The table `name` in `tables.dir`, starting with `head`: a new file holding `head`, or
    /// for a continued run the file as long as it was at the checkpoint, after checking that it
    /// starts with `head` (a table of another scenario or another build is refused).
    pub(crate) fn open(tables: &Tables, name: &str, head: &str) -> Result<Self, OutputError> {
        let path = tables.dir.join(name);
        let Some(lengths) = tables.continued else {
            let file = std::fs::File::create(&path).map_err(OutputError::at(&path))?;
            let mut out = Self {
                path,
                out: std::io::BufWriter::new(file),
            };
            out.write(head)?;
            return Ok(out);
        };
        let refuse = |what: String| OutputError {
            path: path.clone(),
            cause: std::io::Error::new(std::io::ErrorKind::InvalidData, what),
        };
        let Some(&length) = lengths.get(name) else {
            return Err(refuse(
                "the checkpoint holds no length for this table".into(),
            ));
        };
        let file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .open(&path)
            .map_err(OutputError::at(&path))?;
        let held = file.metadata().map_err(OutputError::at(&path))?.len();
        if held < length {
            return Err(refuse(format!(
                "it holds {held} bytes and held {length} at the checkpoint: it was cut short"
            )));
        }
        let mut start = vec![0u8; head.len()];
        use std::io::{Read, Seek};
        let mut reader = &file;
        if length < head.len() as u64
            || reader.read_exact(&mut start).is_err()
            || start != head.as_bytes()
        {
            return Err(refuse(
                "its header is not the one this scenario and this build write".into(),
            ));
        }
        file.set_len(length).map_err(OutputError::at(&path))?;
        (&file)
            .seek(std::io::SeekFrom::End(0))
            .map_err(OutputError::at(&path))?;
        Ok(Self {
            path,
            out: std::io::BufWriter::new(file),
        })
    }

    pub(crate) fn write(&mut self, s: &str) -> Result<(), OutputError> {
        use std::io::Write;
        self.out
            .write_all(s.as_bytes())
            .and_then(|_| self.out.flush())
            .map_err(OutputError::at(&self.path))
    }
}

impl OutputError {
    pub(crate) fn at(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> Self + '_ {
        move |cause| Self {
            path: path.to_path_buf(),
            cause,
        }
    }
}

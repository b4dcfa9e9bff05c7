//! Output files, one module per file. Each file states what its columns or fields mean, and
//! each module holds those definitions.
//!
//! - [`timeseries`] writes `timeseries.csv`.
//! - [`structures`] writes `structures.csv`.
//! - [`face_pressure`] writes `face_pressure.csv`.
//! - [`probes`] writes `probes.csv`.
//! - [`dead_zones`] writes `dead_zones.csv`.
//! - [`velocity_profiles`] writes `velocity_profiles.csv`.
//! - [`summary`] writes `summary.json` and reads it back.
//! - [`vtk`] writes particle snapshots `snapshots/particles_NNNNN.vtp` and the `particles.pvd`
//!   collection that ParaView opens.
//! - [`envelopes`] writes `envelopes.csv`.
//! - [`profile`] writes `talus profile`'s CSV and SVG.
//! - [`table`] writes a CSV table row by row, as the four tables above it use.
//! - [`report`] draws the plots (SVG and PNG) and writes `report.html` from a run directory.
//! - [`resolved`] writes `scenario.resolved.toml`, the scenario with every default filled in.
//! - [`atomic`] writes a file whole or not at all (a temporary beside it, renamed when
//!   complete): every file above that is written in one go goes through it; the tables that
//!   grow with the run are written row by row instead (`FlushedFile`).

pub mod atomic;
pub mod dead_zones;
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

/// A file written line by line and flushed after each write, so that a run that stops keeps
/// every row it wrote. It grows under its own name, as the run goes, and is not written
/// through [`atomic`]: a run killed outright keeps the rows written until then, at most the
/// last of them cut short.
pub(crate) struct FlushedFile {
    path: PathBuf,
    out: std::io::BufWriter<std::fs::File>,
}

impl FlushedFile {
    pub(crate) fn create(path: &std::path::Path) -> Result<Self, OutputError> {
        let file = std::fs::File::create(path).map_err(OutputError::at(path))?;
        Ok(Self {
            path: path.to_path_buf(),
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

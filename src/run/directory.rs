//! The run directory: created at the start with `scenario.resolved.toml`; particle snapshots as
//! the run goes; `envelopes.csv` and `summary.json` at the end. The measurement tables are
//! written by [`super::observers`], into the same directory.

use std::path::{Path, PathBuf};

use crate::measure::envelope::Envelopes;
use crate::output::summary::Summary;
use crate::output::vtk::SnapshotWriter;
use crate::output::{OutputError, envelopes, resolved};
use crate::scenario::Scenario;
use crate::sph::Solver;

/// A run directory being written.
pub(super) struct RunDirectory {
    path: PathBuf,
    snapshots: Option<SnapshotWriter>,
    /// A snapshot every this many output times (`output.snapshot_every`; 0: none).
    snapshot_every: u32,
    /// Whether the state at the last output time has no snapshot yet.
    snapshot_pending: bool,
    /// SHA-256 of `scenario.resolved.toml` as written (hex).
    scenario_sha256: String,
}

impl RunDirectory {
    /// Creates the directory (when missing) and writes the resolved scenario.
    pub fn create(path: &Path, scenario: &Scenario, source: &Path) -> Result<Self, OutputError> {
        std::fs::create_dir_all(path).map_err(OutputError::at(path))?;
        let scenario_sha256 =
            resolved::write(&path.join("scenario.resolved.toml"), scenario, source)?;
        let snapshot_every = scenario.output.snapshot_every;
        let snapshots = if snapshot_every > 0 {
            Some(SnapshotWriter::new(path)?)
        } else {
            None
        };
        Ok(Self {
            path: path.to_path_buf(),
            snapshots,
            snapshot_every,
            snapshot_pending: false,
            scenario_sha256,
        })
    }

    /// SHA-256 of the resolved scenario it holds (hex).
    pub fn scenario_sha256(&self) -> &str {
        &self.scenario_sha256
    }

    /// Where it is.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The snapshot of the start.
    pub fn snapshot_start(&mut self, solver: &Solver) -> Result<(), OutputError> {
        if let Some(s) = self.snapshots.as_mut() {
            s.write(solver)?;
        }
        Ok(())
    }

    /// After output time number `rows`: a snapshot every `snapshot_every` output times, and
    /// of the state a guard stopped at.
    pub fn snapshot_output(
        &mut self,
        solver: &Solver,
        rows: u64,
        failed: bool,
    ) -> Result<(), OutputError> {
        self.snapshot_pending = true;
        if let Some(s) = self.snapshots.as_mut()
            && (failed || rows.is_multiple_of(self.snapshot_every as u64))
        {
            s.write(solver)?;
            self.snapshot_pending = false;
        }
        Ok(())
    }

    /// At the end: the last state is always kept.
    pub fn snapshot_last(&mut self, solver: &Solver) -> Result<(), OutputError> {
        if let Some(s) = self.snapshots.as_mut()
            && self.snapshot_pending
        {
            s.write(solver)?;
        }
        Ok(())
    }

    /// At the end: `envelopes.csv`, then `summary.json`.
    pub fn write_end(&self, envelopes: &Envelopes, summary: &Summary) -> Result<(), OutputError> {
        envelopes::write(&self.path.join("envelopes.csv"), envelopes)?;
        summary.write(&self.path.join("summary.json"))
    }
}

//! `checkpoint.bin`: everything a run needs to go on from where it was, written whole or not at
//! all ([`crate::output::atomic`]) at the output times `RunOptions::checkpoint_every` asks
//! for, and when the run is asked to stop. `talus resume` reads it, builds the scene again from
//! the scenario file with the keys the run set on the command line, checks that the scenario
//! resolves to the same text as the run's (its inputs' SHA-256 included), cuts the
//! tables back to their length at the checkpoint and steps on: the run ends bitwise as it would
//! have without the stop (the wall time and what depends on it aside).
//!
//! The file: the line `talus checkpoint`, a format number (u32, little-endian), the state as
//! postcard (every real as its exact bits), and the SHA-256 of that state, so that a file cut
//! short or damaged is refused rather than read.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::Tally;
use super::observers::ObserversState;
use crate::math::Real;
use crate::output::{OutputError, TableLengths};
use crate::scenario::Override;
use crate::sph::solver::SolverState;

/// The file's name in the run directory.
pub const FILE: &str = "checkpoint.bin";

/// The first bytes of the file.
const MAGIC: &[u8] = b"talus checkpoint\n";

/// The layout of what follows; a file of another is refused.
const FORMAT: u32 = 5;

/// Why a checkpoint cannot be read or used.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// There is none.
    #[error(
        "{path} does not exist: the run wrote no checkpoint (run it with --checkpoint-every, or stop it with Ctrl-C, to leave one)"
    )]
    Missing {
        /// Where it was looked for.
        path: PathBuf,
    },
    /// It could not be read.
    #[error("cannot read {path}: {cause}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        cause: std::io::Error,
    },
    /// It is not a checkpoint this build reads, or it is damaged.
    #[error("{path} is not a checkpoint this build of talus reads: {why}")]
    Unreadable {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        why: String,
    },
    /// The scenario does not resolve to the text the run started from.
    #[error(
        "the scenario {source_file} no longer resolves to the scenario the run in {dir} started from (its SHA-256 was {was}, it is {now}): a run continues only with the scenario it started with"
    )]
    ScenarioChanged {
        /// The scenario file.
        source_file: PathBuf,
        /// The run directory.
        dir: PathBuf,
        /// SHA-256 of the run's resolved scenario.
        was: String,
        /// SHA-256 of the scenario resolved now.
        now: String,
    },
    /// The solver of the rebuilt scene does not take the state.
    #[error("the checkpoint in {dir} does not fit the scene built from its scenario: {why}")]
    Misfit {
        /// The run directory.
        dir: PathBuf,
        /// What does not fit.
        why: String,
    },
}

/// Where a checkpoint is within its output interval.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub(super) enum Place {
    /// At an output time, its rows written.
    OutputTime,
    /// Within an interval (the run was asked to stop): the run goes on to the interval's end
    /// before its next rows.
    WithinInterval,
}

/// The state of a run at a checkpoint.
#[derive(Debug, Serialize, Deserialize)]
pub(super) struct Checkpoint {
    /// The version of talus that wrote it.
    pub talus_version: String,
    /// The scenario file as the run named it (the resolved scenario's first line names it so).
    pub source: PathBuf,
    /// The scenario file as an absolute path, to read it from anywhere.
    pub source_absolute: PathBuf,
    /// The keys the run set on the command line (`--set`), in order, to set them again.
    pub overrides: Vec<Override>,
    /// SHA-256 of the run's `scenario.resolved.toml` (hex).
    pub scenario_sha256: String,
    /// Simulated time between checkpoints (s), as the run was asked.
    pub every: Option<Real>,
    /// Where it is within its interval.
    pub place: Place,
    /// The run loop's counts.
    pub tally: Tally,
    /// The solver.
    pub solver: SolverState,
    /// What was measured so far.
    pub observers: ObserversState,
    /// The snapshots written so far (time (s), file), and whether the last output time has none.
    pub snapshots: (Vec<(Real, String)>, bool),
    /// The length of each growing table.
    pub tables: TableLengths,
}

impl Checkpoint {
    /// Writes it into the run directory `dir`, whole or not at all.
    pub fn write(&self, dir: &Path) -> Result<(), OutputError> {
        let path = dir.join(FILE);
        let state = postcard::to_allocvec(self)
            .map_err(|e| std::io::Error::other(e.to_string()))
            .map_err(OutputError::at(&path))?;
        let mut bytes = Vec::with_capacity(MAGIC.len() + 4 + state.len() + 32);
        bytes.extend_from_slice(MAGIC);
        bytes.extend_from_slice(&FORMAT.to_le_bytes());
        bytes.extend_from_slice(&state);
        bytes.extend_from_slice(&sha256(&state));
        crate::output::atomic::write(&path, bytes)
    }

    /// Reads the checkpoint of the run directory `dir`.
    pub fn read(dir: &Path) -> Result<Self, CheckpointError> {
        let path = dir.join(FILE);
        let bytes = match std::fs::read(&path) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Err(CheckpointError::Missing { path });
            }
            Err(cause) => return Err(CheckpointError::Read { path, cause }),
        };
        let unreadable = |why: String| CheckpointError::Unreadable {
            path: path.clone(),
            why,
        };
        let Some(rest) = bytes.strip_prefix(MAGIC) else {
            return Err(unreadable(
                "it does not start with `talus checkpoint`".into(),
            ));
        };
        if rest.len() < 4 + 32 {
            return Err(unreadable(format!(
                "it is {} bytes long, cut short",
                bytes.len()
            )));
        }
        let (format, rest) = rest.split_at(4);
        let format = u32::from_le_bytes([format[0], format[1], format[2], format[3]]);
        if format != FORMAT {
            return Err(unreadable(format!(
                "its format is {format}, this build reads {FORMAT}"
            )));
        }
        let (state, digest) = rest.split_at(rest.len() - 32);
        if sha256(state) != digest {
            return Err(unreadable(
                "its checksum does not match its contents: it is damaged or cut short".into(),
            ));
        }
        let checkpoint: Self =
            postcard::from_bytes(state).map_err(|e| unreadable(format!("{e}")))?;
        let version = env!("CARGO_PKG_VERSION");
        if checkpoint.talus_version != version {
            return Err(unreadable(format!(
                "it was written by talus {}, this is {version}: a run continues only with the build that started it",
                checkpoint.talus_version
            )));
        }
        Ok(checkpoint)
    }
}

/// SHA-256 of `bytes`.
fn sha256(bytes: &[u8]) -> [u8; 32] {
    use sha2::Digest as _;
    sha2::Sha256::digest(bytes).into()
}

/// The simulated times at which a run writes a checkpoint: every `every` seconds, at the first
/// output time at or after each multiple.
#[derive(Clone, Copy, Debug)]
pub(super) struct Schedule {
    every: Option<Real>,
    next: Real,
}

impl Schedule {
    /// A checkpoint every `every` s (none for `None`), the first after `time` (s).
    pub fn new(every: Option<Real>, time: Real) -> Self {
        let mut s = Self {
            every,
            next: Real::INFINITY,
        };
        s.set_after(time);
        s
    }

    fn set_after(&mut self, time: Real) {
        if let Some(every) = self.every {
            self.next = ((time / every + 1e-9).floor() + 1.0) * every;
        }
    }

    /// Whether a checkpoint is due at `time` (s); if so the next is set.
    pub fn due(&mut self, time: Real) -> bool {
        let due = time >= self.next - 1e-9 * self.next.abs().max(1.0);
        if due {
            self.set_after(time);
        }
        due
    }

    /// The period (s).
    pub fn every(&self) -> Option<Real> {
        self.every
    }
}

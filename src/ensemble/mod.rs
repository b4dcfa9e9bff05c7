//! Many runs of one scenario: the unknowns varied (`talus ensemble`), every member run in its
//! own directory (locally, several at a time, or one per task of a Slurm array job), and the
//! reduce to distributions and exceedance probabilities with their sampling uncertainty.
//!
//! - [`spec`]: the ensemble file (the keys varied: lists, ranges, uniform, normal and lognormal
//!   distributions; a full grid or a seeded Latin hypercube) and its plan, the members.
//! - [`sample`]: the seeded generator, the strata and the quantile functions.
//! - [`member`]: one member run into `members/NNNN/`, any model, and its `member.json`; the
//!   local runner, which skips members already finished (so a stopped ensemble resumes).
//! - [`reduce`](mod@reduce): the members' results to `results.csv`, the empirical CDFs, the exceedance
//!   probabilities along the path and of the design load, with Wilson intervals, as CSV,
//!   GeoJSON, plots and `ensemble.md`.
//! - [`slurm`]: the array job that runs the members on a cluster.
//!
//! The layout of an ensemble directory: `plan.json` (the members, with the scenario and the
//! ensemble file's SHA-256), `members.csv` (the same as a table), `members/NNNN/` (each
//! member's run directory and its `member.json`), and the reduce's files beside them.

use std::path::PathBuf;

pub mod member;
pub mod reduce;
pub mod sample;
pub mod slurm;
pub mod spec;

pub use member::{MemberRecord, run_member, run_members};
pub use reduce::{Reduced, reduce};
pub use spec::{EnsembleFile, Plan};

/// Why an ensemble could not be planned, run or reduced.
#[derive(Debug, thiserror::Error)]
pub enum EnsembleError {
    /// The ensemble file is wrong (the message names the key).
    #[error("{path}: {message}")]
    Spec {
        /// The ensemble file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The ensemble directory holds another plan, or no plan, or a member that does not fit.
    #[error("{dir}: {message}")]
    Directory {
        /// The ensemble directory.
        dir: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A member's scenario or run failed.
    #[error("member {number}: {message}")]
    Member {
        /// Member number (from 1).
        number: usize,
        /// What went wrong.
        message: String,
    },
    /// An output could not be written or read.
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
}

/// The lowercase hex SHA-256 of `bytes`.
pub(crate) fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

//! The scenario file and what it builds.
//!
//! - [`schema`]: the TOML schema (serde, unknown keys rejected), every field documented with
//!   units and default, and its validation.
//! - [`structures`]: weirs, dams and end walls as convex polygons on the profile.
//! - [`release`]: the release block, as particles.
//! - [`overrides`]: keys set on the command line (`--set KEY=VALUE`), applied to the
//!   scenario's TOML before it is read.
//! - [`inputs`]: the files a scenario reads, each with its SHA-256.
//! - [`scene`]: scenario → profile → walls → particles → [`crate::sph::Solver`].

pub mod hydrograph;
pub mod inputs;
pub mod overrides;
pub mod release;
pub mod scene;
pub mod schema;
pub mod structures;

pub use inputs::Input;
pub use overrides::Override;
pub use scene::Scene;
pub use schema::Scenario;

use std::path::PathBuf;

/// Everything that can be wrong with a scenario.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file cannot be read.
    #[error("cannot read scenario {path}: {cause}")]
    Io {
        /// The scenario file.
        path: PathBuf,
        /// Why it could not be read.
        // Not named `source`: the message carries it, and a source would print it again in
        // `{:#}` chains.
        cause: std::io::Error,
    },
    /// The TOML is malformed or does not match the schema (the message names line and key).
    #[error("{path}: {message}")]
    Parse {
        /// The scenario file.
        path: PathBuf,
        /// What is wrong, with line and key.
        message: String,
    },
    /// A key set on the command line (`--set KEY=VALUE`) does not fit the scenario: a key the
    /// schema does not know, a value of the wrong type or out of range.
    #[error("{path}: {given}: {message}")]
    Override {
        /// The scenario file.
        path: PathBuf,
        /// The override as given (`--set numerics.dx=0.5`).
        given: String,
        /// What is wrong, and what was expected.
        message: String,
    },
    /// A value is out of range or inconsistent.
    #[error("{path}: {message}")]
    Invalid {
        /// The scenario file.
        path: PathBuf,
        /// Which value, and what is wrong with it.
        message: String,
    },
    /// The terrain could not be built.
    #[error("{path}: terrain: {cause}")]
    Terrain {
        /// The scenario file.
        path: PathBuf,
        /// What is wrong with the terrain.
        cause: crate::terrain::TerrainError,
    },
}

//! Measurements read off the solver state. Nothing here changes the solver.
//!
//! - [`flow`]: one row of the time series: front, speeds, energies, mass balance, guards.
//! - [`envelope`]: largest speed and flow depth along the path over the run.
//! - [`impact`]: the force of the flow on each structure and end wall.
//! - [`runout`]: the farthest chainage reached by material over the run, and the travel angle.
//! - [`column`](mod@column): the flow in a column normal to the bed at one chainage; the approaching flow
//!   at a probe (depth, density, depth-averaged velocity, Froude number).
//! - [`crest`]: how high the flow runs up a structure, and the mass beyond its crest.
//! - [`dead_zone`]: near-rest material against a structure: its length and height.
//! - [`velocity_profile`]: velocity profiles normal to the bed at stations.
//! - [`depth_averaged`](mod@depth_averaged): the depth-averaged model's flow at points of the bed,
//!   its time series and its envelopes.
//! - [`cut`]: whether cutting the profile (`terrain.keep`) influenced the run.

pub mod column;
pub mod crest;
pub mod cut;
pub mod dead_zone;
pub mod depth_averaged;
pub mod envelope;
pub mod fill;
pub mod flow;
pub mod impact;
pub mod runout;
pub mod velocity_profile;

pub use flow::FlowRecord;
pub use runout::RunoutTracker;

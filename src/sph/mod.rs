//! The SPH solver: kernel, neighbour search, particles, equation of state, rheologies, wall
//! model, inflow, time step and the step loop.

pub mod boundary;
pub mod eos;
pub mod inflow;
pub mod kernel;
pub mod neighbours;
pub mod params;
pub mod particles;
pub mod rheology;
pub mod solver;
pub mod timestep;

pub use params::{GuardLimits, Numerics};
pub use particles::Particles;
pub use solver::{Solver, SolverError, Stage};

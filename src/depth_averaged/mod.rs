//! The depth-averaged (thickness-integrated) SPH model along the path: the long approach at
//! field scale, where the vertical slice would need hours.
//!
//! Particles move along the bed's arc length ξ (the profile's polyline, Eq. 24, read by
//! [`bed::Bed`]), each carrying a mass per metre of width; the depth is the kernel sum of
//! their volumes, and the momentum balance is Savage & Hutter's on a curved bed with the
//! basal friction of [`friction::BasalFriction`] (Coulomb, Voellmy or Pouliquen's
//! granular law). The equations and the
//! step are in [`solver`]; docs/model.md maps them to the code and docs/validation.md gives
//! the closed forms it is checked against.

pub mod bed;
pub mod channel;
pub mod friction;
pub mod solver;

pub use bed::Bed;
pub use channel::{EarthPressure, Width};
pub use friction::BasalFriction;
pub use solver::{Column, DepthAveraged, DepthAveragedStep, Params};

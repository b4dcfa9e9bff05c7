#![warn(missing_docs)]
//! # talus
//!
//! Smoothed Particle Hydrodynamics for dry granular flows (dense snow avalanches, granular
//! debris flows) on a terrain profile, after Lachamp, Faug, Naaim & Laigle (2002), *Simulation
//! of the effect of defence structures on granular flows using SPH*, Nat. Hazards Earth Syst.
//! Sci. 2, 203–209. Equation numbers in the docs are that paper's.
//!
//! ## Data flow and module map
//!
//! scenario → terrain → walls → particles → step loop → measurements → outputs
//!
//! - [`scenario`]: the TOML scenario file (serde, validated, defaults filled) and what it
//!   builds: profile, structures, release blocks, inflow, solver.
//! - [`terrain`]: DEM rasters and flow paths, their profile z(s) (Eq. 24), and the tagged
//!   wall segments with their binned index and exact distance queries.
//! - [`sph`]: kernel (Eq. 1), neighbour cells, particles (structure of arrays), equation of
//!   state (Eq. 15), rheologies behind one trait (Eqs. 9–12), wall forces (Eqs. 16, 21), time
//!   step, the inflow buffer, and the solver split by the stages of a step (`sph::solver`:
//!   cell list, velocity-gradient pass, force pass (Eqs. 4–8), integration, guards).
//! - [`depth_averaged`]: the depth-averaged SPH model along the bed's arc length
//!   (Savage–Hutter with Coulomb or Voellmy basal friction), for the long approach.
//! - [`measure`]: what is read off the particles (front, speeds, energy, mass balance, loads on
//!   structures, the approaching flow at a probe, dead zones, velocity profiles). It never
//!   changes the solver.
//! - [`output`]: one module per file format (CSV time series and tables, summary JSON, VTK
//!   snapshots, resolved scenario, profile CSV and SVG, plots as SVG and PNG in the shipped
//!   font, the HTML report).
//! - [`run`]: drives a scenario from start to end (its stop conditions as a type) and writes
//!   the run directory; a hand-over runs the depth-averaged approach, then the slice at the
//!   structure fed by its hydrograph.
//! - [`bench`](mod@bench): solver throughput at several sizes and thread counts (`talus bench`).
//! - [`compare`]: several finished runs, and along-path tables of other tools, side by side
//!   (`talus compare`).
//! - [`converge`]: one scenario at successive spacings, each result's estimated error against
//!   the run's cost (`talus converge`).
//! - [`ensemble`]: many runs of one scenario, its unknowns varied (a grid or a seeded Latin
//!   hypercube), run locally or as a Slurm array job, reduced to distributions and
//!   exceedance probabilities with Wilson intervals (`talus ensemble`).
//! - [`size`](mod@size): the least value of a key (a structure's height) for which a result
//!   stays within a limit, by bisection, alone or over an ensemble (`talus size`).
//! - [`validate`]: the verification and validation cases against their references
//!   (`talus validate`).
//!
//! The model equation by equation, the scenario reference and the outputs are in `docs/`.
//!
//! ## Units and axes
//!
//! SI throughout: m, s, kg, Pa. The plane is vertical; `x` is the chainage s (horizontal
//! distance along the path from its top vertex, growing downhill), `z` the elevation, gravity
//! (0, −g). Masses and forces are per metre of width (the 2D slice).
//!
//! ## Feature flags
//!
//! - `gdal` (off by default): DEMs in every raster format GDAL reads, through the system
//!   library (libgdal-dev). The default build needs no system library: ESRI ASCII grids and
//!   GeoTIFFs are read in pure Rust.

pub mod bench;
pub mod compare;
pub mod converge;
pub mod depth_averaged;
pub mod ensemble;
pub mod math;
pub mod measure;
pub mod output;
pub mod run;
pub mod scenario;
pub mod size;
pub mod sph;
pub mod terrain;
pub mod validate;

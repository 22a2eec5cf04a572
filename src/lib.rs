//! janssen: mechanics of grains in narrow columns, after Mahajan et al., "Reverse Janssen effect
//! in narrow granular columns". Reduced units throughout (grain diameter σ = 1, grain mass M = 1,
//! gravity g = 1); lab units are converted at the boundary (`units`).
//!
//! - [`continuum`]: the depth-dependent Janssen equation and its solvers;
//! - [`fit`]: readings, least-squares fits with argmin, uncertainties, model comparison;
//! - [`dem`]: the 2D disk DEM engine (LAMMPS `gran/hooke/history` law) and its protocols;
//! - [`lammps`]: input decks out, logs and dumps in;
//! - [`analysis`]: the studies (2D and 3D), from run folders to typed tables;
//! - [`plot`]: SVG figures.

pub mod analysis;
pub mod continuum;
pub mod dem;
pub mod error;
pub mod fit;
pub mod io;
pub mod lammps;
pub mod plot;
pub mod ranges;
pub mod units;

pub use error::{Error, Result};

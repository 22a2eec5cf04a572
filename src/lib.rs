//! janssen: mechanics of grains in narrow columns, after Mahajan et al., "Reverse Janssen effect
//! in narrow granular columns". Reduced units throughout (grain diameter σ = 1, grain mass M = 1,
//! gravity g = 1); lab units are converted at the boundary ([`units`]). What is computed, with
//! its equations and parameters, is written out in `docs/physics.md`; the guides by task are
//! indexed in `docs/README.md`.
//!
//! - [`continuum`]: the depth-dependent Janssen equation and its solvers;
//! - [`fit`]: readings, least-squares fits with argmin, uncertainties, model comparison,
//!   ensembles of seeds;
//! - [`dem`]: the DEM engine for disks (2D) and spheres in a cylinder (3D) with the LAMMPS
//!   `gran/hooke/history` law, its protocols and sweeps;
//! - [`lammps`]: input decks out, logs and dumps in;
//! - [`analysis`]: the studies (2D and 3D), from run folders to typed tables;
//! - [`plot`]: SVG figures;
//! - [`io`], [`units`], [`ranges`], [`error`]: files, lab ⇄ reduced units, height/diameter
//!   ranges, the error type.
//!
//! The `janssen` command line is the binary (`src/main.rs`, `src/cli/`), not part of this
//! library.
//!
//! Predict a column from the paper's simulation parameter set (docs/physics.md §3):
//!
//! ```
//! use janssen::continuum::{Column, Geometry, Model, Params, Solver};
//!
//! let model = Model::new(Params::default(), Column::new(Geometry::Cylinder, 8.0)?)?;
//! let s = model.summary(&Solver::default())?;
//! // The maximum of m_a/m sits at h* and matches the closed form of paper Eq. (maxan).
//! assert_eq!(s.h_star, 10.5);
//! assert!((s.excess - s.excess_analytic).abs() < 1e-12);
//! assert!((s.max_ratio - 1.0527128655).abs() < 1e-9);
//! # Ok::<(), janssen::Error>(())
//! ```

#![warn(missing_docs)]

pub mod analysis;
pub mod continuum;
pub mod dem;
pub mod error;
pub mod figures;
pub mod fit;
pub mod io;
pub mod lammps;
pub mod plot;
pub mod ranges;
pub mod stats;
pub mod units;

pub use error::{Error, Result};

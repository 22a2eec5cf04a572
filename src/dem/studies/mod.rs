//! The studies (2D, and 3D from ensemble snapshots), built on the engine and its protocols:
//!
//! - [`profiles`]: reading deposition outputs, binning by depth or height, n_c;
//! - [`closing`]: readings for the continuum fit, φ and n_c(W) measured, n_c fitted;
//! - [`ensemble3d`]: the 3D ensembles' slope of ln(excess) vs ln D and their figures;
//! - [`mechanism`]: the 3D mechanism from ensemble snapshots (wall forces by depth, rotation);
//! - [`metrics`]: per-run numbers of a deposition (for sweeps) and seed averages;
//! - [`wedge`]: the frictionless add-one test and its automatic finding (paper Fig. 4b);
//! - [`rotation`]: the frictional add-one test, wall slip split into translation and rotation;
//! - [`network`]: contact-force networks and their strongest 5 % (paper Fig. 2c/d);
//! - [`network3d`]: the same in 3D from ensemble snapshots, with the share of strong forces
//!   that leave the wall downward.

pub mod closing;
pub mod ensemble3d;
pub mod mechanism;
pub mod metrics;
pub mod network;
pub mod network3d;
pub mod profiles;
pub mod rotation;
pub mod wedge;

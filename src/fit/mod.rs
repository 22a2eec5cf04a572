//! Fitting toolkit: readings, least-squares problems with argmin, uncertainties, comparison.
//!
//! - [`readings`]: the CSV reader (lab or reduced units, DEM and LAMMPS outputs);
//! - [`models`]: the laws (hydrostatic, janssen, janssen-offset, reverse) behind [`models::Law`];
//! - [`problem`]: the argmin problem struct (residuals, Jacobian, cost) and parameter layout;
//! - [`solvers`]: multistart Nelder–Mead, then projected Levenberg–Marquardt;
//! - [`loss`]: robust losses as in scipy's least_squares;
//! - [`uncertainty`]: covariance, correlations, identifiability flags, bootstrap, propagation;
//! - [`compare`]: χ², AIC, BIC, ΔAIC;
//! - [`report`]: the stdout table and the JSON report;
//! - [`job`]: a whole fit from a configuration struct (what the CLI and the studies call);
//! - [`synth`]: synthetic readings from a law.

pub mod compare;
pub mod fitter;
pub mod job;
pub mod loss;
pub mod models;
pub mod problem;
pub mod readings;
pub mod report;
pub mod reverse;
pub mod solvers;
pub mod synth;
pub mod uncertainty;

//! Fitting toolkit: readings, least-squares problems with argmin, uncertainties, comparison.
//!
//! - [`readings`]: the CSV reader (lab or reduced units, DEM and LAMMPS outputs);
//! - [`law`]: the [`law::Law`] trait every fittable law implements, and parameter bounds;
//! - [`models`]: the laws (hydrostatic, janssen, janssen-offset, reverse) behind [`models::Law`];
//! - [`problem`]: the argmin problem struct (residuals, Jacobian, cost) and parameter layout;
//! - [`solvers`]: multistart Nelder–Mead, then projected Levenberg–Marquardt;
//! - [`loss`]: robust losses as in scipy's least_squares;
//! - [`uncertainty`]: covariance, correlations, identifiability flags, bootstrap, propagation;
//! - [`compare`]: χ², AIC, BIC, ΔAIC;
//! - [`report`]: the stdout table and the JSON report;
//! - [`model_file`]: a fit report read back as a model file (fit → predict);
//! - [`prediction`]: one column's curve and summary from a built model (`janssen predict`);
//! - [`job`]: a whole fit from a configuration struct (what the CLI and the studies call);
//! - [`synth`]: synthetic readings from a law;
//! - [`ensemble`]: replicate runs (seeds), the binned seed-mean curve, its maximum, comparisons;
//! - [`ensemble_job`]: whole ensemble jobs (summary, fits, comparison) from run folders;
//! - [`replicates`]: replicate-aware fits (cluster bootstrap over seeds);
//! - [`twin`]: the twin experiment that checks their coverage;
//! - [`nc`]: the n_c(D) fit (Eq. S-ncd); [`stats`]: small-sample statistics.

pub mod compare;
pub mod ensemble;
pub mod ensemble_job;
pub mod fitter;
pub mod job;
pub mod law;
pub mod loss;
pub mod model_file;
pub mod models;
pub mod nc;
pub mod prediction;
pub mod problem;
pub mod readings;
pub mod replicates;
pub mod report;
pub mod reverse;
pub mod solvers;
pub mod stats;
pub mod synth;
pub mod twin;
pub mod uncertainty;

//! `janssen accuracy continuum|dem`: work–precision reports.

use janssen::error::Result;

/// Arguments of `janssen accuracy`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    pub which: Which,
}

/// Which solver family to report on.
#[derive(Debug, clap::Subcommand)]
pub enum Which {
    /// Σ(z) solvers (exact, dopri5, dop853, rk4): error of m_a/m vs time per curve.
    Continuum(crate::cli::accuracy_continuum::Args),
    /// DEM time step and relax/FIRE thresholds: error vs wall time.
    Dem(crate::cli::accuracy_dem::Args),
}

/// Runs `janssen accuracy`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    match args.which {
        Which::Continuum(a) => crate::cli::accuracy_continuum::run(a, quiet),
        Which::Dem(a) => crate::cli::accuracy_dem::run(a, quiet),
    }
}

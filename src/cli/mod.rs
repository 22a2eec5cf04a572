//! The `janssen` subcommands: one file each, each with an `Args` struct (clap derive) and `run`.

pub mod accuracy;
pub mod accuracy_continuum;
pub mod accuracy_dem;
pub mod ensemble;
pub mod ensemble_3d;
pub mod ensemble_bins;
pub mod ensemble_fit;
pub mod ensemble_friction;
pub mod ensemble_twin;
pub mod ensemble_wall;
pub mod figures_cmd;
pub mod fit;
pub mod fit_options;
pub mod lammps;
pub mod lammps_batch;
pub mod lammps_read;
pub mod predict;
pub mod scaling;
pub mod simulate;
pub mod study;
pub mod sweep;
pub mod synth;
pub mod util;

use clap::{Parser, Subcommand};
use janssen::error::Result;

/// janssen: the reverse Janssen effect in narrow granular columns — continuum model, fits to
/// scale readings, a DEM of disks (2D slot) and spheres (3D cylinder), LAMMPS decks, and the
/// paper's figures.
#[derive(Debug, Parser)]
#[command(name = "janssen", version, about, long_about = None)]
pub struct Cli {
    /// Hide progress bars and chatter ("wrote …"); results are always printed.
    #[arg(long, global = true)]
    pub quiet: bool,
    #[command(subcommand)]
    pub command: Command,
}

/// All subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Predict m_a/m(h) and the characteristic heights for one column from a model file.
    Predict(predict::Args),
    /// Maximum of m_a/m and its excess over 1 against diameter (the 1/D law).
    Scaling(scaling::Args),
    /// What accuracy costs in time: work–precision reports for the solvers.
    Accuracy(accuracy::Args),
    /// Fit models to scale readings or simulated data; compare models.
    Fit(fit::Args),
    /// Make synthetic readings from a model (labelled synthetic in the file).
    Synth(synth::Args),
    /// Run a DEM scene: disks in a slot (2D) or spheres in a cylinder (3D), from its dimension.
    Simulate(simulate::Args),
    /// The studies: wedge (2D and 3D), rotation, deposition profiles, closing the loop with the fit.
    Study(study::Args),
    /// Run a DEM scene over a parameter sweep and several seeds.
    Sweep(sweep::Args),
    /// Write LAMMPS input decks and read LAMMPS output back.
    Lammps(lammps::Args),
    /// Ensembles of replicate runs: binned maximum, comparisons, replicate-aware fits, twin experiment.
    Ensemble(ensemble::Args),
    /// Rebuild every figure of the project.
    Figures(figures_cmd::Args),
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    let quiet = cli.quiet;
    match cli.command {
        Command::Predict(a) => predict::run(a, quiet),
        Command::Scaling(a) => scaling::run(a, quiet),
        Command::Accuracy(a) => accuracy::run(a, quiet),
        Command::Fit(a) => fit::run(a, quiet),
        Command::Synth(a) => synth::run(a, quiet),
        Command::Simulate(a) => simulate::run(a, quiet),
        Command::Study(a) => study::run(a, quiet),
        Command::Sweep(a) => sweep::run(a, quiet),
        Command::Lammps(a) => lammps::run(a, quiet),
        Command::Ensemble(a) => ensemble::run(a, quiet),
        Command::Figures(a) => figures_cmd::run(a, quiet),
    }
}

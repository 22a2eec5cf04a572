//! `janssen ensemble`: ensembles of replicate runs (seeds). `summary` (the binned maximum and
//! the replicate-aware heights per diameter → summary.csv), `compare` (two ensembles bin by
//! bin), `fit` (replicate-aware fits per diameter or jointly across diameters), `twin` (the
//! coverage twin experiment), `nc` (a, b of n_c(D) from measured wall contacts), `mechanism`
//! (the 3D wall tables) and `network` (the 3D force networks). The subcommands' arguments and
//! calls are in `ensemble_fit` (summary, compare, fit), `ensemble_twin` (twin, nc, and the
//! `janssen fit --replicates` mode) and `ensemble_3d` (the 3D tables and figures).

use crate::cli::ensemble_3d::{
    AnatomyArgs, FiguresArgs, MechanismArgs, NetworkArgs, ThresholdArgs,
};
use crate::cli::ensemble_fit::{CompareArgs, EnsembleFitArgs, SummaryArgs};
use crate::cli::ensemble_friction::{self, FrictionArgs};
use crate::cli::ensemble_twin::{NcArgs, TwinArgs};
use crate::cli::ensemble_wall::{FcArgs, ProtocolArgs, TallArgs};
use crate::cli::{ensemble_3d, ensemble_fit, ensemble_twin, ensemble_wall};
use janssen::error::Result;

/// Arguments of `janssen ensemble`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// What to do.
    #[command(subcommand)]
    pub command: Sub,
}

/// `janssen ensemble` subcommands.
#[derive(Debug, clap::Subcommand)]
pub enum Sub {
    /// Binned maximum and replicate-aware h_a, h*, h_d per diameter → summary.csv (+ per-bin tables).
    Summary(SummaryArgs),
    /// Compare two ensembles bin by bin (difference, combined s.e., |z|), or two halves of one.
    Compare(CompareArgs),
    /// Replicate-aware fit of ensembles (cluster bootstrap over seeds), per diameter or joint.
    Fit(EnsembleFitArgs),
    /// Twin experiment: coverage of the replicate-aware intervals on synthetic replicates.
    Twin(TwinArgs),
    /// Fit a, b of n_c(D) (paper Eq. S-ncd) to measured wall contacts per unit height.
    Nc(NcArgs),
    /// 3D force networks at one D (paper Fig. 2c, d): the strongest 5 % of grain–grain forces
    /// and the share of them leaving the wall downward, per seed and over seeds (network.csv).
    Network(NetworkArgs),
    /// The 3D mechanism from the runs' snapshots: wall friction and mobilisation by depth
    /// (fw_profile.csv), rotation vs translation at the wall (rotation.csv), n_c per D (nc.csv).
    Mechanism(MechanismArgs),
    /// The 3D ensemble figures (Figs. 2a, 3a, 4 analogues) and the slope of ln(excess) vs ln D.
    Figures(FiguresArgs),
    /// The equilibrium threshold study: cost against the change of the binned curve, from
    /// DIR/ke{KE}/seed{S}/ (threshold.csv, threshold_bins.csv).
    Threshold(ThresholdArgs),
    /// The friction sweep: binned curves and maxima per μ from DIR/mu{μ}/seed{S}/
    /// (summary.csv, summary_bins.csv).
    Friction(FrictionArgs),
    /// Where the steps of depositions go (fall, bounces, tail; candidate equilibrium rules;
    /// residual energy at the cap), from runs made with `--set output.anatomy=true`.
    Anatomy(AnatomyArgs),
    /// F_c(D), the premise of the 1/D law: the band's wall friction per contact, n_c and the
    /// predicted max − 1 (Eq. maxan) per D from the runs' wall stream (fc_by_diameter.csv).
    Fc(FcArgs),
    /// The open question, arm by arm (one grain at a time, chunks, wall friction, rolling
    /// resistance): binned maximum, fitted h_a, h*, h_d, ξ, F_c, k and F_c at the wall, beside
    /// the paper's simulation and experimental sets (protocol.csv).
    Protocol(ProtocolArgs),
    /// Tall columns (paper Figs. 2d, 3a, 3c, 3d, S1): wall friction by depth with its zones and
    /// decay length ξ, strong chains below 13σ, the wall force on grains as they are buried,
    /// the unrolled wall (tall_*.csv).
    Tall(TallArgs),
}

/// Runs `janssen ensemble`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    match args.command {
        Sub::Summary(a) => ensemble_fit::summary(a, quiet),
        Sub::Compare(a) => ensemble_fit::compare(a, quiet),
        Sub::Fit(a) => ensemble_fit::fit(a, quiet),
        Sub::Twin(a) => ensemble_twin::run_twin(a, quiet),
        Sub::Nc(a) => ensemble_twin::run_nc(a),
        Sub::Network(a) => ensemble_3d::run_network(a, quiet),
        Sub::Mechanism(a) => ensemble_3d::run_mechanism(a, quiet),
        Sub::Figures(a) => ensemble_3d::run_figures(a, quiet),
        Sub::Threshold(a) => ensemble_3d::run_threshold(a, quiet),
        Sub::Friction(a) => ensemble_friction::run_friction(a, quiet),
        Sub::Anatomy(a) => ensemble_3d::run_anatomy(a),
        Sub::Fc(a) => ensemble_wall::run_fc(a, quiet),
        Sub::Protocol(a) => ensemble_wall::run_protocol(a, quiet),
        Sub::Tall(a) => ensemble_wall::run_tall(a, quiet),
    }
}

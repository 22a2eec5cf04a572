//! `janssen ensemble friction`: the friction sweep's tables and panels
//! ([`janssen::figures::open_question::friction_job`]).

use crate::cli::ensemble_bins::BinArgs;
use janssen::error::Result;
use std::path::PathBuf;

/// Arguments of `janssen ensemble friction`.
#[derive(Debug, clap::Args)]
pub struct FrictionArgs {
    /// Folder with mu{μ}/seed{S}/ runs (one diameter).
    pub dir: PathBuf,
    /// Height bins.
    #[command(flatten)]
    pub bins: BinArgs,
    /// Output folder (default DIR).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also draw friction-curves.svg (m_a/m vs h per μ) and friction-max.svg (the binned
    /// maximum against μ) in the output folder.
    #[arg(long)]
    pub figures: bool,
}

/// Runs `janssen ensemble friction`.
pub fn run_friction(a: FrictionArgs, quiet: bool) -> Result<()> {
    let out = a.out.clone().unwrap_or_else(|| a.dir.clone());
    let bins = a.bins.bins()?;
    let job = janssen::figures::open_question::friction_job(&a.dir, &bins, &out, a.figures)?;
    for d in &job.unfinished {
        eprintln!(
            "left out {}: none of its runs has finished yet",
            d.display()
        );
    }
    print!("{}", job.summary);
    if !quiet {
        for f in job.files {
            println!("wrote {}", f.display());
        }
    }
    Ok(())
}

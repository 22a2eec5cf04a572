//! `janssen ensemble fc` (F_c(D) from the runs' wall stream: [`janssen::analysis::fc_diameter`])
//! and `janssen ensemble protocol` (the open question's arms side by side with the paper's
//! sets).

use janssen::analysis::fc_diameter::{Band, BandChoice, SeedSet};
use janssen::dem::wall_stream::Window;
use janssen::error::{Error, Result};
use std::path::PathBuf;

/// `LO:HI` as two numbers, for `flag`.
fn pair(s: &str, flag: &str, example: &str) -> Result<(f64, f64)> {
    let bad = || {
        Error::input(
            flag,
            format!("`{s}` is not LO:HI"),
            format!("give two numbers in σ, e.g. {flag} {example}"),
        )
    };
    let (a, b) = s.split_once(':').ok_or_else(bad)?;
    let num = |x: &str| x.trim().parse::<f64>().map_err(|_| bad());
    Ok((num(a)?, num(b)?))
}

/// The band of `--band`: `measured` or LO:HI.
pub fn band(s: &str) -> Result<BandChoice> {
    if s == "measured" {
        return Ok(BandChoice::Measured);
    }
    let (lo, hi) = pair(s, "--band", "6:11")?;
    Ok(BandChoice::Fixed(Band { lo, hi }))
}

/// The fill-height window of `--window` (all fill heights when absent).
pub fn window(s: Option<&str>) -> Result<Window> {
    match s {
        None => Ok(Window::ALL),
        Some(s) => {
            let (lo, hi) = pair(s, "--window", "0:16")?;
            Ok(Window { lo, hi })
        }
    }
}

/// Arguments of `janssen ensemble fc`.
#[derive(Debug, clap::Args)]
pub struct FcArgs {
    /// Diameter sweeps with D{D}/seed{S}/ runs made with `[output] wall_stream = true`.
    pub sweeps: Vec<PathBuf>,
    /// A single-diameter set of seed{S}/ runs: D=FOLDER (e.g. 8=data/dem3d/tall-D8). Repeatable.
    #[arg(long = "seeds-of", value_name = "D=FOLDER")]
    pub seeds_of: Vec<String>,
    /// The compressive band: `measured` (per D, the bins with ⟨F_w⟩ < 0 around the deepest
    /// dip of the pooled profile) or a depth below the pile top LO:HI [σ] for every D (whole 1σ
    /// bins; LO stands for h_a, HI for h*; the paper's 5.6σ, 10.5σ round to 6:11).
    #[arg(long, default_value = "measured")]
    pub band: String,
    /// Only the records whose fill height is in LO:HI [σ] (default: all).
    #[arg(long)]
    pub window: Option<String>,
    /// Smallest diameter in the test of constancy [σ] (below 2σ there is no band: paper Fig. S5).
    #[arg(long, default_value_t = 3.0)]
    pub min_diameter: f64,
    /// Output folder (fc_by_diameter.csv, fc_by_seed.csv, fc-vs-diameter.svg,
    /// fc-predicted-excess.svg).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `janssen ensemble fc`.
pub fn run_fc(a: FcArgs, quiet: bool) -> Result<()> {
    let mut sets = vec![];
    for s in &a.seeds_of {
        let (d, dir) = s.split_once('=').ok_or_else(|| {
            Error::input(
                "--seeds-of",
                format!("`{s}` is not D=FOLDER"),
                "give the diameter and the folder, e.g. --seeds-of 8=data/dem3d/tall-D8",
            )
        })?;
        let diameter = d.trim().parse::<f64>().map_err(|_| {
            Error::input(
                "--seeds-of",
                format!("`{d}` is not a diameter"),
                "give the diameter in σ, e.g. --seeds-of 8=data/dem3d/tall-D8",
            )
        })?;
        sets.push(SeedSet {
            diameter,
            dir: PathBuf::from(dir),
        });
    }
    let (study, files) = janssen::figures::open_question::write_fc(
        &a.sweeps,
        &sets,
        band(&a.band)?,
        window(a.window.as_deref())?,
        a.min_diameter,
        &a.out,
    )?;
    print!("{}", study.report());
    if !quiet {
        let names: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
        println!("wrote {}", names.join(", "));
    }
    Ok(())
}

/// Arguments of `janssen ensemble protocol`.
#[derive(Debug, clap::Args)]
pub struct ProtocolArgs {
    /// Folder whose subfolders are the arms ({arm}/seed{S}/, e.g. data/dem3d/protocol-D8).
    pub dir: Option<PathBuf>,
    /// An arm elsewhere: NAME=FOLDER with seed{S}/ runs (e.g. single=data/dem3d/tall-D8).
    /// Repeatable; listed first.
    #[arg(long = "arm", value_name = "NAME=FOLDER")]
    pub arms: Vec<String>,
    /// The paper's parameter sets to set beside the arms (model files).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "models/paper-simulation.toml,models/paper-experiment.toml"
    )]
    pub paper: Vec<PathBuf>,
    /// Height bins of the binned maximum.
    #[command(flatten)]
    pub bins: crate::cli::ensemble_bins::BinArgs,
    /// Only the wall-stream records whose fill height is in LO:HI [σ] (default: all).
    #[arg(long)]
    pub window: Option<String>,
    /// Fit options.
    #[command(flatten)]
    pub fit: crate::cli::ensemble_fit::FitOpts,
    /// Output folder (protocol.csv, protocol-*.svg; default DIR).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `janssen ensemble protocol`.
pub fn run_protocol(a: ProtocolArgs, quiet: bool) -> Result<()> {
    let mut arms = vec![];
    for s in &a.arms {
        let (n, d) = s.split_once('=').ok_or_else(|| {
            Error::input(
                "--arm",
                format!("`{s}` is not NAME=FOLDER"),
                "e.g. --arm single=data/dem3d/tall-D8",
            )
        })?;
        arms.push((n.to_string(), PathBuf::from(d)));
    }
    if let Some(dir) = &a.dir {
        arms.extend(janssen::analysis::open_question::arm_folders(dir)?);
    }
    let out = a.out.clone().or(a.dir.clone()).ok_or_else(|| {
        Error::input(
            "--out",
            "no output folder",
            "give DIR or --out FOLDER for protocol.csv",
        )
    })?;
    let (q, files) = janssen::figures::open_question::write_protocol(
        &arms,
        &a.paper,
        &a.bins.bins()?,
        &a.fit.spec(quiet)?,
        window(a.window.as_deref())?,
        &out,
    )?;
    print!("{}", q.report());
    if !quiet {
        let names: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
        println!("wrote {}", names.join(", "));
    }
    Ok(())
}

/// Arguments of `janssen ensemble tall`.
#[derive(Debug, clap::Args)]
pub struct TallArgs {
    /// Folder with seed{S}/ runs of one tall column (e.g. data/dem3d/tall-D8).
    pub dir: PathBuf,
    /// Column diameter [σ].
    #[arg(long, default_value_t = 8.0)]
    pub diameter: f64,
    /// Wall friction coefficient (the ratio f_t,z/(μ|f_n|)).
    #[arg(long, default_value_t = 0.2)]
    pub mu: f64,
    /// Fill height of the depth profile and the network [σ] (paper Figs. 2d, 3a, 3d: 25).
    #[arg(long, default_value_t = 25.0)]
    pub height: f64,
    /// The network's contacts below this height [σ] (paper Fig. 2d: 13).
    #[arg(long, default_value_t = 13.0)]
    pub below: f64,
    /// Fill height of the unrolled wall [σ] (paper Fig. S1: about 11).
    #[arg(long, default_value_t = 11.0)]
    pub wall_height: f64,
    /// Also read the runs still going (`.tmp-seed{S}`).
    #[arg(long)]
    pub unfinished: bool,
    /// Output folder (tall_*.csv, tall-*.svg; default DIR).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `janssen ensemble tall`.
pub fn run_tall(a: TallArgs, quiet: bool) -> Result<()> {
    use janssen::analysis::tall_column::TallSpec;
    let spec = TallSpec {
        dir: a.dir.clone(),
        diameter: a.diameter,
        mu: a.mu,
        height: a.height,
        below: a.below,
        wall_height: a.wall_height,
        unfinished: a.unfinished,
    };
    let out = a.out.unwrap_or(a.dir);
    let (study, files) = janssen::figures::open_question::write_tall(&spec, &out)?;
    print!("{}", study.report());
    if !quiet {
        let names: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
        println!("wrote {}", names.join(", "));
    }
    Ok(())
}

//! `janssen ensemble fc` (F_c(D) from the runs' wall stream: [`janssen::analysis::fc_diameter`])
//! and `janssen ensemble protocol` (the open question's arms side by side with the paper's
//! sets).

use janssen::analysis::fc_diameter::{self, Band, BandChoice, SeedSet};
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
    /// Output folder (fc_by_diameter.csv, fc_by_seed.csv).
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
    let (study, files) = fc_diameter::fc_job(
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

//! `janssen accuracy dem [--out CSV] [--svg SVG]`: what DEM accuracy costs in time — the time
//! step (restitution error, static base force of a relaxed pile) and the relax/FIRE thresholds
//! (base-force error of a frictionless pile vs wall time).

use crate::dem::accuracy::{dt_study, threshold_study, Row};
use crate::error::Result;
use crate::io::write_atomic;
use indicatif::ProgressBar;
use std::path::PathBuf;

/// Arguments of `janssen accuracy dem`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// CSV report (columns study,x_name,x,quantity,value,error,seconds).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// SVG figure (e.g. figures/accuracy-dem.svg).
    #[arg(long)]
    pub svg: Option<PathBuf>,
}

/// Runs `janssen accuracy dem`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    let fractions = [0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001];
    let thresholds = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8];
    let pb = if quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new((fractions.len() + 2 * thresholds.len()) as u64)
    };
    let mut rows = dt_study(&fractions, || pb.inc(1))?;
    rows.extend(threshold_study(&thresholds, || pb.inc(1))?);
    pb.finish_and_clear();
    let mut csv = String::from("study,x_name,x,quantity,value,error,seconds\n");
    for r in &rows {
        csv.push_str(&format!(
            "{},{},{:e},{},{:.12e},{:.4e},{:.4e}\n",
            r.study, r.x_name, r.x, r.quantity, r.value, r.error, r.seconds
        ));
    }
    if let Some(p) = &args.out {
        write_atomic(p, csv.as_bytes())?;
    }
    if let Some(p) = &args.svg {
        crate::plot::dem::accuracy(&rows, p)?;
    }
    if !quiet || args.out.is_none() {
        print_table(&rows);
    }
    Ok(())
}

fn print_table(rows: &[Row]) {
    println!(
        "{:<6} {:<11} {:>9} {:<22} {:>16} {:>10} {:>9}",
        "study", "x_name", "x", "quantity", "value", "error", "seconds"
    );
    for r in rows {
        println!(
            "{:<6} {:<11} {:>9.1e} {:<22} {:>16.10} {:>10.2e} {:>9.3}",
            r.study, r.x_name, r.x, r.quantity, r.value, r.error, r.seconds
        );
    }
}

//! `janssen accuracy dem [--out CSV] [--svg SVG] [--from CSV]`: what DEM accuracy costs in time —
//! the time step (restitution error, static base force of a relaxed pile) and the relax/FIRE
//! thresholds (base-force error of a frictionless pile vs wall time). `--from` redraws a table
//! written earlier instead of running the study (about a minute): its timings are those of the
//! run that wrote it.

use crate::cli::util::Text;
use indicatif::ProgressBar;
use janssen::dem::accuracy::{dt_study, threshold_study, Row};
use janssen::error::{Error, Result};
use janssen::io::output::{check_distinct, write_all, Output};
use std::path::PathBuf;

/// Arguments of `janssen accuracy dem`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The table as CSV (study,x_name,x,quantity,value,error,seconds); `-` for stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The figure (SVG); `-` for stdout.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Redraw from a table written earlier by --out instead of running the study.
    #[arg(long)]
    pub from: Option<PathBuf>,
}

/// Runs `janssen accuracy dem`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    let out = Output::optional("--out", args.out.as_ref())?;
    let svg = Output::optional("--svg", args.svg.as_ref())?;
    let outs: Vec<&Output> = out.iter().chain(svg.iter()).collect();
    check_distinct(&outs)?;
    let (rows, source) = match &args.from {
        Some(p) => (
            janssen::dem::accuracy::read_rows(p)?,
            format!("drawn from {}", p.display()),
        ),
        None => {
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
            (rows, String::new())
        }
    };
    if rows.is_empty() {
        return Err(Error::input(
            "--from",
            "the table has no rows",
            "give a CSV written by janssen accuracy dem --out",
        ));
    }
    let table = janssen::dem::accuracy::rows_csv(&rows)?;
    let text = Text {
        to_stderr: outs.iter().any(|o| o.is_stdout()),
        quiet,
    };
    text.result(&print_table(&rows, &source));
    let mut items = Vec::new();
    if let Some(o) = &out {
        items.push((o, Ok(table.into_bytes())));
    }
    if let Some(o) = &svg {
        items.push((
            o,
            janssen::plot::dem::accuracy_svg(&rows, &source).map(String::into_bytes),
        ));
    }
    for w in write_all(items)? {
        text.chatter(&format!("wrote {w}\n"));
    }
    Ok(())
}

fn print_table(rows: &[Row], source: &str) -> String {
    let mut s = if source.is_empty() {
        String::from("DEM accuracy (seconds are timings on this machine)\n")
    } else {
        format!("DEM accuracy, {source} (seconds are the timings of that run)\n")
    };
    s.push_str(&format!(
        "{:<6} {:<11} {:>9} {:<22} {:>16} {:>10} {:>9}\n",
        "study", "x_name", "x", "quantity", "value", "error", "seconds"
    ));
    for r in rows {
        s.push_str(&format!(
            "{:<6} {:<11} {:>9.1e} {:<22} {:>16.10} {:>10.2e} {:>9.3}\n",
            r.study, r.x_name, r.x, r.quantity, r.value, r.error, r.seconds
        ));
    }
    s
}

//! `janssen figures`: rebuilds every figure of the project from the shipped models and data,
//! from any folder, writing only under `--out` (the job table and runner:
//! [`janssen::figures::jobs`]).

use crate::cli::util::Text;
use janssen::error::{Error, Result};
use janssen::figures::jobs::{make_figures, FiguresConfig};
use std::path::PathBuf;

/// Arguments of `janssen figures`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output folder (created if missing); every file is written under it, with an index
    /// README.md.
    #[arg(long, default_value = "figures")]
    pub out: PathBuf,
    /// Folder holding the shipped models/ and data/ (default: the current folder when it holds
    /// them, else the source tree this binary was built from).
    #[arg(long)]
    pub root: Option<PathBuf>,
    /// Take seconds: redraw the accuracy studies from their shipped tables and skip the fresh
    /// wedge and rotation simulations.
    #[arg(long)]
    pub quick: bool,
}

/// Runs `janssen figures`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    let text = Text {
        to_stderr: false,
        quiet,
    };
    let exe = std::env::current_exe()
        .map_err(|e| Error::runtime(format!("cannot find the janssen binary: {e}")))?;
    let cfg = FiguresConfig {
        out: args.out.clone(),
        root: args.root.clone(),
        quick: args.quick,
        exe,
    };
    let report = make_figures(&cfg, &mut |job| {
        let status = match &job.status {
            Ok(s) => s.clone(),
            Err(e) => {
                eprintln!("figures: FAILED {}: {e}", job.files);
                format!("FAILED: {e}")
            }
        };
        text.chatter(&format!("{:<60} {status}\n", job.files));
    })?;
    text.result(&format!(
        "figures: {} jobs, {} failed, in {:.1} s; index in {}/README.md\n",
        report.jobs,
        report.failed.len(),
        report.seconds,
        args.out.display()
    ));
    if report.failed.is_empty() {
        Ok(())
    } else {
        Err(Error::runtime(format!(
            "{} of {} figure jobs failed: {} (see {}/README.md)",
            report.failed.len(),
            report.jobs,
            report.failed.join(", "),
            args.out.display()
        )))
    }
}

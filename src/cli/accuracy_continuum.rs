//! `janssen accuracy continuum`: the work–precision table and figure of the Σ(z) solvers.
//! `--from` redraws a table written earlier instead of timing the solvers again.

use crate::cli::util::{parse_range, Text};
use janssen::continuum::accuracy::{default_settings, read_table, report, Entry};
use janssen::continuum::{load_and_build, ModelSpec};
use janssen::error::{Error, Result};
use janssen::io::output::{check_distinct, write_all, Output};
use std::path::PathBuf;

/// Arguments of `janssen accuracy continuum`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Model file.
    #[arg(long, default_value = "models/paper-simulation.toml")]
    pub model: PathBuf,
    /// Column size (σ).
    #[arg(long, default_value = "8")]
    pub diameter: f64,
    /// Heights of the curve in σ (START:STOP:step=S, START:STOP:n=N or a list); default:
    /// 1000 points up to 40σ.
    #[arg(long, default_value = "0.04:40:step=0.04")]
    pub heights: String,
    /// Minimum timing per setting (s).
    #[arg(long, default_value = "0.05")]
    pub min_seconds: f64,
    /// The table as CSV (solver,setting,max_rel_error,evaluations,steps,seconds_per_curve,
    /// repeats); `-` for stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Work–precision figure (error vs time per curve, log–log) as SVG; `-` for stdout.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Redraw from a table written earlier by --out instead of timing the solvers.
    #[arg(long)]
    pub from: Option<PathBuf>,
}

/// Runs `janssen accuracy continuum`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    let out = Output::optional("--out", args.out.as_ref())?;
    let svg = Output::optional("--svg", args.svg.as_ref())?;
    let outs: Vec<&Output> = out.iter().chain(svg.iter()).collect();
    check_distinct(&outs)?;
    let heights = parse_range(&args.heights, "--heights")?;
    if heights.iter().any(|h| *h <= 0.0) {
        return Err(Error::input(
            "--heights",
            "heights must be > 0",
            "e.g. 0.04:40:step=0.04",
        ));
    }
    let (entries, name, source) = match &args.from {
        Some(p) => (
            read_table(p)?,
            String::new(),
            format!("drawn from {}", p.display()),
        ),
        None => {
            let b = load_and_build(
                &args.model,
                &ModelSpec {
                    size: args.diameter,
                    ..ModelSpec::default()
                },
            )?;
            let bar = if quiet {
                indicatif::ProgressBar::hidden()
            } else {
                indicatif::ProgressBar::new(1)
            };
            bar.set_message("timing solvers");
            let e = report(&b.model, &heights, &default_settings(), args.min_seconds)?;
            bar.finish_and_clear();
            (e, b.file.name, String::new())
        }
    };
    let text = Text {
        to_stderr: outs.iter().any(|o| o.is_stdout()),
        quiet,
    };
    text.result(&table_text(
        &entries,
        &name,
        args.diameter,
        heights.len(),
        &source,
    ));
    let csv = janssen::continuum::accuracy::table_csv(&entries)?;
    let mut items = Vec::new();
    if let Some(o) = &out {
        items.push((o, Ok(csv.into_bytes())));
    }
    if let Some(o) = &svg {
        let p = janssen::plot::continuum::work_precision(&entries, args.diameter, &source);
        items.push((o, p.render().map(String::into_bytes)));
    }
    for w in write_all(items)? {
        text.chatter(&format!("wrote {w}\n"));
    }
    Ok(())
}

fn table_text(entries: &[Entry], name: &str, d: f64, n: usize, source: &str) -> String {
    let mut s = if source.is_empty() {
        format!(
            "work–precision, {name} D = {d}σ, {n} points (reference: exact, rtol = 1e-15); times are timings on this machine\n"
        )
    } else {
        format!("work–precision, {source} (times are the timings of that run)\n")
    };
    s.push_str(&format!(
        "{:>8} {:>10} {:>14} {:>12} {:>10} {:>14}\n",
        "solver", "setting", "max rel err", "evaluations", "steps", "ms per curve"
    ));
    for e in entries {
        s.push_str(&format!(
            "{:>8} {:>10.0e} {:>14.3e} {:>12} {:>10} {:>14.4}\n",
            e.solver,
            e.setting,
            e.max_rel_error,
            e.evaluations,
            e.steps,
            e.seconds_per_curve * 1e3
        ));
    }
    s
}

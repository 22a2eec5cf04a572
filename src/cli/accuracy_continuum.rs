//! `janssen accuracy continuum`: the work–precision table and figure of the Σ(z) solvers.

use crate::cli::util::parse_range;
use crate::continuum::accuracy::{default_settings, report};
use crate::continuum::{load_and_build, ModelSpec};
use crate::error::{Error, Result};
use crate::plot::xy::{Mark, Series, XyPlot};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `janssen accuracy continuum`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Model file.
    #[arg(long, default_value = "models/paper-simulation.toml")]
    pub model: PathBuf,
    /// Column size (σ).
    #[arg(long, default_value_t = 8.0)]
    pub diameter: f64,
    /// Heights of the curve START:STOP:STEP (σ); default: 1000 points up to 40σ.
    #[arg(long, default_value = "0.04:40:step=0.04")]
    pub heights: String,
    /// Minimum timing per setting (s).
    #[arg(long, default_value_t = 0.05)]
    pub min_seconds: f64,
    /// CSV: solver,setting,max_rel_error,evaluations,steps,seconds_per_curve,repeats.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// SVG work–precision figure (error vs time per curve, log–log).
    #[arg(long)]
    pub svg: Option<PathBuf>,
}

/// Runs `janssen accuracy continuum`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    let b = load_and_build(
        &args.model,
        &ModelSpec {
            size: args.diameter,
            ..ModelSpec::default()
        },
    )?;
    let heights = parse_range(&args.heights, "--heights")?;
    if heights[0] <= 0.0 {
        return Err(Error::input(
            "--heights",
            "START must be > 0",
            "e.g. 0.04:40:step=0.04",
        ));
    }
    let settings = default_settings();
    let bar = if quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(1)
    };
    bar.set_message("timing solvers");
    let entries = report(&b.model, &heights, &settings, args.min_seconds)?;
    bar.finish_and_clear();
    let mut csv =
        String::from("solver,setting,max_rel_error,evaluations,steps,seconds_per_curve,repeats\n");
    println!(
        "work–precision, {} D = {}σ, {} points (reference: exact, rtol = 1e-15)",
        b.file.name,
        args.diameter,
        heights.len()
    );
    println!(
        "{:>8} {:>10} {:>14} {:>12} {:>10} {:>14}",
        "solver", "setting", "max rel err", "evaluations", "steps", "ms per curve"
    );
    for e in &entries {
        println!(
            "{:>8} {:>10.0e} {:>14.3e} {:>12} {:>10} {:>14.4}",
            e.solver,
            e.setting,
            e.max_rel_error,
            e.evaluations,
            e.steps,
            e.seconds_per_curve * 1e3
        );
        csv.push_str(&format!(
            "{},{:e},{:e},{},{},{:e},{}\n",
            e.solver,
            e.setting,
            e.max_rel_error,
            e.evaluations,
            e.steps,
            e.seconds_per_curve,
            e.repeats
        ));
    }
    if let Some(out) = &args.out {
        let mut w = crate::io::AtomicWriter::create(out)?;
        w.write_all(csv.as_bytes()).map_err(|e| Error::io(out, e))?;
        w.commit()?;
    }
    if let Some(svg) = &args.svg {
        let mut p = XyPlot::new(
            &format!(
                "Work–precision of the Σ(z) solvers ({} points, D = {}σ)",
                heights.len(),
                args.diameter
            ),
            "wall time per curve / s",
            "max relative error of m_a/m (floored at 1e-16)",
        );
        p.x_log = true;
        p.y_log = true;
        for (i, name) in ["exact", "dopri5", "dop853", "rk4"].iter().enumerate() {
            let pts: Vec<(f64, f64)> = entries
                .iter()
                .filter(|e| e.solver == *name)
                .map(|e| (e.seconds_per_curve, e.max_rel_error.max(1e-16)))
                .collect();
            p.series.push(Series::new(*name, pts, Mark::LinePoints, i));
        }
        p.save(svg)?;
    }
    Ok(())
}

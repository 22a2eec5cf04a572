//! `janssen scaling`: max(m_a/m) and its excess over 1 against column size, with the log–log
//! slope of the excess (library: [`janssen::continuum::scaling`]).

use crate::cli::predict::ModelArgs;
use crate::cli::util::{grain_from, sizes_sigma, Text};
use janssen::continuum::scaling::{self, Row, Slopes};
use janssen::error::{Error, Result};
use janssen::fit::readings::fmt_size;
use janssen::io::output::{check_distinct, write_all, Output};
use janssen::plot::xy::{Mark, Series, XyPlot};
use janssen::units::Grain;
use std::path::PathBuf;

/// Arguments of `janssen scaling`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Model file (models/*.toml), or the JSON report of `janssen fit --out fit.json` (its
    /// reverse-law parameters, per-series k as a k-by-diameter table, grain for lab sizes).
    #[arg(long)]
    pub model: PathBuf,
    /// Sizes in σ: a list 4,8,16, or START:STOP:n=N, START:STOP:log=N (geometric),
    /// START:STOP:step=S.
    #[arg(long, conflicts_with = "diameters_mm")]
    pub diameters: Option<String>,
    /// Sizes in millimetres (same syntax), converted with the model's [grain] or
    /// --grain-diameter-mm/--grain-mass-mg.
    #[arg(long)]
    pub diameters_mm: Option<String>,
    /// Grain diameter in mm for lab sizes (with --grain-mass-mg).
    #[arg(long)]
    pub grain_diameter_mm: Option<f64>,
    /// Grain mass in mg for lab sizes (with --grain-diameter-mm).
    #[arg(long)]
    pub grain_mass_mg: Option<f64>,
    /// Geometry, parameter overrides and solver.
    #[command(flatten)]
    pub model_args: ModelArgs,
    /// The table as CSV (diameter_over_sigma,max_ratio,excess,excess_analytic,h_star,h_d; with
    /// lab sizes also diameter_mm,h_star_mm,h_d_mm); `-` for stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Figure: excess vs D on log–log axes with the 1/D law (SVG); `-` for stdout.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Print the table and slopes as JSON on stdout instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Runs `janssen scaling`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    let out = Output::optional("--out", args.out.as_ref())?;
    let svg = Output::optional("--svg", args.svg.as_ref())?;
    let outs: Vec<&Output> = out.iter().chain(svg.iter()).collect();
    check_distinct(&outs)?;
    if args.json && outs.iter().any(|o| o.is_stdout()) {
        return Err(Error::input(
            "--json",
            "--json prints on stdout, and so does an output given as -",
            "send the other output to a file, or drop --json",
        ));
    }
    let file = janssen::fit::model_file::load_model(&args.model)?;
    let grain = grain_from(args.grain_diameter_mm, args.grain_mass_mg, Some(&file))?;
    let (ds, lab) = sizes_sigma(
        args.diameters.as_deref(),
        args.diameters_mm.as_deref(),
        ("--diameters", "--diameters-mm"),
        grain,
    )?;
    let lab_grain = if lab { grain } else { None };
    let ma = &args.model_args;
    let solver = ma.solver()?;
    // Builds each size's model with the flags' names in errors (first size first).
    let origin = args.model.display().to_string();
    let flag = if lab { "--diameters-mm" } else { "--diameters" };
    for &d in ds.iter().take(1) {
        crate::cli::predict::build_for(&file, &origin, d, ma, flag)?;
    }
    let rows = scaling::table(
        &file,
        &origin,
        &ds,
        ma.geometry()?,
        &ma.overrides()?,
        &solver,
    )?;
    let slopes = scaling::slopes(&rows);
    let mut items = Vec::new();
    if let Some(o) = &out {
        items.push((o, Ok(table_csv(&rows, lab_grain).into_bytes())));
    }
    if let Some(o) = &svg {
        items.push((
            o,
            figure(&file.name, &rows, lab_grain)
                .render()
                .map(String::into_bytes),
        ));
    }
    let text = Text {
        to_stderr: outs.iter().any(|o| o.is_stdout()),
        quiet,
    };
    if args.json {
        let v = scaling::ScalingReport::new(&file.name, &rows, lab_grain);
        crate::cli::util::print_out(&format!("{}\n", v.text()?));
    } else {
        text.result(&table_text(&rows, &slopes, lab_grain));
    }
    for w in write_all(items)? {
        text.chatter(&format!("wrote {w}\n"));
    }
    Ok(())
}

fn table_csv(rows: &[Row], grain: Option<Grain>) -> String {
    let mut text = String::from("diameter_over_sigma,max_ratio,excess,excess_analytic,h_star,h_d");
    text.push_str(if grain.is_some() {
        ",diameter_mm,h_star_mm,h_d_mm\n"
    } else {
        "\n"
    });
    for r in rows {
        text.push_str(&format!(
            "{},{},{:e},{:e},{},{}",
            r.diameter,
            r.max_ratio,
            r.excess,
            r.excess_analytic,
            r.h_star,
            r.h_d
                .map(|h| h.to_string())
                .unwrap_or_else(|| "none".into())
        ));
        if let Some(g) = grain {
            text.push_str(&format!(
                ",{},{},{}",
                g.sigma_to_mm(r.diameter),
                g.sigma_to_mm(r.h_star),
                r.h_d
                    .map(|h| g.sigma_to_mm(h).to_string())
                    .unwrap_or_else(|| "none".into())
            ));
        }
        text.push('\n');
    }
    text
}

fn table_text(rows: &[Row], slopes: &Slopes, grain: Option<Grain>) -> String {
    let mut t = format!(
        "{:>14} {:>16} {:>14} {:>14} {:>8} {:>10}{}\n",
        "D/σ",
        "max m_a/m",
        "excess",
        "Eq. maxan",
        "h*",
        "h_d",
        if grain.is_some() { "       D/mm" } else { "" }
    );
    for r in rows {
        t.push_str(&format!(
            "{:>13.6}{} {:>16.12} {:>14.6e} {:>14.6e} {:>8.3} {:>10}{}\n",
            r.diameter,
            if r.suppressed { "*" } else { " " },
            r.max_ratio,
            r.excess,
            r.excess_analytic,
            r.h_star,
            r.h_d
                .map(|h| format!("{h:.4}"))
                .unwrap_or_else(|| "none".into()),
            grain
                .map(|g| format!(" {:>10.2}", g.sigma_to_mm(r.diameter)))
                .unwrap_or_default()
        ));
    }
    if rows.iter().any(|r| r.suppressed) {
        t.push_str("  * D < anomaly_min_diameter: no wedge can form, F_c taken as 0 (paper SM)\n");
    }
    let fmt = |s: Option<f64>| {
        s.map(|v| format!("{v:.5}"))
            .unwrap_or_else(|| "n/a (fewer than 2 points with excess > 0)".into())
    };
    let (first, last) = match (rows.first(), rows.last()) {
        (Some(a), Some(b)) => (a.diameter, b.diameter),
        _ => return t,
    };
    t.push_str(&format!(
        "log-log slope of excess vs D: {} over D = {}..{}σ; {} over the large-D half (D >= {}σ); 1/D law: -1\n",
        fmt(slopes.all),
        fmt_size(first),
        fmt_size(last),
        fmt(slopes.large_half),
        slopes
            .large_half_from
            .map(fmt_size)
            .unwrap_or_else(|| "-".into())
    ));
    t
}

fn figure(name: &str, rows: &[Row], grain: Option<Grain>) -> XyPlot {
    let x = |d: f64| grain.map(|g| g.sigma_to_mm(d)).unwrap_or(d);
    let pts: Vec<(f64, f64)> = rows.iter().map(|r| (x(r.diameter), r.excess)).collect();
    let mut p = XyPlot::new(
        &format!("{name}: strength of the anomaly vs column size"),
        &match grain {
            Some(g) => format!("column diameter D / mm (σ = {} mm)", g.diameter_mm),
            None => "column diameter D / σ".into(),
        },
        "max(m_a/m) − 1",
    );
    p.x_log = true;
    p.y_log = true;
    p.series
        .push(Series::new("model (solver)", pts.clone(), Mark::Points, 0));
    p.series.push(Series::new(
        "Eq. maxan",
        rows.iter()
            .map(|r| (x(r.diameter), r.excess_analytic))
            .collect(),
        Mark::Line,
        1,
    ));
    if let Some(&(d_last, e_last)) = pts.iter().rev().find(|p| p.1 > 0.0) {
        p.series.push(Series::new(
            "∝ 1/D",
            rows.iter()
                .map(|r| (x(r.diameter), e_last * d_last / x(r.diameter)))
                .collect(),
            Mark::Dashed,
            6,
        ));
    }
    p
}

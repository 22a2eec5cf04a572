//! `janssen scaling`: max(m_a/m) and its excess over 1 against column size, with the log–log
//! slope of the excess (paper Eq. maxan predicts −1 for D ≫ bσ: excess ∝ n_c(D)/D²).

use crate::cli::predict::build_model;
use crate::cli::util::parse_list;
use crate::error::{Error, Result};
use crate::plot::xy::{Mark, Series, XyPlot};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `janssen scaling`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Model file (models/*.toml).
    #[arg(long)]
    pub model: PathBuf,
    /// Sizes in σ: a list `4,8,16` or `START:STOP:N`.
    #[arg(long)]
    pub diameters: String,
    /// Geometric spacing for START:STOP:N.
    #[arg(long)]
    pub log: bool,
    /// Geometry, parameter overrides and solver.
    #[command(flatten)]
    pub model_args: crate::cli::predict::ModelArgs,
    /// CSV: diameter_over_sigma,max_ratio,excess,excess_analytic,h_star,h_d.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// SVG: excess vs D on log–log axes with the 1/D law.
    #[arg(long)]
    pub svg: Option<PathBuf>,
}

/// One row of the scaling table.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Row {
    /// D/σ.
    pub diameter: f64,
    /// max(m_a/m).
    pub max_ratio: f64,
    /// max(m_a/m) − 1 from the deviation Δ(h*).
    pub excess: f64,
    /// Eq. maxan.
    pub excess_analytic: f64,
    /// h* (σ).
    pub h_star: f64,
    /// h_d (σ), None when it never returns to 1.
    pub h_d: Option<f64>,
    /// F_c taken as 0 because D < anomaly_min_diameter.
    pub suppressed: bool,
}

/// Least-squares slope of ln y against ln x over points with x, y > 0; None with < 2 points.
pub fn loglog_slope(pts: &[(f64, f64)]) -> Option<f64> {
    let v: Vec<(f64, f64)> = pts
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if v.len() < 2 {
        return None;
    }
    let n = v.len() as f64;
    let mx = v.iter().map(|p| p.0).sum::<f64>() / n;
    let my = v.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = v.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = v.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// Computes the scaling table.
pub fn table(args: &Args) -> Result<(Vec<Row>, String)> {
    let ds = parse_list(&args.diameters, "--diameters", args.log)?;
    if let Some(d) = ds.iter().find(|d| **d <= 0.0) {
        return Err(Error::input(
            "--diameters",
            format!("diameter {d} must be > 0"),
            "give sizes in σ, e.g. --diameters 50:100000:30 --log",
        ));
    }
    let solver = args.model_args.solver()?;
    let mut rows = Vec::with_capacity(ds.len());
    let mut name = String::new();
    for &d in &ds {
        let b = build_model(
            &args.model,
            d,
            args.model_args.geometry.as_deref(),
            &args.model_args.set,
        )?;
        name = b.file.name.clone();
        let s = b.model.summary(&solver)?;
        rows.push(Row {
            diameter: d,
            max_ratio: s.max_ratio,
            excess: s.excess,
            excess_analytic: s.excess_analytic,
            h_star: s.h_star,
            h_d: s.h_d,
            suppressed: s.anomaly_suppressed,
        });
    }
    Ok((rows, name))
}

/// Runs `janssen scaling`.
pub fn run(args: Args, _quiet: bool) -> Result<()> {
    let (rows, name) = table(&args)?;
    if let Some(out) = &args.out {
        let mut text =
            String::from("diameter_over_sigma,max_ratio,excess,excess_analytic,h_star,h_d\n");
        for r in &rows {
            text.push_str(&format!(
                "{},{},{:e},{:e},{},{}\n",
                r.diameter,
                r.max_ratio,
                r.excess,
                r.excess_analytic,
                r.h_star,
                r.h_d
                    .map(|h| h.to_string())
                    .unwrap_or_else(|| "none".into())
            ));
        }
        let mut w = crate::io::AtomicWriter::create(out)?;
        w.write_all(text.as_bytes())
            .map_err(|e| Error::io(out, e))?;
        w.commit()?;
    }
    println!(
        "{:>14} {:>16} {:>14} {:>14} {:>8} {:>10}",
        "D/σ", "max m_a/m", "excess", "Eq. maxan", "h*", "h_d"
    );
    for r in &rows {
        println!(
            "{:>13.6}{} {:>16.12} {:>14.6e} {:>14.6e} {:>8.3} {:>10}",
            r.diameter,
            if r.suppressed { "*" } else { " " },
            r.max_ratio,
            r.excess,
            r.excess_analytic,
            r.h_star,
            r.h_d
                .map(|h| format!("{h:.4}"))
                .unwrap_or_else(|| "none".into())
        );
    }
    if rows.iter().any(|r| r.suppressed) {
        println!("  * D < anomaly_min_diameter: no wedge can form, F_c taken as 0 (paper SM)");
    }
    let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.diameter, r.excess)).collect();
    let half = &pts[pts.len() / 2..];
    let fmt = |s: Option<f64>| {
        s.map(|v| format!("{v:.5}"))
            .unwrap_or_else(|| "n/a (fewer than 2 points with excess > 0)".into())
    };
    println!(
        "log-log slope of excess vs D: {} over D = {}..{}σ; {} over the large-D half (D >= {}σ); 1/D law: -1",
        fmt(loglog_slope(&pts)),
        rows[0].diameter,
        rows[rows.len() - 1].diameter,
        fmt(loglog_slope(half)),
        half[0].0
    );
    if let Some(svg) = &args.svg {
        let mut p = XyPlot::new(
            &format!("{name}: strength of the anomaly vs column size"),
            "column diameter D / σ",
            "max(m_a/m) − 1",
        );
        p.x_log = true;
        p.y_log = true;
        p.series
            .push(Series::new("model (solver)", pts.clone(), Mark::Points, 0));
        p.series.push(Series::new(
            "Eq. maxan",
            rows.iter()
                .map(|r| (r.diameter, r.excess_analytic))
                .collect(),
            Mark::Line,
            1,
        ));
        if let Some(&(d_last, e_last)) = pts.iter().rev().find(|p| p.1 > 0.0) {
            p.series.push(Series::new(
                "∝ 1/D",
                rows.iter()
                    .map(|r| (r.diameter, e_last * d_last / r.diameter))
                    .collect(),
                Mark::Dashed,
                6,
            ));
        }
        p.save(svg)?;
    }
    Ok(())
}

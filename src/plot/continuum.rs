//! Figures of the continuum model: m_a/m vs h for several D (paper Fig. 1c/2a analogue), the
//! characteristic heights h_a, h*, h_d vs D (Fig. 1d/2b), and the 1/D law (Fig. 4).

use crate::continuum::{load_and_build, ModelSpec, Solver};
use crate::error::Result;
use crate::plot::xy::{Corner, Mark, Series, XyPlot};
use std::path::Path;

/// m_a/m vs h for each diameter of `diameters`, from the model file at `model`.
pub fn ratio_curves(model: &Path, diameters: &[f64], h_max: f64, out: &Path) -> Result<()> {
    let hs: Vec<f64> = (1..=800).map(|i| h_max * i as f64 / 800.0).collect();
    let mut name = String::new();
    let mut p = XyPlot::new("", "filling height h / σ", "m_a / m");
    for (i, &d) in diameters.iter().enumerate() {
        let b = load_and_build(
            model,
            &ModelSpec {
                size: d,
                ..ModelSpec::default()
            },
        )?;
        name = b.file.name.clone();
        let r = b.model.ratio(&hs, &Solver::default())?;
        p.series.push(Series::new(
            format!("D = {d}σ"),
            hs.iter().copied().zip(r).collect(),
            Mark::Line,
            i,
        ));
    }
    p.title = format!("{name}: apparent over added mass (continuum model)");
    p.h_lines.push((1.0, "m_a = m".into()));
    p.save(out)
}

/// h_a, h* and h_d vs D (h_d only where it exists).
pub fn characteristic_heights(model: &Path, diameters: &[f64], out: &Path) -> Result<()> {
    let mut ha = Vec::new();
    let mut hs = Vec::new();
    let mut hd = Vec::new();
    let mut name = String::new();
    for &d in diameters {
        let b = load_and_build(
            model,
            &ModelSpec {
                size: d,
                ..ModelSpec::default()
            },
        )?;
        name = b.file.name.clone();
        let s = b.model.summary(&Solver::default())?;
        if s.excess > 0.0 {
            ha.push((d, s.h_a));
            hs.push((d, s.h_star));
            if let Some(h) = s.h_d {
                hd.push((d, h));
            }
        }
    }
    let mut p = XyPlot::new(
        &format!("{name}: characteristic heights vs diameter"),
        "column diameter D / σ",
        "height / σ",
    );
    p.x_log = true;
    p.series
        .push(Series::new("h_a (m_a/m leaves 1)", ha, Mark::LinePoints, 0));
    p.series.push(Series::new(
        "h* (maximum of m_a/m)",
        hs,
        Mark::LinePoints,
        1,
    ));
    p.series.push(Series::new(
        "h_d (m_a/m back to 1)",
        hd,
        Mark::LinePoints,
        2,
    ));
    p.legend = Corner::LowerRight;
    p.save(out)
}

/// The work–precision figure of the Σ(z) solvers: max relative error of m_a/m against wall
/// time per curve. Its x axis is a timing (it changes from run to run); `source` says where the
/// table came from when it was not measured just now.
pub fn work_precision(
    entries: &[crate::continuum::accuracy::Entry],
    diameter: f64,
    source: &str,
) -> XyPlot {
    let mut p = XyPlot::new(
        &format!(
            "Work–precision of the Σ(z) solvers (D = {diameter}σ; timings{})",
            if source.is_empty() {
                ", vary run to run".to_string()
            } else {
                format!(", {source}")
            }
        ),
        "wall time per curve / s (a timing on this machine)",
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
    p
}

//! Figures of the continuum model made from a model file: m_a/m vs h for several D (paper
//! Fig. 1c/2a analogue) and the characteristic heights h_a, h*, h_d vs D (Fig. 1d/2b).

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

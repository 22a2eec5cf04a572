//! Figures of the continuum model: the curve of one prediction (`janssen predict`) and the
//! solvers' work–precision figure. The model-file figures (curves and heights for several D)
//! are in `figures::curves`.

use crate::continuum::{Built, Solver, Summary};
use crate::error::Result;
use crate::plot::xy::{Mark, Series, XyPlot};
use crate::units::Grain;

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
    for (i, kind) in crate::continuum::SolverKind::ALL.iter().enumerate() {
        let name = kind.name();
        let pts: Vec<(f64, f64)> = entries
            .iter()
            .filter(|e| e.solver == *kind)
            .map(|e| (e.seconds_per_curve, e.max_rel_error.max(1e-16)))
            .collect();
        p.series.push(Series::new(name, pts, Mark::LinePoints, i));
    }
    p
}

/// The figure of `janssen predict`: m_a/m(h) with h_a, h*, h_d marked (mm with a grain).
pub fn prediction_figure(
    b: &Built,
    s: &Summary,
    solver: &Solver,
    rows: &[[f64; 4]],
    h_max: f64,
    grain: Option<Grain>,
) -> Result<XyPlot> {
    let m = &b.model;
    let x = |h: f64| grain.map(|g| g.sigma_to_mm(h)).unwrap_or(h);
    let mut p = XyPlot::new(
        &format!(
            "{}: m_a/m vs filling height, {} {}",
            b.file.name,
            m.column.geometry,
            crate::fit::prediction::size_label(m, grain)
        ),
        &match grain {
            Some(g) => format!("filling height h / mm (σ = {} mm)", g.diameter_mm),
            None => "filling height h / σ".into(),
        },
        "m_a / m",
    );
    p.series.push(Series::new(
        format!("model ({})", solver.name()),
        rows.iter().map(|r| (x(r[0]), r[3])).collect(),
        Mark::Line,
        0,
    ));
    p.h_lines.push((1.0, "m_a = m (hydrostatic)".into()));
    p.v_lines.push((x(s.h_a), "h_a".into()));
    p.v_lines.push((x(s.h_star), "h*".into()));
    if let Some(hd) = s.h_d {
        if hd <= h_max {
            p.v_lines.push((x(hd), "h_d".into()));
        }
    }
    Ok(p)
}

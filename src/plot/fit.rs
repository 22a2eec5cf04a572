//! The fit figure: readings m_a/m vs h with error bars, the fitted curve per series, the
//! m_a = m line, and a residual panel (weighted residuals vs h).

use super::style::{svg_string, SIZE};
use super::xy::{Corner, Mark, Series, XyPlot};
use crate::error::Result;
use crate::fit::job::FitRun;
use std::path::Path;

pub use crate::fit::job::FitPanelSeries;

/// Writes the two-panel figure to `path`; `title` names the law, `residual_label` the
/// residual's units (heights in σ).
pub fn fit_figure(
    path: impl AsRef<Path>,
    title: &str,
    series: &[FitPanelSeries],
    residual_label: &str,
) -> Result<()> {
    let svg = fit_figure_svg(title, "filling height h (σ)", series, residual_label)?;
    crate::io::write_atomic(path, svg.as_bytes())
}

/// The two-panel figure as SVG text; `x_label` names the height axis and its unit.
pub fn fit_figure_svg(
    title: &str,
    x_label: &str,
    series: &[FitPanelSeries],
    residual_label: &str,
) -> Result<String> {
    let mut top = XyPlot::new(title, x_label, "m_a / m");
    let mut bottom = XyPlot::new("", x_label, residual_label);
    top.h_lines.push((1.0, "m_a = m".into()));
    bottom.h_lines.push((0.0, String::new()));
    bottom.legend = Corner::UpperRight;
    for (i, s) in series.iter().enumerate() {
        let pts: Vec<(f64, f64)> = s.data.iter().map(|d| (d.0, d.1)).collect();
        let err: Vec<f64> = s.data.iter().map(|d| d.2).collect();
        let mut data = Series::new(format!("{} readings", s.name), pts, Mark::Points, i);
        if err.iter().any(|e| *e > 0.0) {
            data = data.with_errors(err);
        }
        top.series.push(data);
        top.series.push(Series::new(
            format!("{} fit", s.name),
            s.curve.clone(),
            Mark::Line,
            i,
        ));
        bottom
            .series
            .push(Series::new("", s.residuals.clone(), Mark::Points, i));
    }
    let x_max = series
        .iter()
        .flat_map(|s| s.data.iter().map(|d| d.0))
        .fold(0.0, f64::max)
        * 1.03;
    top.x_range = Some((0.0, x_max.max(1.0)));
    // Head room above the data for the legend (upper right).
    let (lo, hi) = series
        .iter()
        .flat_map(|s| s.data.iter().map(|d| (d.1 - d.2, d.1 + d.2)))
        .fold((1.0_f64, 1.0_f64), |(a, b), (l, h)| (a.min(l), b.max(h)));
    let span = (hi - lo).max(0.05);
    top.y_range = Some((lo - 0.05 * span, hi + 0.45 * span));
    bottom.x_range = top.x_range;
    let size = (SIZE.0, SIZE.1 + 260);
    svg_string(size, |root| {
        let (a, b) = root.split_vertically(SIZE.1 as i32);
        top.draw_into(&a)?;
        bottom.draw_into(&b)
    })
}

/// The figure of a finished fit ([`FitRun`]): its panels and labels drawn as SVG text.
pub fn fit_run_svg(run: &FitRun) -> Result<String> {
    let (t, x, r) = run.figure_labels();
    fit_figure_svg(&t, &x, &run.panels()?, &r)
}

//! Figures of 3D LAMMPS deposition runs: m_a/m vs fill height, and wall friction vs depth.

use crate::error::Result;
use crate::plot::style::{color, e2s, svg_string, FONT, SIZE};
use plotters::prelude::*;
use std::path::Path;

pub use crate::lammps::series::{ProfileSeries, RatioSeries};

fn bounds(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if lo.is_finite() && hi > lo {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    } else {
        (0.0, 1.0)
    }
}

/// m_a/m vs h for several runs, with the hydrostatic line m_a/m = 1. Filled markers and the
/// line: settled records; hollow markers: records whose run hit the step cap (only those inside
/// the settled records' range are drawn).
pub fn ratio_vs_height(path: impl AsRef<Path>, series: &[RatioSeries]) -> Result<()> {
    let svg = ratio_vs_height_svg(series)?;
    crate::io::write_atomic(path, svg.as_bytes())
}

/// [`ratio_vs_height`] as SVG text.
pub fn ratio_vs_height_svg(series: &[RatioSeries]) -> Result<String> {
    let (x0, x1) = bounds(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    // The y range follows the settled records: an unsettled one can have a grain hitting the
    // floor (m_a/m of 10 or more) and would flatten the curve; such points are left out.
    let any_settled = series.iter().any(|s| s.points.iter().any(|p| p.2));
    let (y0, y1) = bounds(
        series
            .iter()
            .flat_map(|s| s.points.iter().filter(|p| p.2 || !any_settled).map(|p| p.1))
            .chain([1.0]),
    );
    let inside = move |p: &&(f64, f64, bool)| p.1 >= y0 && p.1 <= y1;
    svg_string(SIZE, |root| {
        let mut ch = ChartBuilder::on(root)
            .caption(
                "3D sequential deposition (LAMMPS): apparent / added mass",
                (FONT, 22),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(x0.max(0.0)..x1, y0..y1)
            .map_err(e2s)?;
        ch.configure_mesh()
            .x_desc("fill height h / σ")
            .y_desc("m_a / m")
            .label_style((FONT, 16))
            .draw()
            .map_err(e2s)?;
        ch.draw_series(LineSeries::new([(x0.max(0.0), 1.0), (x1, 1.0)], BLACK))
            .map_err(e2s)?
            .label("hydrostatic m_a = m")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK));
        for (k, s) in series.iter().enumerate() {
            let c = color(k);
            ch.draw_series(LineSeries::new(
                s.points
                    .iter()
                    .filter(|p| p.2 || !any_settled)
                    .map(|p| (p.0, p.1)),
                c.mix(0.5).stroke_width(1),
            ))
            .map_err(e2s)?
            .label(s.label.clone())
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, c.filled()));
            ch.draw_series(s.points.iter().filter(inside).map(|p| {
                let style = if p.2 { c.filled() } else { c.stroke_width(1) };
                Circle::new((p.0, p.1), 3, style)
            }))
            .map_err(e2s)?;
        }
        ch.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font((FONT, 15))
            .position(SeriesLabelPosition::LowerRight)
            .draw()
            .map_err(e2s)?;
        Ok(())
    })
}

/// ⟨F_w⟩ vs depth for several dumps, with ±1 standard error bars and the zero line.
pub fn wall_force_vs_depth(path: impl AsRef<Path>, series: &[ProfileSeries]) -> Result<()> {
    let svg = wall_force_vs_depth_svg(series)?;
    crate::io::write_atomic(path, svg.as_bytes())
}

/// [`wall_force_vs_depth`] as SVG text: the common figure style
/// ([`crate::plot::xy::XyPlot`]), one colour per filling height, solid for the first column
/// size and dashed for the next (the label's `D = …`), headroom above the data for the legend.
pub fn wall_force_vs_depth_svg(series: &[ProfileSeries]) -> Result<String> {
    use crate::plot::xy::{Mark, Series, XyPlot};
    let (x0, x1) = bounds(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let (y0, y1) = bounds(
        series
            .iter()
            .flat_map(|s| s.points.iter().flat_map(|p| [p.1 - p.2, p.1 + p.2]))
            .chain([0.0]),
    );
    let mut p = XyPlot::new(
        "3D LAMMPS: vertical wall friction per wall grain (+ = up)",
        "depth below the pile top z / σ",
        "⟨F_w⟩ / Mg",
    );
    p.x_range = Some((x0.max(0.0), x1));
    // the legend (one line per series) goes above the data
    p.y_range = Some((y0, y1 + (y1 - y0) * (0.1 + 0.07 * series.len() as f64)));
    p.h_lines.push((0.0, String::new()));
    let size_of = |label: &str| label.split(',').next().unwrap_or("").to_string();
    let mut sizes: Vec<String> = vec![];
    let mut per_size: Vec<usize> = vec![];
    for s in series {
        let d = size_of(&s.label);
        let k = match sizes.iter().position(|x| *x == d) {
            Some(k) => k,
            None => {
                sizes.push(d);
                per_size.push(0);
                sizes.len() - 1
            }
        };
        let colour = per_size[k];
        per_size[k] += 1;
        p.series.push(
            Series::new(
                s.label.clone(),
                s.points.iter().map(|q| (q.0, q.1)).collect(),
                if k % 2 == 0 { Mark::Line } else { Mark::Dashed },
                colour,
            )
            .with_errors(s.points.iter().map(|q| q.2).collect()),
        );
    }
    p.render()
}

//! A small, general x–y figure: lines, markers, error bars, reference lines, linear or log axes.
//! Most of the project's panels are instances of it.

use super::style::{color, e2s, svg_string, FONT, SIZE};
use crate::error::Result;
use plotters::coord::combinators::WithKeyPoints;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// A polyline.
    Line,
    /// A dashed polyline.
    Dashed,
    /// Circles.
    Points,
    /// Polyline with circles.
    LinePoints,
}

/// One data series.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text (empty: not in the legend).
    pub label: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
    /// Optional symmetric y error bars, one per point.
    pub y_err: Option<Vec<f64>>,
    /// How it is drawn.
    pub mark: Mark,
    /// Palette index.
    pub color: usize,
}

impl Series {
    /// A series with a label, points, a mark and a palette colour.
    pub fn new(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        mark: Mark,
        color: usize,
    ) -> Self {
        Series {
            label: label.into(),
            points,
            y_err: None,
            mark,
            color,
        }
    }
    /// Adds symmetric y error bars.
    pub fn with_errors(mut self, err: Vec<f64>) -> Self {
        self.y_err = Some(err);
        self
    }
}

/// A figure with one panel.
#[derive(Debug, Clone, Default)]
pub struct XyPlot {
    /// Title on top.
    pub title: String,
    /// x-axis label, with units.
    pub x_label: String,
    /// y-axis label, with units.
    pub y_label: String,
    /// Log x axis.
    pub x_log: bool,
    /// Log y axis.
    pub y_log: bool,
    /// Data.
    pub series: Vec<Series>,
    /// Horizontal reference lines (y, label).
    pub h_lines: Vec<(f64, String)>,
    /// Vertical reference lines (x, label).
    pub v_lines: Vec<(f64, String)>,
    /// Fixed x range (else from data).
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range (else from data).
    pub y_range: Option<(f64, f64)>,
    /// Legend corner.
    pub legend: Corner,
}

/// Where a legend sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Corner {
    /// The corner whose legend box covers the fewest data (points, line samples and error
    /// bars), as matplotlib's `loc="best"`; ties go to upper right, upper left, lower right,
    /// lower left in that order.
    #[default]
    Best,
    /// Upper right.
    UpperRight,
    /// Lower right.
    LowerRight,
    /// Lower left.
    LowerLeft,
    /// Upper left.
    UpperLeft,
    /// Middle of the left edge (chosen by `Best` only when it covers fewer data than every
    /// corner).
    MiddleLeft,
    /// Middle of the right edge.
    MiddleRight,
}

impl Corner {
    fn position(self) -> SeriesLabelPosition {
        match self {
            Corner::Best | Corner::UpperRight => SeriesLabelPosition::UpperRight,
            Corner::LowerRight => SeriesLabelPosition::LowerRight,
            Corner::LowerLeft => SeriesLabelPosition::LowerLeft,
            Corner::UpperLeft => SeriesLabelPosition::UpperLeft,
            Corner::MiddleLeft => SeriesLabelPosition::MiddleLeft,
            Corner::MiddleRight => SeriesLabelPosition::MiddleRight,
        }
    }
}

impl XyPlot {
    /// An empty plot with title and axis labels.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        XyPlot {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Default::default()
        }
    }

    fn data_range(
        &self,
        pick: impl Fn(&(f64, f64)) -> f64,
        log: bool,
        with_err: bool,
    ) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for s in &self.series {
            for (i, p) in s.points.iter().enumerate() {
                let v = pick(p);
                let e = if with_err {
                    s.y_err.as_ref().map(|e| e[i]).unwrap_or(0.0)
                } else {
                    0.0
                };
                for w in [v - e, v + e] {
                    if w.is_finite() && (!log || w > 0.0) {
                        lo = lo.min(w);
                        hi = hi.max(w);
                    }
                }
            }
        }
        if !lo.is_finite() {
            return if log { (1.0, 10.0) } else { (0.0, 1.0) };
        }
        if log {
            let (a, b) = (lo.log10(), hi.log10());
            let pad = ((b - a) * 0.05).max(0.05);
            (10f64.powf(a - pad), 10f64.powf(b + pad))
        } else {
            let pad = ((hi - lo) * 0.05).max(1e-12 * hi.abs().max(1.0));
            (lo - pad, hi + pad)
        }
    }

    /// The legend's corner: [`XyPlot::legend`], with [`Corner::Best`] resolved against the data
    /// as drawn in `chart`.
    fn legend_corner<X, Y>(&self, chart: &ChartContext<SVGBackend, Cartesian2d<X, Y>>) -> Corner
    where
        X: Ranged<ValueType = f64>,
        Y: Ranged<ValueType = f64>,
    {
        if self.legend != Corner::Best {
            return self.legend;
        }
        let rows = self.series.iter().filter(|s| !s.label.is_empty()).count()
            + self.h_lines.iter().filter(|h| !h.1.is_empty()).count();
        let chars = self
            .series
            .iter()
            .map(|s| s.label.chars().count())
            .chain(self.h_lines.iter().map(|h| h.1.chars().count()))
            .max()
            .unwrap_or(0);
        // the legend's size in pixels at the 15 px label font (plotters' layout, roughly)
        let (w, h) = (40 + 8 * chars as i32, 12 + 19 * rows as i32);
        let (px, py) = chart.plotting_area().get_pixel_range();
        // every place a datum is drawn: points, error-bar ends, and samples along lines
        let mut marks: Vec<(i32, i32)> = Vec::new();
        for s in &self.series {
            for (i, &(x, y)) in s.points.iter().enumerate() {
                marks.push(chart.backend_coord(&(x, y)));
                if let Some(e) = s
                    .y_err
                    .as_ref()
                    .and_then(|e| e.get(i))
                    .filter(|e| e.is_finite())
                {
                    marks.push(chart.backend_coord(&(x, y - e)));
                    marks.push(chart.backend_coord(&(x, y + e)));
                }
            }
            if s.mark != Mark::Points {
                for w2 in s.points.windows(2) {
                    let (a, b) = (chart.backend_coord(&w2[0]), chart.backend_coord(&w2[1]));
                    for k in 1..10 {
                        let t = k as f64 / 10.0;
                        marks.push((
                            a.0 + (t * (b.0 - a.0) as f64) as i32,
                            a.1 + (t * (b.1 - a.1) as f64) as i32,
                        ));
                    }
                }
            }
        }
        best_corner(&marks, (px, py), (w, h))
    }

    /// Renders to an SVG file (atomically).
    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        crate::io::write_atomic(path, self.render()?.as_bytes())
    }

    /// Renders the figure as SVG text.
    pub fn render(&self) -> Result<String> {
        let xr = self
            .x_range
            .unwrap_or_else(|| self.data_range(|p| p.0, self.x_log, false));
        let mut yr = self
            .y_range
            .unwrap_or_else(|| self.data_range(|p| p.1, self.y_log, true));
        if self.y_range.is_none() {
            for (y, _) in &self.h_lines {
                if !self.y_log || *y > 0.0 {
                    yr.0 = yr.0.min(*y);
                    yr.1 = yr.1.max(*y);
                }
            }
        }
        svg_string(SIZE, |root| match (self.x_log, self.y_log) {
            (false, false) => self.draw(root, xr.0..xr.1, yr.0..yr.1),
            (true, false) => self.draw(root, log_axis(xr), yr.0..yr.1),
            (false, true) => self.draw(root, xr.0..xr.1, log_axis(yr)),
            (true, true) => self.draw(root, log_axis(xr), log_axis(yr)),
        })
    }

    /// Draws into an existing area (for multi-panel figures).
    pub fn draw_into(
        &self,
        area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    ) -> std::result::Result<(), String> {
        let xr = self
            .x_range
            .unwrap_or_else(|| self.data_range(|p| p.0, self.x_log, false));
        let yr = self
            .y_range
            .unwrap_or_else(|| self.data_range(|p| p.1, self.y_log, true));
        match (self.x_log, self.y_log) {
            (false, false) => self.draw(area, xr.0..xr.1, yr.0..yr.1),
            (true, false) => self.draw(area, log_axis(xr), yr.0..yr.1),
            (false, true) => self.draw(area, xr.0..xr.1, log_axis(yr)),
            (true, true) => self.draw(area, log_axis(xr), log_axis(yr)),
        }
    }

    fn draw<X, Y>(
        &self,
        root: &DrawingArea<SVGBackend, plotters::coord::Shift>,
        xr: X,
        yr: Y,
    ) -> std::result::Result<(), String>
    where
        X: AsRangedCoord<Value = f64>,
        Y: AsRangedCoord<Value = f64>,
        X::CoordDescType: ValueFormatter<f64>,
        Y::CoordDescType: ValueFormatter<f64>,
    {
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FONT, 22))
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(72)
            .build_cartesian_2d(xr, yr)
            .map_err(e2s)?;
        let (xl, yl) = (self.x_log, self.y_log);
        let fx = move |v: &f64| tick(*v, xl);
        let fy = move |v: &f64| tick(*v, yl);
        chart
            .configure_mesh()
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(e2s)?;
        let (x0, x1) = {
            let r = chart.x_range();
            (r.start, r.end)
        };
        let (y0, y1) = {
            let r = chart.y_range();
            (r.start, r.end)
        };
        for (y, label) in &self.h_lines {
            let s = chart
                .draw_series(DashedLineSeries::new(
                    vec![(x0, *y), (x1, *y)],
                    6,
                    4,
                    RGBColor(90, 90, 90).stroke_width(1),
                ))
                .map_err(e2s)?;
            if !label.is_empty() {
                s.label(label.clone()).legend(|(x, y)| {
                    let grey = RGBColor(90, 90, 90);
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (6, 0)], grey)
                        + PathElement::new(vec![(10, 0), (16, 0)], grey)
                });
            }
        }
        for (i, (x, label)) in self.v_lines.iter().enumerate() {
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(*x, y0), (*x, y1)],
                    3,
                    3,
                    RGBColor(150, 150, 150).stroke_width(1),
                ))
                .map_err(e2s)?;
            if !label.is_empty() {
                let frac = 0.97 - 0.05 * (i % 3) as f64;
                let ypos = if chart.y_range().start > 0.0 && self.y_log {
                    (y0.ln() + frac * (y1.ln() - y0.ln())).exp()
                } else {
                    y0 + frac * (y1 - y0)
                };
                chart
                    .draw_series(std::iter::once(Text::new(
                        label.clone(),
                        (*x, ypos),
                        (FONT, 14).into_font().color(&RGBColor(80, 80, 80)),
                    )))
                    .map_err(e2s)?;
            }
        }
        for s in &self.series {
            let c = color(s.color);
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
            if let Some(err) = &s.y_err {
                chart
                    .draw_series(
                        s.points
                            .iter()
                            .zip(err)
                            .filter(|(p, e)| p.1.is_finite() && e.is_finite())
                            .map(|(&(x, y), &e)| {
                                ErrorBar::new_vertical(x, y - e, y, y + e, c.stroke_width(1), 6)
                            }),
                    )
                    .map_err(e2s)?;
            }
            if s.mark == Mark::LinePoints {
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))
                    .map_err(e2s)?;
            }
            let anno = match s.mark {
                Mark::Line | Mark::LinePoints => chart
                    .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
                    .map_err(e2s)?,
                Mark::Dashed => chart
                    .draw_series(DashedLineSeries::new(pts.clone(), 8, 5, c.stroke_width(2)))
                    .map_err(e2s)?,
                Mark::Points => chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 4, c.filled())))
                    .map_err(e2s)?,
            };
            if !s.label.is_empty() {
                let a = anno.label(s.label.clone());
                match s.mark {
                    Mark::Points => {
                        a.legend(move |(x, y)| Circle::new((x + 10, y), 4, c.filled()));
                    }
                    // a dashed line in the plot is a dashed sample in the legend
                    Mark::Dashed => {
                        a.legend(move |(x, y)| {
                            EmptyElement::at((x, y))
                                + PathElement::new(vec![(0, 0), (8, 0)], c.stroke_width(2))
                                + PathElement::new(vec![(12, 0), (20, 0)], c.stroke_width(2))
                        });
                    }
                    Mark::Line | Mark::LinePoints => {
                        a.legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                        });
                    }
                }
            }
        }
        let corner = self.legend_corner(&chart);
        if self.series.iter().any(|s| !s.label.is_empty())
            || self.h_lines.iter().any(|h| !h.1.is_empty())
        {
            chart
                .configure_series_labels()
                .position(corner.position())
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(180, 180, 180))
                .label_font((FONT, 15))
                .draw()
                .map_err(e2s)?;
        }
        Ok(())
    }
}

/// The corner where a legend box of `size` (pixels) inside the plot area covers the fewest
/// `marks` (pixel positions of drawn data); ties go to upper right, upper left, lower right,
/// lower left, then the middles of the right and left edges.
fn best_corner(
    marks: &[(i32, i32)],
    area: (std::ops::Range<i32>, std::ops::Range<i32>),
    size: (i32, i32),
) -> Corner {
    let ((px, py), (w, h)) = (area, size);
    let m = 10; // plotters' legend margin
    let boxes = [
        (Corner::UpperRight, px.end - m - w, py.start + m),
        (Corner::UpperLeft, px.start + m, py.start + m),
        (Corner::LowerRight, px.end - m - w, py.end - m - h),
        (Corner::LowerLeft, px.start + m, py.end - m - h),
        (
            Corner::MiddleRight,
            px.end - m - w,
            (py.start + py.end - h) / 2,
        ),
        (
            Corner::MiddleLeft,
            px.start + m,
            (py.start + py.end - h) / 2,
        ),
    ];
    let covered = |&(_, x0, y0): &(Corner, i32, i32)| {
        marks
            .iter()
            .filter(|&&(x, y)| x >= x0 && x <= x0 + w && y >= y0 && y <= y0 + h)
            .count()
    };
    boxes
        .iter()
        .min_by_key(|b| covered(b))
        .map(|b| b.0)
        .unwrap_or(Corner::UpperRight)
}

/// Ticks of a log axis from `lo` to `hi`: every power of ten over many decades; 1, 2, 5 × 10ᵏ
/// over two or three; 1, 2, 3, 4, 5, 6, 8 × 10ᵏ inside about one decade (at least two ticks,
/// so an axis from 2.6σ to 9σ is numbered too). No minor grid: the numbers are the grid.
pub fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return vec![];
    }
    let decades = (hi / lo).log10();
    let sets: [&[f64]; 4] = [
        &[1.0],
        &[1.0, 2.0, 5.0],
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0],
        &[1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
    ];
    let first = if decades > 3.0 {
        0
    } else if decades > 1.3 {
        1
    } else {
        2
    };
    let (e0, e1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let mut out = vec![];
    for set in &sets[first..] {
        out = (e0..=e1)
            .flat_map(|e| set.iter().map(move |m| m * 10f64.powi(e)))
            .filter(|v| *v >= lo * (1.0 - 1e-12) && *v <= hi * (1.0 + 1e-12))
            .collect();
        if out.len() >= 2 {
            break;
        }
    }
    // many decades: every other power so the labels do not collide
    let mut step = 1;
    while out.len() / step > 12 {
        step += 1;
    }
    out.into_iter().step_by(step).collect()
}

/// A log axis numbered by [`log_ticks`].
fn log_axis(r: (f64, f64)) -> WithKeyPoints<LogCoord<f64>> {
    (r.0..r.1).log_scale().with_key_points(log_ticks(r.0, r.1))
}

/// Tick label: compact numbers ("0.02", "3", "100"; "1e-6" for powers of ten far from 1 on
/// log axes, "1.0e-6" for tiny or huge values on linear ones).
pub fn tick(v: f64, log: bool) -> String {
    if log {
        let e = v.log10();
        if (e - e.round()).abs() < 1e-6 {
            let e = e.round() as i32;
            return if (-3..=4).contains(&e) {
                format!("{}", 10f64.powi(e))
            } else {
                format!("1e{e}")
            };
        }
    }
    // Ticks a rounding error away from zero (e.g. −2.8e-17 on a range symmetric about 0).
    if v.abs() < 1e-14 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.1e}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// Linear coordinate alias, for callers that build their own charts.
pub type Lin = RangedCoordf64;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_axes_are_numbered_inside_a_decade_and_across_many() {
        let close = |a: &[f64], b: &[f64]| {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12 * y)
        };
        // the Fig. 4 analogue: D from 2.6σ to 9.2σ, excess from 0.005 to 0.16
        let x = log_ticks(2.6, 9.2);
        assert!(close(&x, &[3.0, 4.0, 5.0, 6.0, 8.0]), "{x:?}");
        let y = log_ticks(0.005, 0.16);
        assert!(close(&y, &[0.005, 0.01, 0.02, 0.05, 0.1]), "{y:?}");
        let labels: Vec<String> = y.iter().map(|v| tick(*v, true)).collect();
        assert_eq!(labels, ["0.005", "0.01", "0.02", "0.05", "0.1"]);
        // seventeen decades: powers of ten, thinned to at most twelve labels
        let w = log_ticks(1e-17, 1.0);
        assert!(w.len() <= 12 && w.len() >= 6, "{w:?}");
        assert_eq!(tick(1e-12, true), "1e-12");
        assert!(log_ticks(0.0, 1.0).is_empty());
    }

    #[test]
    fn best_corner_avoids_the_data() {
        // a 400 × 300 px area from (100, 50); the legend box is 120 × 60 px
        let area = (100..500, 50..350);
        let size = (120, 60);
        // nothing drawn: the first corner (upper right)
        assert_eq!(best_corner(&[], area.clone(), size), Corner::UpperRight);
        // a curve that falls from the upper left to the lower right, as Fig. 2a's drop:
        // the upper right and lower left are free; the upper right wins the tie
        let diag: Vec<(i32, i32)> = (0..=40).map(|k| (100 + 10 * k, 50 + 7 * k + 3)).collect();
        assert_eq!(best_corner(&diag, area.clone(), size), Corner::UpperRight);
        // data along the top and down the right edge: the lower left is the only free corner
        let mut edge: Vec<(i32, i32)> = (0..=40).map(|k| (100 + 10 * k, 70)).collect();
        edge.extend((0..=30).map(|k| (470, 50 + 10 * k)));
        assert_eq!(best_corner(&edge, area.clone(), size), Corner::LowerLeft);
        // curves through all four corners (an X): the middle of an edge is free
        let mut x: Vec<(i32, i32)> = (0..=40).map(|k| (100 + 10 * k, 50 + 7 * k + 10)).collect();
        x.extend((0..=40).map(|k| (100 + 10 * k, 340 - 7 * k)));
        assert_eq!(best_corner(&x, area, size), Corner::MiddleRight);
    }
}

//! DEM figures: a snapshot of the disks in the slot (coloured by contact count, with the
//! force network) and the
//! accuracy-vs-cost figure of `janssen accuracy dem`.

use crate::dem::snapshot_view::SnapshotView;
use crate::error::Result;
use crate::plot::style::{color, e2s, render_svg, svg_string, FONT, SIZE};
use plotters::prelude::*;
use std::path::Path;

/// Draws the grains to scale, the walls, and a title with the step and kinetic energy (3D:
/// a side view, x against z, of the spheres in the cylinder).
pub fn snapshot(view: &SnapshotView, title: &str, path: &Path) -> Result<()> {
    let n = view.x.len();
    let off = if view.three_d { 0.5 * view.width } else { 0.0 };
    let hx = |i: usize| view.x[i] + off;
    let w = view.width;
    let top = view.top.max(1.0);
    let (x0, x1) = (-0.5, w + 0.5);
    let (y0, y1) = (-0.5, top + 0.5 + 0.35 * (w + 1.0)); // headroom for the legend
                                                         // Keep σ square: pick the figure height from the aspect ratio.
    let plot_w = 560.0;
    let plot_h = (plot_w * (y1 - y0) / (x1 - x0)).clamp(200.0, 1400.0);
    let size = (plot_w as u32 + 140, plot_h as u32 + 110);
    let mut ncont = vec![0usize; n];
    let contacts = &view.contacts;
    // Force network: pair contacts as segments between centres, width ∝ |F_n|; the strongest
    // 5 % (paper Fig. 2c/d) in a second colour.
    let mut chains: Vec<(usize, usize, f64)> = contacts
        .iter()
        .filter_map(|&(i, j, f)| j.map(|j| (i, j, f)))
        .collect();
    chains.sort_by(|a, b| b.2.partial_cmp(&a.2).unwrap_or(std::cmp::Ordering::Equal));
    let fmax = chains.first().map(|c| c.2).unwrap_or(1.0).max(1e-300);
    let n_top = (chains.len() as f64 * 0.05).ceil() as usize;
    for &(i, j, _) in contacts {
        ncont[i] += 1;
        if let Some(j) = j {
            ncont[j] += 1;
        }
    }
    render_svg(path, size, |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, (FONT, 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(e2s)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(if view.three_d {
                "x + D/2 [σ] (side view)"
            } else {
                "x [σ]"
            })
            .y_desc(if view.three_d { "z [σ]" } else { "y [σ]" })
            .label_style((FONT, 13))
            .draw()
            .map_err(e2s)?;
        let xr = chart.plotting_area().get_pixel_range().0;
        let (px0, px1) = (xr.start, xr.end);
        let scale = (px1 - px0) as f64 / (x1 - x0);
        let wall = ShapeStyle::from(&BLACK).stroke_width(3);
        if view.side {
            chart
                .draw_series(LineSeries::new(vec![(0.0, 0.0), (0.0, y1)], wall))
                .map_err(e2s)?;
            chart
                .draw_series(LineSeries::new(vec![(w, 0.0), (w, y1)], wall))
                .map_err(e2s)?;
        }
        if view.bottom {
            chart
                .draw_series(LineSeries::new(vec![(x0, 0.0), (x1, 0.0)], wall))
                .map_err(e2s)?
                .label("walls")
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], BLACK.stroke_width(3))
                });
        }
        for k in 0..4 {
            let label = match k {
                0 => "0 contacts".to_string(),
                3 => "3+ contacts".to_string(),
                k => format!("{k} contacts"),
            };
            let col = color(k);
            chart
                .draw_series((0..n).filter(|&i| ncont[i].min(3) == k).map(|i| {
                    Circle::new(
                        (hx(i), view.up[i]),
                        (view.radius[i] * scale).max(1.0) as i32,
                        col.mix(0.55).filled(),
                    )
                }))
                .map_err(e2s)?
                .label(label)
                .legend(move |(x, y)| Circle::new((x + 9, y), 6, col.mix(0.55).filled()));
        }
        let seg = |k: usize, i: usize, j: usize, f: f64| {
            let col = if k < n_top {
                RGBColor(200, 0, 0)
            } else {
                RGBColor(40, 40, 40)
            };
            let w = (1.0 + 5.0 * f / fmax).round() as u32;
            PathElement::new(
                vec![(hx(i), view.up[i]), (hx(j), view.up[j])],
                col.stroke_width(w),
            )
        };
        if !chains.is_empty() {
            chart
                .draw_series(
                    chains
                        .iter()
                        .enumerate()
                        .skip(n_top)
                        .map(|(k, c)| seg(k, c.0, c.1, c.2)),
                )
                .map_err(e2s)?
                .label("contact force (width ∝ |F_n|)")
                .legend(|(x, y)| {
                    PathElement::new(
                        vec![(x, y), (x + 18, y)],
                        RGBColor(40, 40, 40).stroke_width(2),
                    )
                });
            chart
                .draw_series(
                    chains
                        .iter()
                        .enumerate()
                        .take(n_top)
                        .map(|(k, c)| seg(k, c.0, c.1, c.2)),
                )
                .map_err(e2s)?
                .label("strongest 5 %")
                .legend(|(x, y)| {
                    PathElement::new(
                        vec![(x, y), (x + 18, y)],
                        RGBColor(200, 0, 0).stroke_width(4),
                    )
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, 13))
            .draw()
            .map_err(e2s)?;
        Ok(())
    })?;
    let _ = SIZE;
    Ok(())
}

/// The accuracy figure: on top, error vs dt/t_c; below, base-force error vs wall time for
/// relax and FIRE. Log–log axes; zero errors are drawn at the axis floor.
pub fn accuracy(rows: &[crate::dem::accuracy::Row], path: &Path) -> Result<()> {
    let svg = accuracy_svg(rows, "")?;
    crate::io::write_atomic(path, svg.as_bytes())
}

/// [`accuracy`] as SVG text; `source` (e.g. `drawn from figures/accuracy-dem.csv`) is added to
/// the timing panel's title. The lower panel's x axis is wall time: a re-run changes it. Two
/// panels of the common figure size, one above the other (the shared style of
/// [`crate::plot::xy::XyPlot`]: fonts, palette, numbered log ticks, the legend where it covers
/// no data), each axis fitted to its data.
pub fn accuracy_svg(rows: &[crate::dem::accuracy::Row], source: &str) -> Result<String> {
    use crate::plot::xy::{Mark, Series, XyPlot};
    let floor = 1e-16; // errors at round-off are drawn at this floor
    use crate::dem::accuracy::Study;
    let series = |study: Study, q: &str, by_time: bool| -> Vec<(f64, f64)> {
        rows.iter()
            .filter(|r| r.study == study && r.quantity == q)
            .filter(|r| !(r.quantity == "base_force_vs_finest" && r.error == 0.0))
            .map(|r| {
                (
                    if by_time { r.seconds.max(1e-5) } else { r.x },
                    r.error.max(floor),
                )
            })
            .collect()
    };
    let mut top = XyPlot::new(
        "DEM time step: error vs dt / t_c",
        "dt / t_c",
        "error (relative)",
    );
    top.x_log = true;
    top.y_log = true;
    for (k, (q, label)) in [
        ("restitution", "restitution e_n vs analytic"),
        (
            "base_force_vs_finest",
            "pile base force vs finest dt (/ weight)",
        ),
        ("base_force_balance", "pile |F_base + F_wall − W| / W"),
    ]
    .iter()
    .enumerate()
    {
        top.series.push(Series::new(
            *label,
            series(Study::Dt, q, false),
            Mark::LinePoints,
            k,
        ));
    }
    let mut bottom = XyPlot::new(
        &if source.is_empty() {
            "DEM thresholds: error vs wall time (timings vary run to run)".to_string()
        } else {
            format!("DEM thresholds: error vs wall time ({source})")
        },
        "wall time [s] (a timing on this machine)",
        "|F_base − W| / W (frictionless pile)",
    );
    bottom.x_log = true;
    bottom.y_log = true;
    for (k, (study, label)) in [
        (Study::Relax, "damped dynamics (relax)"),
        (Study::Fire, "FIRE"),
    ]
    .iter()
    .enumerate()
    {
        bottom.series.push(Series::new(
            format!("{label}, max force 1e-2 … 1e-8"),
            series(*study, "base_force", true),
            Mark::LinePoints,
            k + 3,
        ));
    }
    svg_string((SIZE.0, 2 * SIZE.1), |root| {
        let (a, b) = root.split_vertically(SIZE.1);
        top.draw_into(&a)?;
        bottom.draw_into(&b)
    })
}

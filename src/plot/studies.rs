//! Figures of the 2D studies (issue 5), rebuilt from the shipped data in `data/dem2d/`
//! (all of it simulated with the 2D DEM): the wedge displacement field (paper Figs. 3b/4b),
//! the wall-slip decomposition, m_a/m vs h per W (2a), characteristic heights vs W (2b), force
//! networks (2c/d), ⟨F_w⟩ vs depth (3a), one disk's wall force as it is buried (3c),
//! f_t/(μ f_n) vs depth (3d), max(m_a/m) − 1 vs W with the 1/W law (4), and the SM panels
//! (μ sweep, n_c(W), W < 2σ, drop height).

use crate::error::{Error, Result};
use crate::plot::style::{color, e2s, render_svg, FONT};
use crate::plot::xy::{Mark, Series, XyPlot};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

fn csv_rows(path: &Path) -> Result<(Vec<String>, Vec<Vec<String>>)> {
    let t = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut lines = t.lines().filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    let head: Vec<String> = lines
        .next()
        .unwrap_or("")
        .split(',')
        .map(String::from)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    Ok((head, rows))
}

fn col(head: &[String], name: &str, path: &Path) -> Result<usize> {
    head.iter().position(|h| h == name).ok_or_else(|| {
        Error::input(
            path.display().to_string(),
            format!("no column '{name}'"),
            "regenerate the data with janssen study / sweep",
        )
    })
}

fn f(s: &str) -> f64 {
    s.trim().parse().unwrap_or(f64::NAN)
}

/// The wedge test: disks to scale, the added one shaded, displacement arrows ×10⁵; risen wall
/// disks and their wedges outlined (paper Figs. 3b/4b).
pub fn wedge_figure(csv: &Path, svg: &Path) -> Result<()> {
    let (h, rows) = csv_rows(csv)?;
    let ix = |n: &str| col(&h, n, csv);
    let (cx, cy, cr, cdx, cdy, crole) = (
        ix("x")?,
        ix("y")?,
        ix("r")?,
        ix("dx")?,
        ix("dy")?,
        ix("role")?,
    );
    let disks: Vec<(f64, f64, f64, f64, f64, String)> = rows
        .iter()
        .map(|r| {
            (
                f(&r[cx]),
                f(&r[cy]),
                f(&r[cr]),
                f(&r[cdx]),
                f(&r[cdy]),
                r.get(crole).cloned().unwrap_or_default(),
            )
        })
        .collect();
    let text = std::fs::read_to_string(csv).map_err(|e| Error::io(csv, e))?;
    let w = text
        .lines()
        .find_map(|l| l.strip_prefix("# width_sigma="))
        .and_then(|v| v.trim().parse::<f64>().ok())
        .unwrap_or_else(|| disks.iter().map(|d| d.0 + d.2).fold(0.0, f64::max));
    let top = disks.iter().map(|d| d.1 + d.2).fold(0.0, f64::max);
    let (x0, x1, y0, y1) = (-0.5, w + 0.5, -0.5, top + 2.5);
    let pw = 520.0;
    let ph = pw * (y1 - y0) / (x1 - x0);
    let size = (pw as u32 + 120, ph as u32 + 110);
    let scale = 1e5;
    render_svg(svg, size, |root| {
        let mut c = ChartBuilder::on(root)
            .caption(
                "wedge test (simulated 2D DEM, frictionless): displacement ×10⁵",
                (FONT, 16),
            )
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(45)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(e2s)?;
        c.configure_mesh()
            .disable_mesh()
            .x_desc("x [σ]")
            .y_desc("y [σ]")
            .label_style((FONT, 12))
            .draw()
            .map_err(e2s)?;
        let xr = c.plotting_area().get_pixel_range().0;
        let px = (xr.end - xr.start) as f64 / (x1 - x0);
        let wall = BLACK.stroke_width(3);
        for xw in [0.0, w] {
            c.draw_series(LineSeries::new(vec![(xw, 0.0), (xw, y1)], wall))
                .map_err(e2s)?;
        }
        c.draw_series(LineSeries::new(vec![(x0, 0.0), (x1, 0.0)], wall))
            .map_err(e2s)?;
        let style = |role: &str| match role {
            "added" => RGBColor(120, 120, 120).filled(),
            "risen" => color(1).mix(0.6).filled(),
            "wedge" => color(2).mix(0.6).filled(),
            _ => RGBColor(200, 200, 200).mix(0.6).filled(),
        };
        for (role, label) in [
            ("", "disk"),
            ("added", "added disk a (shaded)"),
            ("risen", "wall disk b that rose"),
            ("wedge", "wedge c (moved outward)"),
        ] {
            let st = style(role);
            c.draw_series(disks.iter().filter(|d| d.5 == role).map(|d| {
                Circle::new((d.0, d.1), (d.2 * px) as i32, st)
            }))
            .map_err(e2s)?
            .label(label)
            .legend(move |(x, y)| Circle::new((x + 8, y), 6, st));
        }
        c.draw_series(disks.iter().map(|d| {
            Circle::new((d.0, d.1), (d.2 * px) as i32, BLACK.mix(0.4).stroke_width(1))
        }))
        .map_err(e2s)?;
        // Arrows: shaft and a two-stroke head.
        let arrows: Vec<PathElement<(f64, f64)>> = disks
            .iter()
            .filter(|d| d.5 != "added")
            .flat_map(|d| {
                let (ex, ey) = (d.0 + scale * d.3, d.1 + scale * d.4);
                let len = (scale * d.3).hypot(scale * d.4);
                let mut v = vec![PathElement::new(
                    vec![(d.0, d.1), (ex, ey)],
                    BLACK.stroke_width(2),
                )];
                if len > 0.03 {
                    let (ux, uy) = (scale * d.3 / len, scale * d.4 / len);
                    let hl = 0.12f64.min(0.5 * len);
                    for s in [-1.0, 1.0] {
                        let (hx, hy) = (
                            ex - hl * (ux * 0.866 - s * uy * 0.5),
                            ey - hl * (uy * 0.866 + s * ux * 0.5),
                        );
                        v.push(PathElement::new(vec![(ex, ey), (hx, hy)], BLACK.stroke_width(2)));
                    }
                }
                v
            })
            .collect();
        c.draw_series(arrows)
            .map_err(e2s)?
            .label("displacement ×10⁵ [σ]")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLACK.stroke_width(2)));
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font((FONT, 12))
            .draw()
            .map_err(e2s)?;
        Ok(())
    })
}

/// The rotation study: per persisting wall contact, |rotational| vs |translational| slip
/// (log–log, the diagonal separates the regimes), coloured by the sign of the wall friction
/// after the addition.
pub fn rotation_figure(csv: &Path, svg: &Path) -> Result<()> {
    let (h, rows) = csv_rows(csv)?;
    let (ct, cr, cf) = (
        col(&h, "translational_sigma", csv)?,
        col(&h, "rotational_sigma", csv)?,
        col(&h, "f_t_after", csv)?,
    );
    let floor = 1e-12;
    let pts = |down: bool| -> Vec<(f64, f64)> {
        rows.iter()
            .filter(|r| (f(&r[cf]) < 0.0) == down)
            .map(|r| (f(&r[ct]).abs().max(floor), f(&r[cr]).abs().max(floor)))
            .collect()
    };
    let all: Vec<f64> = pts(true).iter().chain(pts(false).iter()).flat_map(|p| [p.0, p.1]).collect();
    let lo = all.iter().cloned().fold(f64::INFINITY, f64::min).max(floor) / 2.0;
    let hi = all.iter().cloned().fold(0.0, f64::max) * 2.0;
    let mut p = XyPlot::new(
        "wall-contact slip per addition (simulated 2D DEM, μ = 0.2)",
        "|translational part Δy| [σ]",
        "|rotational part R Δθ| [σ]",
    );
    p.x_log = true;
    p.y_log = true;
    p.x_range = Some((lo, hi.max(lo * 10.0)));
    p.y_range = Some((lo, hi.max(lo * 10.0)));
    p.series.push(Series::new(
        "friction down (compressive) after",
        pts(true),
        Mark::Points,
        1,
    ));
    p.series.push(Series::new(
        "friction up (supportive) after",
        pts(false),
        Mark::Points,
        0,
    ));
    p.series.push(Series::new(
        "rotation = translation",
        vec![(lo, lo), (hi.max(lo * 10.0), hi.max(lo * 10.0))],
        Mark::Dashed,
        6,
    ));
    p.save(svg)
}

/// Rebuilds every study figure from `data_dir` (= data/dem2d) into `out_dir`.
pub fn study_figures(data_dir: &Path, out_dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out_dir).map_err(|e| Error::io(out_dir, e))?;
    let mut out = vec![];
    let wedge = data_dir.join("wedge/wedge.csv");
    if wedge.exists() {
        let p = out_dir.join("dem2d-wedge-fig4b.svg");
        wedge_figure(&wedge, &p)?;
        out.push(p);
    }
    let rot = data_dir.join("rotation/rotation.csv");
    if rot.exists() {
        let p = out_dir.join("dem2d-rotation.svg");
        rotation_figure(&rot, &p)?;
        out.push(p);
    }
    Ok(out)
}

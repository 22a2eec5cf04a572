//! Figures of the 2D studies, rebuilt from the shipped data in `data/dem2d/`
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

/// The wedge test: disks to scale, the added one shaded, displacement arrows ×10⁵; risen wall
/// disks and their wedges outlined (paper Figs. 3b/4b).
pub fn wedge_figure(csv: &Path, svg: &Path) -> Result<()> {
    let (width, rows) = crate::analysis::wedge::read_csv(csv)?;
    let disks: Vec<(f64, f64, f64, f64, f64, String)> = rows
        .into_iter()
        .map(|r| {
            (
                r.x,
                r.y,
                r.r,
                r.dx.unwrap_or(0.0),
                r.dy.unwrap_or(0.0),
                r.role,
            )
        })
        .collect();
    let w = width.unwrap_or_else(|| disks.iter().map(|d| d.0 + d.2).fold(0.0, f64::max));
    let top = disks.iter().map(|d| d.1 + d.2).fold(0.0, f64::max);
    let (x0, x1, y0, y1) = (-0.5, w + 0.5, -0.5, top + 2.5);
    let pw = 520.0;
    let ph = pw * (y1 - y0) / (x1 - x0);
    let size = (pw as u32 + 120, ph as u32 + 110);
    // arrows magnified by a power of ten that makes the longest at most 0.8σ
    let longest = disks
        .iter()
        .filter(|d| d.5 != "added")
        .map(|d| d.3.hypot(d.4))
        .fold(0.0, f64::max);
    let exponent = if longest > 0.0 {
        (0.8 / longest).log10().floor() as i32
    } else {
        0
    };
    let scale = 10f64.powi(exponent);
    let times = format!("×10{}", superscript(exponent));
    let title = format!("wedge test (simulated 2D DEM, frictionless): displacement {times}");
    let legend = format!("displacement {times} [σ]");
    // an arrow stops at the walls, the floor and the frame (a head still shows its direction)
    let clip = |(sx, sy): (f64, f64), (ex, ey): (f64, f64)| -> (f64, f64) {
        let (lo_x, hi_x, lo_y, hi_y) = (0.0f64.max(x0), w.min(x1), 0.0f64.max(y0), y1);
        let mut t: f64 = 1.0;
        for (p, d, lo, hi) in [(sx, ex - sx, lo_x, hi_x), (sy, ey - sy, lo_y, hi_y)] {
            if p + t * d > hi && d > 0.0 {
                t = t.min((hi - p) / d);
            }
            if p + t * d < lo && d < 0.0 {
                t = t.min((lo - p) / d);
            }
        }
        let t = t.max(0.0);
        (sx + t * (ex - sx), sy + t * (ey - sy))
    };
    render_svg(svg, size, |root| {
        let mut c = ChartBuilder::on(root)
            .caption(title.as_str(), (FONT, 19))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(45)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(e2s)?;
        c.configure_mesh()
            .disable_mesh()
            .x_desc("x [σ]")
            .y_desc("y [σ]")
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 16))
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
            c.draw_series(
                disks
                    .iter()
                    .filter(|d| d.5 == role)
                    .map(|d| Circle::new((d.0, d.1), (d.2 * px) as i32, st)),
            )
            .map_err(e2s)?
            .label(label)
            .legend(move |(x, y)| Circle::new((x + 8, y), 6, st));
        }
        c.draw_series(disks.iter().map(|d| {
            Circle::new(
                (d.0, d.1),
                (d.2 * px) as i32,
                BLACK.mix(0.4).stroke_width(1),
            )
        }))
        .map_err(e2s)?;
        // Arrows: shaft and a two-stroke head.
        let arrows: Vec<PathElement<(f64, f64)>> = disks
            .iter()
            .filter(|d| d.5 != "added")
            .flat_map(|d| {
                let (ex, ey) = clip((d.0, d.1), (d.0 + scale * d.3, d.1 + scale * d.4));
                let len = (ex - d.0).hypot(ey - d.1);
                let mut v = vec![PathElement::new(
                    vec![(d.0, d.1), (ex, ey)],
                    BLACK.stroke_width(2),
                )];
                if len > 0.03 {
                    let (ux, uy) = ((ex - d.0) / len, (ey - d.1) / len);
                    let hl = 0.12f64.min(0.5 * len);
                    for s in [-1.0, 1.0] {
                        let (hx, hy) = (
                            ex - hl * (ux * 0.866 - s * uy * 0.5),
                            ey - hl * (uy * 0.866 + s * ux * 0.5),
                        );
                        v.push(PathElement::new(
                            vec![(ex, ey), (hx, hy)],
                            BLACK.stroke_width(2),
                        ));
                    }
                }
                v
            })
            .collect();
        c.draw_series(arrows)
            .map_err(e2s)?
            .label(legend.as_str())
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLACK.stroke_width(2)));
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(180, 180, 180))
            .label_font((FONT, 15))
            .draw()
            .map_err(e2s)?;
        Ok(())
    })
}

/// An empty cell (a value the table does not know) as NaN.
fn nan(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

/// `k` in Unicode superscript digits (`5` → `⁵`, `-3` → `⁻³`).
fn superscript(k: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::new();
    if k < 0 {
        s.push('⁻');
    }
    for c in k.unsigned_abs().to_string().chars() {
        s.push(DIGITS[c.to_digit(10).unwrap_or(0) as usize]);
    }
    s
}

/// The rotation study: per persisting wall contact, |rotational| vs |translational| slip
/// (log–log, the diagonal separates the regimes), coloured by the sign of the wall friction
/// after the addition.
pub fn rotation_figure(csv: &Path, svg: &Path) -> Result<()> {
    let rows = crate::analysis::rotation::read_csv(csv)?;
    let floor = 1e-12;
    let pts = |down: bool| -> Vec<(f64, f64)> {
        rows.iter()
            .filter(|r| (r.f_t_after < 0.0) == down)
            .map(|r| {
                (
                    r.translational.abs().max(floor),
                    r.rotational.abs().max(floor),
                )
            })
            .collect()
    };
    let all: Vec<f64> = pts(true)
        .iter()
        .chain(pts(false).iter())
        .flat_map(|p| [p.0, p.1])
        .collect();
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

/// `curves.csv` of a sweep grouped by parameter value: (value, [(h, mean, std, seeds)]).
type Curve = Vec<(f64, f64, f64, usize)>;

/// The curves of a sweep's `curves.csv` by the value of its first swept parameter.
fn read_curves(path: &Path) -> Result<Vec<(f64, Curve)>> {
    let mut out: Vec<(f64, Curve)> = vec![];
    for (lead, r) in crate::dem::sweep::read_curves(path)? {
        let v = first_value(&lead);
        let p = (r.height, r.mean, r.std, r.n_seeds);
        match out.iter_mut().find(|g| g.0 == v) {
            Some(g) => g.1.push(p),
            None => out.push((v, vec![p])),
        }
    }
    Ok(out)
}

/// The value of a row's first swept parameter (NaN for a table without one).
fn first_value(lead: &[(String, f64)]) -> f64 {
    lead.first().map(|l| l.1).unwrap_or(f64::NAN)
}

/// (first swept value, `value` − 1, `err`) of every row of a sweep's `summary.csv` with a
/// finite value.
fn excess_rows(
    rows: &[crate::io::typed::Led<crate::dem::sweep::SweepSummaryRow>],
    pick: impl Fn(&crate::dem::sweep::SweepSummaryRow) -> (f64, f64),
) -> Vec<(f64, f64, f64)> {
    rows.iter()
        .map(|(lead, r)| {
            let (v, e) = pick(r);
            (first_value(lead), v - 1.0, e)
        })
        .filter(|p| p.1.is_finite())
        .collect()
}

/// The maximum of the seed-averaged curve and its standard error (NaN without one).
fn curve_max(r: &crate::dem::sweep::SweepSummaryRow) -> (f64, f64) {
    (
        r.curve_max_ratio.unwrap_or(f64::NAN),
        r.curve_max_ratio_sem.unwrap_or(f64::NAN),
    )
}

/// The mean over seeds of each run's maximum and its std.
fn run_max(r: &crate::dem::sweep::SweepSummaryRow) -> (f64, f64) {
    (r.max_ratio_mean, r.max_ratio_std)
}

/// Points of a curve with full seed count, above 1σ, with standard errors.
fn curve_series(label: String, c: &Curve, mark: Mark, color: usize) -> Series {
    let full = c.iter().map(|p| p.3).max().unwrap_or(0);
    let pts: Vec<&(f64, f64, f64, usize)> = c.iter().filter(|p| p.3 == full && p.0 > 1.0).collect();
    Series::new(label, pts.iter().map(|p| (p.0, p.1)).collect(), mark, color)
        .with_errors(pts.iter().map(|p| p.2 / (p.3 as f64).sqrt()).collect())
}

fn ratio_plot(title: &str) -> XyPlot {
    let mut p = XyPlot::new(title, "filling height h [σ]", "m_a / m");
    p.h_lines.push((1.0, "hydrostatic m_a = m".into()));
    p
}

/// Fitted model curve of one width from `fit/fit-curve-W=…csv` (None when the file is
/// missing).
fn fit_curve(dir: &Path, w: f64) -> Result<Option<Vec<(f64, f64)>>> {
    let p = dir.join(format!("fit/fit-curve-W={w}.csv"));
    if !p.exists() {
        return Ok(None);
    }
    Ok(Some(
        crate::fit::job::read_curves(&p)?
            .iter()
            .map(|r| (r.height, r.ratio))
            .collect(),
    ))
}

/// A force network: disks, disk–disk links with width ∝ |F|, the strongest 5 % in red.
pub fn network_figure(run: &Path, title: &str, svg: &Path) -> Result<()> {
    use crate::analysis::network;
    let (disks, links) = network::read(run)?;
    let thr = network::threshold(&links, 0.05);
    let fmax = links.iter().map(|l| l.f).fold(1e-300, f64::max);
    let (w, ins) = crate::dem::profiles::read_deposit(&run.join("deposit.csv"))?;
    let w = if w.is_finite() { w } else { 10.0 };
    let top = ins.last().map(|r| r.height).unwrap_or(10.0);
    let (x0, x1, y0, y1) = (-0.5, w + 0.5, -0.5, top + 0.5 + 3.0);
    let pw = 360.0;
    let ph = (pw * (y1 - y0) / (x1 - x0)).min(1500.0);
    let pw = ph * (x1 - x0) / (y1 - y0);
    let size = (pw as u32 + 110, ph as u32 + 100);
    render_svg(svg, size, |root| {
        let mut c = ChartBuilder::on(root)
            .caption(title, (FONT, 14))
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(40)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(e2s)?;
        c.configure_mesh()
            .disable_mesh()
            .x_desc("x [σ]")
            .y_desc("y [σ]")
            .label_style((FONT, 11))
            .draw()
            .map_err(e2s)?;
        let xr = c.plotting_area().get_pixel_range().0;
        let px = (xr.end - xr.start) as f64 / (x1 - x0);
        for xw in [0.0, w] {
            c.draw_series(LineSeries::new(
                vec![(xw, 0.0), (xw, y1)],
                BLACK.stroke_width(2),
            ))
            .map_err(e2s)?;
        }
        c.draw_series(LineSeries::new(
            vec![(x0, 0.0), (x1, 0.0)],
            BLACK.stroke_width(2),
        ))
        .map_err(e2s)?;
        c.draw_series(disks.iter().map(|d| {
            Circle::new(
                (d.x, d.y),
                (d.r * px) as i32,
                RGBColor(215, 215, 215).filled(),
            )
        }))
        .map_err(e2s)?
        .label("disk")
        .legend(|(x, y)| Circle::new((x + 8, y), 5, RGBColor(215, 215, 215).filled()));
        let seg = |l: &network::Link, red: bool| {
            let (a, b) = (disks[l.i], disks[l.j]);
            let col = if red {
                RGBColor(200, 0, 0)
            } else {
                RGBColor(60, 60, 60)
            };
            PathElement::new(
                vec![(a.x, a.y), (b.x, b.y)],
                col.stroke_width((0.5 + 4.0 * l.f / fmax).round().max(1.0) as u32),
            )
        };
        let ok = |l: &&network::Link| l.i < disks.len() && l.j < disks.len();
        c.draw_series(
            links
                .iter()
                .filter(ok)
                .filter(|l| l.f < thr)
                .map(|l| seg(l, false)),
        )
        .map_err(e2s)?
        .label("contact force (width ∝ |F|)")
        .legend(|(x, y)| {
            PathElement::new(
                vec![(x, y), (x + 16, y)],
                RGBColor(60, 60, 60).stroke_width(2),
            )
        });
        c.draw_series(
            links
                .iter()
                .filter(ok)
                .filter(|l| l.f >= thr)
                .map(|l| seg(l, true)),
        )
        .map_err(e2s)?
        .label("strongest 5 %")
        .legend(|(x, y)| {
            PathElement::new(
                vec![(x, y), (x + 16, y)],
                RGBColor(200, 0, 0).stroke_width(3),
            )
        });
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font((FONT, 11))
            .draw()
            .map_err(e2s)?;
        Ok(())
    })
}

/// Insertions pooled per run for the depth profiles (the last ones: tall piles).
pub const POOLED_INSERTIONS: usize = 30;

/// Wall contacts of the last [`POOLED_INSERTIONS`] piles of the given runs, pooled (depths are
/// measured from each pile's own top).
fn final_wall_rows(runs: &[PathBuf]) -> Result<Vec<crate::dem::profiles::WallRow>> {
    use crate::dem::profiles;
    let mut v = vec![];
    for r in runs {
        let p = r.join("deposit_wall_contacts.csv");
        if p.exists() {
            let rows = profiles::read_wall_contacts(&p)?;
            let last = rows.iter().map(|r| r.n).max().unwrap_or(0);
            v.extend(rows.into_iter().filter(|r| r.n + POOLED_INSERTIONS > last));
        }
    }
    Ok(v)
}

/// Rebuilds every study figure from `data_dir` (= data/dem2d) into `out_dir`.
pub fn study_figures(data_dir: &Path, out_dir: &Path) -> Result<Vec<PathBuf>> {
    use crate::analysis::closing;
    use crate::dem::profiles;
    std::fs::create_dir_all(out_dir).map_err(|e| Error::io(out_dir, e))?;
    let mut out = vec![];
    let save = |p: &XyPlot, name: &str, out: &mut Vec<PathBuf>| -> Result<()> {
        let path = out_dir.join(name);
        p.save(&path)?;
        out.push(path);
        Ok(())
    };
    let wedge = data_dir.join("wedge/wedge.csv");
    if wedge.exists() {
        let p = out_dir.join("dem2d-fig3b-wedge.svg");
        wedge_figure(&wedge, &p)?;
        out.push(p);
    }
    let rot = data_dir.join("rotation/rotation.csv");
    if rot.exists() {
        let p = out_dir.join("dem2d-sm-rotation.svg");
        rotation_figure(&rot, &p)?;
        out.push(p);
    }
    let sw = data_dir.join("sweep-width");
    if sw.join("curves.csv").exists() {
        let curves = read_curves(&sw.join("curves.csv"))?;
        // Fig. 2a: m_a/m vs h per W with the fitted model.
        let mut p = ratio_plot("m_a/m vs h per slot width (simulated 2D DEM, μ = 0.2; mean ± s.e. over seeds; lines: fitted model)");
        let show = [2.0, 4.0, 8.0, 16.0];
        for (k, (w, c)) in curves.iter().filter(|c| show.contains(&c.0)).enumerate() {
            p.series
                .push(curve_series(format!("W = {w} σ"), c, Mark::Points, k));
            if let Some(fc) = fit_curve(data_dir, *w)? {
                p.series
                    .push(Series::new(format!("model, W = {w} σ"), fc, Mark::Line, k));
            }
        }
        p.y_range = Some((0.75, 1.25));
        save(&p, "dem2d-fig2a-ratio-vs-height.svg", &mut out)?;
        // SM: W < 2σ (single file) against wider slots.
        let mut p =
            ratio_plot("narrow slots: m_a/m vs h (simulated 2D DEM; W < 2σ is single file)");
        for (k, (w, c)) in curves.iter().filter(|c| c.0 <= 3.0).enumerate() {
            p.series
                .push(curve_series(format!("W = {w} σ"), c, Mark::LinePoints, k));
        }
        p.y_range = Some((0.75, 1.25));
        save(&p, "dem2d-sm-narrow-slots.svg", &mut out)?;
        // Fig. 4: excess vs W with the 1/W law.
        let rows = crate::dem::sweep::read_summary(&sw.join("summary.csv"))?;
        let pts: Vec<(f64, f64, f64)> = excess_rows(&rows, curve_max);
        let per_run: Vec<(f64, f64, f64)> = excess_rows(&rows, run_max);
        // c/W through the W ≥ 2σ points, weighted by 1/se² (study code).
        let c = closing::fit_inverse_width(&pts, 2.0);
        let mut p = XyPlot::new(
            "strength of the anomaly vs slot width (simulated 2D DEM, μ = 0.2)",
            "slot width W [σ]",
            "max(m_a/m) − 1",
        );
        p.series.push(
            Series::new(
                "max of the seed-averaged curve (± s.e.)",
                pts.iter().map(|p| (p.0, p.1)).collect(),
                Mark::Points,
                0,
            )
            .with_errors(pts.iter().map(|p| p.2).collect()),
        );
        p.series.push(
            Series::new(
                "mean over seeds of each run's max (± std)",
                per_run.iter().map(|p| (p.0 * 1.03, p.1)).collect(),
                Mark::Points,
                1,
            )
            .with_errors(per_run.iter().map(|p| p.2).collect()),
        );
        let wmax = pts.iter().map(|p| p.0).fold(2.0, f64::max);
        p.series.push(Series::new(
            format!("1/W law c/W, c = {c:.3} σ (fit to W ≥ 2σ)"),
            (0..60)
                .map(|i| 2.0 + (wmax - 2.0) * i as f64 / 59.0)
                .map(|w| (w, c / w))
                .collect(),
            Mark::Dashed,
            6,
        ));
        let fits = data_dir.join("fit/fits.csv");
        if fits.exists() {
            let frows = crate::analysis::study2d::read_fits(&fits)?;
            let m: Vec<(f64, f64, f64)> = frows
                .iter()
                .map(|r| (r.width, nan(r.excess), nan(r.excess_se)))
                .filter(|p| p.1.is_finite() && p.2.is_finite() && p.2 < 1.0)
                .collect();
            p.series.push(
                Series::new(
                    "fitted continuum model (± s.e.; fits with s.e. ≥ 1 left out)",
                    m.iter().map(|p| (p.0 * 0.97, p.1)).collect(),
                    Mark::Points,
                    2,
                )
                .with_errors(
                    m.iter()
                        .map(|p| if p.2.is_finite() { p.2 } else { 0.0 })
                        .collect(),
                ),
            );
        }
        p.h_lines.push((0.0, "no anomaly".into()));
        p.y_range = Some((-0.3, 0.6));
        save(&p, "dem2d-fig4-excess-vs-width.svg", &mut out)?;
        // SM: n_c(W) with its fit.
        let ncf = data_dir.join("fit/nc_fit.json");
        if ncf.exists() {
            let v = crate::analysis::study2d::NcFitFile::read(&ncf)?;
            let pts: Vec<(f64, f64, f64)> = v
                .points
                .iter()
                .map(|p| (p.width, p.n_c, p.n_c_std.unwrap_or(0.0)))
                .collect();
            let (a, b) = (v.a, v.b);
            let mut p = XyPlot::new(
                "wall contacts per unit height vs slot width (simulated 2D DEM)",
                "slot width W [σ]",
                "σ n_c (both walls)",
            );
            p.series.push(
                Series::new(
                    "measured (± std over seeds)",
                    pts.iter().map(|p| (p.0, p.1)).collect(),
                    Mark::Points,
                    0,
                )
                .with_errors(pts.iter().map(|p| p.2).collect()),
            );
            let wmax = pts.iter().map(|p| p.0).fold(2.0, f64::max);
            p.series.push(Series::new(
                format!("fit 2a/(1 + bσ/W): a = {a:.3}, b = {b:.3}"),
                (0..80)
                    .map(|i| 1.2 + (wmax - 1.2) * i as f64 / 79.0)
                    .map(|w| (w, 2.0 * a / (1.0 + b / w)))
                    .collect(),
                Mark::Line,
                1,
            ));
            save(&p, "dem2d-sm-nc-vs-width.svg", &mut out)?;
        }
        // Fig. 2b: characteristic heights vs W from the fits.
        if fits.exists() {
            let frows = crate::analysis::study2d::read_fits(&fits)?;
            let mut p = XyPlot::new(
                "fitted characteristic heights vs slot width (simulated 2D DEM; determined values only)",
                "slot width W [σ]",
                "height [σ]",
            );
            type Pick = fn(&crate::analysis::study2d::FitsRow) -> (Option<f64>, Option<f64>);
            let heights: [(Pick, &str); 3] = [
                (|r| (r.h_a, r.h_a_se), "h_a"),
                (|r| (r.h_star, r.h_star_se), "h*"),
                (|r| (r.h_d, r.h_d_se), "h_d"),
            ];
            for (k, (pick, label)) in heights.iter().enumerate() {
                let pts: Vec<(f64, f64, f64)> = frows
                    .iter()
                    .map(|r| {
                        let (v, e) = pick(r);
                        (r.width, nan(v), nan(e))
                    })
                    .filter(|p| p.1.is_finite() && p.2.is_finite() && p.2 < p.1.abs())
                    .collect();
                p.series.push(
                    Series::new(
                        *label,
                        pts.iter().map(|p| (p.0, p.1)).collect(),
                        Mark::LinePoints,
                        k,
                    )
                    .with_errors(pts.iter().map(|p| p.2).collect()),
                );
            }
            save(&p, "dem2d-fig2b-heights-vs-width.svg", &mut out)?;
        }
        // Figs. 2c/d: force networks, narrow and wide.
        let ws = closing::widths(&sw)?;
        for (tag, w) in [("2c", 8.0), ("2d", ws.last().copied().unwrap_or(8.0))] {
            if let Some(run) = closing::runs_of_width(&sw, w)?.first() {
                if run.join("contacts.csv").exists() && run.join("final.csv").exists() {
                    let path = out_dir.join(format!("dem2d-fig{tag}-network-W={w}.svg"));
                    network_figure(
                        run,
                        &format!("force network, W = {w} σ (simulated 2D DEM, seed 1)"),
                        &path,
                    )?;
                    out.push(path);
                }
            }
        }
        // Figs. 3a, 3c, 3d at W = 8σ.
        let runs = closing::runs_of_width(&sw, 8.0)?;
        let rows = final_wall_rows(&runs)?;
        if !rows.is_empty() {
            let fw = profiles::bin_profile(
                &rows.iter().map(|r| (r.depth, r.f_t)).collect::<Vec<_>>(),
                2.0,
            );
            let mut p = XyPlot::new(
                &format!("mean wall friction per wall contact vs depth, W = 8σ (simulated 2D DEM, last {POOLED_INSERTIONS} piles of {} seeds)", runs.len()),
                "depth below the free surface z [σ]",
                "⟨F_w⟩ [Mg] (+ = up, supportive)",
            );
            p.series.push(
                Series::new(
                    "⟨F_w⟩ in 2σ bins (± s.e.)",
                    fw.iter().map(|b| (b.center, b.mean)).collect(),
                    Mark::LinePoints,
                    0,
                )
                .with_errors(fw.iter().map(|b| b.sem).collect()),
            );
            p.h_lines.push((0.0, "F_w = 0".into()));
            save(&p, "dem2d-fig3a-wall-force-vs-depth.svg", &mut out)?;
            let mob = profiles::bin_profile(
                &rows
                    .iter()
                    .map(|r| (r.depth, r.mobilisation))
                    .collect::<Vec<_>>(),
                2.0,
            );
            let mut p = XyPlot::new(
                "friction mobilisation at the wall vs depth, W = 8σ, μ = 0.2 (simulated 2D DEM)",
                "depth below the free surface z [σ]",
                "f_t / (μ f_n)",
            );
            p.series.push(Series::new(
                "every wall contact",
                rows.iter().map(|r| (r.depth, r.mobilisation)).collect(),
                Mark::Points,
                5,
            ));
            p.series.push(
                Series::new(
                    "2σ bins (± s.e.)",
                    mob.iter().map(|b| (b.center, b.mean)).collect(),
                    Mark::LinePoints,
                    1,
                )
                .with_errors(mob.iter().map(|b| b.sem).collect()),
            );
            p.h_lines.push((0.0, "".into()));
            p.y_range = Some((-1.1, 1.1));
            save(&p, "dem2d-fig3d-mobilisation-vs-depth.svg", &mut out)?;
        }
        if let Some(run) = runs.first() {
            let all = profiles::read_wall_contacts(&run.join("deposit_wall_contacts.csv"))?;
            // The disk that first touched a wall within 2σ of the top and stayed in contact for
            // the most insertions.
            let mut best: Option<(usize, usize)> = None;
            let mut seen = std::collections::BTreeMap::<usize, (f64, f64, usize)>::new();
            for r in &all {
                let e = seen.entry(r.disk).or_insert((r.depth, r.y, 0));
                e.2 += 1;
            }
            // Away from the floor (first wall contact above 5σ) so the floor does not carry it.
            for (d, (d0, y0, n)) in &seen {
                if *d0 < 2.0 && *y0 > 5.0 && best.map(|b| *n > b.1).unwrap_or(true) {
                    best = Some((*d, *n));
                }
            }
            if let Some((disk, _)) = best {
                let h: Vec<(f64, f64)> = all
                    .iter()
                    .filter(|r| r.disk == disk)
                    .map(|r| (r.depth, r.f_t))
                    .collect();
                let mut p = XyPlot::new(
                    &format!("wall friction on one disk (#{disk}) as it gets buried, W = 8σ (simulated 2D DEM, seed 1)"),
                    "its depth below the free surface [σ]",
                    "F_w on the disk [Mg] (+ = up, supportive)",
                );
                p.series.push(Series::new(
                    format!("disk {disk}, one point per insertion"),
                    h,
                    Mark::LinePoints,
                    1,
                ));
                p.h_lines.push((0.0, "F_w = 0".into()));
                save(&p, "dem2d-fig3c-buried-disk.svg", &mut out)?;
            }
        }
    }
    // SM: μ sweep and drop height.
    for (dir, key, name, title) in [
        (
            "sweep-mu",
            "μ",
            "dem2d-sm-mu",
            "friction coefficient μ (W = 4σ)",
        ),
        (
            "sweep-drop",
            "drop height",
            "dem2d-sm-drop-height",
            "drop height above the pile (W = 4σ, μ = 0.2)",
        ),
    ] {
        let d = data_dir.join(dir);
        if !d.join("curves.csv").exists() {
            continue;
        }
        let curves = read_curves(&d.join("curves.csv"))?;
        let mut p = ratio_plot(&format!(
            "m_a/m vs h for several values of the {title} (simulated 2D DEM)"
        ));
        for (k, (v, c)) in curves.iter().enumerate() {
            let unit = if key == "μ" { "" } else { " σ" };
            p.series.push(curve_series(
                format!("{key} = {v}{unit}"),
                c,
                Mark::LinePoints,
                k,
            ));
        }
        p.y_range = Some((0.7, 1.3));
        save(&p, &format!("{name}-curves.svg"), &mut out)?;
        let rows = crate::dem::sweep::read_summary(&d.join("summary.csv"))?;
        let mut p = XyPlot::new(
            &format!("strength of the anomaly vs {title} (simulated 2D DEM)"),
            &if key == "μ" {
                "μ (disk–disk = disk–wall)".to_string()
            } else {
                "drop height [σ]".to_string()
            },
            "max(m_a/m) − 1",
        );
        p.x_log = key == "μ";
        let pts: Vec<(f64, f64, f64)> = excess_rows(&rows, curve_max);
        p.series.push(
            Series::new(
                "max of the seed-averaged curve (± s.e.)",
                pts.iter().map(|p| (p.0, p.1)).collect(),
                Mark::LinePoints,
                0,
            )
            .with_errors(pts.iter().map(|p| p.2).collect()),
        );
        let pr: Vec<(f64, f64, f64)> = excess_rows(&rows, run_max);
        p.series.push(
            Series::new(
                "mean over seeds of each run's max (± std)",
                pr.iter().map(|p| (p.0, p.1)).collect(),
                Mark::Points,
                1,
            )
            .with_errors(pr.iter().map(|p| p.2).collect()),
        );
        p.h_lines.push((0.0, "no anomaly".into()));
        save(&p, &format!("{name}-max.svg"), &mut out)?;
    }
    Ok(out)
}

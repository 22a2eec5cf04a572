//! Figures of the 3D mechanism (simulated data, marked so in every title): the strongest 5 %
//! of grain–grain forces in the (r, h) plane (paper Fig. 2c, d), the mobilisation
//! f_t/(μ f_n) of the wall contacts against depth (Fig. 3d), and rotation against translation
//! at the wall with the friction reversals (SM rotation figure). The numbers come from
//! [`crate::analysis::network3d`] and the `janssen ensemble mechanism` tables; these
//! functions only read those tables and draw. [`mechanism_figures`] is the `janssen figures`
//! entry: it draws what the shipped data allow and says why it skips the rest.

use crate::analysis::mechanism::RunDir;
use crate::analysis::network3d::{self, Segment, SnapshotNetwork};
use crate::error::{Error, Result};
use crate::plot::style::{e2s, render_svg, svg_string, FONT, SIZE};
use crate::plot::xy::{Corner, Mark, Series, XyPlot};
use plotters::prelude::*;
use std::path::Path;

/// Viridis, sampled at 9 points (matplotlib's values), linearly interpolated: `t` in [0, 1].
pub fn viridis(t: f64) -> RGBColor {
    const V: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (V.len() - 1) as f64;
    let k = (x.floor() as usize).min(V.len() - 2);
    let u = x - k as f64;
    let mix = |a: u8, b: u8| (a as f64 + u * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (V[k], V[k + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// One panel of the network figure: a snapshot's strongest contacts.
#[derive(Debug, Clone)]
pub struct NetworkPanel {
    /// The segments.
    pub segments: Vec<Segment>,
    /// The snapshot's numbers (fill height, counts, fractions).
    pub net: SnapshotNetwork,
}

/// Fig. 2c, d analogue: one panel per fill height, segments in the (r, h) plane coloured by
/// |F| on one scale for all panels (colour bar in Mg), drawn thick when they touch the wall
/// and point down from it; the wall at r = D/2.
pub fn network_figure(
    panels: &[NetworkPanel],
    diameter: f64,
    seed: u64,
    path: &Path,
) -> Result<()> {
    let forces = panels
        .iter()
        .flat_map(|p| p.segments.iter().map(|s| s.force));
    let (fmin, fmax) = forces.fold((f64::INFINITY, 0.0f64), |a, f| (a.0.min(f), a.1.max(f)));
    let (fmin, fmax) = if fmin < fmax {
        (fmin, fmax)
    } else {
        (0.0, fmax.max(1.0))
    };
    let h_max = panels.iter().map(|p| p.net.fill_height).fold(0.0, f64::max) + 1.5;
    let r_wall = 0.5 * diameter;
    let (x0, x1) = (0.0, r_wall + 0.4);
    let plot_h = 820.0;
    let panel_w = ((plot_h * (x1 - x0) / h_max) as u32 + 90).max(400);
    let bar_w = 110;
    let size = (
        (panel_w * panels.len() as u32 + bar_w).max(780),
        plot_h as u32 + 150,
    );
    let title = format!(
        "Simulated (3D DEM): strongest 5 % of grain–grain forces, D = {diameter}σ, seed {seed}"
    );
    render_svg(path, size, |root| {
        let root = root.titled(&title, (FONT, 20)).map_err(e2s)?;
        let (left, bar) = root.split_horizontally(size.0 - bar_w);
        let areas = left.split_evenly((1, panels.len().max(1)));
        for (p, area) in panels.iter().zip(&areas) {
            let n = &p.net;
            let caption = format!(
                "h = {}σ: {} of {} ≥ {:.1} Mg, wall-down {:.0} % (all: {:.0} %)",
                n.fill_height,
                n.top,
                n.contacts,
                n.threshold,
                100.0 * n.frac_top(),
                100.0 * n.frac_all()
            );
            let mut c = ChartBuilder::on(area)
                .caption(caption, (FONT, 12))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(44)
                .build_cartesian_2d(x0..x1, 0.0..h_max)
                .map_err(e2s)?;
            c.configure_mesh()
                .disable_mesh()
                .x_desc("r = distance from the axis [σ]")
                .y_desc("h [σ]")
                .label_style((FONT, 12))
                .axis_desc_style((FONT, 13))
                .draw()
                .map_err(e2s)?;
            c.draw_series(LineSeries::new(
                vec![(r_wall, 0.0), (r_wall, h_max)],
                BLACK.stroke_width(3),
            ))
            .map_err(e2s)?
            .label(format!("wall, r = D/2 = {r_wall}σ"))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], BLACK.stroke_width(3)));
            let col = |f: f64| viridis((f - fmin) / (fmax - fmin));
            let mut segs: Vec<&Segment> = p.segments.iter().collect();
            segs.sort_by(|a, b| a.force.total_cmp(&b.force)); // strongest on top
            c.draw_series(
                segs.iter()
                    .filter(|s| !s.wall_down)
                    .map(|s| PathElement::new(vec![s.a, s.b], col(s.force).stroke_width(2))),
            )
            .map_err(e2s)?
            .label("strongest 5 % (colour = |F|)")
            .legend(|(x, y)| {
                PathElement::new(vec![(x, y), (x + 16, y)], viridis(0.5).stroke_width(2))
            });
            c.draw_series(
                segs.iter()
                    .filter(|s| s.wall_down)
                    .map(|s| PathElement::new(vec![s.a, s.b], col(s.force).stroke_width(5))),
            )
            .map_err(e2s)?
            .label("… touching the wall, pointing down")
            .legend(|(x, y)| {
                PathElement::new(vec![(x, y), (x + 16, y)], viridis(0.5).stroke_width(5))
            });
            c.configure_series_labels()
                .position(SeriesLabelPosition::UpperLeft)
                .background_style(WHITE.mix(0.9))
                .border_style(RGBColor(180, 180, 180))
                .label_font((FONT, 11))
                .draw()
                .map_err(e2s)?;
        }
        let mut c = ChartBuilder::on(&bar)
            .margin_top(40)
            .margin_bottom(50)
            .margin_right(10)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..1.0, fmin..fmax)
            .map_err(e2s)?;
        c.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc("|F| [Mg]")
            .label_style((FONT, 12))
            .axis_desc_style((FONT, 13))
            .draw()
            .map_err(e2s)?;
        let steps = 60;
        c.draw_series((0..steps).map(|k| {
            let (a, b) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
            Rectangle::new(
                [
                    (0.0, fmin + a * (fmax - fmin)),
                    (1.0, fmin + b * (fmax - fmin)),
                ],
                viridis(0.5 * (a + b)).filled(),
            )
        }))
        .map_err(e2s)?;
        Ok(())
    })
}

/// Reads a run's snapshots at `heights` and draws [`network_figure`].
pub fn network_figure_of(run: &RunDir, diameter: f64, heights: &[f64], path: &Path) -> Result<()> {
    let mut panels = vec![];
    for &h in heights {
        if let Some((segments, net)) = network3d::strongest_segments(run, h)? {
            panels.push(NetworkPanel { segments, net });
        }
    }
    network_figure(&panels, diameter, run.seed, path)
}

fn series(label: String, pts: &[(f64, f64, f64)], k: usize) -> Series {
    Series::new(
        label,
        pts.iter().map(|p| (p.0, p.1)).collect(),
        Mark::LinePoints,
        k,
    )
    .with_errors(pts.iter().map(|p| p.2).collect())
}

fn panels(plots: &[XyPlot], path: &Path) -> Result<()> {
    let size = (SIZE.0 * plots.len() as u32 * 3 / 4, SIZE.1);
    let svg = svg_string(size, |root| {
        for (p, a) in plots.iter().zip(root.split_evenly((1, plots.len()))) {
            p.draw_into(&a)?;
        }
        Ok(())
    })?;
    crate::io::write_atomic(path, svg.as_bytes())
}

/// Fig. 3d analogue from `fw_profile.csv`: mobilisation f_t/(μ f_n) of the wall contacts
/// against depth below the pile top (bin centres), one series per D with the s.e. over seeds,
/// one panel per fill height in `heights` (heights absent from the table are left out).
pub fn mobilisation_figure(fw_profile: &Path, heights: &[f64], path: &Path) -> Result<()> {
    let rows = crate::analysis::mechanism::read_fw_profile(fw_profile)?;
    let mut diameters: Vec<f64> = rows.iter().map(|r| r.diameter).collect();
    diameters.sort_by(f64::total_cmp);
    diameters.dedup();
    let mut plots = vec![];
    for &h in heights {
        let mut p = XyPlot::new(
            &format!("Simulated (3D DEM): wall mobilisation at fill height {h}σ"),
            "depth below the pile top [σ]",
            "|f_t| / (μ |f_n|), mean ± s.e. over seeds",
        );
        for (k, &d) in diameters.iter().enumerate() {
            let sel: Vec<_> = rows
                .iter()
                .filter(|r| r.diameter == d && r.fill_height == h)
                .collect();
            if sel.is_empty() {
                continue;
            }
            let seeds = sel.iter().map(|r| r.seeds).max().unwrap_or(0);
            let pts: Vec<(f64, f64, f64)> = sel
                .iter()
                .map(|r| {
                    (
                        r.depth_lo as f64 + 0.5,
                        r.mobilisation_mean,
                        r.mobilisation_se,
                    )
                })
                .collect();
            p.series
                .push(series(format!("D = {d}σ ({seeds} seeds)"), &pts, k));
        }
        if p.series.is_empty() {
            continue;
        }
        p.y_range = Some((0.0, 1.05));
        p.legend = Corner::LowerRight;
        p.h_lines.push((1.0, "Coulomb threshold".into()));
        plots.push(p);
    }
    if plots.is_empty() {
        return Err(Error::input(
            fw_profile.display().to_string(),
            format!("no rows at the fill heights {heights:?}"),
            "regenerate it with `janssen ensemble mechanism --heights …` including them",
        ));
    }
    panels(&plots, path)
}

/// SM rotation figure, 3D analogue: left, the fraction of wall contacts whose vertical
/// friction reverses over an addition against the rotation share of their slip
/// (`rotation_bins.csv`), per D; right, per D, the rotation share and the reversed
/// fractions of rotation- and translation-dominated contacts (`rotation_by_diameter.csv`),
/// all with the s.e. over seeds.
pub fn rotation_figure(bins: &Path, by_diameter: &Path, path: &Path) -> Result<()> {
    use crate::analysis::mechanism::{self, RotationByDiameterKey, RotationStats};
    let nan = |v: Option<f64>| v.unwrap_or(f64::NAN);
    let b = mechanism::read_rotation_bins(bins)?;
    let mut left = XyPlot::new(
        "Simulated (3D DEM): friction reversals vs rotation share",
        "rotation share of the wall slip |s_r| / (|s_t| + |s_r|)",
        "fraction of wall contacts with f_t,z reversed",
    );
    let mut ds: Vec<f64> = b.iter().map(|r| r.diameter).collect();
    ds.sort_by(f64::total_cmp);
    ds.dedup();
    for (k, d) in ds.into_iter().enumerate() {
        let sel: Vec<_> = b.iter().filter(|r| r.diameter == d).collect();
        let pts: Vec<(f64, f64, f64)> = sel
            .iter()
            .map(|r| {
                (
                    0.5 * (r.share_lo + r.share_hi),
                    nan(r.reversed_mean),
                    nan(r.reversed_se),
                )
            })
            .collect();
        let seeds = sel.iter().map(|r| r.seeds as f64).fold(0.0, f64::max);
        left.series
            .push(series(format!("D = {d}σ ({seeds} seeds)"), &pts, k));
    }
    left.x_range = Some((0.0, 1.0));
    left.y_range = Some((0.0, 1.0));
    let t: Vec<(RotationByDiameterKey, RotationStats)> = mechanism::read_keyed(by_diameter)?;
    let mut right = XyPlot::new(
        "Simulated (3D DEM): per diameter, fill heights pooled",
        "cylinder diameter D [σ]",
        "fraction, mean ± s.e. over seeds",
    );
    type Pick = fn(&RotationStats) -> (Option<f64>, Option<f64>);
    let picks: [(Pick, &str); 3] = [
        (
            |s| (s.rotation_share_mean, s.rotation_share_se),
            "rotation share of the slip",
        ),
        (
            |s| {
                (
                    s.reversed_when_rotation_dominated,
                    s.reversed_when_rotation_dominated_se,
                )
            },
            "reversed | rotation dominates",
        ),
        (
            |s| {
                (
                    s.reversed_when_translation_dominated,
                    s.reversed_when_translation_dominated_se,
                )
            },
            "reversed | translation dominates",
        ),
    ];
    for (k, (pick, label)) in picks.into_iter().enumerate() {
        let pts: Vec<(f64, f64, f64)> = t
            .iter()
            .map(|(key, s)| {
                let (y, e) = pick(s);
                (key.diameter, nan(y), nan(e))
            })
            .collect();
        right.series.push(series(label.into(), &pts, k + 3));
    }
    right.y_range = Some((0.0, 1.0));
    panels(&[left, right], path)
}

/// One figure made (or skipped) by [`mechanism_figures`].
#[derive(Debug, Clone)]
pub struct Made {
    /// File name under the output folder.
    pub file: String,
    /// The paper panel it mirrors.
    pub panel: &'static str,
    /// What it shows.
    pub what: String,
    /// Where it came from (the library call and its inputs).
    pub source: String,
    /// Ok("made …" or "skipped (reason)"), or Err(what failed).
    pub status: std::result::Result<String, String>,
}

/// Diameter and fill heights of the network figure (paper: the anomaly and the Janssen
/// regime at D ≈ 8σ).
pub const NETWORK_D: f64 = 8.0;
/// Fill heights of the network and mobilisation panels \[σ\].
pub const MECHANISM_HEIGHTS: [f64; 2] = [10.0, 16.0];

/// The 3D mechanism figures for `janssen figures`, from the shipped data under `root`
/// (`data/dem3d/sweep-diameter` snapshots, `data/dem3d/mechanism` tables), into `out`. A
/// missing input skips its figure with the reason; nothing is simulated.
pub fn mechanism_figures(root: &Path, out: &Path) -> Vec<Made> {
    let sweep = root.join("data/dem3d/sweep-diameter");
    let mech = root.join("data/dem3d/mechanism");
    let rel = |p: &Path| p.strip_prefix(root).unwrap_or(p).display().to_string();
    let mut v = vec![];
    let t = std::time::Instant::now();
    let file = format!("dem3d-fig2cd-network-D{NETWORK_D}.svg");
    let status = (|| -> std::result::Result<String, String> {
        if !sweep.is_dir() {
            return Ok(format!("skipped ({} is not under the root)", rel(&sweep)));
        }
        let run = network3d::figure_run(&sweep, NETWORK_D, &MECHANISM_HEIGHTS, false)
            .map_err(|e| e.to_string())?;
        let Some((run, hs)) = run else {
            return Ok(format!(
                "skipped (no finished D{NETWORK_D} run under {} has contacts_h10.csv or contacts_h16.csv)",
                rel(&sweep)
            ));
        };
        network_figure_of(&run, NETWORK_D, &hs, &out.join(&file)).map_err(|e| e.to_string())?;
        Ok(format!(
            "made in {:.1} s (seed {}, h = {hs:?}σ)",
            t.elapsed().as_secs_f64(),
            run.seed
        ))
    })();
    v.push(Made {
        file,
        panel: "Fig. 2c/d (3D)",
        what: format!("strongest 5 % of grain–grain forces in the (r, h) plane at h = 10σ and 16σ, D = {NETWORK_D}σ, one seed; wall-down share vs all contacts"),
        source: format!("library: `janssen::figures::mechanism3d::network_figure_of({}/D{NETWORK_D}/seed…)`; numbers: `janssen ensemble network {} --diameter {NETWORK_D} --heights 10,16`", rel(&sweep), rel(&sweep)),
        status,
    });
    let t = std::time::Instant::now();
    let fw = mech.join("fw_profile.csv");
    let file = "dem3d-fig3d-mobilisation.svg".to_string();
    let status = if fw.exists() {
        mobilisation_figure(&fw, &MECHANISM_HEIGHTS, &out.join(&file))
            .map(|()| format!("made in {:.1} s", t.elapsed().as_secs_f64()))
            .map_err(|e| e.to_string())
    } else {
        Ok(format!("skipped ({} is not under the root)", rel(&fw)))
    };
    v.push(Made {
        file,
        panel: "Fig. 3d (3D)",
        what: "mobilisation f_t/(μ f_n) of the wall contacts vs depth per D at h = 10σ, 16σ, s.e. over seeds".into(),
        source: format!("library: `janssen::figures::mechanism3d::mobilisation_figure({})`", rel(&fw)),
        status,
    });
    let t = std::time::Instant::now();
    let (bins, by_d) = (
        mech.join("rotation_bins.csv"),
        mech.join("rotation_by_diameter.csv"),
    );
    let file = "dem3d-sm-rotation.svg".to_string();
    let status = match [&bins, &by_d].into_iter().find(|p| !p.exists()) {
        Some(p) => Ok(format!("skipped ({} is not under the root)", rel(p))),
        None => rotation_figure(&bins, &by_d, &out.join(&file))
            .map(|()| format!("made in {:.1} s", t.elapsed().as_secs_f64()))
            .map_err(|e| e.to_string()),
    };
    v.push(Made {
        file,
        panel: "SM rotation (3D)",
        what: "friction reversals at the wall vs the rotation share of the slip, per D, s.e. over seeds".into(),
        source: format!(
            "library: `janssen::figures::mechanism3d::rotation_figure({}, {})`",
            rel(&bins),
            rel(&by_d)
        ),
        status,
    });
    v
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_rotation_table_cell_that_is_not_a_number_names_file_and_column() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rotation_bins.csv");
        let head = "diameter_sigma,share_lo,share_hi,seeds,contacts,reversed_mean,reversed_se";
        std::fs::write(&path, format!("# c\n{head}\n8,0.0,0.1,3,40,0.2500,\n")).unwrap();
        let rows = crate::analysis::mechanism::read_rotation_bins(&path).unwrap();
        assert_eq!((rows[0].seeds, rows[0].reversed_se), (3, None));
        std::fs::write(&path, format!("# c\n{head}\n8,0.0,0.1,x,40,0.25,\n")).unwrap();
        let e = crate::analysis::mechanism::read_rotation_bins(&path).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("rotation_bins.csv:3, column 'seeds'"), "{msg}");
        assert_eq!(e.exit_code(), 2);
        let renamed = head.replace("reversed_se", "reversed_sd");
        std::fs::write(&path, format!("{renamed}\n8,0.0,0.1,3,40,0.25,\n")).unwrap();
        let e = crate::analysis::mechanism::read_rotation_bins(&path).unwrap_err();
        assert!(
            e.to_string().contains("rotation_bins.csv") && e.to_string().contains("reversed_se"),
            "{e}"
        );
    }
}

//! The 3D wedge figure (paper Fig. 4b in a cylinder; simulated data): two views of one
//! packing near the addition. Left, the (ρ, z) projection: every sphere at its distance from
//! the axis and its height, arrows (Δρ, Δz) scaled by a power of ten; the wall at ρ = R. Right,
//! the wall unrolled: the wall spheres at (R φ, z) with arrows (R Δφ, Δz). Risen wall spheres b
//! and their wedges c are filled, each wedge joined to its b, the added sphere a is shaded.
//! The plot only draws: roles and displacements come from the study's `seedS.csv`.

use crate::error::{Error, Result};
use crate::plot::style::{color, e2s, render_svg, FONT};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// One sphere of the table.
#[derive(Debug, Clone)]
struct Row {
    id: usize,
    p: [f64; 3],
    r: f64,
    rho: f64,
    u: [f64; 3],
    d_rho: f64,
    wall: bool,
    role: String,
    wedge: Option<usize>,
}

/// The table's rows (read through [`crate::analysis::wedge3d::Wedge3Row`]), its diameter (NaN
/// without its `#` line) and seed.
fn read(csv: &Path) -> Result<(Vec<Row>, f64, String)> {
    let t = crate::analysis::wedge3d::read_csv(csv)?;
    let z = |v: Option<f64>| v.unwrap_or(0.0);
    let rows = t
        .rows
        .into_iter()
        .map(|r| Row {
            id: r.id,
            p: [r.x, r.y, r.z],
            r: r.r,
            rho: r.rho,
            u: [z(r.dx), z(r.dy), z(r.dz)],
            d_rho: z(r.d_rho),
            wall: r.wall.is_some(),
            role: r.role,
            wedge: r.wedge,
        })
        .collect();
    Ok((
        rows,
        t.diameter.unwrap_or(f64::NAN),
        t.seed.unwrap_or_default(),
    ))
}

/// Risen wall spheres highlighted (largest rises first).
const HIGHLIGHT: usize = 5;

/// "10" with a superscript exponent.
fn pow10(e: i32) -> String {
    let sup = |c: char| match c {
        '-' => '⁻',
        '0' => '⁰',
        '1' => '¹',
        '2' => '²',
        '3' => '³',
        '4' => '⁴',
        '5' => '⁵',
        '6' => '⁶',
        '7' => '⁷',
        '8' => '⁸',
        _ => '⁹',
    };
    format!("10{}", e.to_string().chars().map(sup).collect::<String>())
}

/// The arrow scale 1, 2 or 5 × 10ᵏ (at most 10⁷) that makes the largest arrow at most 1.5σ
/// long, and its label.
fn arrow_scale(rows: &[Row]) -> (f64, String) {
    let m = rows
        .iter()
        .map(|r| (r.u[0] * r.u[0] + r.u[1] * r.u[1] + r.u[2] * r.u[2]).sqrt())
        .fold(0.0, f64::max);
    let want = if m > 0.0 { (1.5 / m).min(1e7) } else { 1e5 };
    let e = want.log10().floor();
    let mant = [5.0, 2.0, 1.0]
        .into_iter()
        .find(|k| k * 10f64.powf(e) <= want)
        .unwrap_or(1.0);
    let label = if mant == 1.0 {
        pow10(e as i32)
    } else {
        format!("{mant}·{}", pow10(e as i32))
    };
    (mant * 10f64.powf(e), label)
}

/// Draws one packing's table (`seedS.csv` of `janssen study models/scenes/wedge3d.toml`)
/// into `svg`, showing the top `window` σ of the pile (or more, down to the highlighted
/// spheres).
pub fn wedge3d_figure(csv: &Path, svg: &Path, window: f64) -> Result<()> {
    let (rows, d, seed) = read(csv)?;
    let cyl = 0.5 * d;
    let top = rows.iter().map(|r| r.p[2] + r.r).fold(0.0, f64::max);
    // The five largest rises and their wedges are highlighted, the other risen spheres paled.
    let mut rows = rows;
    let mut risen: Vec<(f64, usize)> = rows
        .iter()
        .filter(|r| r.role == "risen")
        .map(|r| (r.u[2], r.id))
        .collect();
    risen.sort_by(|a, b| b.0.total_cmp(&a.0));
    let n_risen = risen.len();
    let top_ids: Vec<usize> = risen.iter().take(HIGHLIGHT).map(|q| q.1).collect();
    let wedges: Vec<usize> = rows
        .iter()
        .filter(|r| top_ids.contains(&r.id))
        .filter_map(|r| r.wedge)
        .collect();
    for r in rows.iter_mut() {
        r.role = if top_ids.contains(&r.id) {
            "risen".into()
        } else if wedges.contains(&r.id) {
            "wedge".into()
        } else if r.role == "risen" {
            "other".into()
        } else if r.role == "added" {
            "added".into()
        } else {
            String::new()
        };
        if r.role != "risen" {
            r.wedge = None;
        }
    }
    let rows = rows;
    // The window: the top `window` σ, extended down to the highlighted spheres.
    let low = rows
        .iter()
        .filter(|r| r.role == "risen" || r.role == "wedge")
        .map(|r| r.p[2] - r.r - 0.3)
        .fold(top - window, f64::min);
    let (z0, z1) = (low.max(-0.3), top + 2.2);
    let shown: Vec<&Row> = rows
        .iter()
        .filter(|r| r.p[2] + r.r >= z0 && r.p[2] - r.r <= z1)
        .collect();
    let (scale, scale_label) = arrow_scale(&rows);
    // The unrolled wall: azimuth measured from the added sphere's (so a sits at 0).
    let a = rows.iter().find(|r| r.role == "added");
    let phi_a = a.map(|a| a.p[1].atan2(a.p[0])).unwrap_or(0.0);
    let wrap = |phi: f64| {
        let mut q = phi - phi_a;
        while q > std::f64::consts::PI {
            q -= 2.0 * std::f64::consts::PI;
        }
        while q < -std::f64::consts::PI {
            q += 2.0 * std::f64::consts::PI;
        }
        q
    };
    let half = std::f64::consts::PI * cyl;
    let ph = 620.0;
    let pw_left = ph * (cyl + 0.8) / (z1 - z0);
    let pw_right = ph * (2.0 * half + 1.0) / (z1 - z0);
    let size = ((pw_left + pw_right) as u32 + 260, ph as u32 + 120);
    let role_style = |role: &str| match role {
        "added" => RGBColor(110, 110, 110).filled(),
        "risen" => color(1).mix(0.8).filled(),
        "other" => color(1).mix(0.22).filled(),
        "wedge" => color(2).mix(0.8).filled(),
        _ => RGBColor(215, 215, 215).mix(0.35).filled(),
    };
    let title = format!(
        "wedge test in 3D (simulated DEM, frictionless spheres, D = {d}σ, seed {seed}): displacement ×{scale_label}"
    );
    render_svg(svg, size, |root| {
        let root = root.titled(&title, (FONT, 16)).map_err(e2s)?;
        let split = pw_left as u32 + 110;
        let (left, right) = root.split_horizontally(split);
        // Arrows: shaft and a two-stroke head, in data units.
        let arrow = |from: (f64, f64), d: (f64, f64), st: ShapeStyle| {
            let to = (from.0 + scale * d.0, from.1 + scale * d.1);
            let len = (scale * d.0).hypot(scale * d.1);
            let mut v = vec![PathElement::new(vec![from, to], st)];
            if len > 0.03 {
                let (ux, uy) = (scale * d.0 / len, scale * d.1 / len);
                let hl = 0.1f64.min(0.5 * len);
                for s in [-1.0, 1.0] {
                    let h = (
                        to.0 - hl * (ux * 0.866 - s * uy * 0.5),
                        to.1 - hl * (uy * 0.866 + s * ux * 0.5),
                    );
                    v.push(PathElement::new(vec![to, h], st));
                }
            }
            v
        };
        // Left: (ρ, z).
        let mut c = ChartBuilder::on(&left)
            .caption("(ρ, z): all spheres, arrows (Δρ, Δz)", (FONT, 13))
            .margin(8)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..cyl + 0.8, z0..z1)
            .map_err(e2s)?;
        c.configure_mesh()
            .disable_mesh()
            .x_desc("distance from the axis ρ [σ]")
            .y_desc("height z [σ]")
            .label_style((FONT, 12))
            .draw()
            .map_err(e2s)?;
        let px = {
            let xr = c.plotting_area().get_pixel_range().0;
            (xr.end - xr.start) as f64 / (cyl + 0.8)
        };
        c.draw_series(LineSeries::new(
            vec![(cyl, z0), (cyl, z1)],
            BLACK.stroke_width(3),
        ))
        .map_err(e2s)?;
        for role in ["", "other", "wedge", "risen", "added"] {
            let st = role_style(role);
            c.draw_series(
                shown
                    .iter()
                    .filter(|r| r.role == role)
                    .map(|r| Circle::new((r.rho, r.p[2]), (r.r * px) as i32, st)),
            )
            .map_err(e2s)?;
        }
        c.draw_series(
            shown
                .iter()
                .filter(|r| !r.role.is_empty() && r.role != "other")
                .map(|r| Circle::new((r.rho, r.p[2]), (r.r * px) as i32, BLACK.stroke_width(1))),
        )
        .map_err(e2s)?;
        c.draw_series(
            shown
                .iter()
                .filter(|r| r.role != "added")
                .flat_map(|r| arrow((r.rho, r.p[2]), (r.d_rho, r.u[2]), BLACK.stroke_width(1))),
        )
        .map_err(e2s)?;
        // Each risen b joined to its wedge c.
        c.draw_series(shown.iter().filter_map(|b| {
            let w = b.wedge?;
            let cw = rows.iter().find(|r| r.id == w)?;
            Some(PathElement::new(
                vec![(b.rho, b.p[2]), (cw.rho, cw.p[2])],
                color(2).stroke_width(2),
            ))
        }))
        .map_err(e2s)?;
        // Right: the unrolled wall.
        let mut c = ChartBuilder::on(&right)
            .caption(
                "wall unrolled: wall spheres, arrows (R Δφ, Δz); a at R φ = 0",
                (FONT, 13),
            )
            .margin(8)
            .x_label_area_size(40)
            .y_label_area_size(40)
            .build_cartesian_2d(-half - 0.5..half + 0.5, z0..z1)
            .map_err(e2s)?;
        c.configure_mesh()
            .disable_mesh()
            .x_desc("arc length along the wall R φ [σ]")
            .y_desc("height z [σ]")
            .label_style((FONT, 12))
            .draw()
            .map_err(e2s)?;
        let px = {
            let xr = c.plotting_area().get_pixel_range().0;
            (xr.end - xr.start) as f64 / (2.0 * half + 1.0)
        };
        let on_wall: Vec<&&Row> = shown
            .iter()
            .filter(|r| r.wall || r.role == "added")
            .collect();
        let at = |r: &Row| (cyl * wrap(r.p[1].atan2(r.p[0])), r.p[2]);
        let other = format!(
            "other risen wall spheres ({} in all rose > threshold)",
            n_risen
        );
        for (role, label) in [
            ("", "sphere (right: wall spheres only)"),
            ("other", other.as_str()),
            ("wedge", "wedge c of a highlighted b (moved outward)"),
            ("risen", "the five largest rises b"),
            ("added", "added sphere a"),
        ] {
            let st = role_style(role);
            c.draw_series(
                on_wall
                    .iter()
                    .filter(|r| r.role == role)
                    .map(|r| Circle::new(at(r), (r.r * px) as i32, st)),
            )
            .map_err(e2s)?
            .label(label)
            .legend(move |(x, y)| Circle::new((x + 8, y), 6, st));
        }
        c.draw_series(
            on_wall
                .iter()
                .filter(|r| !r.role.is_empty() && r.role != "other")
                .map(|r| Circle::new(at(r), (r.r * px) as i32, BLACK.stroke_width(1))),
        )
        .map_err(e2s)?;
        c.draw_series(on_wall.iter().filter(|r| r.role != "added").flat_map(|r| {
            let rho = r.rho.max(1e-9);
            // tangential displacement ẑ×ρ̂ · u
            let ut = (-r.p[1] * r.u[0] + r.p[0] * r.u[1]) / rho;
            arrow(at(r), (ut * cyl / rho, r.u[2]), BLACK.stroke_width(1))
        }))
        .map_err(e2s)?
        .label(format!("displacement ×{scale_label} [σ]"))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLACK.stroke_width(1)));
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

/// The 3D wedge figure of a study folder (`packings.csv`, `summary.json` naming the packing
/// to draw in `figure_csv`) as `OUT/dem3d-fig4b-wedge.svg`.
pub fn wedge3d_figures(data_dir: &Path, out_dir: &Path) -> Result<Vec<PathBuf>> {
    use crate::analysis::wedge3d::{Wedge3dSummary, SUMMARY_HINT};
    let sp = data_dir.join("summary.json");
    let file = Wedge3dSummary::read(data_dir)?.figure_csv.ok_or_else(|| {
        Error::input(
            sp.display().to_string(),
            "figure_csv is null: the study has no packing to draw",
            SUMMARY_HINT,
        )
    })?;
    std::fs::create_dir_all(out_dir).map_err(|e| Error::io(out_dir, e))?;
    let out = out_dir.join("dem3d-fig4b-wedge.svg");
    wedge3d_figure(&data_dir.join(file), &out, 7.0)?;
    Ok(vec![out])
}

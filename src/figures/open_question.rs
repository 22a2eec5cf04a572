//! The figures of the paper's remaining 3D panels and of its open question: F_c(D)
//! (`janssen ensemble fc`), the deposition arms (`janssen ensemble protocol`) and the tall
//! column (`janssen ensemble tall`), friction at one D (`janssen ensemble friction --figures`). Each `write_*` runs its study (which writes the tables),
//! then draws the panels next to them with [`crate::plot::xy`]. Every panel is simulated data
//! and says so in its title.

use crate::analysis::ensemble3d::model_curve;
use crate::analysis::fc_diameter::{fc_job, BandChoice, FcStudy, SeedSet};
use crate::analysis::open_question::{open_question, OpenQuestion};
use crate::analysis::tall_column::{binned_track, tall_job, TallSpec, TallStudy};
use crate::dem::wall_stream::Window;
use crate::error::Result;
use crate::fit::ensemble::Bins;
use crate::fit::ensemble_job::EnsembleFitSpec;
use crate::plot::xy::{Corner, Mark, Series, XyPlot};
use std::path::{Path, PathBuf};

/// The paper's simulation-set F_c \[Mg\] (its Fig. 2a fit).
pub const PAPER_F_C: f64 = -0.36;

fn finite(v: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        0.0
    }
}

/// A binned seed-mean curve as a line with ± s.e. bars, over the bins every seed has.
fn seed_mean_series(
    label: String,
    stats: &[crate::fit::ensemble::BinStat],
    color: usize,
) -> Series {
    let pts: Vec<_> = stats
        .iter()
        .filter(|b| b.in_every_seed && b.mean.is_finite())
        .collect();
    Series::new(
        label,
        pts.iter().map(|b| (b.centre, b.mean)).collect(),
        Mark::LinePoints,
        color,
    )
    .with_errors(pts.iter().map(|b| b.se.unwrap_or(0.0)).collect())
}

fn save(p: &XyPlot, out: &Path, name: &str, files: &mut Vec<PathBuf>) -> Result<()> {
    let f = out.join(name);
    p.save(&f)?;
    files.push(f);
    Ok(())
}

/// `janssen ensemble fc` with its figures `fc-vs-diameter.svg` (F_c per D with seed errors,
/// their weighted mean and the paper's value) and `fc-predicted-excess.svg` (Eq. maxan from
/// the wall against the measured binned maximum, per D).
pub fn write_fc(
    sweeps: &[PathBuf],
    sets: &[SeedSet],
    band: BandChoice,
    window: Window,
    min_diameter: f64,
    out: &Path,
) -> Result<(FcStudy, Vec<PathBuf>)> {
    let (study, mut files) = fc_job(sweeps, sets, band, window, min_diameter, out)?;
    let rows: Vec<_> = study
        .rows
        .iter()
        .filter(|r| r.diameter >= min_diameter)
        .collect();
    let label = study.band_label();
    // a diameter with one seed has no error bar and stays out of the χ² and the fits
    let single = if rows.iter().any(|r| !r.f_c_se.is_finite()) {
        " (no bar: one seed, not in χ² or fits)"
    } else {
        ""
    };
    let mut p = XyPlot::new(
        &format!("F_c(D) measured at the wall, {label} (simulated, 3D DEM)"),
        "column diameter D [σ]",
        "band mean wall friction per contact F_c [Mg]",
    );
    p.series.push(
        Series::new(
            format!("measured band, mean ± s.e. over seeds{single}"),
            rows.iter().map(|r| (r.diameter, r.f_c)).collect(),
            Mark::Points,
            0,
        )
        .with_errors(rows.iter().map(|r| finite(r.f_c_se)).collect()),
    );
    if let Some(t) = &study.test {
        p.h_lines.push((
            t.f_c_mean,
            format!(
                "weighted mean {:.3} ± {:.3} (χ² {:.1}/{} dof, p = {:.2})",
                t.f_c_mean, t.f_c_mean_se, t.chi2, t.dof, t.p
            ),
        ));
    }
    p.h_lines
        .push((PAPER_F_C, "paper's simulation fit −0.36".into()));
    p.legend = Corner::LowerRight;
    save(&p, out, "fc-vs-diameter.svg", &mut files)?;

    let mut q = XyPlot::new(
        &format!("max(m_a/m) − 1, wall (Eq. maxan) and scale, {label} (simulated)"),
        "column diameter D [σ]",
        "max(m_a/m) − 1",
    );
    q.series.push(
        Series::new(
            format!("Eq. maxan with the measured F_c, n_c, band{single}"),
            rows.iter()
                .map(|r| (r.diameter, r.predicted_excess))
                .collect(),
            Mark::Points,
            0,
        )
        .with_errors(rows.iter().map(|r| finite(r.predicted_excess_se)).collect()),
    );
    let measured: Vec<_> = rows
        .iter()
        .filter_map(|r| r.binned_max.map(|m| (r.diameter, m)))
        .collect();
    if !measured.is_empty() {
        q.series.push(
            Series::new(
                "binned maximum of the same runs",
                measured.iter().map(|m| (m.0 + 0.08, m.1 .0)).collect(),
                Mark::Points,
                1,
            )
            .with_errors(
                measured
                    .iter()
                    .map(|m| finite(m.1 .1.unwrap_or(0.0)))
                    .collect(),
            ),
        );
    }
    // the weighted power laws of both (the slopes of the report), drawn over the diameters shown
    let (d_lo, d_hi) = rows.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), r| {
        (lo.min(r.diameter), hi.max(r.diameter))
    });
    for (color, (what, fit)) in study.excess_slopes(min_diameter).into_iter().enumerate() {
        let Some(fit) = fit else { continue };
        let curve = (0..=40)
            .map(|i| {
                let d = d_lo * (d_hi / d_lo).powf(i as f64 / 40.0);
                (d, fit.at(d))
            })
            .collect();
        q.series.push(Series::new(
            format!(
                "{what}: fitted ∝ D^({:.2} ± {:.2}), {} diameters (1/D: −1)",
                fit.slope, fit.se, fit.points
            ),
            curve,
            Mark::Dashed,
            color,
        ));
    }
    q.h_lines.push((0.0, String::new()));
    save(&q, out, "fc-predicted-excess.svg", &mut files)?;
    Ok((study, files))
}

/// `janssen ensemble protocol` with its figures: `protocol-curves.svg` (m_a/m against h per
/// arm, with the paper's two model curves at the arms' D), `protocol-excess.svg` (the binned
/// maximum per arm against the paper's sets) and `protocol-fc.svg` (F_c per arm, fitted and at
/// the wall, against the paper's).
pub fn write_protocol(
    arms: &[(String, PathBuf)],
    paper: &[PathBuf],
    bins: &Bins,
    spec: &EnsembleFitSpec,
    window: Window,
    out: &Path,
) -> Result<(OpenQuestion, Vec<PathBuf>)> {
    let (q, file) = open_question(arms, paper, bins, spec, window, out)?;
    let mut files = vec![file];
    let d = q.arms.first().map(|a| a.diameter).unwrap_or(8.0);
    let h_max = q
        .arms
        .iter()
        .map(|a| a.curve.bins.stop)
        .fold(16.0, f64::max);
    let mut c = XyPlot::new(
        &format!("The open question at D = {d}σ: deposition arms (simulated) and the paper's sets"),
        "filling height h [σ]",
        "m_a / m",
    );
    for (i, a) in q.arms.iter().enumerate() {
        let label = format!("{} ({} seeds)", a.name, a.seeds);
        c.series.push(seed_mean_series(label, &a.curve.stats, i));
    }
    for (k, p) in q.paper.iter().enumerate() {
        c.series.push(Series::new(
            format!("{} (model)", p.name),
            model_curve(&p.params, d, h_max)?,
            Mark::Dashed,
            q.arms.len() + k,
        ));
    }
    c.h_lines.push((1.0, String::new()));
    save(&c, out, "protocol-curves.svg", &mut files)?;

    let mut e = XyPlot::new(
        &format!("Binned maximum per arm at D = {d}σ (simulated) and the paper's models"),
        "arm (see legend)",
        "max(m_a/m) − 1",
    );
    for (i, a) in q.arms.iter().enumerate() {
        if let Some(m) = a.binned_max {
            e.series.push(
                Series::new(
                    format!("{} ({} seeds)", a.name, a.seeds),
                    vec![((i + 1) as f64, m.value)],
                    Mark::Points,
                    i,
                )
                .with_errors(vec![m.se.unwrap_or(0.0)]),
            );
        }
    }
    for p in &q.paper {
        e.h_lines
            .push((p.excess, format!("{} model: {:.3}", p.name, p.excess)));
    }
    e.x_range = Some((0.0, q.arms.len() as f64 + 1.0));
    save(&e, out, "protocol-excess.svg", &mut files)?;

    let mut f = XyPlot::new(
        &format!("F_c per arm at D = {d}σ (simulated): fitted and measured at the wall"),
        "arm (see legend)",
        "F_c [Mg]",
    );
    for (i, a) in q.arms.iter().enumerate() {
        let x = (i + 1) as f64;
        if let Some(v) = a.fit[4] {
            f.series.push(
                Series::new(
                    format!("{}: fit", a.name),
                    vec![(x - 0.1, v.value)],
                    Mark::Points,
                    i,
                )
                .with_errors(vec![v.se.unwrap_or(0.0)]),
            );
        }
        if let Some(v) = a.f_c_wall {
            f.series.push(
                Series::new(
                    format!("{}: at the wall", a.name),
                    vec![(x + 0.1, v.value)],
                    Mark::Points,
                    i,
                )
                .with_errors(vec![v.se.unwrap_or(0.0)]),
            );
        }
    }
    for p in &q.paper {
        f.h_lines
            .push((p.params.f_c, format!("{}: {}", p.name, p.params.f_c)));
    }
    f.x_range = Some((0.0, q.arms.len() as f64 + 1.0));
    f.legend = Corner::LowerRight;
    save(&f, out, "protocol-fc.svg", &mut files)?;
    Ok((q, files))
}

/// How many tracked grains Fig. 3c draws (the longest tracks).
pub const TRACKS_DRAWN: usize = 8;

/// `janssen ensemble tall` with its figures: `tall-fig3a-fw-depth.svg` (⟨F_w⟩ by depth with the
/// zones), `tall-fig3d-ratio-depth.svg` (f_t,z/(μ|f_n|) by depth with the ξ fit),
/// `tall-fig3c-burial.svg` (the wall force of tracked grains against their depth),
/// `tall-figS1-wall.svg` (the unrolled wall, one arrow per contact) and
/// `tall-figS1-fraction.svg` (the compressive share by height).
pub fn write_tall(spec: &TallSpec, out: &Path) -> Result<(TallStudy, Vec<PathBuf>)> {
    let (s, mut files) = tall_job(spec, out)?;
    let tag = format!(
        "D = {}σ, fill {}σ, {} seeds (simulated)",
        spec.diameter,
        spec.height,
        s.seeds.len()
    );
    let mut a = XyPlot::new(
        &format!("Wall friction by depth, {tag}"),
        "depth below the pile top z [σ]",
        "⟨F_w⟩ per wall contact [Mg] (+ = up)",
    );
    a.series.push(
        Series::new(
            "mean ± s.e. over seeds",
            s.profile.iter().map(|b| (b.depth_lo + 0.5, b.fw)).collect(),
            Mark::LinePoints,
            0,
        )
        .with_errors(s.profile.iter().map(|b| finite(b.fw_se)).collect()),
    );
    if let Some((b, z)) = &s.zones {
        a.v_lines.push((b.lo, format!("band top {}σ (h_a)", b.lo)));
        a.v_lines
            .push((b.hi, format!("band bottom {}σ (h*)", b.hi)));
        a.h_lines.push((
            z[1].fw,
            format!("band mean {:.3} ± {:.3}", z[1].fw, z[1].fw_se),
        ));
    }
    a.h_lines.push((0.0, String::new()));
    a.legend = Corner::UpperLeft;
    save(&a, out, "tall-fig3a-fw-depth.svg", &mut files)?;

    let mut d = XyPlot::new(
        &format!("Mobilisation of the wall contacts by depth, {tag}"),
        "depth below the pile top z [σ]",
        "f_t,z / (μ |f_n|)",
    );
    d.series.push(
        Series::new(
            "mean ± s.e. over seeds",
            s.profile
                .iter()
                .map(|b| (b.depth_lo + 0.5, b.ratio))
                .collect(),
            Mark::Points,
            0,
        )
        .with_errors(s.profile.iter().map(|b| finite(b.ratio_se)).collect()),
    );
    let (xm, xs, xn) = s.xi_mean_se();
    if let Some(f) = s.xi_mean_profile {
        let zmax = s.profile.last().map(|b| b.depth_lo + 1.0).unwrap_or(f.z0);
        let n = 60;
        let pts = (0..=n)
            .map(|i| {
                let z = f.z0 + (zmax - f.z0) * i as f64 / n as f64;
                (z, f.r_inf * (1.0 - (-(z - f.z0) / f.xi).exp()))
            })
            .collect();
        let label = if xn > 0 {
            format!(
                "r∞(1 − e^(−(z − {})/ξ)), ξ = {:.1}σ; per seed {xm:.1} ± {xs:.1}σ",
                f.z0, f.xi
            )
        } else {
            format!("r∞(1 − e^(−(z − {})/ξ)), ξ = {:.1}σ", f.z0, f.xi)
        };
        d.series.push(Series::new(label, pts, Mark::Line, 1));
    }
    d.h_lines.push((0.0, String::new()));
    d.legend = Corner::UpperLeft;
    save(&d, out, "tall-fig3d-ratio-depth.svg", &mut files)?;

    let mut longest: Vec<_> = s.tracks.iter().collect();
    longest.sort_by_key(|t| std::cmp::Reverse(binned_track(t).len()));
    let mut c = XyPlot::new(
        &format!(
            "Wall force on single grains as they are buried, D = {}σ (simulated)",
            spec.diameter
        ),
        "depth of the grain below the pile top [σ]",
        "f_t,z on the grain, mean per 1σ of depth [Mg] (+ = up)",
    );
    for (i, t) in longest.iter().take(TRACKS_DRAWN).enumerate() {
        c.series.push(Series::new(
            format!("seed {} grain {}", t.seed, t.id),
            binned_track(t).iter().map(|b| (b.0 + 0.5, b.1)).collect(),
            Mark::LinePoints,
            i,
        ));
    }
    c.h_lines.push((0.0, String::new()));
    save(&c, out, "tall-fig3c-burial.svg", &mut files)?;

    if let Some(w) = &s.wall {
        let scale = {
            let m = w.arrows.iter().map(|a| a.ft_z.abs()).fold(0.0, f64::max);
            if m > 0.0 {
                0.9 / m
            } else {
                1.0
            }
        };
        let mut u = XyPlot::new(
            &format!(
                "The wall unrolled at fill {}σ, seed {}, D = {}σ (simulated): arrows ∝ f_t,z",
                spec.wall_height, w.seed, spec.diameter
            ),
            "arc length along the wall [σ]",
            "grain-centre height z [σ]",
        );
        for (k, up) in [(1usize, false), (0usize, true)] {
            let mut first = true;
            for a in w.arrows.iter().filter(|a| (a.ft_z >= 0.0) == up) {
                let label = if first {
                    first = false;
                    if up {
                        "supportive (up on the grain)".to_string()
                    } else {
                        "compressive (down on the grain)".to_string()
                    }
                } else {
                    String::new()
                };
                u.series.push(Series::new(
                    label,
                    vec![(a.s, a.z), (a.s, a.z + scale * a.ft_z)],
                    Mark::Line,
                    k,
                ));
                u.series
                    .push(Series::new("", vec![(a.s, a.z)], Mark::Points, k));
            }
        }
        u.legend = Corner::UpperRight;
        save(&u, out, "tall-figS1-wall.svg", &mut files)?;

        let mut fr = XyPlot::new(
            &format!(
                "Compressive share of the wall contacts by height at fill {}σ (simulated)",
                spec.wall_height
            ),
            "grain-centre height z [σ]",
            "share with f_t,z < 0",
        );
        fr.series.push(Series::new(
            format!("seed {}", w.seed),
            w.by_height
                .iter()
                .map(|f| (f.z_lo + 0.5, f.compressive))
                .collect(),
            Mark::LinePoints,
            0,
        ));
        fr.series.push(Series::new(
            "all seeds pooled",
            s.wall_pooled
                .iter()
                .map(|f| (f.z_lo + 0.5, f.compressive))
                .collect(),
            Mark::LinePoints,
            1,
        ));
        fr.h_lines.push((0.5, String::new()));
        fr.y_range = Some((0.0, 1.0));
        save(&fr, out, "tall-figS1-fraction.svg", &mut files)?;
    }
    Ok((s, files))
}

/// `janssen ensemble friction`: the binned curve of every `dir/mu{μ}` ensemble, written as
/// `summary.csv` and `summary_bins.csv` into `out` ([`crate::analysis::friction::tables`]),
/// and with `figures` the panels of [`write_friction`]. A `mu{μ}` folder with no finished
/// run yet is left out and named in [`FrictionJob::unfinished`].
pub fn friction_job(dir: &Path, bins: &Bins, out: &Path, figures: bool) -> Result<FrictionJob> {
    let sweep = crate::analysis::friction::load(dir, bins)?;
    let curves = sweep.curves;
    let (summary, by_bin) = crate::analysis::friction::tables(&curves)?;
    std::fs::create_dir_all(out).map_err(|e| crate::error::Error::io(out, e))?;
    let mut files = vec![out.join("summary.csv"), out.join("summary_bins.csv")];
    crate::io::write_atomic(&files[0], summary.as_bytes())?;
    crate::io::write_atomic(&files[1], by_bin.as_bytes())?;
    if figures {
        files.extend(write_friction(&curves, out)?);
    }
    Ok(FrictionJob {
        summary,
        files,
        unfinished: sweep.unfinished,
    })
}

/// What [`friction_job`] made.
#[derive(Debug)]
pub struct FrictionJob {
    /// `summary.csv`'s text.
    pub summary: String,
    /// The files written.
    pub files: Vec<PathBuf>,
    /// The `mu{μ}` folders left out: none of their runs has finished.
    pub unfinished: Vec<PathBuf>,
}

/// The friction sweep's panels (the paper's SM friction panel, `janssen ensemble friction
/// --figures`): `friction-curves.svg` (m_a/m against h per μ, ± s.e. over seeds) and
/// `friction-max.svg` (the binned maximum of m_a/m − 1 against μ, ± s.e. over seeds: the
/// strength of the anomaly and whether it is monotonic in μ). `curves` are
/// [`crate::analysis::friction::load`]'s, by increasing μ.
pub fn write_friction(
    curves: &[(f64, crate::fit::ensemble::BinnedCurve)],
    out: &Path,
) -> Result<Vec<PathBuf>> {
    let mut files = vec![];
    let d = curves.first().map(|c| c.1.diameter).unwrap_or(f64::NAN);
    let mut c = XyPlot::new(
        &format!(
            "Simulated (3D DEM, D = {d}σ): m_a/m vs h per friction μ (grain–grain = wall), ± s.e. over seeds"
        ),
        "filling height h [σ]",
        "m_a / m",
    );
    for (i, (mu, curve)) in curves.iter().enumerate() {
        let label = format!("μ = {mu} ({} seeds)", curve.seeds);
        c.series.push(seed_mean_series(label, &curve.stats, i));
    }
    c.h_lines.push((1.0, "m_a = m".into()));
    save(&c, out, "friction-curves.svg", &mut files)?;

    let mut m = XyPlot::new(
        &format!("Simulated (3D DEM, D = {d}σ): strength of the anomaly against friction μ"),
        "friction coefficient μ (grain–grain = grain–wall)",
        "binned max(m_a/m) − 1",
    );
    let maxima: Vec<_> = curves
        .iter()
        .filter_map(|(mu, c)| c.max().map(|b| (*mu, b)))
        .collect();
    m.series.push(
        Series::new(
            "mean over seeds ± s.e. (2σ bins every seed has)".to_string(),
            maxima.iter().map(|(mu, b)| (*mu, b.mean)).collect(),
            Mark::LinePoints,
            0,
        )
        .with_errors(maxima.iter().map(|(_, b)| b.se.unwrap_or(0.0)).collect()),
    );
    m.x_log = true;
    m.h_lines.push((0.0, "no anomaly".into()));
    save(&m, out, "friction-max.svg", &mut files)?;
    Ok(files)
}

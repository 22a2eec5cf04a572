//! Figures of the 3D ensembles (simulated data, marked as such in every title): m_a/m against
//! fill height per diameter with between-seed error bars (paper Fig. 2a), the binned maximum
//! excess against D on log–log axes with a fitted power law and the 1/D law (Fig. 4), and the
//! wall friction by depth (Fig. 3a). The plots only draw: the numbers come from
//! `janssen ensemble summary` and `janssen ensemble mechanism` tables.

use crate::error::Result;
use crate::plot::xy::{Corner, Mark, Series, XyPlot};
use std::path::Path;

/// One diameter's binned curve: (bin centre, seed-mean m_a/m, s.e. over seeds), and seeds.
#[derive(Debug, Clone)]
pub struct BinnedCurve {
    /// Diameter \[σ\].
    pub diameter: f64,
    /// Number of seeds.
    pub seeds: usize,
    /// (h, mean, se).
    pub bins: Vec<(f64, f64, f64)>,
    /// Legend prefix (e.g. "native" or "LAMMPS").
    pub source: String,
}

/// A model line: legend, points, palette colour.
pub type ModelLine = (String, Vec<(f64, f64)>, usize);

/// Fig. 2a analogue: binned curves (colour = position in `curves`) and model lines.
pub fn ratio_vs_height(
    title: &str,
    curves: &[BinnedCurve],
    models: &[ModelLine],
    path: &Path,
) -> Result<()> {
    let mut p = XyPlot::new(title, "fill height h [σ]", "m_a / m");
    for (label, pts, k) in models {
        p.series
            .push(Series::new(label.clone(), pts.clone(), Mark::Dashed, *k));
    }
    for (k, c) in curves.iter().enumerate() {
        let pts = c.bins.iter().map(|b| (b.0, b.1)).collect();
        let err = c.bins.iter().map(|b| b.2).collect();
        p.series.push(
            Series::new(
                format!("{} D = {}σ ({} seeds)", c.source, c.diameter, c.seeds),
                pts,
                Mark::LinePoints,
                k,
            )
            .with_errors(err),
        );
    }
    p.h_lines.push((1.0, "m_a = m".into()));
    p.save(path)
}

/// Fig. 2b analogue: h_a, h*, h_d per diameter (value, s.e.; NaN s.e. drawn without a bar)
/// and the joint fit's shared h_a, h* as reference lines.
pub fn heights_vs_diameter(
    rows: &[(f64, [(f64, f64); 3])],
    shared: &[(f64, String)],
    path: &Path,
) -> Result<()> {
    let mut p = XyPlot::new(
        "Simulated (3D DEM): fitted h_a, h*, h_d vs D, ± s.e. over seeds (cluster bootstrap)",
        "cylinder diameter D [σ]",
        "height [σ]",
    );
    for (k, name) in ["h_a", "h*", "h_d"].iter().enumerate() {
        let pts: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.1[k].0.is_finite())
            .map(|r| (r.0, r.1[k].0))
            .collect();
        let err: Vec<f64> = rows
            .iter()
            .filter(|r| r.1[k].0.is_finite())
            .map(|r| if r.1[k].1.is_finite() { r.1[k].1 } else { 0.0 })
            .collect();
        p.series.push(
            Series::new(format!("{name} (fit per D)"), pts, Mark::LinePoints, k).with_errors(err),
        );
    }
    p.h_lines.extend(shared.iter().cloned());
    p.save(path)
}

/// Cost against accuracy of the deposition threshold: per threshold (label, steps per grain,
/// largest change of the binned curve in between-seed s.d.), and the noise level of a change.
pub fn threshold_cost(points: &[(String, f64, f64)], noise: f64, path: &Path) -> Result<()> {
    let mut p = XyPlot::new(
        "Simulated (3D DEM, D = 4σ): equilibrium threshold, change of m_a/m(h) vs cost",
        "cost: integration steps per grain",
        "largest change of a bin vs the tightest threshold [between-seed s.d.]",
    );
    for (k, (label, x, y)) in points.iter().enumerate() {
        p.series
            .push(Series::new(label.clone(), vec![(*x, *y)], Mark::Points, k));
    }
    if noise.is_finite() {
        p.h_lines
            .push((noise, "s.e. of a difference of two ensemble means".into()));
    }
    p.save(path)
}

/// Fig. 4 analogue: (D, excess, se) points, the fitted power law c·D^s, the 1/D law
/// through the points' weighted mean of excess·D, and model lines (e.g. Eq. maxan).
pub fn excess_vs_diameter(
    points: &[(f64, f64, f64)],
    fit: Option<(f64, f64)>,
    models: &[ModelLine],
    path: &Path,
) -> Result<()> {
    let mut p = XyPlot::new(
        "Simulated (3D DEM): binned max(m_a/m) − 1 vs D, mean ± s.e. over seeds",
        "cylinder diameter D [σ]",
        "max(m_a/m) − 1",
    );
    p.x_log = true;
    p.y_log = true;
    let pos: Vec<&(f64, f64, f64)> = points.iter().filter(|q| q.1 > 0.0).collect();
    let (lo, hi) = pos
        .iter()
        .fold((f64::INFINITY, 0.0f64), |a, q| (a.0.min(q.1), a.1.max(q.1)));
    if hi > 0.0 {
        p.y_range = Some((lo / 4.0, hi * 4.0));
    }
    let (dlo, dhi) = pos
        .iter()
        .fold((f64::INFINITY, 0.0f64), |a, q| (a.0.min(q.0), a.1.max(q.0)));
    if dhi > 0.0 {
        p.x_range = Some((dlo / 1.15, dhi * 1.15));
    }
    p.legend = Corner::LowerRight;
    // plotters puts no ticks inside a decade of a log axis: mark each diameter instead
    for q in &pos {
        p.v_lines.push((q.0, format!("D = {}σ", q.0)));
    }
    p.series.push(
        Series::new(
            "DEM ensembles (no bar: one seed)",
            pos.iter().map(|q| (q.0, q.1)).collect(),
            Mark::Points,
            0,
        )
        // a bar reaching below the axis is cut at a quarter of the lowest point; one seed: no bar
        .with_errors(
            pos.iter()
                .map(|q| {
                    if q.2.is_finite() {
                        q.2.min(q.1 - lo / 4.0)
                    } else {
                        0.0
                    }
                })
                .collect(),
        ),
    );
    let (d0, d1) = points
        .iter()
        .fold((f64::INFINITY, 0.0f64), |a, q| (a.0.min(q.0), a.1.max(q.0)));
    if d1 > d0 {
        let xs: Vec<f64> = (0..=20)
            .map(|i| d0 * (d1 / d0).powf(i as f64 / 20.0))
            .collect();
        let w: Vec<f64> = pos
            .iter()
            .map(|q| 1.0 / (q.2 * q.0).powi(2).max(1e-300))
            .collect();
        let c1 = pos.iter().zip(&w).map(|(q, w)| q.1 * q.0 * w).sum::<f64>()
            / w.iter().sum::<f64>().max(1e-300);
        p.series.push(Series::new(
            format!("1/D law: {c1:.3}/D"),
            xs.iter().map(|&x| (x, c1 / x)).collect(),
            Mark::Dashed,
            1,
        ));
        if let Some((c, s)) = fit {
            p.series.push(Series::new(
                format!("fit: {c:.3}·D^{s:.2}"),
                xs.iter().map(|&x| (x, c * x.powf(s))).collect(),
                Mark::Line,
                2,
            ));
        }
    }
    for (label, pts, k) in models {
        p.series
            .push(Series::new(label.clone(), pts.clone(), Mark::Dashed, *k));
    }
    p.save(path)
}

/// One diameter's depth profile: (D, [(depth, mean, se)]).
pub type DepthProfile = (f64, Vec<(f64, f64, f64)>);

/// Fig. 3a analogue: ⟨F_w⟩ against depth, one series per diameter: (depth, mean, se).
pub fn fw_vs_depth(
    profiles: &[DepthProfile],
    models: &[ModelLine],
    fill_height: f64,
    path: &Path,
) -> Result<()> {
    let mut p = XyPlot::new(
        &format!("Simulated (3D DEM): wall friction ⟨F_w⟩ by depth at fill height {fill_height}σ, mean ± s.e. over seeds"),
        "depth below the pile top [σ]",
        "⟨F_w⟩ [Mg] (+ = up, supportive)",
    );
    for (k, (d, rows)) in profiles.iter().enumerate() {
        p.series.push(
            Series::new(
                format!("D = {d}σ"),
                rows.iter().map(|r| (r.0, r.1)).collect(),
                Mark::LinePoints,
                k,
            )
            .with_errors(rows.iter().map(|r| r.2).collect()),
        );
    }
    for (label, pts, k) in models {
        p.series
            .push(Series::new(label.clone(), pts.clone(), Mark::Dashed, *k));
    }
    p.h_lines.push((0.0, "".into()));
    p.save(path)
}

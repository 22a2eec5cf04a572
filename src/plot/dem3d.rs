//! Figures of the 3D ensembles (simulated data, marked as such in every title): m_a/m against
//! fill height per diameter with between-seed error bars (paper Fig. 2a), the binned maximum
//! excess against D on log–log axes with a fitted power law and the 1/D law (Fig. 4), and the
//! wall friction by depth (Fig. 3a). The plots only draw: the numbers come from
//! `janssen ensemble summary` and `janssen ensemble mechanism` tables.

use crate::error::Result;
use crate::plot::xy::{Mark, Series, XyPlot};
use std::path::Path;

/// One diameter's binned curve: (bin centre, seed-mean m_a/m, s.e. over seeds), and seeds.
#[derive(Debug, Clone)]
pub struct BinnedCurve {
    /// Diameter [σ].
    pub diameter: f64,
    /// Number of seeds.
    pub seeds: usize,
    /// (h, mean, se).
    pub bins: Vec<(f64, f64, f64)>,
    /// Legend prefix (e.g. "native" or "LAMMPS").
    pub source: String,
}

/// Fig. 2a analogue.
pub fn ratio_vs_height(curves: &[BinnedCurve], path: &Path) -> Result<()> {
    let mut p = XyPlot::new(
        "Simulated (3D DEM): m_a/m vs fill height, mean ± s.e. over seeds",
        "fill height h [σ]",
        "m_a / m",
    );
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

/// Fig. 4 analogue: (D, excess, se) points, the fitted power law c·D^s and the 1/D law
/// through the points' weighted mean of excess·D.
pub fn excess_vs_diameter(
    points: &[(f64, f64, f64)],
    fit: Option<(f64, f64)>,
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
    p.series.push(
        Series::new(
            "DEM ensembles",
            pos.iter().map(|q| (q.0, q.1)).collect(),
            Mark::Points,
            0,
        )
        .with_errors(pos.iter().map(|q| q.2.min(0.999 * q.1)).collect()),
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
    p.save(path)
}

/// One diameter's depth profile: (D, [(depth, mean, se)]).
pub type DepthProfile = (f64, Vec<(f64, f64, f64)>);

/// Fig. 3a analogue: ⟨F_w⟩ against depth, one series per diameter: (depth, mean, se).
pub fn fw_vs_depth(profiles: &[DepthProfile], fill_height: f64, path: &Path) -> Result<()> {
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
    p.h_lines.push((0.0, "".into()));
    p.save(path)
}

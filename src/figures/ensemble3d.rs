//! The 3D ensemble figures (simulated data): reads the tables `janssen ensemble summary` and
//! `janssen ensemble mechanism` write, takes the numbers from [`crate::analysis::ensemble3d`]
//! and draws them with [`crate::plot::dem3d`].

use crate::analysis::ensemble3d::{
    fitted_params, model_curve, model_wall_force, power_law, read_maxima,
};
use crate::continuum::model::Model;
use crate::continuum::{Column, Geometry};
use crate::error::{Error, Result};
use crate::plot::dem3d::{self, BinnedCurve};
use std::path::{Path, PathBuf};

/// An empty cell (a value the table does not know) as NaN.
fn nan(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

/// Binned curves per diameter from `summary_bins.csv` (bins every seed has).
pub fn read_binned(path: &Path, source: &str) -> Result<Vec<BinnedCurve>> {
    let mut out: Vec<BinnedCurve> = vec![];
    for r in crate::fit::ensemble::read_bins(path)? {
        if !r.in_every_seed {
            continue;
        }
        let b = (r.centre, nan(r.mean), nan(r.se));
        match out.iter_mut().find(|c| c.diameter == r.diameter) {
            Some(c) => c.bins.push(b),
            None => out.push(BinnedCurve {
                diameter: r.diameter,
                seeds: r.seeds,
                bins: vec![b],
                source: source.into(),
            }),
        }
    }
    Ok(out)
}

/// m_a/m against h per diameter from an ensemble's `summary_bins.csv` (`janssen ensemble
/// summary --svg`): seed means ± s.e. over the bins every seed has (e.g. paper Fig. S5, D < 2σ).
pub fn summary_figure(bins_csv: &Path, svg: &Path) -> Result<()> {
    let curves = read_binned(bins_csv, "simulated")?;
    let mut ds: Vec<String> = curves.iter().map(|c| format!("{}σ", c.diameter)).collect();
    ds.dedup();
    dem3d::ratio_vs_height(
        &format!(
            "Simulated (3D DEM): m_a/m vs h at D = {}, mean ± s.e. over seeds",
            ds.join(", ")
        ),
        &curves,
        &[],
        svg,
    )
}

/// Rows of `fw_profile.csv` at one fill height: per D, (depth bin centre, mean, se).
pub fn read_fw(fw: &Path, fill_height: f64) -> Result<Vec<dem3d::DepthProfile>> {
    let rows = crate::analysis::mechanism::read_fw_profile(fw)?;
    let mut profiles: Vec<dem3d::DepthProfile> = vec![];
    for r in rows.iter().filter(|r| r.fill_height == fill_height) {
        let d = r.diameter;
        let p = (
            0.5 * (r.depth_lo as f64 + r.depth_hi as f64),
            r.fw_mean,
            if r.fw_se.is_finite() { r.fw_se } else { 0.0 },
        );
        match profiles.iter_mut().find(|x| x.0 == d) {
            Some(x) => x.1.push(p),
            None => profiles.push((d, vec![p])),
        }
    }
    Ok(profiles)
}

/// What the 3D ensemble figures are drawn from (folders and tables of `janssen ensemble`).
#[derive(Debug, Clone, Default)]
pub struct Inputs {
    /// Diameter sweep with summary.csv and summary_bins.csv.
    pub dir: PathBuf,
    /// LAMMPS ensemble folder (its summary_bins.csv) to overlay.
    pub lammps: Option<PathBuf>,
    /// fw_profile.csv.
    pub fw: Option<PathBuf>,
    /// The joint fit's JSON report (model lines, Eq. maxan, the piecewise ⟨F_w⟩).
    pub fits: Option<PathBuf>,
    /// Friction sweep folder with summary_bins.csv (`janssen ensemble friction`).
    pub friction: Option<PathBuf>,
    /// threshold.csv (`janssen ensemble threshold`).
    pub threshold: Option<PathBuf>,
}

/// Writes the 3D ensemble figures into `out` (a panel whose optional input table is absent is
/// left out); returns the power-law fit of the binned excess
/// against D (c, slope, s.e., points).
pub fn figures(inp: &Inputs, out: &Path) -> Result<Option<(f64, f64, f64, usize)>> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let dir = &inp.dir;
    let native = read_binned(&dir.join("summary_bins.csv"), "native")?;
    let params = match &inp.fits {
        Some(f) => fitted_params(f)?,
        None => vec![],
    };
    let mut models = vec![];
    for (k, c) in native.iter().enumerate() {
        if let Some((_, p)) = params.iter().find(|q| q.0 == c.diameter) {
            models.push((
                format!("joint fit, D = {}σ", c.diameter),
                model_curve(p, c.diameter, 16.0)?,
                k,
            ));
        }
    }
    let mut curves = native.clone();
    if let Some(l) = &inp.lammps {
        curves.extend(read_binned(&l.join("summary_bins.csv"), "LAMMPS")?);
    }
    dem3d::ratio_vs_height(
        "Simulated (3D DEM): m_a/m vs fill height, mean ± s.e. over seeds; dashed: joint fit",
        &curves,
        &models,
        &out.join("dem3d-fig2a-ratio-vs-height.svg"),
    )?;
    let maxima = read_maxima(&dir.join("summary.csv"))?;
    let pts: Vec<(f64, f64, f64)> = maxima.iter().map(|m| (m.0, m.1, m.2)).collect();
    let fit = power_law(&pts);
    let mut maxan = vec![];
    if let Some((_, p)) = params.first() {
        let (d0, d1) = pts
            .iter()
            .fold((f64::INFINITY, 0.0f64), |a, q| (a.0.min(q.0), a.1.max(q.0)));
        let mut line = vec![];
        for i in 0..=20 {
            let d = d0 * (d1 / d0).powf(i as f64 / 20.0);
            let m = Model::new(*p, Column::new(Geometry::Cylinder, d)?)?;
            line.push((d, m.excess_analytic()));
        }
        maxan.push(("Eq. maxan, joint-fit parameters".to_string(), line, 3));
    }
    dem3d::excess_vs_diameter(
        &pts,
        fit.map(|f| (f.0, f.1)),
        &maxan,
        &out.join("dem3d-fig4-excess-vs-diameter.svg"),
    )?;
    let hrows: Vec<(f64, [(f64, f64); 3])> =
        crate::fit::ensemble::read_summary(&dir.join("summary.csv"))?
            .iter()
            .map(|r| {
                (
                    r.diameter_sigma,
                    [
                        (nan(r.h_a), nan(r.h_a_se)),
                        (nan(r.h_star), nan(r.h_star_se)),
                        (nan(r.h_d), nan(r.h_d_se)),
                    ],
                )
            })
            .collect();
    let mut shared = vec![];
    if let Some((_, p)) = params.first() {
        shared.push((p.h_a, format!("joint fit h_a = {:.2}σ", p.h_a)));
        shared.push((p.h_star, format!("joint fit h* = {:.2}σ", p.h_star)));
    }
    dem3d::heights_vs_diameter(
        &hrows,
        &shared,
        &out.join("dem3d-fig2b-heights-vs-diameter.svg"),
    )?;
    if let Some(fw) = inp.fw.as_deref().filter(|p| p.exists()) {
        for fill in [10.0, 16.0] {
            let profiles = read_fw(fw, fill)?;
            if profiles.is_empty() {
                continue;
            }
            let mut lines = vec![];
            for (k, (d, _)) in profiles.iter().enumerate() {
                if let Some((_, p)) = params.iter().find(|q| q.0 == *d) {
                    lines.push((
                        format!("model ⟨F_w⟩, D = {d}σ (joint fit)"),
                        model_wall_force(p, *d, fill)?,
                        k,
                    ));
                }
            }
            dem3d::fw_vs_depth(
                &profiles,
                &lines,
                fill,
                &out.join(format!("dem3d-fig3a-fw-vs-depth-h{fill}.svg")),
            )?;
        }
    }
    if let Some(path) = inp
        .friction
        .as_ref()
        .map(|f| f.join("summary_bins.csv"))
        .filter(|p| p.exists())
    {
        let mut curves: Vec<(f64, BinnedCurve)> = vec![];
        for r in crate::analysis::friction::read_bins(&path)?
            .iter()
            .filter(|r| r.in_every_seed)
        {
            let mu = r.mu;
            let b = (r.centre, r.mean, nan(r.se));
            match curves.iter_mut().find(|c| c.0 == mu) {
                Some(c) => c.1.bins.push(b),
                None => curves.push((
                    mu,
                    BinnedCurve {
                        diameter: 4.0,
                        seeds: r.seeds,
                        bins: vec![b],
                        source: format!("μ = {mu},"),
                    },
                )),
            }
        }
        let c: Vec<BinnedCurve> = curves.into_iter().map(|c| c.1).collect();
        dem3d::ratio_vs_height(
            "Simulated (3D DEM, D = 4σ): m_a/m vs h per friction μ (grain–grain = wall), ± s.e. over seeds",
            &c,
            &[],
            &out.join("dem3d-friction-ratio-vs-height.svg"),
        )?;
    }
    if let Some(th) = inp.threshold.as_ref().filter(|p| p.exists()) {
        let rows = crate::analysis::threshold::read_table(th)?;
        let pts: Vec<(String, f64, f64)> = rows
            .iter()
            .map(|r| {
                let change = r.max_abs_change_sd;
                // the tightest threshold is the reference: its change is 0 by definition
                let tag = if change == 0.0 { " (reference)" } else { "" };
                (
                    format!("KE/grain < {:e}{tag}", r.threshold),
                    r.steps_per_grain_mean,
                    change,
                )
            })
            .collect();
        let noise = rows
            .iter()
            .map(|r| r.noise_sd)
            .find(|x| x.is_finite())
            .unwrap_or(f64::NAN);
        dem3d::threshold_cost(&pts, noise, &out.join("dem3d-threshold.svg"))?;
    }
    Ok(fit)
}

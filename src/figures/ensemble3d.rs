//! The 3D ensemble figures (simulated data): reads the tables `janssen ensemble summary` and
//! `janssen ensemble mechanism` write, takes the numbers from [`crate::analysis::ensemble3d`]
//! and draws them with [`crate::plot::dem3d`].

use crate::analysis::ensemble3d::{
    col, fitted_params, model_curve, model_wall_force, num, power_law, read_maxima, table,
};
use crate::continuum::model::Model;
use crate::continuum::{Column, Geometry};
use crate::error::{Error, Result};
use crate::plot::dem3d::{self, BinnedCurve};
use std::path::{Path, PathBuf};

/// Binned curves per diameter from `summary_bins.csv` (bins every seed has).
pub fn read_binned(path: &Path, source: &str) -> Result<Vec<BinnedCurve>> {
    let (h, rows) = table(path)?;
    let (cd, cc, cm, cs, cn, ce) = (
        col(&h, "diameter_sigma", path)?,
        col(&h, "bin_centre_sigma", path)?,
        col(&h, "mean_ratio", path)?,
        col(&h, "se_ratio", path)?,
        col(&h, "seeds", path)?,
        col(&h, "in_every_seed", path)?,
    );
    let mut out: Vec<BinnedCurve> = vec![];
    for r in rows {
        if num(&r[ce]) != 1.0 {
            continue;
        }
        let d = num(&r[cd]);
        let b = (num(&r[cc]), num(&r[cm]), num(&r[cs]));
        match out.iter_mut().find(|c| c.diameter == d) {
            Some(c) => c.bins.push(b),
            None => out.push(BinnedCurve {
                diameter: d,
                seeds: num(&r[cn]) as usize,
                bins: vec![b],
                source: source.into(),
            }),
        }
    }
    Ok(out)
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
    let (h, rows) = table(&dir.join("summary.csv"))?;
    let s_path = dir.join("summary.csv");
    let cols = [
        "diameter_sigma",
        "h_a",
        "h_a_se",
        "h_star",
        "h_star_se",
        "h_d",
        "h_d_se",
    ]
    .iter()
    .map(|c| col(&h, c, &s_path))
    .collect::<Result<Vec<usize>>>()?;
    let hrows: Vec<(f64, [(f64, f64); 3])> = rows
        .iter()
        .map(|r| {
            let v = |i: usize| num(&r[cols[i]]);
            (v(0), [(v(1), v(2)), (v(3), v(4)), (v(5), v(6))])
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
        let (h, rows) = table(&path)?;
        let (cm, cc, cmean, cse, cn, ce) = (
            col(&h, "mu", &path)?,
            col(&h, "bin_centre_sigma", &path)?,
            col(&h, "mean_ratio", &path)?,
            col(&h, "se_ratio", &path)?,
            col(&h, "seeds", &path)?,
            col(&h, "in_every_seed", &path)?,
        );
        let mut curves: Vec<(f64, BinnedCurve)> = vec![];
        for r in rows.iter().filter(|r| num(&r[ce]) == 1.0) {
            let mu = num(&r[cm]);
            let b = (num(&r[cc]), num(&r[cmean]), num(&r[cse]));
            match curves.iter_mut().find(|c| c.0 == mu) {
                Some(c) => c.1.bins.push(b),
                None => curves.push((
                    mu,
                    BinnedCurve {
                        diameter: 4.0,
                        seeds: num(&r[cn]) as usize,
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
        let (h, rows) = table(th)?;
        let (ck, cs, cx, cn) = (
            col(&h, "ke_per_grain", th)?,
            col(&h, "steps_per_grain_mean", th)?,
            col(&h, "max_abs_change_sd", th)?,
            col(&h, "noise_sd", th)?,
        );
        let pts: Vec<(String, f64, f64)> = rows
            .iter()
            .map(|r| {
                let change = num(&r[cx]);
                // the tightest threshold is the reference: its change is 0 by definition
                let tag = if change == 0.0 { " (reference)" } else { "" };
                (format!("KE/grain < {}{tag}", r[ck]), num(&r[cs]), change)
            })
            .collect();
        let noise = rows
            .iter()
            .map(|r| num(&r[cn]))
            .find(|x| x.is_finite())
            .unwrap_or(f64::NAN);
        dem3d::threshold_cost(&pts, noise, &out.join("dem3d-threshold.svg"))?;
    }
    Ok(fit)
}

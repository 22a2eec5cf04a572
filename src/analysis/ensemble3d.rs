//! The 3D ensembles' headline numbers and figures, from the tables that `janssen ensemble
//! summary` and `janssen ensemble mechanism` write: the slope of ln(binned excess) against
//! ln D with its standard error (weighted least squares, weights from the between-seed
//! standard errors), and the SVG figures of [`crate::plot::dem3d`].

use crate::continuum::model::Model;
use crate::continuum::params::Params;
use crate::continuum::solve::Solver;
use crate::continuum::{Column, Geometry};
use crate::error::{Error, Result};
use crate::plot::dem3d::{self, BinnedCurve};
use std::path::{Path, PathBuf};

/// Reads a CSV with a header into rows of named fields (`#` comments skipped).
fn table(path: &Path) -> Result<(Vec<String>, Vec<Vec<String>>)> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut lines = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    let head: Vec<String> = lines
        .next()
        .unwrap_or("")
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|s| s.trim().to_string()).collect())
        .collect();
    Ok((head, rows))
}

fn col(head: &[String], name: &str, path: &Path) -> Result<usize> {
    head.iter().position(|h| h == name).ok_or_else(|| {
        Error::input(
            format!("{}:1", path.display()),
            format!("no column '{name}' (columns: {})", head.join(",")),
            "give a table written by janssen ensemble summary / mechanism",
        )
    })
}

fn num(s: &str) -> f64 {
    s.parse().unwrap_or(f64::NAN)
}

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

/// (D, binned_max_mean, binned_max_se, seeds) from `summary.csv`.
pub fn read_maxima(path: &Path) -> Result<Vec<(f64, f64, f64, usize)>> {
    let (h, rows) = table(path)?;
    let (cd, cm, cs, cn) = (
        col(&h, "diameter_sigma", path)?,
        col(&h, "binned_max_mean", path)?,
        col(&h, "binned_max_se", path)?,
        col(&h, "seeds", path)?,
    );
    Ok(rows
        .iter()
        .map(|r| (num(&r[cd]), num(&r[cm]), num(&r[cs]), num(&r[cn]) as usize))
        .collect())
}

/// Weighted least squares of ln(excess) = ln c + s ln D with σ(ln excess) = se/excess, over
/// points with excess > 0 and a finite s.e.: (c, s, se(s), points used). The s.e. of s is
/// scaled by √(χ²/dof) when χ²/dof > 1 (scatter beyond the stated errors).
pub fn power_law(points: &[(f64, f64, f64)]) -> Option<(f64, f64, f64, usize)> {
    let pts: Vec<(f64, f64, f64)> = points
        .iter()
        .filter(|p| p.1 > 0.0 && p.2.is_finite() && p.2 > 0.0)
        .map(|p| (p.0.ln(), p.1.ln(), 1.0 / (p.2 / p.1).powi(2)))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let sw: f64 = pts.iter().map(|p| p.2).sum();
    let sx: f64 = pts.iter().map(|p| p.2 * p.0).sum();
    let sy: f64 = pts.iter().map(|p| p.2 * p.1).sum();
    let sxx: f64 = pts.iter().map(|p| p.2 * p.0 * p.0).sum();
    let sxy: f64 = pts.iter().map(|p| p.2 * p.0 * p.1).sum();
    let det = sw * sxx - sx * sx;
    if det <= 0.0 {
        return None;
    }
    let s = (sw * sxy - sx * sy) / det;
    let a = (sy - s * sx) / sw;
    let mut var_s = sw / det;
    if pts.len() > 2 {
        let chi2: f64 = pts.iter().map(|p| p.2 * (p.1 - a - s * p.0).powi(2)).sum();
        let red = chi2 / (pts.len() - 2) as f64;
        if red > 1.0 {
            var_s *= red;
        }
    }
    Some((a.exp(), s, var_s.sqrt(), pts.len()))
}

/// Model parameters per column of a replicate-fit JSON report (`janssen ensemble fit --out`,
/// `janssen ensemble summary --json`; one fit or a list): (D, parameters), the shared values
/// with each column's own per-series values.
pub fn fitted_params(path: &Path) -> Result<Vec<(f64, Params)>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
        Error::input(
            path.display().to_string(),
            format!("not JSON: {e}"),
            "give the JSON report of janssen ensemble fit --out",
        )
    })?;
    let fits: Vec<&serde_json::Value> = match &v {
        serde_json::Value::Array(a) => a.iter().collect(),
        o => vec![o],
    };
    let bad = |what: &str| {
        Error::input(
            path.display().to_string(),
            format!("no {what} in the fit report"),
            "give the JSON report of janssen ensemble fit --out",
        )
    };
    let mut out = Vec::new();
    for f in fits {
        let groups = f["groups"].as_array().ok_or_else(|| bad("groups"))?;
        let pooled = &f["pooled"];
        for g in groups {
            let name = g["name"].as_str().ok_or_else(|| bad("group name"))?;
            let d = g["size"].as_f64().ok_or_else(|| bad("group size"))?;
            let mut p = Params::default();
            for fx in pooled["fixed"].as_array().ok_or_else(|| bad("fixed"))? {
                if let (Some(n), Some(x)) = (fx[0].as_str(), fx[1].as_f64()) {
                    p.set(n, x)?;
                }
            }
            for q in pooled["params"].as_array().ok_or_else(|| bad("params"))? {
                let series = q["series"].as_str();
                if series.is_none() || series == Some(name) {
                    if let (Some(n), Some(x)) = (q["name"].as_str(), q["value"].as_f64()) {
                        p.set(n, x)?;
                    }
                }
            }
            out.push((d, p));
        }
    }
    Ok(out)
}

/// m_a/m(h) of the model with `p` in a cylinder of diameter `d`, h in [0.25, h_max].
pub fn model_curve(p: &Params, d: f64, h_max: f64) -> Result<Vec<(f64, f64)>> {
    let m = Model::new(*p, Column::new(Geometry::Cylinder, d)?)?;
    let hs: Vec<f64> = (1..=(h_max * 4.0) as usize)
        .map(|i| i as f64 * 0.25)
        .collect();
    let r = m.ratio(&hs, &Solver::default())?;
    Ok(hs.into_iter().zip(r).collect())
}

/// The model's piecewise ⟨F_w⟩ against depth (0 above h_a, F_c in the band, the Janssen
/// branch k P Σ (1 − e^{−(z−h*)/ξ})/n_c below h*), depths in [0, depth_max].
pub fn model_wall_force(p: &Params, d: f64, depth_max: f64) -> Result<Vec<(f64, f64)>> {
    let column = Column::new(Geometry::Cylinder, d)?;
    let m = Model::new(*p, column)?;
    let zs: Vec<f64> = (0..=(depth_max * 20.0) as usize)
        .map(|i| i as f64 * 0.05)
        .collect();
    let sol = m.stress(&zs, &Solver::default())?;
    let prof = m.profile();
    Ok(zs
        .iter()
        .zip(&sol.sigma)
        .map(|(&z, &s)| (z, prof.wall_force(z, s, &column)))
        .collect())
}

/// Rows of `fw_profile.csv` at one fill height: per D, (depth bin centre, mean, se).
pub fn read_fw(fw: &Path, fill_height: f64) -> Result<Vec<dem3d::DepthProfile>> {
    let (h, rows) = table(fw)?;
    let (cd, ch, clo, chi, cm, cs) = (
        col(&h, "diameter_sigma", fw)?,
        col(&h, "fill_height_sigma", fw)?,
        col(&h, "depth_lo", fw)?,
        col(&h, "depth_hi", fw)?,
        col(&h, "fw_mean", fw)?,
        col(&h, "fw_se", fw)?,
    );
    let mut profiles: Vec<dem3d::DepthProfile> = vec![];
    for r in rows.iter().filter(|r| num(&r[ch]) == fill_height) {
        let d = num(&r[cd]);
        let se = num(&r[cs]);
        let p = (
            0.5 * (num(&r[clo]) + num(&r[chi])),
            num(&r[cm]),
            if se.is_finite() { se } else { 0.0 },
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

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn power_law_recovers_one_over_d() {
        let pts: Vec<(f64, f64, f64)> = [3.0, 4.0, 6.0, 8.0]
            .iter()
            .map(|&d| (d, 0.2 / d, 0.01 / d))
            .collect();
        let (c, s, se, n) = power_law(&pts).unwrap();
        assert_eq!(n, 4);
        assert!(
            (s + 1.0).abs() < 1e-12 && (c - 0.2).abs() < 1e-12,
            "{c} {s}"
        );
        // exact data: no scatter beyond the errors, se from the weights alone
        assert!(se > 0.0 && se < 0.2, "{se}");
        assert!(power_law(&pts[..1]).is_none());
    }
}

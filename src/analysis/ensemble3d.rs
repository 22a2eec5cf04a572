//! The 3D ensembles' headline numbers, from the tables that `janssen ensemble summary` and
//! `janssen ensemble mechanism` write: the slope of ln(binned excess) against ln D with its
//! standard error (weighted least squares, weights from the between-seed standard errors) and
//! the fitted model's curves. Their figures are `crate::figures::ensemble3d`.

use crate::continuum::model::Model;
use crate::continuum::params::Params;
use crate::continuum::solve::Solver;
use crate::continuum::{Column, Geometry};
use crate::error::Result;
use std::path::Path;

/// (D, binned_max_mean, binned_max_se, seeds) from `summary.csv` (an empty cell, a value the
/// table does not know, is NaN).
pub fn read_maxima(path: &Path) -> Result<Vec<(f64, f64, f64, usize)>> {
    let nan = |v: Option<f64>| v.unwrap_or(f64::NAN);
    Ok(crate::fit::ensemble::read_summary(path)?
        .iter()
        .map(|r| {
            (
                r.diameter_sigma,
                nan(r.binned_max_mean),
                nan(r.binned_max_se),
                r.seeds,
            )
        })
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
/// `janssen ensemble summary --json`; one fit or a list, read through
/// [`crate::fit::replicates::ReplicateReportIn`]): (D, parameters), the shared values with each
/// column's own per-series values.
pub fn fitted_params(path: &Path) -> Result<Vec<(f64, Params)>> {
    let mut out = Vec::new();
    for f in crate::fit::replicates::read_reports(path)? {
        for g in &f.groups {
            let mut p = Params::default();
            for (n, x) in &f.pooled.fixed {
                if let Some(x) = x {
                    p.set(n, *x)?;
                }
            }
            for q in &f.pooled.params {
                if q.series.is_none() || q.series.as_deref() == Some(g.name.as_str()) {
                    if let Some(x) = q.value {
                        p.set(&q.name, x)?;
                    }
                }
            }
            out.push((g.size, p));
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

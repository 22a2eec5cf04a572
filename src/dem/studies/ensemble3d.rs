//! The 3D ensembles' headline numbers and figures, from the tables that `janssen ensemble
//! summary` and `janssen ensemble mechanism` write: the slope of ln(binned excess) against
//! ln D with its standard error (weighted least squares, weights from the between-seed
//! standard errors), and the SVG figures of [`crate::plot::dem3d`].

use crate::error::{Error, Result};
use crate::plot::dem3d::{self, BinnedCurve};
use std::path::Path;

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

/// Writes the 3D ensemble figures into `out` from an ensemble folder (its `summary.csv`,
/// `summary_bins.csv`, and `mechanism/fw_profile.csv` next to it when present) and an optional
/// LAMMPS ensemble folder; returns the power-law fit.
pub fn figures(
    dir: &Path,
    lammps: Option<&Path>,
    fw: Option<&Path>,
    out: &Path,
) -> Result<Option<(f64, f64, f64, usize)>> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let mut curves = read_binned(&dir.join("summary_bins.csv"), "native")?;
    if let Some(l) = lammps {
        curves.extend(read_binned(&l.join("summary_bins.csv"), "LAMMPS")?);
    }
    dem3d::ratio_vs_height(&curves, &out.join("dem3d-fig2a-ratio-vs-height.svg"))?;
    let maxima = read_maxima(&dir.join("summary.csv"))?;
    let pts: Vec<(f64, f64, f64)> = maxima.iter().map(|m| (m.0, m.1, m.2)).collect();
    let fit = power_law(&pts);
    dem3d::excess_vs_diameter(
        &pts,
        fit.map(|f| (f.0, f.1)),
        &out.join("dem3d-fig4-excess-vs-diameter.svg"),
    )?;
    if let Some(fw) = fw.filter(|p| p.exists()) {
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
        for r in rows.iter().filter(|r| num(&r[ch]) == 10.0) {
            let d = num(&r[cd]);
            let p = (
                0.5 * (num(&r[clo]) + num(&r[chi])),
                num(&r[cm]),
                num(&r[cs]).max(0.0),
            );
            match profiles.iter_mut().find(|x| x.0 == d) {
                Some(x) => x.1.push(p),
                None => profiles.push((d, vec![p])),
            }
        }
        if !profiles.is_empty() {
            dem3d::fw_vs_depth(&profiles, 10.0, &out.join("dem3d-fig3a-fw-vs-depth.svg"))?;
        }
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

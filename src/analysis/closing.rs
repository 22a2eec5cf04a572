//! Closing the loop: the width sweep's depositions become readings for the continuum model
//! (slot geometry). Per width, the seeds' m_a and m are averaged in 1σ bins of filling height;
//! the packing fraction φ = π m / (4 W h) (reduced units: a diameter-1 disk has mass 1) and the
//! wall-contact density n_c(W) are measured, and σ n_c = 2a/(1 + bσ/W) is fitted to n_c(W).

use crate::dem::metrics::mean_std;
use crate::dem::profiles::{self, bin_profile};
use crate::error::{Error, Result};
use std::path::Path;

/// The runs of one width in a sweep folder (`container.width=W,seed=S`), sorted by seed.
pub fn runs_of_width(sweep: &Path, width: f64) -> Result<Vec<std::path::PathBuf>> {
    let mut v = vec![];
    for e in std::fs::read_dir(sweep).map_err(|e| Error::io(sweep, e))? {
        let e = e.map_err(|e| Error::io(sweep, e))?;
        let name = e.file_name().to_string_lossy().to_string();
        if let Some(r) = crate::dem::sweep::parse_name(&name) {
            if r.values.len() == 1
                && (r.values[0].1 - width).abs() < 1e-9
                && e.path().join("metrics.json").exists()
            {
                v.push((r.seed, e.path()));
            }
        }
    }
    v.sort();
    Ok(v.into_iter().map(|x| x.1).collect())
}

/// The widths present in a sweep folder, ascending.
pub fn widths(sweep: &Path) -> Result<Vec<f64>> {
    let mut w: Vec<f64> = vec![];
    for e in std::fs::read_dir(sweep).map_err(|e| Error::io(sweep, e))? {
        let e = e.map_err(|e| Error::io(sweep, e))?;
        if let Some(r) = crate::dem::sweep::parse_name(&e.file_name().to_string_lossy()) {
            if r.values.len() == 1 && e.path().join("metrics.json").exists() {
                w.push(r.values[0].1);
            }
        }
    }
    w.sort_by(|a, b| a.total_cmp(b));
    w.dedup();
    Ok(w)
}

/// One seed-averaged reading: (height, added mass, apparent mass, standard error of m_a).
pub type Reading = (f64, f64, f64, f64);

/// Seed-averaged readings of one width: (height, added mass, apparent mass, its standard error
/// across seeds) per 1σ bin present in every run (above 1σ), and the mean packing fraction.
pub fn averaged_readings(runs: &[std::path::PathBuf]) -> Result<(Vec<Reading>, f64)> {
    let mut per_run = vec![];
    let mut phis = vec![];
    for r in runs {
        let (w, ins) = profiles::read_deposit(&r.join("deposit.csv"))?;
        let m: Vec<(f64, f64)> = ins.iter().map(|i| (i.height, i.added_mass)).collect();
        let ma: Vec<(f64, f64)> = ins.iter().map(|i| (i.height, i.apparent_mass)).collect();
        let h: Vec<(f64, f64)> = ins.iter().map(|i| (i.height, i.height)).collect();
        per_run.push((
            bin_profile(&h, 1.0),
            bin_profile(&m, 1.0),
            bin_profile(&ma, 1.0),
        ));
        if let Some(l) = ins.last() {
            phis.push(std::f64::consts::PI * l.added_mass / (4.0 * w * l.height));
        }
    }
    let mut out = vec![];
    if let Some(first) = per_run.first() {
        for (k, b) in first.0.iter().enumerate() {
            let c = b.center;
            let mut hs = vec![];
            let mut ms = vec![];
            let mut mas = vec![];
            for (h, m, ma) in &per_run {
                if let Some(j) = h.iter().position(|x| (x.center - c).abs() < 1e-9) {
                    hs.push(h[j].mean);
                    ms.push(m[j].mean);
                    mas.push(ma[j].mean);
                }
            }
            let _ = k;
            if hs.len() == per_run.len() && c > 1.0 {
                let (ma, sd) = mean_std(&mas);
                // Standard error across seeds, floored at 0.1 % of m_a (three seeds can agree
                // by chance).
                let sem = (sd / (mas.len() as f64).sqrt()).max(1e-3 * ma.abs());
                out.push((mean_std(&hs).0, mean_std(&ms).0, ma, sem));
            }
        }
    }
    Ok((out, mean_std(&phis).0))
}

/// Readings CSV (the fit toolkit's reduced-unit format) for one width.
pub fn readings_csv(width: f64, rows: &[Reading], seeds: usize) -> String {
    let mut s = format!(
        "# simulated (2D DEM, janssen sweep): seed-averaged ({seeds} seeds) deposition in a slot of width {width} σ, 1σ height bins; apparent_mass_std_M = standard error across seeds\ngeometry,diameter_sigma,height_sigma,added_mass_M,apparent_mass_M,apparent_mass_std_M\n"
    );
    for r in rows {
        s.push_str(&format!(
            "slot,{width},{:.6},{:.6},{:.6},{:.6}\n",
            r.0, r.1, r.2, r.3
        ));
    }
    s
}

/// Least-squares fit of σ n_c = 2a/(1 + b/W) to (W, n_c) points: (a, b, σ_a, σ_b), errors
/// from the Jacobian scaled by the residual variance.
pub fn fit_nc(points: &[(f64, f64)]) -> (f64, f64, f64, f64) {
    let model = |a: f64, b: f64, w: f64| 2.0 * a / (1.0 + b / w);
    let best_a = |b: f64| {
        // linear in a: a = Σ g y / Σ g², g = 2/(1 + b/W)
        let (mut num, mut den) = (0.0, 0.0);
        for &(w, y) in points {
            let g = 2.0 / (1.0 + b / w);
            num += g * y;
            den += g * g;
        }
        num / den
    };
    let chi = |b: f64| {
        let a = best_a(b);
        points
            .iter()
            .map(|&(w, y)| (y - model(a, b, w)).powi(2))
            .sum::<f64>()
    };
    let mut b = 0.0;
    let mut c = chi(0.0);
    let mut bb = -0.5;
    while bb <= 10.0 {
        let cc = chi(bb);
        if cc < c {
            c = cc;
            b = bb;
        }
        bb += 1e-4;
    }
    let a = best_a(b);
    let n = points.len();
    let s2 = if n > 2 { c / (n - 2) as f64 } else { 0.0 };
    let (mut jaa, mut jab, mut jbb) = (0.0, 0.0, 0.0);
    for &(w, _) in points {
        let da = 2.0 / (1.0 + b / w);
        let db = -2.0 * a / w / (1.0 + b / w).powi(2);
        jaa += da * da;
        jab += da * db;
        jbb += db * db;
    }
    let det = jaa * jbb - jab * jab;
    let (sa, sb) = if det > 0.0 {
        ((s2 * jbb / det).sqrt(), (s2 * jaa / det).sqrt())
    } else {
        (f64::NAN, f64::NAN)
    };
    (a, b, sa, sb)
}

/// The 1/W law through the maxima of m_a/m − 1: c of excess = c/W, fitted by weighted least
/// squares (weights 1/se², se floored at 1e-4) to the points (W, excess, se) with W ≥ `w_min`;
/// 0 when no point qualifies.
pub fn fit_inverse_width(points: &[(f64, f64, f64)], w_min: f64) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for &(w, e, s) in points.iter().filter(|p| p.0 >= w_min) {
        let wt = 1.0 / (s * s).max(1e-8);
        num += wt * e / w;
        den += wt / (w * w);
    }
    if den > 0.0 {
        num / den
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_width_law_and_run_names() {
        let pts: Vec<(f64, f64, f64)> = [1.5, 2.0, 4.0, 8.0]
            .iter()
            .map(|&w| (w, 0.19 / w + if w < 2.0 { 1.0 } else { 0.0 }, 0.01))
            .collect();
        assert!((fit_inverse_width(&pts, 2.0) - 0.19).abs() < 1e-12);
        assert_eq!(fit_inverse_width(&pts, 100.0), 0.0);
        let r = crate::dem::sweep::parse_name("container.width=8,seed=2").unwrap();
        assert_eq!(
            (r.values, r.seed),
            (vec![("container.width".to_string(), 8.0)], 2)
        );
        assert!(crate::dem::sweep::parse_name(".tmp-x").is_none());
    }
}

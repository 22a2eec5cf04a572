//! The continuum model's central assumption tested on the measured wall friction (issue 12
//! item 3): the piecewise ⟨F_w⟩ of a fit (0 above h_a, F_c in the band [h_a, h*), the Janssen
//! branch below h*) against the side-wall contacts of the 3D ensembles, zone by zone.
//!
//! Per seed and snapshot (fill height H), the mean vertical wall friction f_t,z of the wall
//! contacts whose depth below the pile top lies in each zone; then mean and standard error
//! over seeds, next to the model's mean over the same depths, and z = (measured − model)/s.e.
//! The band as measured: the 1σ depth bins whose seed mean is compressive by more than two
//! standard errors, from the first to the last of them.

use crate::analysis::ensemble3d::model_wall_force;
use crate::analysis::mechanism::{ensemble_runs, read_wall_snapshot, seed_profile};
use crate::continuum::params::Params;
use crate::error::Result;
use crate::stats::mean_se_or_nan as mean_se;
use std::fmt::Write as _;
use std::path::Path;

/// Mean of the model's ⟨F_w⟩ over depths in [lo, hi).
fn model_mean(line: &[(f64, f64)], lo: f64, hi: f64) -> f64 {
    let v: Vec<f64> = line
        .iter()
        .filter(|p| p.0 >= lo && p.0 < hi)
        .map(|p| p.1)
        .collect();
    if v.is_empty() {
        f64::NAN
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

fn f(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.5}")
    } else {
        String::new()
    }
}

/// `fw_band.csv`: per diameter (with fitted parameters in `params`) and fill height, the
/// measured and modelled mean ⟨F_w⟩ above the band, in it and below it, and the measured band.
pub fn fw_zones(dir: &Path, heights: &[f64], params: &[(f64, Params)], mu: f64) -> Result<String> {
    let runs = ensemble_runs(dir)?;
    let mut t = String::from(
        "# simulated (3D DEM ensembles) against the fitted piecewise <F_w>: zones from the fit's h_a, h* (depth below the pile top); per seed the mean vertical wall friction f_t,z [Mg] (+ = up) of the wall contacts in the zone, then mean and s.e. over seeds; z = (measured - model)/se\n# measured band: 1 sigma depth bins whose seed-mean <F_w> + 2 se < 0, from the first to the last (band_bins of them)\n",
    );
    t.push_str("diameter_sigma,fill_height_sigma,seeds,h_a,h_star,f_c,above_mean,above_se,above_z,band_mean,band_se,band_z,below_mean,below_se,below_model,below_z,band_top,band_bottom,band_bins,band_measured_mean,band_measured_se\n");
    let mut ds: Vec<f64> = runs.iter().map(|r| r.0).collect();
    ds.dedup();
    for d in ds {
        let Some((_, p)) = params.iter().find(|q| q.0 == d) else {
            continue;
        };
        for &h in heights {
            let snaps = runs
                .iter()
                .filter(|r| r.0 == d)
                .map(|r| r.2.join(format!("wall_contacts_h{h}.csv")))
                .filter(|f| f.exists())
                .map(|f| read_wall_snapshot(&f))
                .collect::<Result<Vec<_>>>()?;
            if snaps.is_empty() {
                continue;
            }
            let line = model_wall_force(p, d, h + 1.0)?;
            let zones = [(0.0, p.h_a), (p.h_a, p.h_star), (p.h_star, f64::INFINITY)];
            let mut cells = vec![];
            for (lo, hi) in zones {
                let per: Vec<f64> = snaps
                    .iter()
                    .filter_map(|s| {
                        let v: Vec<f64> = s
                            .rows
                            .iter()
                            .filter(|r| {
                                let z = s.top - r.z;
                                z >= lo && z < hi
                            })
                            .map(|r| r.ft_z)
                            .collect();
                        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
                    })
                    .collect();
                let (m, se) = if per.is_empty() {
                    (f64::NAN, f64::NAN)
                } else {
                    mean_se(&per)
                };
                let model = model_mean(&line, lo, hi.min(h + 1.0));
                cells.push((m, se, model, (m - model) / se));
            }
            // the band as measured, from 1σ bins
            let nb = h.ceil() as usize + 1;
            let profs: Vec<Vec<(usize, f64, f64)>> =
                snaps.iter().map(|s| seed_profile(s, mu, nb)).collect();
            let mut sig = vec![];
            let mut bin_means = vec![];
            for b in 0..nb {
                let v: Vec<f64> = profs
                    .iter()
                    .filter(|p| p[b].0 > 0)
                    .map(|p| p[b].1)
                    .collect();
                if v.len() < 2 {
                    bin_means.push(None);
                    continue;
                }
                let (m, se) = mean_se(&v);
                bin_means.push(Some((m, se)));
                if m + 2.0 * se < 0.0 {
                    sig.push(b);
                }
            }
            let (top, bottom, n, bm, bse) = match (sig.first(), sig.last()) {
                (Some(&a), Some(&b)) => {
                    let inside: Vec<(f64, f64)> =
                        bin_means[a..=b].iter().flatten().copied().collect();
                    let k = inside.len() as f64;
                    let m = inside.iter().map(|x| x.0).sum::<f64>() / k;
                    let se = inside.iter().map(|x| x.1 * x.1).sum::<f64>().sqrt() / k;
                    (a as f64, (b + 1) as f64, sig.len(), m, se)
                }
                _ => (f64::NAN, f64::NAN, 0, f64::NAN, f64::NAN),
            };
            let _ = writeln!(
                t,
                "{d},{h},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{n},{},{}",
                snaps.len(),
                f(p.h_a),
                f(p.h_star),
                f(p.f_c),
                f(cells[0].0),
                f(cells[0].1),
                f(cells[0].3),
                f(cells[1].0),
                f(cells[1].1),
                f(cells[1].3),
                f(cells[2].0),
                f(cells[2].1),
                f(cells[2].2),
                f(cells[2].3),
                f(top),
                f(bottom),
                f(bm),
                f(bse),
            );
        }
    }
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_mean_averages_the_zone_only() {
        let line: Vec<(f64, f64)> = (0..100)
            .map(|i| (i as f64 * 0.1, if i < 50 { 0.0 } else { -0.3 }))
            .collect();
        assert_eq!(model_mean(&line, 0.0, 5.0), 0.0);
        assert!((model_mean(&line, 5.0, 10.0) + 0.3).abs() < 1e-12);
        assert!(model_mean(&line, 20.0, 30.0).is_nan());
    }
}

//! What accuracy costs in time for deposition (issue 10 item 6): the equilibrium threshold
//! (kinetic energy per grain below which an insertion counts as relaxed) against the cost of
//! the run and the change of the binned m_a/m curve.
//!
//! Input: one ensemble folder per threshold, `DIR/ke{KE}/seed{S}/` (readings.csv + run.json;
//! a folder may be a link to another ensemble run with the same scene). The tightest
//! threshold is the reference. Per bin (the issue-10 bins), the change is
//! Δ = mean_KE − mean_ref, measured in units of the between-seed scatter s (the pooled
//! single-seed standard deviation of the two ensembles in that bin), next to the standard
//! error of Δ in the same units, √(1/n_KE + 1/n_ref): a change well below that is noise.

use crate::error::{Error, Result};
use crate::fit::ensemble::{self, BinnedCurve, Bins};
use crate::io::typed::{self, fmt};
use crate::stats::mean_se_or_nan as mean_se;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The cost and the curve of one threshold.
#[derive(Debug, Clone)]
pub struct Threshold {
    /// Kinetic energy per grain threshold \[Mgσ\].
    pub ke: f64,
    /// Its folder.
    pub dir: PathBuf,
    /// The binned curve over seeds.
    pub curve: BinnedCurve,
    /// Per seed: (steps per grain, CPU seconds, settled fraction).
    pub costs: Vec<(f64, f64, f64)>,
}

/// One threshold against the reference, bin by bin.
#[derive(Debug, Clone)]
pub struct Change {
    /// Bin centre \[σ\].
    pub centre: f64,
    /// Δ / s.
    pub delta_sd: f64,
    /// s.e.(Δ) / s.
    pub noise_sd: f64,
}

/// The `ke{KE}` folders of `dir`, loosest first.
pub fn load(dir: &Path, bins: &Bins) -> Result<Vec<Threshold>> {
    load_prefix(dir, "ke", bins)
}

/// The `{prefix}{value}` folders of `dir` (a larger value is a looser threshold: `ke` for
/// the energy rules, `tol` for the force-balance rules), loosest first.
pub fn load_prefix(dir: &Path, prefix: &str, bins: &Bins) -> Result<Vec<Threshold>> {
    let mut out = Vec::new();
    for (ke, p, ens) in ensemble::load_by_prefix(dir, prefix, "threshold")?.found {
        let curve = ensemble::binned_curve(&ens, bins);
        let mut costs = Vec::new();
        for r in &ens.replicates {
            let run = crate::dem::run_files::RunRecord::read(&p.join(&r.label))?;
            costs.push((run.steps_per_grain, run.cpu_seconds, run.settled_fraction));
        }
        out.push(Threshold {
            ke,
            dir: p,
            curve,
            costs,
        });
    }
    if out.len() < 2 {
        return Err(Error::input(
            dir.display().to_string(),
            format!("{} threshold folders", out.len()),
            format!("expected two or more DIR/{prefix}{{value}}/seed{{S}}/ ensembles"),
        ));
    }
    out.sort_by(|a, b| b.ke.total_cmp(&a.ke));
    Ok(out)
}

/// The change of `t`'s curve against `reference`'s, bin by bin (bins both have in every seed,
/// each with at least two seeds).
pub fn changes(t: &BinnedCurve, reference: &BinnedCurve) -> Vec<Change> {
    t.stats
        .iter()
        .zip(&reference.stats)
        .filter(|(a, b)| a.in_every_seed && b.in_every_seed && a.seeds >= 2 && b.seeds >= 2)
        .filter_map(|(a, b)| {
            let (sa, sb) = (a.sd?, b.sd?);
            let (na, nb) = (a.seeds as f64, b.seeds as f64);
            let pooled = (((na - 1.0) * sa * sa + (nb - 1.0) * sb * sb) / (na + nb - 2.0)).sqrt();
            (pooled > 0.0).then(|| Change {
                centre: a.centre,
                delta_sd: (a.mean - b.mean) / pooled,
                noise_sd: (1.0 / na + 1.0 / nb).sqrt(),
            })
        })
        .collect()
}

/// What to do about a damaged threshold table.
pub const HINT: &str = "regenerate it with janssen ensemble threshold (or restore it from git)";

/// One row of `threshold.csv`: the cost of one threshold and the change of its curve against
/// the reference. The first column is `ke_per_grain` for the energy rules and `force_tol` for
/// the force-balance rules (either is read).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct ThresholdRow {
    /// The threshold (kinetic energy per grain \[Mgσ\], or the force tolerance).
    #[serde(
        rename = "ke_per_grain",
        alias = "force_tol",
        serialize_with = "fmt::e"
    )]
    pub threshold: f64,
    /// Seeds.
    pub seeds: usize,
    /// Mean steps per inserted grain over seeds.
    #[serde(serialize_with = "fmt::f1")]
    pub steps_per_grain_mean: f64,
    /// Its standard error.
    #[serde(serialize_with = "fmt::f1")]
    pub steps_per_grain_se: f64,
    /// Mean CPU seconds of a run (a timing).
    #[serde(serialize_with = "fmt::f2")]
    pub cpu_seconds_mean: f64,
    /// Its standard error.
    #[serde(serialize_with = "fmt::f2")]
    pub cpu_seconds_se: f64,
    /// Mean share of settled relaxations.
    #[serde(serialize_with = "fmt::f4")]
    pub settled_fraction_mean: f64,
    /// Steps per grain over the reference's.
    #[serde(serialize_with = "fmt::f4")]
    pub cost_vs_reference: f64,
    /// Bins compared with the reference.
    pub bins_compared: usize,
    /// Largest |Δ|/s over the bins.
    #[serde(serialize_with = "fmt::f4")]
    pub max_abs_change_sd: f64,
    /// RMS Δ/s over the bins (NaN without bins).
    #[serde(serialize_with = "fmt::f4")]
    pub rms_change_sd: f64,
    /// s.e.(Δ)/s (NaN without bins).
    #[serde(serialize_with = "fmt::f4")]
    pub noise_sd: f64,
    /// Binned maximum of m_a/m − 1 (empty without one).
    #[serde(serialize_with = "fmt::opt_f6", deserialize_with = "typed::present")]
    pub binned_max_mean: Option<f64>,
    /// Its standard error (empty with one seed).
    #[serde(serialize_with = "fmt::opt_f6", deserialize_with = "typed::present")]
    pub binned_max_se: Option<f64>,
}

/// One row of `threshold_bins.csv`: one threshold's bin against the reference.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct ThresholdBinRow {
    /// The threshold (first column named as in [`ThresholdRow`]).
    #[serde(
        rename = "ke_per_grain",
        alias = "force_tol",
        serialize_with = "fmt::e"
    )]
    pub threshold: f64,
    /// Bin centre \[σ\].
    #[serde(rename = "bin_centre_sigma", serialize_with = "fmt::shortest")]
    pub centre: f64,
    /// Seeds with the bin.
    pub seeds: usize,
    /// Seed-mean m_a/m.
    #[serde(rename = "mean_ratio", serialize_with = "fmt::f6")]
    pub mean: f64,
    /// Its standard error (empty with one seed).
    #[serde(
        rename = "se_ratio",
        serialize_with = "fmt::opt_f6",
        deserialize_with = "typed::present"
    )]
    pub se: Option<f64>,
    /// Δ/s (empty when the bin is not compared).
    #[serde(
        rename = "change_sd",
        serialize_with = "fmt::opt_f4",
        deserialize_with = "typed::present"
    )]
    pub change: Option<f64>,
    /// s.e.(Δ)/s (empty when the bin is not compared).
    #[serde(
        rename = "noise_sd",
        serialize_with = "fmt::opt_f4",
        deserialize_with = "typed::present"
    )]
    pub noise: Option<f64>,
}

/// Reads `threshold.csv` through [`ThresholdRow`].
pub fn read_table(path: &Path) -> Result<Vec<ThresholdRow>> {
    typed::read_csv(path, HINT)
}

/// The study's tables: `threshold.csv` (one row per threshold) and `threshold_bins.csv`
/// (one row per threshold and bin).
pub fn tables(ts: &[Threshold]) -> Result<(String, String)> {
    tables_named(ts, "ke_per_grain")
}

/// [`tables`] with `name` for the threshold column (`ke_per_grain` for the energy rules,
/// `force_tol` for the force-balance rules).
pub fn tables_named(ts: &[Threshold], name: &str) -> Result<(String, String)> {
    let reference = ts.last().expect("two or more thresholds");
    let mut a = format!(
        "# simulated (3D DEM, D = {}σ): cost of the equilibrium threshold and the change of the binned m_a/m curve against the tightest threshold ({:e}), in units of the between-seed standard deviation s; noise_sd = s.e. of the change in the same units\n{}\n",
        reference.curve.diameter,
        reference.ke,
        typed::csv_header_renamed(&ThresholdRow::default(), name)?
    );
    let mut b = format!(
        "# simulated (3D DEM): per-bin change against the tightest threshold in units of the between-seed s.d.\n{}\n",
        typed::csv_header_renamed(&ThresholdBinRow::default(), name)?
    );
    let ref_steps = mean_se(&reference.costs.iter().map(|c| c.0).collect::<Vec<_>>()).0;
    for t in ts {
        let steps: Vec<f64> = t.costs.iter().map(|c| c.0).collect();
        let cpu: Vec<f64> = t.costs.iter().map(|c| c.1).collect();
        let settled: Vec<f64> = t.costs.iter().map(|c| c.2).collect();
        let (sm, ss) = mean_se(&steps);
        let (cm, cs) = mean_se(&cpu);
        let ch = changes(&t.curve, &reference.curve);
        let n = ch.len();
        let max_abs = ch.iter().map(|c| c.delta_sd.abs()).fold(0.0, f64::max);
        let rms = if n > 0 {
            (ch.iter().map(|c| c.delta_sd.powi(2)).sum::<f64>() / n as f64).sqrt()
        } else {
            f64::NAN
        };
        let noise = ch.first().map(|c| c.noise_sd).unwrap_or(f64::NAN);
        let mx = t.curve.max();
        let row = ThresholdRow {
            threshold: t.ke,
            seeds: t.curve.seeds,
            steps_per_grain_mean: sm,
            steps_per_grain_se: ss,
            cpu_seconds_mean: cm,
            cpu_seconds_se: cs,
            settled_fraction_mean: mean_se(&settled).0,
            cost_vs_reference: sm / ref_steps,
            bins_compared: n,
            max_abs_change_sd: max_abs,
            rms_change_sd: rms,
            noise_sd: noise,
            binned_max_mean: mx.map(|m| m.mean),
            binned_max_se: mx.and_then(|m| m.se),
        };
        a.push_str(&typed::csv_line(&row)?);
        a.push('\n');
        for s in &t.curve.stats {
            let c = ch.iter().find(|c| c.centre == s.centre);
            let row = ThresholdBinRow {
                threshold: t.ke,
                centre: s.centre,
                seeds: s.seeds,
                mean: s.mean,
                se: s.se,
                change: c.map(|c| c.delta_sd),
                noise: c.map(|c| c.noise_sd),
            };
            b.push_str(&typed::csv_line(&row)?);
            b.push('\n');
        }
    }
    Ok((a, b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::continuum::Geometry;
    use crate::fit::ensemble::{BinStat, SeedBins};

    fn curve(means: &[f64], sd: f64, seeds: usize) -> BinnedCurve {
        let bins = Bins {
            start: 4.0,
            width: 2.0,
            stop: 4.0 + 2.0 * means.len() as f64,
            min_records: 2,
        };
        BinnedCurve {
            geometry: Geometry::Cylinder,
            diameter: 4.0,
            seeds,
            bins,
            stats: means
                .iter()
                .enumerate()
                .map(|(i, &m)| BinStat {
                    lo: bins.lo(i),
                    hi: bins.hi(i),
                    centre: bins.centre(i),
                    seeds,
                    records: 10 * seeds,
                    mean: m,
                    sd: Some(sd),
                    se: Some(sd / (seeds as f64).sqrt()),
                    in_every_seed: true,
                })
                .collect(),
            per_seed: Vec::<SeedBins>::new(),
        }
    }

    #[test]
    fn change_is_in_units_of_the_between_seed_sd() {
        let r = curve(&[1.0, 1.02, 1.04], 0.02, 4);
        let t = curve(&[1.01, 1.02, 1.0], 0.02, 4);
        let ch = changes(&t, &r);
        assert_eq!(ch.len(), 3);
        assert!((ch[0].delta_sd - 0.5).abs() < 1e-12);
        assert!(ch[1].delta_sd.abs() < 1e-12);
        assert!((ch[2].delta_sd + 2.0).abs() < 1e-12);
        // four seeds each: s.e. of a difference of means is √(1/4 + 1/4) s
        assert!((ch[0].noise_sd - 0.5f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn a_single_seed_bin_is_not_compared() {
        let r = curve(&[1.0, 1.02], 0.02, 4);
        let t = curve(&[1.0, 1.02], 0.02, 1);
        assert!(changes(&t, &r).is_empty());
    }
}

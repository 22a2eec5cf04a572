//! The friction sweep (issue 10 item 5): ensembles `DIR/mu{μ}/seed{S}/` at one diameter, with
//! grain–grain = grain–wall friction μ. Per μ the issue-10 binned curve (seed means in 2σ
//! bins) and its binned maximum, as `summary.csv` (one row per μ) and `summary_bins.csv`.

use crate::error::{Error, Result};
use crate::fit::ensemble::{self, BinnedCurve, Bins};
use crate::io::typed::{self, fmt};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The friction sweep as [`load`] reads it.
#[derive(Debug, Default)]
pub struct FrictionSweep {
    /// The binned curve of every `mu{μ}` folder with a finished run, by increasing μ.
    pub curves: Vec<(f64, BinnedCurve)>,
    /// The `mu{μ}` folders left out because none of their runs has finished yet.
    pub unfinished: Vec<std::path::PathBuf>,
}

/// The binned curve of every `mu{μ}` folder of `dir`, by increasing μ. A folder whose runs
/// are all unfinished (a sweep still running) is left out and named in
/// [`FrictionSweep::unfinished`]; no finished folder at all is an error.
pub fn load(dir: &Path, bins: &Bins) -> Result<FrictionSweep> {
    let by = ensemble::load_by_prefix(dir, "mu", "friction")?;
    let mut curves: Vec<(f64, BinnedCurve)> = by
        .found
        .into_iter()
        .map(|(mu, _, e)| (mu, ensemble::binned_curve(&e, bins)))
        .collect();
    if curves.is_empty() {
        let what = if by.unfinished.is_empty() {
            "no mu{μ} folders".to_string()
        } else {
            format!(
                "no finished run: {} mu{{μ}} folders hold only unfinished runs",
                by.unfinished.len()
            )
        };
        return Err(Error::input(
            dir.display().to_string(),
            what,
            "expected DIR/mu{μ}/seed{S}/readings.csv (let the sweep finish a run first)",
        ));
    }
    curves.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(FrictionSweep {
        curves,
        unfinished: by.unfinished,
    })
}

/// What to do about a damaged friction-sweep table.
pub const HINT: &str = "regenerate it with janssen ensemble friction (or restore it from git)";

/// One row of a friction sweep's `summary.csv`: the binned maximum at one μ.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct FrictionRow {
    /// Grain–grain = grain–wall friction coefficient μ.
    #[serde(serialize_with = "fmt::shortest")]
    pub mu: f64,
    /// Column diameter \[σ\].
    #[serde(rename = "diameter_sigma", serialize_with = "fmt::shortest")]
    pub diameter: f64,
    /// Seeds.
    pub seeds: usize,
    /// Binned maximum of m_a/m − 1 (empty without a bin every seed has).
    #[serde(serialize_with = "fmt::opt_f6", deserialize_with = "typed::present")]
    pub binned_max_mean: Option<f64>,
    /// Its standard error over seeds (empty with one seed).
    #[serde(serialize_with = "fmt::opt_f6", deserialize_with = "typed::present")]
    pub binned_max_se: Option<f64>,
    /// Centre of the maximum's bin \[σ\].
    #[serde(
        serialize_with = "fmt::opt_shortest",
        deserialize_with = "typed::present"
    )]
    pub h_at_max: Option<f64>,
}

/// One row of a friction sweep's `summary_bins.csv`: one bin of the seed-mean curve at one μ.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct FrictionBinRow {
    /// Friction coefficient μ.
    #[serde(serialize_with = "fmt::shortest")]
    pub mu: f64,
    /// Column diameter \[σ\].
    #[serde(rename = "diameter_sigma", serialize_with = "fmt::shortest")]
    pub diameter: f64,
    /// Lower edge \[σ\].
    #[serde(rename = "bin_lo_sigma", serialize_with = "fmt::shortest")]
    pub lo: f64,
    /// Upper edge \[σ\].
    #[serde(rename = "bin_hi_sigma", serialize_with = "fmt::shortest")]
    pub hi: f64,
    /// Centre \[σ\].
    #[serde(rename = "bin_centre_sigma", serialize_with = "fmt::shortest")]
    pub centre: f64,
    /// Seeds with the bin.
    pub seeds: usize,
    /// Records over those seeds.
    pub records: usize,
    /// Seed-mean m_a/m.
    #[serde(rename = "mean_ratio", serialize_with = "fmt::f6")]
    pub mean: f64,
    /// Its standard error over seeds (empty with one seed).
    #[serde(
        rename = "se_ratio",
        serialize_with = "fmt::opt_f6",
        deserialize_with = "typed::present"
    )]
    pub se: Option<f64>,
    /// Every seed has the bin (`1` / `0`).
    #[serde(serialize_with = "fmt::bit", deserialize_with = "typed::bit")]
    pub in_every_seed: bool,
}

/// Reads a friction sweep's `summary_bins.csv` through [`FrictionBinRow`].
pub fn read_bins(path: &Path) -> Result<Vec<FrictionBinRow>> {
    typed::read_csv(path, HINT)
}

/// `summary.csv` and `summary_bins.csv` of a friction sweep (rows [`FrictionRow`],
/// [`FrictionBinRow`]).
pub fn tables(curves: &[(f64, BinnedCurve)]) -> Result<(String, String)> {
    let mut a = format!(
        "# simulated (3D DEM): friction sweep, grain-grain = grain-wall mu; binned maximum of m_a/m - 1 over the bins every seed has, s.e. over seeds\n{}\n",
        typed::csv_header(&FrictionRow::default())?
    );
    let mut b = format!(
        "# simulated (3D DEM): friction sweep, seed-mean m_a/m per 2 sigma bin (seeds with >= min records in the bin)\n{}\n",
        typed::csv_header(&FrictionBinRow::default())?
    );
    for (mu, c) in curves {
        let m = c.max();
        let row = FrictionRow {
            mu: *mu,
            diameter: c.diameter,
            seeds: c.seeds,
            binned_max_mean: m.map(|m| m.mean),
            binned_max_se: m.and_then(|m| m.se),
            h_at_max: m.map(|m| m.h_at_max),
        };
        a.push_str(&typed::csv_line(&row)?);
        a.push('\n');
        for s in c.stats.iter().filter(|s| s.seeds > 0) {
            let row = FrictionBinRow {
                mu: *mu,
                diameter: c.diameter,
                lo: s.lo,
                hi: s.hi,
                centre: s.centre,
                seeds: s.seeds,
                records: s.records,
                mean: s.mean,
                se: s.se,
                in_every_seed: s.in_every_seed,
            };
            b.push_str(&typed::csv_line(&row)?);
            b.push('\n');
        }
    }
    Ok((a, b))
}

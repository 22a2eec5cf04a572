//! The friction sweep (issue 10 item 5): ensembles `DIR/mu{μ}/seed{S}/` at one diameter, with
//! grain–grain = grain–wall friction μ. Per μ the issue-10 binned curve (seed means in 2σ
//! bins) and its binned maximum, as `summary.csv` (one row per μ) and `summary_bins.csv`.

use crate::error::{Error, Result};
use crate::fit::ensemble::{self, BinnedCurve, Bins};
use std::fmt::Write as _;
use std::path::Path;

/// The binned curve of every `mu{μ}` folder of `dir`, by increasing μ.
pub fn load(dir: &Path, bins: &Bins) -> Result<Vec<(f64, BinnedCurve)>> {
    let mut out: Vec<(f64, BinnedCurve)> = ensemble::load_by_prefix(dir, "mu", "friction")?
        .into_iter()
        .map(|(mu, _, e)| (mu, ensemble::binned_curve(&e, bins)))
        .collect();
    if out.is_empty() {
        return Err(Error::input(
            dir.display().to_string(),
            "no mu{μ} folders",
            "expected DIR/mu{μ}/seed{S}/readings.csv",
        ));
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(out)
}

/// `summary.csv` and `summary_bins.csv` of a friction sweep.
pub fn tables(curves: &[(f64, BinnedCurve)]) -> (String, String) {
    let mut a = String::from(
        "# simulated (3D DEM): friction sweep, grain-grain = grain-wall mu; binned maximum of m_a/m - 1 over the bins every seed has, s.e. over seeds\nmu,diameter_sigma,seeds,binned_max_mean,binned_max_se,h_at_max\n",
    );
    let mut b = String::from(
        "# simulated (3D DEM): friction sweep, seed-mean m_a/m per 2 sigma bin (seeds with >= min records in the bin)\nmu,diameter_sigma,bin_lo_sigma,bin_hi_sigma,bin_centre_sigma,seeds,records,mean_ratio,se_ratio,in_every_seed\n",
    );
    for (mu, c) in curves {
        let m = c.max();
        let _ = writeln!(
            a,
            "{mu},{},{},{},{},{}",
            c.diameter,
            c.seeds,
            m.as_ref()
                .map(|m| format!("{:.6}", m.mean))
                .unwrap_or_default(),
            m.as_ref()
                .and_then(|m| m.se)
                .map(|s| format!("{s:.6}"))
                .unwrap_or_default(),
            m.as_ref()
                .map(|m| format!("{}", m.h_at_max))
                .unwrap_or_default(),
        );
        for s in c.stats.iter().filter(|s| s.seeds > 0) {
            let _ = writeln!(
                b,
                "{mu},{},{},{},{},{},{},{:.6},{},{}",
                c.diameter,
                s.lo,
                s.hi,
                s.centre,
                s.seeds,
                s.records,
                s.mean,
                s.se.map(|x| format!("{x:.6}")).unwrap_or_default(),
                u8::from(s.in_every_seed)
            );
        }
    }
    (a, b)
}

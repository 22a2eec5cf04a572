//! Deposition outputs read back (`deposit.csv`, `deposit_wall_contacts.csv`), binned profiles
//! (by depth below the pile top or by filling height) and the wall-contact density n_c.

pub use crate::dem::run_files::deposit::{
    read_deposit, read_wall_contacts, DepositRow as Insertion, WallContactRow as WallRow,
};

/// A bin of a profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bin {
    /// Bin centre.
    pub center: f64,
    /// Mean of the values in the bin.
    pub mean: f64,
    /// Standard error of that mean (sample std / √n; 0 for n = 1).
    pub sem: f64,
    /// Number of values.
    pub n: usize,
}

/// Bins (coordinate, value) samples in bins [k w, (k+1) w), k ≥ 0, and returns the non-empty
/// bins in order. Samples with a negative coordinate go to bin 0 (a disk's centre can sit a
/// hair above the pile top by round-off).
pub fn bin_profile(samples: &[(f64, f64)], width: f64) -> Vec<Bin> {
    let mut acc: Vec<crate::stats::Moments> = vec![];
    for &(z, v) in samples {
        let k = (z.max(0.0) / width).floor() as usize;
        if acc.len() <= k {
            acc.resize(k + 1, Default::default());
        }
        acc[k].push(v);
    }
    acc.iter()
        .enumerate()
        .filter(|(_, a)| a.n > 0)
        .map(|(k, a)| Bin {
            center: (k as f64 + 0.5) * width,
            mean: a.mean(),
            // profile tables write the undefined s.e. of one value as 0
            sem: a.se().unwrap_or(0.0),
            n: a.n as usize,
        })
        .collect()
}

/// The wall contacts of the last insertion in the file.
pub fn last_state(rows: &[WallRow]) -> Vec<WallRow> {
    let last = rows.iter().map(|r| r.n).max().unwrap_or(0);
    rows.iter().filter(|r| r.n == last).copied().collect()
}

/// Wall contacts (both walls) per unit height of the final pile: n_c = contacts / height.
pub fn n_c(final_contacts: &[WallRow], height: f64) -> f64 {
    final_contacts.len() as f64 / height
}

/// m_a/m averaged in 1σ bins of filling height: (bin centre, mean ratio).
pub fn ratio_curve(ins: &[Insertion]) -> Vec<(f64, f64)> {
    let s: Vec<(f64, f64)> = ins
        .iter()
        .map(|r| (r.height, r.apparent_mass / r.added_mass))
        .collect();
    bin_profile(&s, 1.0)
        .iter()
        .map(|b| (b.center, b.mean))
        .collect()
}

//! Deposition outputs read back (`deposit.csv`, `deposit_wall_contacts.csv`), binned profiles
//! (by depth below the pile top or by filling height) and the wall-contact density n_c.

use crate::error::{Error, Result};
use std::path::Path;

/// One row of `deposit.csv`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Insertion {
    /// Disks inserted.
    pub n: usize,
    /// Pile top \[σ\].
    pub height: f64,
    /// Added mass \[M\].
    pub added_mass: f64,
    /// Apparent mass \[M\].
    pub apparent_mass: f64,
    /// Vertical wall friction total \[M\] (+ = supportive).
    pub wall_friction: f64,
    /// Steps of this insertion.
    pub steps: u64,
}

/// One row of `deposit_wall_contacts.csv`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallRow {
    /// Insertion number (1-based).
    pub n: usize,
    /// Disk id.
    pub disk: usize,
    /// Disk centre height \[σ\].
    pub y: f64,
    /// Depth below the pile top \[σ\].
    pub depth: f64,
    /// Normal force \[Mg\].
    pub f_n: f64,
    /// Vertical friction on the disk \[Mg\] (+ = up, supportive).
    pub f_t: f64,
    /// f_t/(μ f_n).
    pub mobilisation: f64,
}

fn rows(path: &Path) -> Result<Vec<Vec<String>>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    Ok(text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .skip(1)
        .map(|l| l.split(',').map(|s| s.to_string()).collect())
        .collect())
}

fn num<T: std::str::FromStr>(path: &Path, i: usize, s: &str) -> Result<T> {
    s.trim().parse().map_err(|_| {
        Error::input(
            format!("{}:{}", path.display(), i + 2),
            format!("'{s}' is not a number"),
            "regenerate the file with janssen simulate",
        )
    })
}

/// Reads `deposit.csv`; also returns the slot width from its `# geometry=slot diameter_sigma=W`.
pub fn read_deposit(path: &Path) -> Result<(f64, Vec<Insertion>)> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let width = text
        .lines()
        .find_map(|l| l.split("diameter_sigma=").nth(1))
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .unwrap_or(f64::NAN);
    let mut out = vec![];
    for (i, r) in rows(path)?.iter().enumerate() {
        if r.len() < 7 {
            return Err(Error::input(
                format!("{}:{}", path.display(), i + 2),
                "expected 7 fields",
                "regenerate the file with janssen simulate",
            ));
        }
        out.push(Insertion {
            n: num(path, i, &r[0])?,
            height: num(path, i, &r[1])?,
            added_mass: num(path, i, &r[2])?,
            apparent_mass: num(path, i, &r[3])?,
            wall_friction: num(path, i, &r[4])?,
            steps: num(path, i, &r[6])?,
        });
    }
    Ok((width, out))
}

/// Reads `deposit_wall_contacts.csv`.
pub fn read_wall_contacts(path: &Path) -> Result<Vec<WallRow>> {
    let mut out = vec![];
    for (i, r) in rows(path)?.iter().enumerate() {
        if r.len() < 9 {
            return Err(Error::input(
                format!("{}:{}", path.display(), i + 2),
                "expected 9 fields",
                "regenerate the file with janssen simulate",
            ));
        }
        out.push(WallRow {
            n: num(path, i, &r[0])?,
            disk: num(path, i, &r[1])?,
            y: num(path, i, &r[4])?,
            depth: num(path, i, &r[5])?,
            f_n: num(path, i, &r[6])?,
            f_t: num(path, i, &r[7])?,
            mobilisation: num(path, i, &r[8])?,
        });
    }
    Ok(out)
}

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

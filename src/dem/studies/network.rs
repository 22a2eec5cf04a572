//! Contact-force networks (paper Fig. 2c/d) from a run's `final.csv` and `contacts.csv`:
//! disk–disk contacts as segments between centres with |F| = |F_n + F_t|, and the strongest 5 %.

use crate::error::{Error, Result};
use std::path::Path;

/// A disk of the final state.
#[derive(Debug, Clone, Copy)]
pub struct Disk {
    /// Centre [σ].
    pub x: f64,
    /// Centre [σ].
    pub y: f64,
    /// Radius [σ].
    pub r: f64,
}

/// A disk–disk contact force.
#[derive(Debug, Clone, Copy)]
pub struct Link {
    /// Disk i.
    pub i: usize,
    /// Disk j.
    pub j: usize,
    /// |F_n + F_t| [Mg].
    pub f: f64,
}

/// Disks (id order) and disk–disk links.
pub fn read(dir: &Path) -> Result<(Vec<Disk>, Vec<Link>)> {
    let read = |name: &str| -> Result<Vec<Vec<String>>> {
        let p = dir.join(name);
        let t = std::fs::read_to_string(&p).map_err(|e| Error::io(&p, e))?;
        Ok(t.lines()
            .filter(|l| !l.starts_with('#'))
            .skip(1)
            .map(|l| l.split(',').map(String::from).collect())
            .collect())
    };
    let f = |s: &str| s.trim().parse::<f64>().unwrap_or(f64::NAN);
    let disks: Vec<Disk> = read("final.csv")?
        .iter()
        .filter(|r| r.len() >= 7)
        .map(|r| Disk {
            x: f(&r[1]),
            y: f(&r[2]),
            r: 0.5 * f(&r[6]),
        })
        .collect();
    let links = read("contacts.csv")?
        .iter()
        .filter(|r| r.len() >= 6)
        .filter_map(|r| {
            let j: usize = r[1].trim().parse().ok()?;
            let i: usize = r[0].trim().parse().ok()?;
            let (fx, fy) = (f(&r[2]) + f(&r[4]), f(&r[3]) + f(&r[5]));
            Some(Link {
                i,
                j,
                f: fx.hypot(fy),
            })
        })
        .collect();
    Ok((disks, links))
}

/// The force above which a link is in the strongest `frac` of all links.
pub fn threshold(links: &[Link], frac: f64) -> f64 {
    let mut f: Vec<f64> = links.iter().map(|l| l.f).collect();
    f.sort_by(|a, b| b.total_cmp(a));
    let k = ((f.len() as f64 * frac).ceil() as usize).max(1);
    f.get(k - 1).copied().unwrap_or(0.0)
}

//! Contact-force networks (paper Fig. 2c/d) from a run's `final.csv` and `contacts.csv`:
//! disk–disk contacts as segments between centres with |F| = |F_n + F_t|, and the strongest 5 %.

use crate::dem::run_files::contacts::ContactRow2;
use crate::error::Result;
use crate::io::{csv, typed};
use std::path::Path;

/// A disk of the final state.
#[derive(Debug, Clone, Copy)]
pub struct Disk {
    /// Centre \[σ\].
    pub x: f64,
    /// Centre \[σ\].
    pub y: f64,
    /// Radius \[σ\].
    pub r: f64,
}

/// A disk–disk contact force.
#[derive(Debug, Clone, Copy)]
pub struct Link {
    /// Disk i.
    pub i: usize,
    /// Disk j.
    pub j: usize,
    /// |F_n + F_t| \[Mg\].
    pub f: f64,
}

/// Disks (indexed by their `id`, else in file order) and disk–disk links (wall contacts,
/// whose j is a wall name, are left out), read through the crate's CSV reader.
pub fn read(dir: &Path) -> Result<(Vec<Disk>, Vec<Link>)> {
    let (_, rows) = csv::read_particles(&dir.join("final.csv"))?;
    let mut disks = vec![
        Disk {
            x: f64::NAN,
            y: f64::NAN,
            r: 0.0,
        };
        rows.len()
    ];
    for (k, p) in rows.iter().enumerate() {
        let at = p.id.map(|v| v as usize).unwrap_or(k);
        if at >= disks.len() {
            disks.resize(
                at + 1,
                Disk {
                    x: f64::NAN,
                    y: f64::NAN,
                    r: 0.0,
                },
            );
        }
        disks[at] = Disk {
            x: p.pos[0],
            y: p.pos[1],
            r: 0.5 * p.diameter,
        };
    }
    let rows: Vec<ContactRow2> = typed::read_csv(
        &dir.join("contacts.csv"),
        "expected contacts.csv as `janssen simulate` writes it for a 2D scene (i,j,fn_x,fn_y,ft_x,ft_y,…)",
    )?;
    let mut links = vec![];
    for r in &rows {
        // A wall contact names its wall in j.
        let Ok(j) = r.j.parse::<usize>() else {
            continue;
        };
        let (fx, fy) = (r.fn_x + r.ft_x, r.fn_y + r.ft_y);
        links.push(Link {
            i: r.i,
            j,
            f: fx.hypot(fy),
        });
    }
    Ok((disks, links))
}

/// The force above which a link is in the strongest `frac` of all links.
pub fn threshold(links: &[Link], frac: f64) -> f64 {
    let mut f: Vec<f64> = links.iter().map(|l| l.f).collect();
    f.sort_by(|a, b| b.total_cmp(a));
    let k = top_count(f.len(), frac).max(1);
    f.get(k - 1).copied().unwrap_or(0.0)
}

/// How many of `n` contacts are the strongest `frac`: ⌈frac·n⌉, computed so that a product
/// that is an integer stays one (100 · 0.07 is 7.000000000000001 in floating point: 7, not 8).
pub fn top_count(n: usize, frac: f64) -> usize {
    (((n as f64 * frac) - 1e-9).ceil().max(0.0) as usize).min(n)
}

//! The mechanism in 3D from the ensembles' snapshots (`wall_contacts_h{H}.csv`,
//! `wall_contacts_h{H}_next.csv`, `contacts_h{H}.csv` in `D{D}/seed{S}/` run folders):
//!
//! - ⟨F_w⟩ and the mobilisation |f_t|/(μ|f_n|) of the side-wall contacts against depth
//!   below the pile top, in 1σ bins, per seed, then mean and standard error over seeds
//!   (`fw_profile.csv`, paper Figs. 3a, 3d);
//! - the share of the wall contacts' slip due to rotation, and how often the vertical wall
//!   friction on a grain changes sign between two consecutive additions, split by whether
//!   rotation dominates its slip (paper SM);
//! - the strongest 5 % of grain–grain contact forces and the fraction of them that touch the
//!   wall and point down from it (paper Fig. 2c, d).
//!
//! Signs: f_t,z > 0 is up on the grain (supportive), as in the continuum model's ⟨F_w⟩.

use crate::dem::studies::metrics::mean_std;
use crate::error::{Error, Result};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// One side-wall contact of a snapshot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallRow {
    /// Grain id.
    pub id: usize,
    /// Centre height [σ].
    pub z: f64,
    /// |f_n| [Mg].
    pub f_n: f64,
    /// Vertical tangential force on the grain [Mg] (+ = up).
    pub ft_z: f64,
    /// |f_t| [Mg].
    pub f_t: f64,
    /// |slip| of the last step, translational part [σ].
    pub slip_t: f64,
    /// |slip|, rotational part [σ].
    pub slip_r: f64,
}

/// A wall-contact snapshot: the pile top and its contacts.
#[derive(Debug, Clone, PartialEq)]
pub struct WallSnapshot {
    /// Pile top (highest centre + radius) [σ].
    pub top: f64,
    /// The contacts.
    pub rows: Vec<WallRow>,
}

fn bad(path: &Path, line: usize, msg: impl Into<String>) -> Error {
    Error::input(
        format!("{}:{line}", path.display()),
        msg,
        "expected a wall_contacts_h*.csv written by a 3D `janssen simulate` deposition",
    )
}

/// Reads a 3D `wall_contacts_h{H}.csv`.
pub fn read_wall_snapshot(path: &Path) -> Result<WallSnapshot> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut top = f64::NAN;
    let mut cols: Vec<String> = vec![];
    let mut rows = vec![];
    for (k, line) in text.lines().enumerate() {
        if let Some(c) = line.strip_prefix('#') {
            if let Some(rest) = c.split("pile top ").nth(1) {
                top = rest
                    .split_whitespace()
                    .next()
                    .and_then(|v| v.parse().ok())
                    .unwrap_or(f64::NAN);
            }
            continue;
        }
        if cols.is_empty() {
            cols = line.split(',').map(|s| s.trim().to_string()).collect();
            continue;
        }
        let v: Vec<f64> = line
            .split(',')
            .map(|s| s.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| bad(path, k + 1, "not a row of numbers"))?;
        let get = |name: &str| -> Result<f64> {
            cols.iter()
                .position(|c| c == name)
                .and_then(|i| v.get(i).copied())
                .ok_or_else(|| bad(path, k + 1, format!("no column '{name}'")))
        };
        let n3 = |p: &str| -> Result<f64> {
            Ok((get(&format!("{p}x"))?.powi(2)
                + get(&format!("{p}y"))?.powi(2)
                + get(&format!("{p}z"))?.powi(2))
            .sqrt())
        };
        rows.push(WallRow {
            id: get("id")? as usize,
            z: get("z")?,
            f_n: n3("fn_")?,
            ft_z: get("ft_z")?,
            f_t: n3("ft_")?,
            slip_t: n3("slip_t_")?,
            slip_r: n3("slip_r_")?,
        });
    }
    if !top.is_finite() {
        return Err(bad(path, 1, "no 'pile top' in the header comment"));
    }
    Ok(WallSnapshot { top, rows })
}

/// Per-seed depth profile: per 1σ depth bin, (contacts, mean f_t,z, mean mobilisation).
pub fn seed_profile(s: &WallSnapshot, mu: f64, nbins: usize) -> Vec<(usize, f64, f64)> {
    let mut acc = vec![(0usize, 0.0f64, 0.0f64); nbins];
    for r in &s.rows {
        let depth = s.top - r.z;
        if depth < 0.0 {
            continue;
        }
        let b = depth.floor() as usize;
        if b >= nbins {
            continue;
        }
        acc[b].0 += 1;
        acc[b].1 += r.ft_z;
        acc[b].2 += if mu > 0.0 && r.f_n > 0.0 {
            r.f_t / (mu * r.f_n)
        } else {
            0.0
        };
    }
    acc.into_iter()
        .map(|(n, f, m)| {
            if n == 0 {
                (0, f64::NAN, f64::NAN)
            } else {
                (n, f / n as f64, m / n as f64)
            }
        })
        .collect()
}

/// The run folders `dir/{prefix}{V}/seed{S}` with a run.json (with their V), sorted by V then
/// seed; `prefix` is `D` for a diameter sweep, `mu` for a friction sweep.
pub fn runs_by(dir: &Path, prefix: &str) -> Result<Vec<(f64, u64, PathBuf)>> {
    let mut out = vec![];
    let rd = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    for e in rd.flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        let Some(d) = name
            .strip_prefix(prefix)
            .and_then(|v| v.parse::<f64>().ok())
        else {
            continue;
        };
        for s in std::fs::read_dir(e.path())
            .map_err(|er| Error::io(e.path(), er))?
            .flatten()
        {
            let sn = s.file_name().to_string_lossy().to_string();
            if let Some(seed) = sn.strip_prefix("seed").and_then(|v| v.parse::<u64>().ok()) {
                if s.path().join("run.json").exists() {
                    out.push((d, seed, s.path()));
                }
            }
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    Ok(out)
}

/// The run folders `dir/D{D}/seed{S}` (with their D), sorted by D then seed.
pub fn ensemble_runs(dir: &Path) -> Result<Vec<(f64, u64, PathBuf)>> {
    runs_by(dir, "D")
}

const FW_COMMENT: &str = "# simulated (3D DEM ensembles): side-wall friction by depth; per seed the mean over the bin's wall contacts, then mean and standard error over seeds\n# fw = vertical wall friction on the grain [Mg] (+ = up, supportive); mobilisation = |f_t|/(mu |f_n|); depth = pile top - z [sigma]\n";
const FW_COLUMNS: &str = "diameter_sigma,fill_height_sigma,depth_lo,depth_hi,seeds,contacts,fw_mean,fw_se,mobilisation_mean,mobilisation_se";

/// Rows of one ensemble (runs of one column and friction) at fill height `h`, each starting
/// with `lead` (the leading columns).
fn profile_rows(t: &mut String, lead: &str, runs: &[&PathBuf], h: f64, mu: f64) -> Result<()> {
    let nb = h.ceil() as usize + 1;
    let mut per: Vec<Vec<(usize, f64, f64)>> = vec![];
    for p in runs {
        let f = p.join(format!("wall_contacts_h{h}.csv"));
        if f.exists() {
            per.push(seed_profile(&read_wall_snapshot(&f)?, mu, nb));
        }
    }
    for b in 0..nb {
        let seeds: Vec<&(usize, f64, f64)> =
            per.iter().map(|p| &p[b]).filter(|c| c.0 > 0).collect();
        if seeds.is_empty() {
            continue;
        }
        let fw: Vec<f64> = seeds.iter().map(|c| c.1).collect();
        let mo: Vec<f64> = seeds.iter().map(|c| c.2).collect();
        let n = seeds.len() as f64;
        let (fm, fs) = mean_std(&fw);
        let (mm, ms) = mean_std(&mo);
        let se = |s: f64| {
            if seeds.len() > 1 {
                s / n.sqrt()
            } else {
                f64::NAN
            }
        };
        t.push_str(&format!(
            "{lead}{h},{b},{},{},{},{fm:.6e},{:.6e},{mm:.6},{:.6}\n",
            b + 1,
            seeds.len(),
            seeds.iter().map(|c| c.0).sum::<usize>(),
            se(fs),
            se(ms)
        ));
    }
    Ok(())
}

/// `fw_profile.csv` of an ensemble folder: per D and fill height, 1σ depth bins with mean and
/// standard error over seeds of ⟨F_w⟩ and of the mobilisation.
pub fn fw_profile(dir: &Path, heights: &[f64], mu: f64) -> Result<String> {
    let runs = ensemble_runs(dir)?;
    let mut t = format!("{FW_COMMENT}{FW_COLUMNS}\n");
    let mut ds: Vec<f64> = runs.iter().map(|r| r.0).collect();
    ds.dedup();
    for d in ds {
        let of_d: Vec<&PathBuf> = runs.iter().filter(|r| r.0 == d).map(|r| &r.2).collect();
        for &h in heights {
            profile_rows(&mut t, &format!("{d},"), &of_d, h, mu)?;
        }
    }
    Ok(t)
}

/// The same for a friction sweep `dir/mu{μ}/seed{S}` at one diameter: a leading `mu` column,
/// mobilisation with each folder's own μ (grain–wall = grain–grain).
pub fn fw_profile_mu(dir: &Path, diameter: f64, heights: &[f64]) -> Result<String> {
    let runs = runs_by(dir, "mu")?;
    let mut t = format!("{FW_COMMENT}mu,{FW_COLUMNS}\n");
    let mut mus: Vec<f64> = runs.iter().map(|r| r.0).collect();
    mus.dedup();
    for mu in mus {
        let of_mu: Vec<&PathBuf> = runs.iter().filter(|r| r.0 == mu).map(|r| &r.2).collect();
        for &h in heights {
            profile_rows(&mut t, &format!("{mu},{diameter},"), &of_mu, h, mu)?;
        }
    }
    Ok(t)
}

/// Rotation against translation at the wall between a snapshot and the next addition: the
/// mean share of slip due to rotation |slip_r|/(|slip_t| + |slip_r|), and the fractions of
/// wall contacts (present in both) whose vertical friction changed sign, for rotation-
/// dominated and translation-dominated slip. Returns (share, reversed_rot, n_rot,
/// reversed_trans, n_trans).
pub fn reversals(a: &WallSnapshot, b: &WallSnapshot) -> (f64, usize, usize, usize, usize) {
    let before: HashMap<usize, &WallRow> = a.rows.iter().map(|r| (r.id, r)).collect();
    let (mut share, mut ns) = (0.0, 0usize);
    let (mut rr, mut nr, mut rt, mut nt) = (0, 0, 0, 0);
    for r in &b.rows {
        let tot = r.slip_t + r.slip_r;
        if tot > 0.0 {
            share += r.slip_r / tot;
            ns += 1;
        }
        if let Some(p) = before.get(&r.id) {
            let flipped = p.ft_z * r.ft_z < 0.0;
            if r.slip_r > r.slip_t {
                nr += 1;
                rr += flipped as usize;
            } else {
                nt += 1;
                rt += flipped as usize;
            }
        }
    }
    (share / ns.max(1) as f64, rr, nr, rt, nt)
}

/// Wall contacts per unit height n_c [1/σ] of each run at fill height `h` (contacts with
/// centres between 1σ above the floor and 2σ below the pile top, over that span), then mean
/// and standard error over seeds per D: CSV `diameter_sigma,n_c_per_sigma,n_c_se,seeds`
/// (the input of `janssen ensemble nc`).
pub fn nc_points(dir: &Path, h: f64) -> Result<String> {
    let runs = ensemble_runs(dir)?;
    let mut t = String::from(
        "# simulated (3D DEM ensembles): side-wall contacts per unit height n_c (centres in [1, top - 2] sigma of the snapshot at the largest fill height) and the packing fraction phi (final.csv, centres in the same range, grain volume / column volume), mean and s.e. over seeds; columns with one seed are left out (no s.e.)\ndiameter_sigma,n_c_per_sigma,n_c_se,seeds,phi,phi_se\n",
    );
    let mut ds: Vec<f64> = runs.iter().map(|r| r.0).collect();
    ds.dedup();
    for d in ds {
        let mut per = vec![];
        let mut phis = vec![];
        for (_, _, p) in runs.iter().filter(|r| r.0 == d) {
            let f = p.join(format!("wall_contacts_h{h}.csv"));
            if !f.exists() {
                continue;
            }
            let s = read_wall_snapshot(&f)?;
            let (lo, hi) = (1.0, s.top - 2.0);
            if hi <= lo {
                continue;
            }
            let n = s.rows.iter().filter(|r| r.z >= lo && r.z < hi).count();
            per.push(n as f64 / (hi - lo));
            if let Some(phi) = packing_fraction(&p.join("final.csv"), d, lo, hi)? {
                phis.push(phi);
            }
        }
        if per.len() < 2 {
            t.push_str(&format!("# D = {d}: {} seed(s), left out\n", per.len()));
            continue;
        }
        let se = |v: &[f64]| {
            let (m, sd) = mean_std(v);
            (m, sd / (v.len() as f64).sqrt())
        };
        let (m, s) = se(&per);
        let (pm, ps) = if phis.len() > 1 {
            se(&phis)
        } else {
            (f64::NAN, f64::NAN)
        };
        t.push_str(&format!(
            "{d},{m:.6},{s:.6},{},{pm:.5},{ps:.5}\n",
            per.len()
        ));
    }
    Ok(t)
}

/// Packing fraction of the grains of a 3D `final.csv` with centres in [lo, hi) in a cylinder of
/// diameter `d` (None without the file).
pub fn packing_fraction(path: &Path, d: f64, lo: f64, hi: f64) -> Result<Option<f64>> {
    if !path.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let (Some(cz), Some(cd)) = (
        head.iter().position(|c| *c == "z"),
        head.iter().position(|c| *c == "diameter"),
    ) else {
        return Err(bad(path, 1, "a 3D final.csv needs columns z and diameter"));
    };
    let mut vol = 0.0;
    for (i, l) in lines.enumerate() {
        let c: Vec<&str> = l.split(',').collect();
        let num = |k: usize| c.get(k).and_then(|v| v.trim().parse::<f64>().ok());
        let (Some(z), Some(dia)) = (num(cz), num(cd)) else {
            return Err(bad(path, i + 2, "z or diameter is not a number"));
        };
        if z >= lo && z < hi {
            vol += std::f64::consts::PI / 6.0 * dia.powi(3);
        }
    }
    Ok(Some(vol / (std::f64::consts::PI * d * d / 4.0 * (hi - lo))))
}

/// The rotation study over an ensemble: per D and fill height, mean over seeds of the
/// rotational share of wall slip and of the reversal fractions (rotation-dominated,
/// translation-dominated), with standard errors. CSV.
pub fn rotation_table(dir: &Path, heights: &[f64]) -> Result<String> {
    let runs = ensemble_runs(dir)?;
    let mut t = String::from(
        "# simulated (3D DEM ensembles): wall contacts between the snapshot at fill height h and the next addition; share = |slip_r|/(|slip_t|+|slip_r|) of the last step; reversed = vertical wall friction changed sign\ndiameter_sigma,fill_height_sigma,seeds,rotation_share_mean,rotation_share_se,rotation_dominated_fraction,reversed_when_rotation_dominated,reversed_when_rotation_dominated_se,reversed_when_translation_dominated,reversed_when_translation_dominated_se\n",
    );
    let mut ds: Vec<f64> = runs.iter().map(|r| r.0).collect();
    ds.dedup();
    let se = |v: &[f64]| {
        let (_, s) = mean_std(v);
        if v.len() > 1 {
            s / (v.len() as f64).sqrt()
        } else {
            f64::NAN
        }
    };
    for d in ds {
        for &h in heights {
            let (mut sh, mut rr, mut rt, mut dom) = (vec![], vec![], vec![], vec![]);
            for (_, _, p) in runs.iter().filter(|r| r.0 == d) {
                let (fa, fb) = (
                    p.join(format!("wall_contacts_h{h}.csv")),
                    p.join(format!("wall_contacts_h{h}_next.csv")),
                );
                if !(fa.exists() && fb.exists()) {
                    continue;
                }
                let (s, a, na, b, nb) =
                    reversals(&read_wall_snapshot(&fa)?, &read_wall_snapshot(&fb)?);
                sh.push(s);
                if na > 0 {
                    rr.push(a as f64 / na as f64);
                }
                if nb > 0 {
                    rt.push(b as f64 / nb as f64);
                }
                if na + nb > 0 {
                    dom.push(na as f64 / (na + nb) as f64);
                }
            }
            if sh.is_empty() {
                continue;
            }
            let m = |v: &[f64]| mean_std(v).0;
            t.push_str(&format!(
                "{d},{h},{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4}\n",
                sh.len(),
                m(&sh),
                se(&sh),
                m(&dom),
                m(&rr),
                se(&rr),
                m(&rt),
                se(&rt)
            ));
        }
    }
    Ok(t)
}

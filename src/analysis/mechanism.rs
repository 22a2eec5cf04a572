//! The mechanism in 3D from the ensembles' snapshots (`wall_contacts_h{H}.csv`,
//! `wall_contacts_h{H}_next.csv` in `D{D}/seed{S}/` run folders):
//!
//! - ⟨F_w⟩ and the mobilisation |f_t|/(μ|f_n|) of the side-wall contacts against depth
//!   below the pile top, in 1σ bins, per seed, then mean and standard error over seeds
//!   (`fw_profile.csv`, paper Figs. 3a, 3d);
//! - the share of the wall contacts' slip due to rotation, and how often the vertical wall
//!   friction on a grain changes sign between two consecutive additions, split by whether
//!   rotation dominates its slip (paper SM)
//!   (`rotation.csv` per D and fill height, `rotation_by_diameter.csv` pooled over heights,
//!   `rotation_bins.csv` reversals against the rotation share);
//! - the run folders of an ensemble, finished or still going ([`ensemble_runs_with`]), which
//!   [`crate::analysis::network3d`] (paper Fig. 2c, d) also reads.
//!
//! Signs: f_t,z > 0 is up on the grain (supportive), as in the continuum model's ⟨F_w⟩.

use crate::dem::metrics::mean_std;
use crate::dem::run_files::snapshot::WallSnapshotRow;
use crate::error::{Error, Result};
use crate::io::typed::{self, fmt};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

/// One side-wall contact of a snapshot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallRow {
    /// Grain id.
    pub id: usize,
    /// Centre height \[σ\].
    pub z: f64,
    /// |f_n| \[Mg\].
    pub f_n: f64,
    /// Vertical tangential force on the grain \[Mg\] (+ = up).
    pub ft_z: f64,
    /// |f_t| \[Mg\].
    pub f_t: f64,
    /// |slip| of the last step, translational part \[σ\].
    pub slip_t: f64,
    /// |slip|, rotational part \[σ\].
    pub slip_r: f64,
}

/// A wall-contact snapshot: the pile top and its contacts.
#[derive(Debug, Clone, PartialEq)]
pub struct WallSnapshot {
    /// Pile top (highest centre + radius) \[σ\].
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

/// Reads a 3D `wall_contacts_h{H}.csv`: the pile top from the header comment
/// (`pile top 10.194605 sigma`), the rows by column name; a missing column or an unreadable
/// cell is an input error naming the file, line and column.
pub fn read_wall_snapshot(path: &Path) -> Result<WallSnapshot> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut top = f64::NAN;
    for line in text.lines() {
        if let Some(c) = line.strip_prefix('#') {
            if let Some(rest) = c.split("pile top ").nth(1) {
                top = rest
                    .split_whitespace()
                    .next()
                    .and_then(|v| v.parse().ok())
                    .unwrap_or(f64::NAN);
            }
        }
    }
    let n3 = |x: f64, y: f64, z: f64| (x.powi(2) + y.powi(2) + z.powi(2)).sqrt();
    let rows: Vec<WallSnapshotRow> = typed::parse_csv(
        &text,
        &path.display().to_string(),
        "expected a wall_contacts_h*.csv written by a 3D `janssen simulate` deposition",
    )?;
    let rows = rows
        .into_iter()
        .map(|r| {
            // a 2D snapshot has no z columns: name the first one missing
            let z3 = |v: Option<f64>, column: &str| {
                v.ok_or_else(|| bad(path, 1, format!("no column '{column}': not a 3D snapshot")))
            };
            let (z, fn_z, ft_z) = (z3(r.z, "z")?, z3(r.fn_z, "fn_z")?, z3(r.ft_z, "ft_z")?);
            let (st_z, sr_z) = (z3(r.slip_t_z, "slip_t_z")?, z3(r.slip_r_z, "slip_r_z")?);
            Ok(WallRow {
                id: r.id,
                z,
                f_n: n3(r.fn_x, r.fn_y, fn_z),
                ft_z,
                f_t: n3(r.ft_x, r.ft_y, ft_z),
                slip_t: n3(r.slip_t_x, r.slip_t_y, st_z),
                slip_r: n3(r.slip_r_x, r.slip_r_y, sr_z),
            })
        })
        .collect::<Result<Vec<_>>>()?;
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
/// One row of `fw_profile.csv` (and, after its leading `mu`, of `fw_profile_mu.csv`): a 1σ
/// depth bin of one diameter at one fill height, over seeds.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FwProfileRow {
    /// Column diameter D \[σ\].
    #[serde(rename = "diameter_sigma", serialize_with = "fmt::shortest")]
    pub diameter: f64,
    /// Fill height \[σ\].
    #[serde(rename = "fill_height_sigma", serialize_with = "fmt::shortest")]
    pub fill_height: f64,
    /// Depth bin \[depth_lo, depth_hi) below the pile top \[σ\].
    pub depth_lo: usize,
    /// Upper end of the bin \[σ\].
    pub depth_hi: usize,
    /// Seeds with a wall contact in the bin.
    pub seeds: usize,
    /// Wall contacts over those seeds.
    pub contacts: usize,
    /// Mean over seeds of the per-seed mean vertical wall friction \[Mg\] (+ = up).
    #[serde(serialize_with = "fmt::e6")]
    pub fw_mean: f64,
    /// Its standard error over seeds (NaN for one seed).
    #[serde(serialize_with = "fmt::e6")]
    pub fw_se: f64,
    /// Mean mobilisation |f_t|/(μ |f_n|).
    #[serde(serialize_with = "fmt::f6")]
    pub mobilisation_mean: f64,
    /// Its standard error over seeds (NaN for one seed).
    #[serde(serialize_with = "fmt::f6")]
    pub mobilisation_se: f64,
}

/// What to do about a damaged `fw_profile.csv`.
pub const FW_PROFILE_HINT: &str = "regenerate it with `janssen ensemble mechanism`";

/// Reads `fw_profile.csv` through [`FwProfileRow`].
pub fn read_fw_profile(path: &Path) -> Result<Vec<FwProfileRow>> {
    crate::io::typed::read_csv(path, FW_PROFILE_HINT)
}

/// Appends the rows of one diameter at fill height `h` to `t`, each after `lead` (`""`, or
/// `"{mu},"` in `fw_profile_mu.csv`).
fn profile_rows(
    t: &mut String,
    lead: &str,
    diameter: f64,
    runs: &[&PathBuf],
    h: f64,
    mu: f64,
) -> Result<()> {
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
        let row = FwProfileRow {
            diameter,
            fill_height: h,
            depth_lo: b,
            depth_hi: b + 1,
            seeds: seeds.len(),
            contacts: seeds.iter().map(|c| c.0).sum::<usize>(),
            fw_mean: fm,
            fw_se: se(fs),
            mobilisation_mean: mm,
            mobilisation_se: se(ms),
        };
        t.push_str(lead);
        t.push_str(&crate::io::typed::csv_line(&row)?);
        t.push('\n');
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
            profile_rows(&mut t, "", d, &of_d, h, mu)?;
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
            profile_rows(&mut t, &format!("{mu},"), diameter, &of_mu, h, mu)?;
        }
    }
    Ok(t)
}

/// The share of a wall contact's last-step slip due to rotation,
/// |slip_r| / (|slip_t| + |slip_r|) (both tangential), or None when the contact did not slip.
pub fn rotation_share(r: &WallRow) -> Option<f64> {
    let tot = r.slip_t + r.slip_r;
    (tot > 0.0).then(|| r.slip_r / tot)
}

/// Whether rotation dominates a contact's slip: share > 0.5 (None: no slip).
pub fn rotation_dominated(r: &WallRow) -> Option<bool> {
    rotation_share(r).map(|s| s > 0.5)
}

/// A wall contact present in a snapshot and in the next one (the same grain on the wall).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallChange {
    /// Rotation share of the later snapshot's last-step slip (None: no slip).
    pub share: Option<f64>,
    /// Whether the vertical wall friction f_t,z changed sign between the two snapshots.
    pub reversed: bool,
}

/// The wall contacts of `b` that were already on the wall in `a` (by grain id), with the
/// rotation share of their slip in `b` (the slip that ends the addition between the two) and
/// whether their vertical friction changed sign.
pub fn wall_changes(a: &WallSnapshot, b: &WallSnapshot) -> Vec<WallChange> {
    let before: HashMap<usize, &WallRow> = a.rows.iter().map(|r| (r.id, r)).collect();
    b.rows
        .iter()
        .filter_map(|r| {
            before.get(&r.id).map(|p| WallChange {
                share: rotation_share(r),
                reversed: p.ft_z * r.ft_z < 0.0,
            })
        })
        .collect()
}

/// Rotation against translation at the wall over one addition (a snapshot and the next).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Reversals {
    /// Sum of the rotation shares over the later snapshot's slipping contacts.
    pub share_sum: f64,
    /// Slipping contacts of the later snapshot (the shares' count).
    pub slipping: usize,
    /// Contacts present in both snapshots.
    pub matched: usize,
    /// Of those, with reversed vertical friction.
    pub reversed: usize,
    /// Matched contacts whose slip is rotation-dominated (share > 0.5).
    pub rot: usize,
    /// Of those, reversed.
    pub reversed_rot: usize,
    /// Matched contacts whose slip is translation-dominated (0 < slip, share ≤ 0.5).
    pub trans: usize,
    /// Of those, reversed.
    pub reversed_trans: usize,
}

impl Reversals {
    /// Adds another addition's counts (pooling over fill heights).
    pub fn add(&mut self, o: &Reversals) {
        self.share_sum += o.share_sum;
        self.slipping += o.slipping;
        self.matched += o.matched;
        self.reversed += o.reversed;
        self.rot += o.rot;
        self.reversed_rot += o.reversed_rot;
        self.trans += o.trans;
        self.reversed_trans += o.reversed_trans;
    }

    /// Mean rotation share (NaN when nothing slipped).
    pub fn share_mean(&self) -> f64 {
        ratio(self.share_sum, self.slipping)
    }

    /// Fraction of matched slipping contacts that are rotation-dominated.
    pub fn rotation_dominated_fraction(&self) -> f64 {
        ratio(self.rot as f64, self.rot + self.trans)
    }

    /// Fraction of matched contacts whose friction reversed.
    pub fn reversed_fraction(&self) -> f64 {
        ratio(self.reversed as f64, self.matched)
    }

    /// Reversed fraction among rotation-dominated contacts.
    pub fn reversed_rot_fraction(&self) -> f64 {
        ratio(self.reversed_rot as f64, self.rot)
    }

    /// Reversed fraction among translation-dominated contacts.
    pub fn reversed_trans_fraction(&self) -> f64 {
        ratio(self.reversed_trans as f64, self.trans)
    }
}

fn ratio(a: f64, n: usize) -> f64 {
    if n == 0 {
        f64::NAN
    } else {
        a / n as f64
    }
}

/// Rotation against translation at the wall between a snapshot and the next addition: the
/// rotation shares of the later snapshot's slipping contacts, and for the contacts present in
/// both, how many reversed their vertical friction, split by whether rotation dominates their
/// slip. Contacts that did not slip count in `matched`/`reversed` only.
pub fn reversals(a: &WallSnapshot, b: &WallSnapshot) -> Reversals {
    let mut out = Reversals::default();
    for s in b.rows.iter().filter_map(rotation_share) {
        out.share_sum += s;
        out.slipping += 1;
    }
    for c in wall_changes(a, b) {
        out.matched += 1;
        out.reversed += c.reversed as usize;
        match c.share {
            Some(s) if s > 0.5 => {
                out.rot += 1;
                out.reversed_rot += c.reversed as usize;
            }
            Some(_) => {
                out.trans += 1;
                out.reversed_trans += c.reversed as usize;
            }
            None => {}
        }
    }
    out
}

/// Bins of the rotation share for [`rotation_bins`]: [0, 0.2), …, [0.8, 1].
pub const SHARE_BINS: usize = 5;

/// Per rotation-share bin: (matched slipping contacts, of those reversed).
pub type ShareBins = [(usize, usize); SHARE_BINS];

/// Per share bin: (matched contacts, reversed) of one addition.
pub fn reversals_by_share(a: &WallSnapshot, b: &WallSnapshot) -> ShareBins {
    let mut out = [(0, 0); SHARE_BINS];
    for c in wall_changes(a, b) {
        if let Some(s) = c.share {
            let k = ((s * SHARE_BINS as f64) as usize).min(SHARE_BINS - 1);
            out[k].0 += 1;
            out[k].1 += c.reversed as usize;
        }
    }
    out
}

/// Wall contacts per unit height n_c [1/σ] of each run at fill height `h` (contacts with
/// centres between 1σ above the floor and 2σ below the pile top, over that span), then mean
/// and standard error over seeds per D: CSV rows [`crate::fit::nc::NcRow`]
/// (`diameter_sigma,n_c_per_sigma,n_c_se,seeds,phi,phi_se`, the input of `janssen ensemble nc`).
pub fn nc_points(dir: &Path, h: f64) -> Result<String> {
    let runs = ensemble_runs(dir)?;
    let full = crate::fit::nc::NcRow {
        seeds: Some(0),
        phi: Some(0.0),
        phi_se: Some(0.0),
        ..Default::default()
    };
    let mut t = format!(
        "# simulated (3D DEM ensembles): side-wall contacts per unit height n_c (centres in [1, top - 2] sigma of the snapshot at the largest fill height) and the packing fraction phi (final.csv, centres in the same range, grain volume / column volume), mean and s.e. over seeds; columns with one seed are left out (no s.e.)\n{}\n",
        typed::csv_header(&full)?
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
        let row = crate::fit::nc::NcRow {
            diameter: d,
            n_c: m,
            se: s,
            seeds: Some(per.len()),
            phi: Some(pm),
            phi_se: Some(ps),
        };
        t.push_str(&typed::csv_line(&row)?);
        t.push('\n');
    }
    Ok(t)
}

/// Packing fraction of the grains of a 3D `final.csv` with centres in [lo, hi) in a cylinder of
/// diameter `d` (None without the file).
pub fn packing_fraction(path: &Path, d: f64, lo: f64, hi: f64) -> Result<Option<f64>> {
    if !path.exists() {
        return Ok(None);
    }
    /// The columns of a 3D `final.csv` the packing fraction needs (the file has more).
    #[derive(serde::Deserialize)]
    struct GrainZd {
        z: f64,
        diameter: f64,
    }
    let grains: Vec<GrainZd> = typed::read_csv(
        path,
        "final.csv is a 3D run's last state (id,x,y,z,...,diameter,mass)",
    )?;
    let vol: f64 = grains
        .iter()
        .filter(|g| g.z >= lo && g.z < hi)
        .map(|g| std::f64::consts::PI / 6.0 * g.diameter.powi(3))
        .sum();
    Ok(Some(vol / (std::f64::consts::PI * d * d / 4.0 * (hi - lo))))
}

/// The rotation study over an ensemble: per D and fill height, mean over seeds of the
/// rotational share of wall slip and of the reversal fractions (rotation-dominated,
/// translation-dominated), with standard errors. CSV.
/// (`rotation.csv`; all reversed, and the share of rotation-dominated contacts too).
pub fn rotation_table(dir: &Path, heights: &[f64]) -> Result<String> {
    rotation_rows(&seed_additions(dir, heights)?)
}

/// [`rotation_table`] of already read additions.
pub fn rotation_rows(runs: &[SeedAdditions]) -> Result<String> {
    let mut t = format!(
        "{ROTATION_NOTE}{}\n",
        keyed_header(&RotationKey::default())?
    );
    for d in diameters(runs) {
        let mut hs: Vec<f64> = runs
            .iter()
            .filter(|r| r.diameter == d)
            .flat_map(|r| r.per_height.iter().map(|x| x.0))
            .collect();
        hs.sort_by(f64::total_cmp);
        hs.dedup();
        for h in hs {
            let per: Vec<Reversals> = runs
                .iter()
                .filter(|r| r.diameter == d)
                .filter_map(|r| r.per_height.iter().find(|x| x.0 == h).map(|x| x.1))
                .collect();
            let key = RotationKey {
                diameter: d,
                fill_height: h,
                seeds: per.len(),
                matched_contacts: per.iter().map(|r| r.matched).sum::<usize>(),
            };
            t.push_str(&keyed_line(&key, &RotationStats::of(&per))?);
        }
    }
    Ok(t)
}

/// Mean and standard error over seeds of the finite values of `v` (s.e. NaN for fewer than
/// two), and how many there were.
pub fn mean_se(v: &[f64]) -> (f64, f64, usize) {
    let f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    let (m, se) = crate::stats::mean_se_or_nan(&f);
    (m, se, f.len())
}

/// One run's additions at the wall: per fill height with both snapshots, the counts and the
/// share-binned counts.
#[derive(Debug, Clone)]
pub struct SeedAdditions {
    /// Diameter \[σ\].
    pub diameter: f64,
    /// Seed.
    pub seed: u64,
    /// (fill height, counts, per share bin (matched, reversed)).
    pub per_height: Vec<(f64, Reversals, ShareBins)>,
}

impl SeedAdditions {
    /// The counts pooled over the fill heights.
    pub fn pooled(&self) -> Reversals {
        let mut r = Reversals::default();
        for (_, c, _) in &self.per_height {
            r.add(c);
        }
        r
    }
}

/// Every run's additions at the given fill heights (runs without any snapshot pair left out).
pub fn seed_additions(dir: &Path, heights: &[f64]) -> Result<Vec<SeedAdditions>> {
    let mut out = vec![];
    for (d, seed, p) in ensemble_runs(dir)? {
        let mut per_height = vec![];
        for &h in heights {
            let (fa, fb) = (
                p.join(format!("wall_contacts_h{h}.csv")),
                p.join(format!("wall_contacts_h{h}_next.csv")),
            );
            if !(fa.exists() && fb.exists()) {
                continue;
            }
            let (a, b) = (read_wall_snapshot(&fa)?, read_wall_snapshot(&fb)?);
            per_height.push((h, reversals(&a, &b), reversals_by_share(&a, &b)));
        }
        if !per_height.is_empty() {
            out.push(SeedAdditions {
                diameter: d,
                seed,
                per_height,
            });
        }
    }
    Ok(out)
}

const ROTATION_NOTE: &str = "# simulated (3D DEM ensembles): side-wall contacts between the snapshot at fill height h (wall_contacts_h{h}.csv) and the next addition (_next.csv); share = |slip_r|/(|slip_t|+|slip_r|) of the tangential contact-point slip in the last step of that addition (the engine keeps no slip integrated over an addition); rotation-dominated = share > 0.5; reversed = vertical wall friction f_t,z changed sign (contacts on the wall in both snapshots); per seed a fraction over its contacts, then mean and standard error over the seeds where it is defined (se empty for one seed)\n";

/// The statistics columns of `rotation.csv` and `rotation_by_diameter.csv`, after each row's
/// key ([`RotationKey`], [`RotationByDiameterKey`]): per seed a fraction over its contacts,
/// then mean and standard error over the seeds where it is defined (an empty cell where it
/// is not, or for one seed). A row is its key then these, read back by column name into both.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RotationStats {
    /// Mean rotation share |s_r|/(|s_t| + |s_r|) of the wall slip.
    #[serde(serialize_with = "fmt::fin_f4", deserialize_with = "typed::present")]
    pub rotation_share_mean: Option<f64>,
    /// Its standard error.
    #[serde(serialize_with = "fmt::fin_f4", deserialize_with = "typed::present")]
    pub rotation_share_se: Option<f64>,
    /// Share of rotation-dominated contacts.
    #[serde(serialize_with = "fmt::fin_f4", deserialize_with = "typed::present")]
    pub rotation_dominated_fraction: Option<f64>,
    /// Its standard error.
    #[serde(serialize_with = "fmt::fin_f4", deserialize_with = "typed::present")]
    pub rotation_dominated_fraction_se: Option<f64>,
    /// Share of contacts whose f_t,z reversed.
    #[serde(serialize_with = "fmt::fin_f4", deserialize_with = "typed::present")]
    pub reversed_fraction: Option<f64>,
    /// Its standard error.
    #[serde(serialize_with = "fmt::fin_f4", deserialize_with = "typed::present")]
    pub reversed_fraction_se: Option<f64>,
    /// Reversed share of the rotation-dominated contacts.
    #[serde(serialize_with = "fmt::fin_f4", deserialize_with = "typed::present")]
    pub reversed_when_rotation_dominated: Option<f64>,
    /// Its standard error.
    #[serde(serialize_with = "fmt::fin_f4", deserialize_with = "typed::present")]
    pub reversed_when_rotation_dominated_se: Option<f64>,
    /// Reversed share of the translation-dominated contacts.
    #[serde(serialize_with = "fmt::fin_f4", deserialize_with = "typed::present")]
    pub reversed_when_translation_dominated: Option<f64>,
    /// Its standard error.
    #[serde(serialize_with = "fmt::fin_f4", deserialize_with = "typed::present")]
    pub reversed_when_translation_dominated_se: Option<f64>,
}

impl RotationStats {
    /// The statistics over the seeds' counts `per`.
    pub fn of(per: &[Reversals]) -> RotationStats {
        let stat = |f: fn(&Reversals) -> f64| {
            let v: Vec<f64> = per.iter().map(f).collect();
            let (m, se, _) = mean_se(&v);
            (Some(m), Some(se))
        };
        let (rotation_share_mean, rotation_share_se) = stat(Reversals::share_mean);
        let (rotation_dominated_fraction, rotation_dominated_fraction_se) =
            stat(Reversals::rotation_dominated_fraction);
        let (reversed_fraction, reversed_fraction_se) = stat(Reversals::reversed_fraction);
        let (reversed_when_rotation_dominated, reversed_when_rotation_dominated_se) =
            stat(Reversals::reversed_rot_fraction);
        let (reversed_when_translation_dominated, reversed_when_translation_dominated_se) =
            stat(Reversals::reversed_trans_fraction);
        RotationStats {
            rotation_share_mean,
            rotation_share_se,
            rotation_dominated_fraction,
            rotation_dominated_fraction_se,
            reversed_fraction,
            reversed_fraction_se,
            reversed_when_rotation_dominated,
            reversed_when_rotation_dominated_se,
            reversed_when_translation_dominated,
            reversed_when_translation_dominated_se,
        }
    }
}

/// The key of a `rotation.csv` row (one D and fill height), before its [`RotationStats`].
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RotationKey {
    /// Column diameter \[σ\].
    #[serde(rename = "diameter_sigma", serialize_with = "fmt::shortest")]
    pub diameter: f64,
    /// Fill height of the snapshot \[σ\].
    #[serde(rename = "fill_height_sigma", serialize_with = "fmt::shortest")]
    pub fill_height: f64,
    /// Seeds with both snapshots.
    pub seeds: usize,
    /// Wall contacts on the wall in both snapshots, over the seeds.
    pub matched_contacts: usize,
}

/// The key of a `rotation_by_diameter.csv` row (one D, its fill heights pooled), before its
/// [`RotationStats`].
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RotationByDiameterKey {
    /// Column diameter \[σ\].
    #[serde(rename = "diameter_sigma", serialize_with = "fmt::shortest")]
    pub diameter: f64,
    /// The fill heights pooled \[σ\], space-separated.
    #[serde(rename = "fill_heights_sigma")]
    pub fill_heights: String,
    /// Seeds.
    pub seeds: usize,
    /// Matched wall contacts over the seeds.
    pub matched_contacts: usize,
}

/// One row of `rotation_bins.csv`: the reversed fraction in one rotation-share bin of one D.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RotationBinRow {
    /// Column diameter \[σ\].
    #[serde(rename = "diameter_sigma", serialize_with = "fmt::shortest")]
    pub diameter: f64,
    /// Lower edge of the share bin.
    #[serde(serialize_with = "fmt::f1")]
    pub share_lo: f64,
    /// Upper edge.
    #[serde(serialize_with = "fmt::f1")]
    pub share_hi: f64,
    /// Seeds with contacts in the bin.
    pub seeds: usize,
    /// Contacts in the bin over the seeds.
    pub contacts: usize,
    /// Mean reversed fraction over seeds.
    #[serde(serialize_with = "fmt::fin_f4", deserialize_with = "typed::present")]
    pub reversed_mean: Option<f64>,
    /// Its standard error (empty for one seed).
    #[serde(serialize_with = "fmt::fin_f4", deserialize_with = "typed::present")]
    pub reversed_se: Option<f64>,
}

/// What to do about a damaged rotation table.
pub const ROTATION_HINT: &str = "regenerate it with `janssen ensemble mechanism`";

/// The header of a table whose rows are `key` then [`RotationStats`].
fn keyed_header<K: serde::Serialize>(key: &K) -> Result<String> {
    Ok(format!(
        "{},{}",
        typed::csv_header(key)?,
        typed::csv_header(&RotationStats::default())?
    ))
}

/// One row: `key` then `stats`.
fn keyed_line<K: serde::Serialize>(key: &K, stats: &RotationStats) -> Result<String> {
    Ok(format!(
        "{},{}\n",
        typed::csv_line(key)?,
        typed::csv_line(stats)?
    ))
}

/// Reads a table whose rows are a key `K` then [`RotationStats`] (`rotation.csv` with
/// [`RotationKey`], `rotation_by_diameter.csv` with [`RotationByDiameterKey`]).
pub fn read_keyed<K: serde::de::DeserializeOwned>(path: &Path) -> Result<Vec<(K, RotationStats)>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let origin = path.display().to_string();
    let keys: Vec<K> = typed::parse_csv(&text, &origin, ROTATION_HINT)?;
    let stats: Vec<RotationStats> = typed::parse_csv(&text, &origin, ROTATION_HINT)?;
    Ok(keys.into_iter().zip(stats).collect())
}

/// Reads `rotation_bins.csv` through [`RotationBinRow`].
pub fn read_rotation_bins(path: &Path) -> Result<Vec<RotationBinRow>> {
    typed::read_csv(path, ROTATION_HINT)
}

fn diameters(runs: &[SeedAdditions]) -> Vec<f64> {
    let mut ds: Vec<f64> = runs.iter().map(|r| r.diameter).collect();
    ds.dedup();
    ds
}

/// The rotation study per D, each seed's additions pooled over the fill heights
/// (`rotation_by_diameter.csv`).
pub fn rotation_by_diameter(dir: &Path, heights: &[f64]) -> Result<String> {
    rotation_by_diameter_rows(&seed_additions(dir, heights)?)
}

/// [`rotation_by_diameter`] of already read additions.
pub fn rotation_by_diameter_rows(runs: &[SeedAdditions]) -> Result<String> {
    let mut t = format!("{ROTATION_NOTE}# each seed pools its additions over the fill heights listed (counts summed) before the mean over seeds\n{}\n", keyed_header(&RotationByDiameterKey::default())?);
    for d in diameters(runs) {
        let sel: Vec<&SeedAdditions> = runs.iter().filter(|r| r.diameter == d).collect();
        let mut hs: Vec<f64> = sel
            .iter()
            .flat_map(|r| r.per_height.iter().map(|x| x.0))
            .collect();
        hs.sort_by(f64::total_cmp);
        hs.dedup();
        let per: Vec<Reversals> = sel.iter().map(|r| r.pooled()).collect();
        let key = RotationByDiameterKey {
            diameter: d,
            fill_heights: hs
                .iter()
                .map(|h| h.to_string())
                .collect::<Vec<_>>()
                .join(" "),
            seeds: per.len(),
            matched_contacts: per.iter().map(|r| r.matched).sum::<usize>(),
        };
        t.push_str(&keyed_line(&key, &RotationStats::of(&per))?);
    }
    Ok(t)
}

/// Reversed fraction against the rotation share of the slip, per D, in [`SHARE_BINS`] bins
/// (`rotation_bins.csv`): per seed pooled over the fill heights, then mean and standard error
/// over the seeds with contacts in the bin.
pub fn rotation_bins(dir: &Path, heights: &[f64]) -> Result<String> {
    rotation_bins_rows(&seed_additions(dir, heights)?)
}

/// [`rotation_bins`] of already read additions.
pub fn rotation_bins_rows(runs: &[SeedAdditions]) -> Result<String> {
    let mut t = format!(
        "{ROTATION_NOTE}# per share bin; each seed pools its additions over the fill heights\n{}\n",
        typed::csv_header(&RotationBinRow::default())?
    );
    for d in diameters(runs) {
        let sel: Vec<&SeedAdditions> = runs.iter().filter(|r| r.diameter == d).collect();
        for k in 0..SHARE_BINS {
            let counts: Vec<(usize, usize)> = sel
                .iter()
                .map(|r| {
                    r.per_height
                        .iter()
                        .fold((0, 0), |a, x| (a.0 + x.2[k].0, a.1 + x.2[k].1))
                })
                .collect();
            let fr: Vec<f64> = counts.iter().map(|c| ratio(c.1 as f64, c.0)).collect();
            let (m, se, n) = mean_se(&fr);
            if n == 0 {
                continue;
            }
            let w = 1.0 / SHARE_BINS as f64;
            let row = RotationBinRow {
                diameter: d,
                share_lo: k as f64 * w,
                share_hi: (k + 1) as f64 * w,
                seeds: n,
                contacts: counts.iter().map(|c| c.0).sum::<usize>(),
                reversed_mean: Some(m),
                reversed_se: Some(se),
            };
            t.push_str(&typed::csv_line(&row)?);
            t.push('\n');
        }
    }
    Ok(t)
}

/// A run folder of an ensemble.
#[derive(Debug, Clone, PartialEq)]
pub struct RunDir {
    /// Diameter \[σ\].
    pub diameter: f64,
    /// Seed.
    pub seed: u64,
    /// The folder.
    pub path: PathBuf,
    /// Still running (`.tmp-seed{S}`, the sweep's working folder): its snapshots so far are
    /// final (a snapshot on disk is never rewritten), later ones are missing.
    pub unfinished: bool,
}

/// The finished runs `dir/D{D}/seed{S}` (with a run.json), and with `unfinished` also the
/// working folders `dir/D{D}/.tmp-seed{S}` of runs not finished yet; sorted by D then seed.
pub fn ensemble_runs_with(dir: &Path, unfinished: bool) -> Result<Vec<RunDir>> {
    let mut out: Vec<RunDir> = vec![];
    let rd = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    for e in rd.flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        let Some(d) = name.strip_prefix('D').and_then(|v| v.parse::<f64>().ok()) else {
            continue;
        };
        for s in std::fs::read_dir(e.path())
            .map_err(|er| Error::io(e.path(), er))?
            .flatten()
        {
            let sn = s.file_name().to_string_lossy().to_string();
            let (tmp, rest) = match sn.strip_prefix(".tmp-") {
                Some(r) => (true, r),
                None => (false, sn.as_str()),
            };
            let Some(seed) = rest
                .strip_prefix("seed")
                .and_then(|v| v.parse::<u64>().ok())
            else {
                continue;
            };
            if (tmp && unfinished) || (!tmp && s.path().join("run.json").exists()) {
                out.push(RunDir {
                    diameter: d,
                    seed,
                    path: s.path(),
                    unfinished: tmp,
                });
            }
        }
    }
    out.sort_by(|a, b| {
        a.diameter
            .total_cmp(&b.diameter)
            .then(a.seed.cmp(&b.seed))
            .then(a.unfinished.cmp(&b.unfinished))
    });
    // A finished run wins over a stale working folder of the same seed.
    out.dedup_by(|b, a| a.diameter == b.diameter && a.seed == b.seed);
    Ok(out)
}

/// A run of the column: seed and folder (finished, or still going with `unfinished`).
#[derive(Debug, Clone, PartialEq)]
pub struct SeedRun {
    /// Seed.
    pub seed: u64,
    /// Folder.
    pub path: PathBuf,
    /// Still going (`.tmp-seed{S}`): the snapshots so far are final, later ones missing.
    pub unfinished: bool,
}

/// The runs `dir/seed{S}/` with a run.json, and with `unfinished` also `dir/.tmp-seed{S}/`
/// (a finished run wins over a working folder of the same seed); sorted by seed.
pub fn seed_runs(dir: &Path, unfinished: bool) -> Result<Vec<SeedRun>> {
    let mut v: BTreeMap<u64, SeedRun> = BTreeMap::new();
    for e in std::fs::read_dir(dir)
        .map_err(|e| Error::io(dir, e))?
        .flatten()
    {
        let name = e.file_name().to_string_lossy().to_string();
        let (tmp, rest) = match name.strip_prefix(".tmp-") {
            Some(r) => (true, r.to_string()),
            None => (false, name.clone()),
        };
        let Some(seed) = rest
            .strip_prefix("seed")
            .and_then(|s| s.parse::<u64>().ok())
        else {
            continue;
        };
        let keep = if tmp {
            unfinished
        } else {
            e.path().join("run.json").exists()
        };
        if keep && !(tmp && v.get(&seed).is_some_and(|r| !r.unfinished)) {
            v.insert(
                seed,
                SeedRun {
                    seed,
                    path: e.path(),
                    unfinished: tmp,
                },
            );
        }
    }
    Ok(v.into_values().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wall_snapshot_keeps_the_pile_top_and_names_a_missing_column() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("wall_contacts_h10.csv");
        let head = "id,x,y,z,radius,fn_x,fn_y,fn_z,ft_x,ft_y,ft_z,slip_t_x,slip_t_y,slip_t_z,slip_r_x,slip_r_y,slip_r_z";
        let row = "3,-1.0,1.0,0.5,0.5,3.0,4.0,0.0,0.0,0.0,-0.5,0,0,0,0,0,0\n";
        let comment =
            "# simulated (3D DEM): side-wall contacts (pile top 10.194605 sigma, 1 grains)\n";
        std::fs::write(&path, format!("{comment}{head}\n{row}")).unwrap();
        let s = read_wall_snapshot(&path).unwrap();
        assert_eq!(s.top, 10.194605);
        assert_eq!(
            (s.rows[0].id, s.rows[0].f_n, s.rows[0].ft_z),
            (3, 5.0, -0.5)
        );
        std::fs::write(
            &path,
            format!("{comment}{}\n{row}", head.replace("ft_z", "ftz")),
        )
        .unwrap();
        let e = read_wall_snapshot(&path).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("wall_contacts_h10.csv") && msg.contains("no column 'ft_z'"),
            "{msg}"
        );
        assert_eq!(e.exit_code(), 2);
        std::fs::write(&path, format!("# no top\n{head}\n{row}")).unwrap();
        assert!(read_wall_snapshot(&path)
            .unwrap_err()
            .to_string()
            .contains("pile top"));
    }

    #[test]
    fn fw_profile_rows_write_the_columns_and_the_shipped_table_reads() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/dem3d/mechanism");
        let rows = read_fw_profile(&dir.join("fw_profile.csv")).unwrap();
        assert!(!rows.is_empty());
        assert_eq!(crate::io::typed::csv_header(&rows[0]).unwrap(), FW_COLUMNS);
        // every shipped row writes back to its own bytes
        let text = std::fs::read_to_string(dir.join("fw_profile.csv")).unwrap();
        let data: Vec<&str> = text
            .lines()
            .filter(|l| !l.starts_with('#'))
            .skip(1)
            .collect();
        for (r, line) in rows.iter().zip(&data) {
            assert_eq!(crate::io::typed::csv_line(r).unwrap(), *line);
        }
        let e = crate::io::typed::parse_csv::<FwProfileRow>(
            &text.replace("fw_se", "fw_sem"),
            "fw_profile.csv",
            FW_PROFILE_HINT,
        )
        .unwrap_err();
        assert!(e.to_string().contains("no column 'fw_se'"), "{e}");
    }
}

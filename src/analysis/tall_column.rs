//! Tall columns (paper Figs. 2d, 3a, 3c, 3d and S1 in 3D), from the runs of one column in
//! `seed{S}/` folders (`data/dem3d/tall-D8`: D = 8σ filled to 25σ, wall snapshots every 1σ of
//! fill, grain–grain contacts at 10σ and 25σ, the wall contacts of every 25th grain after every
//! relaxation).
//!
//! - [`depth_profile`]: per 1σ depth bin at fill height H, ⟨F_w⟩ = mean vertical wall friction
//!   per contact and the signed ratio f_t,z/(μ|f_n|), per seed then mean and s.e. over seeds
//!   (Figs. 3a, 3d); [`zones`]: the profile's three zones around its measured compressive band;
//! - [`fit_xi`]: the decay length ξ of the ratio below the band, r(z) = r∞(1 − e^{−(z − z0)/ξ})
//!   for z ≥ z0 = the band's lower end (the model's h*), per seed, then mean and s.e. (Fig. 3d);
//! - [`network_below`]: the strongest 5 % of the grain–grain forces whose contact point lies
//!   below `z_max`, and the share of them that touch the wall and point up (or down) from it,
//!   against the same share among all contacts below `z_max` (Fig. 2d: deep in a tall column the
//!   strong chains lean on the wall);
//! - [`burial`]: the wall force on individual grains as they are buried (Fig. 3c): how often it
//!   changes sign after burial, and at which depth it turns supportive;
//! - [`unrolled_wall`]: the wall unrolled at one fill height, one arrow per wall contact (Fig. S1),
//!   and the compressive fraction by height.
//!
//! Signs: f_t,z > 0 is up on the grain (supportive), as in the continuum model's ⟨F_w⟩.

use crate::analysis::fc_diameter::{fixed6, measured_band, Band};
use crate::analysis::mechanism::{mean_se, read_wall_snapshot, WallSnapshot};
pub use crate::analysis::mechanism::{seed_runs, SeedRun};
use crate::analysis::network3d::{read_pair_contacts, strongest, PairContact, TOP_FRACTION};
use crate::dem::run_files::wall_stream::TrackRow;
use crate::dem::wall_stream::FwBin;
use crate::error::{Error, Result};
use crate::io::atomic::write_atomic;
use crate::io::typed::read_csv;
use std::collections::{BTreeMap, HashSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One 1σ depth bin of [`depth_profile`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepthBin {
    /// Depth below the pile top, lower end \[σ\].
    pub depth_lo: f64,
    /// Seeds with a contact in the bin.
    pub seeds: usize,
    /// Contacts over the seeds.
    pub contacts: usize,
    /// ⟨F_w⟩ \[Mg\], mean over seeds of the per-seed contact mean.
    pub fw: f64,
    /// Its s.e. over seeds.
    pub fw_se: f64,
    /// f_t,z/(μ|f_n|), mean over seeds of the per-seed contact mean.
    pub ratio: f64,
    /// Its s.e.
    pub ratio_se: f64,
}

/// Per seed, per 1σ depth bin: (contacts, mean f_t,z, mean f_t,z/(μ|f_n|)).
pub fn seed_bins(s: &WallSnapshot, mu: f64) -> Vec<(usize, f64, f64)> {
    let n = s.top.ceil().max(0.0) as usize + 1;
    let mut acc = vec![(0usize, 0.0, 0.0); n];
    for r in &s.rows {
        let d = s.top - r.z;
        if d < 0.0 || r.f_n <= 0.0 {
            continue;
        }
        let b = (d.floor() as usize).min(n - 1);
        acc[b].0 += 1;
        acc[b].1 += r.ft_z;
        acc[b].2 += r.ft_z / (mu * r.f_n);
    }
    acc.into_iter()
        .map(|(c, f, q)| {
            if c == 0 {
                (0, f64::NAN, f64::NAN)
            } else {
                (c, f / c as f64, q / c as f64)
            }
        })
        .collect()
}

/// The snapshots `wall_contacts_h{H}.csv` of `runs` that exist, with their seeds.
pub fn snapshots(runs: &[SeedRun], h: f64) -> Result<Vec<(u64, WallSnapshot)>> {
    let mut v = vec![];
    for r in runs {
        let p = r.path.join(format!("wall_contacts_h{h}.csv"));
        if p.exists() {
            v.push((r.seed, read_wall_snapshot(&p)?));
        }
    }
    Ok(v)
}

/// ⟨F_w⟩ and f_t,z/(μ|f_n|) by depth over the seeds' snapshots (module docs).
pub fn depth_profile(snaps: &[(u64, WallSnapshot)], mu: f64) -> Vec<DepthBin> {
    let per: Vec<Vec<(usize, f64, f64)>> = snaps.iter().map(|(_, s)| seed_bins(s, mu)).collect();
    let n = per.iter().map(|p| p.len()).max().unwrap_or(0);
    (0..n)
        .filter_map(|b| {
            let here: Vec<&(usize, f64, f64)> = per
                .iter()
                .filter_map(|p| p.get(b))
                .filter(|c| c.0 > 0)
                .collect();
            if here.is_empty() {
                return None;
            }
            let (fw, fw_se, seeds) = mean_se(&here.iter().map(|c| c.1).collect::<Vec<_>>());
            let (ratio, ratio_se, _) = mean_se(&here.iter().map(|c| c.2).collect::<Vec<_>>());
            Some(DepthBin {
                depth_lo: b as f64,
                seeds,
                contacts: here.iter().map(|c| c.0).sum(),
                fw,
                fw_se,
                ratio,
                ratio_se,
            })
        })
        .collect()
}

/// A zone of the profile: depth range and the mean ⟨F_w⟩ of its contacts, per seed then mean
/// and s.e. over seeds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Zone {
    /// Upper end (shallow) \[σ\].
    pub lo: f64,
    /// Lower end \[σ\].
    pub hi: f64,
    /// ⟨F_w⟩ \[Mg\].
    pub fw: f64,
    /// Its s.e. over seeds.
    pub fw_se: f64,
}

/// The three zones of the paper's profile, located by the measured compressive band of the
/// pooled profile: above it (≈ 0 in the model), the band (F_c < 0), below it (supportive,
/// Janssen). None when the profile has no negative bin.
pub fn zones(snaps: &[(u64, WallSnapshot)], mu: f64) -> Option<(Band, [Zone; 3])> {
    let per: Vec<Vec<(usize, f64, f64)>> = snaps.iter().map(|(_, s)| seed_bins(s, mu)).collect();
    let as_bins: Vec<Vec<FwBin>> = per
        .iter()
        .map(|p| {
            p.iter()
                .enumerate()
                .filter(|(_, c)| c.0 > 0)
                .map(|(b, c)| FwBin {
                    depth_lo: b as f64,
                    depth_hi: b as f64 + 1.0,
                    contacts: c.0 as u64,
                    records: 1,
                    fw_mean: c.1,
                    fw_sd: f64::NAN,
                    fn_mean: f64::NAN,
                })
                .collect()
        })
        .collect();
    let band = measured_band(&as_bins)?;
    let deepest = per.iter().map(|p| p.len()).max().unwrap_or(0) as f64;
    let zone = |lo: f64, hi: f64| {
        let v: Vec<f64> = per
            .iter()
            .filter_map(|p| {
                let (mut f, mut c) = (0.0, 0usize);
                for (b, x) in p.iter().enumerate() {
                    if x.0 > 0 && b as f64 >= lo && (b as f64) < hi {
                        f += x.1 * x.0 as f64;
                        c += x.0;
                    }
                }
                (c > 0).then(|| f / c as f64)
            })
            .collect();
        let (fw, fw_se, _) = mean_se(&v);
        Zone { lo, hi, fw, fw_se }
    };
    Some((
        band,
        [
            zone(0.0, band.lo),
            zone(band.lo, band.hi),
            zone(band.hi, deepest),
        ],
    ))
}

/// The fit of r(z) = r∞ (1 − e^{−(z − z0)/ξ}), z ≥ z0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct XiFit {
    /// Start of the rise \[σ\] (held).
    pub z0: f64,
    /// Plateau r∞.
    pub r_inf: f64,
    /// Decay length ξ \[σ\].
    pub xi: f64,
    /// Weighted residual sum of squares.
    pub rss: f64,
}

/// Weighted least squares of r(z) = r∞(1 − e^{−(z − z0)/ξ}) to `points` (z, r, weight) with
/// z ≥ z0, z0 held: r∞ is linear (closed form for each ξ), ξ by golden-section search of the
/// residual on ln ξ in [0.2σ, 200σ] after a coarse scan. None with fewer than three points or
/// when the best ξ sits at an end of the range (not determined).
pub fn fit_xi(points: &[(f64, f64, f64)], z0: f64) -> Option<XiFit> {
    let pts: Vec<(f64, f64, f64)> = points
        .iter()
        .copied()
        .filter(|p| p.0 >= z0 && p.1.is_finite() && p.2 > 0.0)
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let at = |ln_xi: f64| {
        let xi = ln_xi.exp();
        let g: Vec<f64> = pts.iter().map(|p| 1.0 - (-(p.0 - z0) / xi).exp()).collect();
        let sgg: f64 = pts.iter().zip(&g).map(|(p, g)| p.2 * g * g).sum();
        let sgr: f64 = pts.iter().zip(&g).map(|(p, g)| p.2 * g * p.1).sum();
        let r_inf = if sgg > 0.0 { sgr / sgg } else { 0.0 };
        let rss: f64 = pts
            .iter()
            .zip(&g)
            .map(|(p, g)| p.2 * (p.1 - r_inf * g).powi(2))
            .sum();
        (rss, r_inf, xi)
    };
    let (lo, hi) = (0.2f64.ln(), 200f64.ln());
    let n = 200;
    let grid: Vec<f64> = (0..=n)
        .map(|i| lo + (hi - lo) * i as f64 / n as f64)
        .collect();
    let k = (0..=n).min_by(|&a, &b| at(grid[a]).0.total_cmp(&at(grid[b]).0))?;
    if k == 0 || k == n {
        return None;
    }
    let (mut a, mut b) = (grid[k - 1], grid[k + 1]);
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..100 {
        let c = b - phi * (b - a);
        let d = a + phi * (b - a);
        if at(c).0 < at(d).0 {
            b = d;
        } else {
            a = c;
        }
    }
    let (rss, r_inf, xi) = at(0.5 * (a + b));
    Some(XiFit { z0, r_inf, xi, rss })
}

/// ξ per seed from each seed's ratio profile (contacts as weights), z0 = `band.hi`.
pub fn xi_by_seed(snaps: &[(u64, WallSnapshot)], mu: f64, band: Band) -> Vec<(u64, XiFit)> {
    snaps
        .iter()
        .filter_map(|(seed, s)| {
            let pts: Vec<(f64, f64, f64)> = seed_bins(s, mu)
                .iter()
                .enumerate()
                .filter(|(_, c)| c.0 > 0)
                .map(|(b, c)| (b as f64 + 0.5, c.2, c.0 as f64))
                .collect();
            fit_xi(&pts, band.hi).map(|f| (*seed, f))
        })
        .collect()
}

/// The strongest forces below a height in one snapshot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NetworkBelow {
    /// Seed.
    pub seed: u64,
    /// Contacts whose contact point is below `z_max`.
    pub contacts: usize,
    /// The strongest [`TOP_FRACTION`] of them.
    pub top: usize,
    /// Strongest that touch the wall and point up from it (the other grain above).
    pub top_up: usize,
    /// All below `z_max` that touch the wall and point up.
    pub all_up: usize,
    /// Strongest that touch the wall and point down from it.
    pub top_down: usize,
    /// All that touch the wall and point down.
    pub all_down: usize,
}

fn wall_up(c: &PairContact, wall: &HashSet<usize>) -> bool {
    (wall.contains(&c.i) && c.pos_j[2] > c.pos_i[2])
        || (wall.contains(&c.j) && c.pos_i[2] > c.pos_j[2])
}

/// [`NetworkBelow`] of the snapshot at fill height `h` of one run, None when its files are
/// missing.
pub fn network_below(run: &SeedRun, h: f64, z_max: f64) -> Result<Option<NetworkBelow>> {
    let cp = run.path.join(format!("contacts_h{h}.csv"));
    let wp = run.path.join(format!("wall_contacts_h{h}.csv"));
    if !(cp.exists() && wp.exists()) {
        return Ok(None);
    }
    let all = read_pair_contacts(&cp)?;
    let wall: HashSet<usize> = read_wall_snapshot(&wp)?.rows.iter().map(|r| r.id).collect();
    let below: Vec<PairContact> = all
        .into_iter()
        .filter(|c| 0.5 * (c.pos_i[2] + c.pos_j[2]) < z_max)
        .collect();
    let top = strongest(&below, TOP_FRACTION);
    let count = |ix: &mut dyn Iterator<Item = &PairContact>, up: bool| {
        ix.filter(|c| {
            if up {
                wall_up(c, &wall)
            } else {
                c.wall_down(&wall)
            }
        })
        .count()
    };
    Ok(Some(NetworkBelow {
        seed: run.seed,
        contacts: below.len(),
        top: top.len(),
        top_up: count(&mut top.iter().map(|&k| &below[k]), true),
        all_up: count(&mut below.iter(), true),
        top_down: count(&mut top.iter().map(|&k| &below[k]), false),
        all_down: count(&mut below.iter(), false),
    }))
}

/// One tracked grain's wall force as it is buried: (fill height, depth, f_t,up) of its settled
/// records, in order; a grain with two wall contacts in one record has their sum.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Seed.
    pub seed: u64,
    /// Grain id.
    pub id: usize,
    /// (fill height \[σ\], depth \[σ\], f_t,up \[Mg\]).
    pub points: Vec<(f64, f64, f64)>,
}

/// The tracks of one run's `wall_track.csv` (read through its row struct,
/// [`crate::dem::run_files::wall_stream::TrackRow`]).
pub fn read_tracks(run: &SeedRun) -> Result<Vec<Track>> {
    let p = run.path.join("wall_track.csv");
    let rows: Vec<TrackRow> = read_csv(
        &p,
        "expected a wall_track.csv written by a 3D deposition with output.wall_track_every",
    )?;
    let mut by: BTreeMap<usize, Vec<(usize, f64, f64, f64)>> = BTreeMap::new();
    for r in rows.iter().filter(|r| r.settled == 1) {
        let v = by.entry(r.id).or_default();
        match v.last_mut() {
            Some(last) if last.0 == r.n => last.3 += r.ft_up,
            _ => v.push((r.n, r.height, r.depth, r.ft_up)),
        }
    }
    Ok(by
        .into_iter()
        .map(|(id, v)| Track {
            seed: run.seed,
            id,
            points: v.into_iter().map(|p| (p.1, p.2, p.3)).collect(),
        })
        .collect())
}

/// What the tracked grains' wall force does as they are buried. A track's force is first
/// averaged over its records in 1σ depth bins (one insertion's disturbance flips the sign of a
/// surface grain's friction back and forth; burial is what the bins follow); a sign change is a
/// change between consecutive occupied bins whose mean exceeds `floor` in size.
#[derive(Debug, Clone, PartialEq)]
pub struct Burial {
    /// Tracks with at least `min_bins` occupied depth bins.
    pub tracks: usize,
    /// Tracks whose binned force changes sign at least once.
    pub changed: usize,
    /// Sign changes per track, mean.
    pub changes_mean: f64,
    /// Tracks compressive (binned mean < −floor) in some depth bin.
    pub ever_compressive: usize,
    /// Per track that turns supportive after being compressive: the upper end of the depth bin
    /// of its last compressive → supportive change \[σ\] (sorted).
    pub turn_depths: Vec<f64>,
    /// Tracks compressive in their deepest bin (not yet turned, or turned back).
    pub compressive_at_end: usize,
}

/// A track's force by 1σ depth bin: (bin lower end, mean f_t,up, records), deepest last.
pub fn binned_track(t: &Track) -> Vec<(f64, f64, usize)> {
    let mut by: BTreeMap<i64, (f64, usize)> = BTreeMap::new();
    for p in &t.points {
        let e = by.entry(p.1.max(0.0).floor() as i64).or_default();
        e.0 += p.2;
        e.1 += 1;
    }
    by.into_iter()
        .map(|(b, (f, n))| (b as f64, f / n as f64, n))
        .collect()
}

/// The burial summary of `tracks` ([`Burial`]).
pub fn burial(tracks: &[Track], floor: f64, min_bins: usize) -> Burial {
    let mut b = Burial {
        tracks: 0,
        changed: 0,
        changes_mean: 0.0,
        ever_compressive: 0,
        turn_depths: vec![],
        compressive_at_end: 0,
    };
    let mut changes = 0usize;
    for t in tracks {
        let bins = binned_track(t);
        if bins.len() < min_bins {
            continue;
        }
        b.tracks += 1;
        let signed: Vec<(f64, f64)> = bins
            .iter()
            .filter(|x| x.1.abs() > floor)
            .map(|x| (x.0, x.1.signum()))
            .collect();
        let n = signed.windows(2).filter(|w| w[0].1 != w[1].1).count();
        changes += n;
        b.changed += usize::from(n > 0);
        if signed.iter().any(|x| x.1 < 0.0) {
            b.ever_compressive += 1;
            if let Some(w) = signed
                .windows(2)
                .rev()
                .find(|w| w[0].1 < 0.0 && w[1].1 > 0.0)
            {
                b.turn_depths.push(w[1].0);
            }
        }
        b.compressive_at_end += usize::from(signed.last().is_some_and(|x| x.1 < 0.0));
    }
    b.turn_depths.sort_by(f64::total_cmp);
    b.changes_mean = changes as f64 / b.tracks.max(1) as f64;
    b
}

/// One wall contact on the unrolled wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallArrow {
    /// Arc length along the wall, R·atan2(y, x) \[σ\] in (−πR, πR].
    pub s: f64,
    /// Height of the grain centre \[σ\].
    pub z: f64,
    /// f_t,z \[Mg\] (+ = up, supportive).
    pub ft_z: f64,
}

/// The compressive share of the wall contacts in one 1σ height bin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeightFraction {
    /// Lower end of the bin (grain-centre height) \[σ\].
    pub z_lo: f64,
    /// Contacts in the bin.
    pub contacts: usize,
    /// Share of them with f_t,z < 0.
    pub compressive: f64,
}

/// One snapshot's wall unrolled.
#[derive(Debug, Clone, PartialEq)]
pub struct UnrolledWall {
    /// Seed.
    pub seed: u64,
    /// One arrow per contact.
    pub arrows: Vec<WallArrow>,
    /// The compressive share by height.
    pub by_height: Vec<HeightFraction>,
}

/// The wall of one snapshot unrolled: one arrow per contact, R the radius of the grain centres'
/// circle (column radius − grain radius), and the compressive share by 1σ height bin.
pub fn unrolled_wall(path: &Path, radius: f64, seed: u64) -> Result<UnrolledWall> {
    /// The columns of a `wall_contacts_h*.csv` row the unrolled wall needs.
    #[derive(serde::Deserialize)]
    struct Row {
        x: f64,
        y: f64,
        z: f64,
        ft_z: f64,
    }
    let snap = read_wall_snapshot(path)?;
    let rows: Vec<Row> = read_csv(path, "expected a wall_contacts_h*.csv of a 3D deposition")?;
    let arrows: Vec<WallArrow> = rows
        .iter()
        .map(|r| WallArrow {
            s: radius * r.y.atan2(r.x),
            z: r.z,
            ft_z: r.ft_z,
        })
        .collect();
    let nb = snap.top.ceil().max(1.0) as usize;
    let mut by = vec![(0usize, 0usize); nb];
    for a in &arrows {
        let b = (a.z.max(0.0).floor() as usize).min(nb - 1);
        by[b].0 += 1;
        if a.ft_z < 0.0 {
            by[b].1 += 1;
        }
    }
    let by_height = by
        .iter()
        .enumerate()
        .filter(|(_, c)| c.0 > 0)
        .map(|(b, c)| HeightFraction {
            z_lo: b as f64,
            contacts: c.0,
            compressive: c.1 as f64 / c.0 as f64,
        })
        .collect();
    Ok(UnrolledWall {
        seed,
        arrows,
        by_height,
    })
}

/// `depth_profile` rows as CSV text.
pub fn profile_csv(h: f64, bins: &[DepthBin], mu: f64) -> String {
    let mut t = format!("# simulated (3D DEM): side-wall friction by depth at fill height {h} sigma; per seed the contact mean in each 1 sigma bin, then mean and s.e. over seeds; fw = vertical wall friction on the grain [Mg] (+ = up, supportive); ratio = f_t,z/(mu |f_n|), mu = {mu}\ndepth_lo,depth_hi,seeds,contacts,fw_mean,fw_se,ratio_mean,ratio_se\n");
    let c = fixed6;
    for b in bins {
        let _ = writeln!(
            t,
            "{},{},{},{},{},{},{},{}",
            b.depth_lo,
            b.depth_lo + 1.0,
            b.seeds,
            b.contacts,
            c(b.fw),
            c(b.fw_se),
            c(b.ratio),
            c(b.ratio_se)
        );
    }
    t
}

/// What `janssen ensemble tall` is asked.
#[derive(Debug, Clone, PartialEq)]
pub struct TallSpec {
    /// Folder with `seed{S}/` runs of one column.
    pub dir: PathBuf,
    /// Column diameter \[σ\].
    pub diameter: f64,
    /// Wall friction coefficient.
    pub mu: f64,
    /// Fill height of the depth profile and the network \[σ\] (paper: 25).
    pub height: f64,
    /// The network's contacts below this height \[σ\] (paper: 13).
    pub below: f64,
    /// Fill height of the unrolled wall \[σ\] (paper Fig. S1: ≈ 11).
    pub wall_height: f64,
    /// Also the runs still going.
    pub unfinished: bool,
}

/// The tall-column study ([`tall_job`]).
#[derive(Debug, Clone, PartialEq)]
pub struct TallStudy {
    /// The question.
    pub spec: TallSpec,
    /// Seeds with a snapshot at `height`.
    pub seeds: Vec<u64>,
    /// ⟨F_w⟩ and the ratio by depth at `height`.
    pub profile: Vec<DepthBin>,
    /// The measured band and the three zones.
    pub zones: Option<(Band, [Zone; 3])>,
    /// ξ per seed.
    pub xi: Vec<(u64, XiFit)>,
    /// ξ fitted to the seed-mean ratio (weights 1/s.e.²).
    pub xi_mean_profile: Option<XiFit>,
    /// The network below `below` per seed.
    pub network: Vec<NetworkBelow>,
    /// The tracked grains.
    pub tracks: Vec<Track>,
    /// Their burial summary.
    pub burial: Burial,
    /// The unrolled wall of the first seed at `wall_height`.
    pub wall: Option<UnrolledWall>,
    /// The compressive share by height over all seeds' walls at `wall_height`.
    pub wall_pooled: Vec<HeightFraction>,
}

/// Binned force below which a tracked grain's sign is not counted \[Mg\] (10⁻³ of a grain's
/// weight: a grain without a wall force).
pub const SIGN_FLOOR: f64 = 1e-3;

/// Fewest occupied 1σ depth bins for a track to count.
pub const MIN_BINS: usize = 3;

/// Runs the tall-column study and writes its tables into `out` (`tall_profile.csv`,
/// `tall_xi.csv`, `tall_network.csv`, `tall_burial.csv`, `tall_tracks.csv`, `tall_wall.csv`,
/// `tall_wall_fraction.csv`); returns the study and the files.
pub fn tall_job(spec: &TallSpec, out: &Path) -> Result<(TallStudy, Vec<PathBuf>)> {
    let runs = seed_runs(&spec.dir, spec.unfinished)?;
    if runs.is_empty() {
        return Err(Error::input(
            spec.dir.display().to_string(),
            "no runs (seed{S}/ folders with a run.json)",
            "give the folder of a tall-column sweep, or add --unfinished for runs still going",
        ));
    }
    let snaps = snapshots(&runs, spec.height)?;
    let profile = depth_profile(&snaps, spec.mu);
    let zones = zones(&snaps, spec.mu);
    let xi = zones
        .map(|(b, _)| xi_by_seed(&snaps, spec.mu, b))
        .unwrap_or_default();
    let xi_mean_profile = zones.and_then(|(b, _)| {
        let pts: Vec<(f64, f64, f64)> = profile
            .iter()
            .filter(|p| p.ratio_se.is_finite() && p.ratio_se > 0.0)
            .map(|p| (p.depth_lo + 0.5, p.ratio, 1.0 / (p.ratio_se * p.ratio_se)))
            .collect();
        fit_xi(&pts, b.hi)
    });
    let mut network = vec![];
    for r in &runs {
        network.extend(network_below(r, spec.height, spec.below)?);
    }
    let mut tracks = vec![];
    for r in &runs {
        if r.path.join("wall_track.csv").exists() {
            tracks.extend(read_tracks(r)?);
        }
    }
    let burial = burial(&tracks, SIGN_FLOOR, MIN_BINS);
    let radius = 0.5 * spec.diameter - 0.5;
    let mut wall = None;
    let mut pooled: BTreeMap<i64, (usize, usize)> = BTreeMap::new();
    for r in &runs {
        let p = r
            .path
            .join(format!("wall_contacts_h{}.csv", spec.wall_height));
        if !p.exists() {
            continue;
        }
        let w = unrolled_wall(&p, radius, r.seed)?;
        for f in &w.by_height {
            let e = pooled.entry(f.z_lo as i64).or_default();
            e.0 += f.contacts;
            e.1 += (f.compressive * f.contacts as f64).round() as usize;
        }
        if wall.is_none() {
            wall = Some(w);
        }
    }
    let wall_pooled = pooled
        .into_iter()
        .map(|(b, (c, k))| HeightFraction {
            z_lo: b as f64,
            contacts: c,
            compressive: k as f64 / c as f64,
        })
        .collect();
    let study = TallStudy {
        spec: spec.clone(),
        seeds: snaps.iter().map(|s| s.0).collect(),
        profile,
        zones,
        xi,
        xi_mean_profile,
        network,
        tracks,
        burial,
        wall,
        wall_pooled,
    };
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let files: Vec<(String, String)> = vec![
        (
            "tall_profile.csv".into(),
            profile_csv(spec.height, &study.profile, spec.mu),
        ),
        ("tall_xi.csv".into(), study.xi_csv()),
        ("tall_network.csv".into(), study.network_csv()),
        ("tall_burial.csv".into(), study.burial_csv()),
        ("tall_tracks.csv".into(), study.tracks_csv()),
        ("tall_wall.csv".into(), study.wall_csv()),
        ("tall_wall_fraction.csv".into(), study.wall_fraction_csv()),
    ];
    let mut written = vec![];
    for (name, text) in files {
        let p = out.join(name);
        write_atomic(&p, text.as_bytes())?;
        written.push(p);
    }
    Ok((study, written))
}

impl TallStudy {
    fn head(&self, what: &str) -> String {
        format!(
            "# simulated (3D DEM): {what}; D = {} sigma, runs in {}\n",
            self.spec.diameter,
            self.spec.dir.display()
        )
    }

    /// The seed mean and s.e. of ξ.
    pub fn xi_mean_se(&self) -> (f64, f64, usize) {
        mean_se(&self.xi.iter().map(|x| x.1.xi).collect::<Vec<_>>())
    }

    /// `tall_xi.csv`.
    pub fn xi_csv(&self) -> String {
        let mut t = self.head(&format!("decay length xi of the ratio f_t,z/(mu |f_n|) at fill height {} sigma, r = r_inf (1 - exp(-(z - z0)/xi)) for depth z >= z0 (the measured band's lower end), weighted least squares per seed (contacts as weights)", self.spec.height));
        t.push_str("seed,z0,r_inf,xi,rss\n");
        for (s, f) in &self.xi {
            let _ = writeln!(
                t,
                "{s},{},{},{},{}",
                f.z0,
                fixed6(f.r_inf),
                fixed6(f.xi),
                fixed6(f.rss)
            );
        }
        t
    }

    /// `tall_network.csv`.
    pub fn network_csv(&self) -> String {
        let mut t = self.head(&format!("strongest {} % of the grain-grain forces |F| among the contacts whose contact point is below {} sigma, at fill height {} sigma; a contact touches the wall when one grain is in that snapshot's wall contacts, it points up (down) from the wall when the other grain's centre is above (below) the wall grain's", TOP_FRACTION * 100.0, self.spec.below, self.spec.height));
        t.push_str("seed,contacts,top,top_up,all_up,top_down,all_down,frac_top_up,frac_all_up,frac_top_down,frac_all_down\n");
        for n in &self.network {
            let f = |a: usize, b: usize| fixed6(a as f64 / b.max(1) as f64);
            let _ = writeln!(
                t,
                "{},{},{},{},{},{},{},{},{},{},{}",
                n.seed,
                n.contacts,
                n.top,
                n.top_up,
                n.all_up,
                n.top_down,
                n.all_down,
                f(n.top_up, n.top),
                f(n.all_up, n.contacts),
                f(n.top_down, n.top),
                f(n.all_down, n.contacts)
            );
        }
        t
    }

    /// `tall_burial.csv`: one row per tracked grain.
    pub fn burial_csv(&self) -> String {
        let mut t = self.head(&format!("the wall force of tracked grains as they are buried (settled records), averaged per grain in 1 sigma depth bins; bins with |mean| below {SIGN_FLOOR} Mg carry no sign; changes = sign changes between consecutive bins; turn_depth = upper end of the bin of the last compressive -> supportive change [sigma]"));
        t.push_str("seed,id,records,depth_bins,deepest_bin,changes,ever_compressive,compressive_at_end,turn_depth\n");
        for tr in &self.tracks {
            let one = burial(std::slice::from_ref(tr), SIGN_FLOOR, 1);
            let bins = binned_track(tr);
            let _ = writeln!(
                t,
                "{},{},{},{},{},{},{},{},{}",
                tr.seed,
                tr.id,
                tr.points.len(),
                bins.len(),
                bins.last().map(|b| b.0).unwrap_or(f64::NAN),
                (one.changes_mean * one.tracks as f64).round(),
                one.ever_compressive,
                one.compressive_at_end,
                fixed6(one.turn_depths.first().copied().unwrap_or(f64::NAN))
            );
        }
        t
    }

    /// `tall_tracks.csv`: every point of every track (the figure's lines).
    pub fn tracks_csv(&self) -> String {
        let mut t = self.head("the wall force of tracked grains as they are buried (Fig. 3c): one row per grain and settled record");
        t.push_str("seed,id,height_sigma,depth,ft_up\n");
        for tr in &self.tracks {
            for p in &tr.points {
                let _ = writeln!(
                    t,
                    "{},{},{},{},{}",
                    tr.seed,
                    tr.id,
                    fixed6(p.0),
                    fixed6(p.1),
                    p.2
                );
            }
        }
        t
    }

    /// `tall_wall.csv`: the unrolled wall of one seed.
    pub fn wall_csv(&self) -> String {
        let mut t = self.head(&format!("the side wall unrolled at fill height {} sigma (Fig. S1): s = arc length of the grain centre along the wall [sigma], z = its height, ft_z = vertical wall friction on the grain [Mg] (+ = up, supportive; - = compressive)", self.spec.wall_height));
        t.push_str("seed,s,z,ft_z\n");
        if let Some(w) = &self.wall {
            for a in &w.arrows {
                let _ = writeln!(t, "{},{},{},{}", w.seed, fixed6(a.s), fixed6(a.z), a.ft_z);
            }
        }
        t
    }

    /// `tall_wall_fraction.csv`: compressive fraction by height, the first seed and pooled.
    pub fn wall_fraction_csv(&self) -> String {
        let mut t = self.head(&format!("fraction of the side-wall contacts with compressive friction (f_t,z < 0) by 1 sigma bin of grain-centre height, at fill height {} sigma; pooled = all seeds' contacts", self.spec.wall_height));
        t.push_str("z_lo,z_hi,contacts_pooled,compressive_pooled\n");
        for f in &self.wall_pooled {
            let _ = writeln!(
                t,
                "{},{},{},{}",
                f.z_lo,
                f.z_lo + 1.0,
                f.contacts,
                fixed6(f.compressive)
            );
        }
        t
    }

    /// The findings, for the terminal.
    pub fn report(&self) -> String {
        let s = &self.spec;
        let mut t = format!(
            "Tall column (simulated): D = {}σ, fill height {}σ, {} seed(s) with a snapshot ({})\n",
            s.diameter,
            s.height,
            self.seeds.len(),
            self.seeds
                .iter()
                .map(|x| x.to_string())
                .collect::<Vec<_>>()
                .join(",")
        );
        // a seed error needs two seeds: with one, say so instead of printing NaN
        let pm = |v: f64, se: f64, p: usize| match se.is_finite() {
            true => format!("{v:.p$} ± {se:.p$}"),
            false => format!("{v:.p$} (1 seed)"),
        };
        // a zone no seed has a contact in (the band reaching the top): say so, not NaN
        let zone = |z: &Zone| match z.fw.is_nan() {
            true => "none (no contacts in it)".to_string(),
            false => format!("{} Mg", pm(z.fw, z.fw_se, 3)),
        };
        match &self.zones {
            Some((b, z)) => {
                let _ = writeln!(
                    t,
                    "  ⟨F_w⟩ zones (measured band {}–{}σ deep): above {}, band {}, below {}",
                    b.lo,
                    b.hi,
                    zone(&z[0]),
                    zone(&z[1]),
                    zone(&z[2])
                );
            }
            None => t.push_str("  ⟨F_w⟩: no compressive band (no bin below zero)\n"),
        }
        let (xm, xs, xn) = self.xi_mean_se();
        if xn > 0 {
            let _ = writeln!(
                t,
                "  ξ of f_t,z/(μ|f_n|) below the band: {}σ over {xn} seed(s) (per-seed fits){}",
                pm(xm, xs, 2),
                self.xi_mean_profile
                    .map(|f| format!(
                        "; seed-mean profile: ξ = {:.2}σ, plateau {:.3}",
                        f.xi, f.r_inf
                    ))
                    .unwrap_or_default()
            );
        } else {
            t.push_str(
                "  ξ: not determined (no seed's ratio rises to a plateau inside 0.2–200σ)\n",
            );
        }
        if !self.network.is_empty() {
            let fr = |f: &dyn Fn(&NetworkBelow) -> f64| {
                mean_se(&self.network.iter().map(f).collect::<Vec<_>>())
            };
            let (tu, tus, n) = fr(&|x| x.top_up as f64 / x.top.max(1) as f64);
            let (au, aus, _) = fr(&|x| x.all_up as f64 / x.contacts.max(1) as f64);
            let (td, tds, _) = fr(&|x| x.top_down as f64 / x.top.max(1) as f64);
            let (ad, ads, _) = fr(&|x| x.all_down as f64 / x.contacts.max(1) as f64);
            let _ = writeln!(
                t,
                "  strongest 5 % below {}σ ({n} seed(s)): wall-up share {} (baseline {}); wall-down {} (baseline {})",
                s.below,
                pm(tu, tus, 3),
                pm(au, aus, 3),
                pm(td, tds, 3),
                pm(ad, ads, 3)
            );
        }
        let b = &self.burial;
        if b.tracks > 0 {
            let q = |p: f64| {
                let v = &b.turn_depths;
                if v.is_empty() {
                    f64::NAN
                } else {
                    v[((v.len() - 1) as f64 * p).round() as usize]
                }
            };
            let _ = writeln!(
                t,
                "  tracked wall grains: {} (force in ≥ {MIN_BINS} 1σ depth bins); {} change sign as they are buried ({:.0} %), {:.2} changes per grain; {} are compressive in some bin, {} of them turn supportive, at depths (quartiles) {:.0} / {:.0} / {:.0}σ; {} are compressive in their deepest bin",
                b.tracks,
                b.changed,
                100.0 * b.changed as f64 / b.tracks as f64,
                b.changes_mean,
                b.ever_compressive,
                b.turn_depths.len(),
                q(0.25),
                q(0.5),
                q(0.75),
                b.compressive_at_end
            );
        }
        if !self.wall_pooled.is_empty() {
            let (c, k): (usize, f64) = self.wall_pooled.iter().fold((0, 0.0), |a, x| {
                (a.0 + x.contacts, a.1 + x.compressive * x.contacts as f64)
            });
            let _ = writeln!(
                t,
                "  unrolled wall at {}σ: {} contacts over the seeds, {:.0} % compressive (by height: tall_wall_fraction.csv)",
                s.wall_height,
                c,
                100.0 * k / c.max(1) as f64
            );
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::mechanism::WallRow;

    #[test]
    fn fit_xi_recovers_the_decay_length_of_an_exact_rise() {
        let pts: Vec<(f64, f64, f64)> = (0..14)
            .map(|i| {
                let z = 9.5 + i as f64;
                (z, 0.7 * (1.0 - (-(z - 9.0) / 4.0f64).exp()), 1.0)
            })
            .collect();
        let f = fit_xi(&pts, 9.0).unwrap();
        assert!((f.xi - 4.0).abs() < 1e-6, "{f:?}");
        assert!((f.r_inf - 0.7).abs() < 1e-6, "{f:?}");
        // a flat profile has no decay length inside the range
        let flat: Vec<(f64, f64, f64)> = (0..10).map(|i| (10.0 + i as f64, 0.5, 1.0)).collect();
        assert!(fit_xi(&flat, 9.0).is_none());
    }

    /// A snapshot with pile top 10σ and one contact at each depth `d` (centre at 10 − d − 0.5)
    /// with vertical friction `f`.
    fn snapshot(fw: &[(f64, f64)]) -> WallSnapshot {
        WallSnapshot {
            top: 10.0,
            rows: fw
                .iter()
                .enumerate()
                .map(|(id, &(d, f))| WallRow {
                    id,
                    z: 10.0 - d - 0.5,
                    f_n: 1.0,
                    ft_z: f,
                    f_t: f.abs(),
                    slip_t: 0.0,
                    slip_r: 0.0,
                })
                .collect(),
        }
    }

    #[test]
    fn zones_split_the_profile_at_the_measured_band_and_an_empty_zone_stays_empty() {
        // ≈ 0 in the top two bins, compressive at 2–4σ, supportive below
        let s = snapshot(&[
            (0.0, 0.01),
            (1.0, 0.02),
            (2.0, -0.1),
            (3.0, -0.3),
            (4.0, -0.2),
            (5.0, 1.0),
            (6.0, 1.2),
        ]);
        let (b, z) = zones(&[(1, s)], 0.2).unwrap();
        assert_eq!((b.lo, b.hi), (2.0, 5.0));
        assert!((z[0].fw - 0.015).abs() < 1e-12, "{z:?}");
        assert!((z[1].fw + 0.2).abs() < 1e-12, "{z:?}");
        assert!((z[2].fw - 1.1).abs() < 1e-12, "{z:?}");
        // a band that reaches the top leaves no zone above it: NaN, not a number from nothing
        let s = snapshot(&[(0.0, -0.01), (1.0, -0.3), (2.0, 0.5)]);
        let (b, z) = zones(&[(1, s)], 0.2).unwrap();
        assert_eq!((b.lo, b.hi), (0.0, 2.0));
        assert!(z[0].fw.is_nan());
    }

    fn track(points: &[(f64, f64)]) -> Track {
        Track {
            seed: 1,
            id: 0,
            points: points.iter().map(|&(d, f)| (d + 1.0, d, f)).collect(),
        }
    }

    #[test]
    fn burial_counts_sign_changes_of_the_binned_force_and_the_last_turn() {
        let t = [
            // compressive near the top (bins 1, 3), flickering in bin 3, supportive from bin 8
            track(&[
                (1.0, -0.1),
                (3.2, 0.05),
                (3.5, -0.2),
                (5.0, -0.1),
                (8.0, 0.3),
                (12.0, 0.5),
            ]),
            // always supportive; a bin with a tiny mean carries no sign
            track(&[(1.0, 0.1), (2.0, -1e-5), (4.0, 0.2)]),
            // too few bins
            track(&[(1.0, -0.1), (1.5, 0.1)]),
        ];
        let b = burial(&t, 1e-3, 3);
        assert_eq!((b.tracks, b.changed, b.ever_compressive), (2, 1, 1));
        // track 1 binned: 1: −0.1, 3: −0.075, 5: −0.1, 8: +0.3, 12: +0.5 → one change, at 8σ
        assert!((b.changes_mean - 0.5).abs() < 1e-12);
        assert_eq!(b.turn_depths, vec![8.0]);
        assert_eq!(b.compressive_at_end, 0);
    }
}

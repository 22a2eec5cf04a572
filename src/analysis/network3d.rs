//! Contact-force networks in 3D (paper Fig. 2c, d) from a deposition's snapshots at fill
//! height H: `contacts_h{H}.csv` (every grain–grain contact: ids, |F_n|, |F_t|, both centres)
//! and `wall_contacts_h{H}.csv` (the grains on the side wall).
//!
//! The strongest 5 % of the grain–grain forces |F| = √(f_n² + f_t²), and the fraction of them
//! that touch the wall and point down from it, against the same fraction among all grain–grain
//! contacts (the baseline). The paper's networks show strong chains leaving the wall grains
//! downward where the wall friction is compressive (the anomaly, h ≈ h*) — the wedge grain c
//! below a lifted wall grain b — and not in the Janssen regime.
//!
//! Definition (stated in the CSV too): a contact *touches the wall* when one of its grains is
//! in that snapshot's `wall_contacts_h{H}.csv` (by id); it *points down* from the wall when the
//! other grain's centre is below that wall grain's centre (z_other < z_wall). A contact between
//! two wall grains at different heights counts (it points down from the upper one).

use crate::analysis::mechanism::{ensemble_runs_with, mean_se, read_wall_snapshot, RunDir};
use crate::dem::run_files::snapshot::PairContactRow;
use crate::error::{Error, Result};
use crate::io::typed;
use std::collections::HashSet;
use std::path::{Path, PathBuf};

/// Share of the contacts drawn and counted as "strongest" (paper: 5 %).
pub const TOP_FRACTION: f64 = 0.05;

/// One grain–grain contact of a 3D snapshot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairContact {
    /// Grain i (id).
    pub i: usize,
    /// Grain j (id).
    pub j: usize,
    /// |F_n| \[Mg\].
    pub f_n: f64,
    /// |F_t| \[Mg\].
    pub f_t: f64,
    /// Centre of i \[σ\].
    pub pos_i: [f64; 3],
    /// Centre of j \[σ\].
    pub pos_j: [f64; 3],
}

impl PairContact {
    /// |F| = √(f_n² + f_t²) \[Mg\] (normal and tangential parts are orthogonal).
    pub fn force(&self) -> f64 {
        self.f_n.hypot(self.f_t)
    }

    /// Whether the contact touches the wall (one grain in `wall`) and points down from it
    /// (the other grain's centre below that wall grain's centre).
    pub fn wall_down(&self, wall: &HashSet<usize>) -> bool {
        (wall.contains(&self.i) && self.pos_j[2] < self.pos_i[2])
            || (wall.contains(&self.j) && self.pos_i[2] < self.pos_j[2])
    }
}

/// Reads a 3D `contacts_h{H}.csv` (written by `janssen simulate` with `output.contacts_at`); a
/// missing column or an unreadable cell is an input error naming the file, line and column.
pub fn read_pair_contacts(path: &Path) -> Result<Vec<PairContact>> {
    const HINT: &str = "expected a 3D contacts_h*.csv (i,j,fn,ft,i_x,i_y,i_z,j_x,j_y,j_z) written by `janssen simulate` with output.contacts_at";
    let rows: Vec<PairContactRow> = typed::read_csv(path, HINT)?;
    rows.into_iter()
        .map(|r| {
            // a 2D snapshot has no z columns
            let z = |v: Option<f64>, column: &str| {
                v.ok_or_else(|| {
                    Error::input(
                        format!("{}:1", path.display()),
                        format!("no column '{column}': not a 3D snapshot"),
                        HINT,
                    )
                })
            };
            let (iz, jz) = (z(r.i_z, "i_z")?, z(r.j_z, "j_z")?);
            Ok(PairContact {
                i: r.i,
                j: r.j,
                f_n: r.f_n,
                f_t: r.f_t,
                pos_i: [r.i_x, r.i_y, iz],
                pos_j: [r.j_x, r.j_y, jz],
            })
        })
        .collect()
}

/// Indices of the strongest `frac` of `contacts` by |F|, strongest first: the ⌈frac·n⌉
/// largest ([`super::network::top_count`]; ties broken by file order), none for no contacts.
pub fn strongest(contacts: &[PairContact], frac: f64) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..contacts.len()).collect();
    idx.sort_by(|&a, &b| contacts[b].force().total_cmp(&contacts[a].force()));
    let k = super::network::top_count(contacts.len(), frac);
    idx.truncate(k);
    idx
}

/// The network numbers of one snapshot.
#[derive(Debug, Clone, PartialEq)]
pub struct SnapshotNetwork {
    /// Seed of the run.
    pub seed: u64,
    /// Whether the run was still going (its working folder).
    pub unfinished: bool,
    /// Fill height H of the snapshot \[σ\].
    pub fill_height: f64,
    /// Grain–grain contacts.
    pub contacts: usize,
    /// Grains on the side wall.
    pub wall_grains: usize,
    /// Contacts in the strongest [`TOP_FRACTION`].
    pub top: usize,
    /// The smallest |F| among them \[Mg\].
    pub threshold: f64,
    /// Strongest contacts that touch the wall and point down.
    pub top_wall_down: usize,
    /// All contacts that touch the wall and point down.
    pub all_wall_down: usize,
}

impl SnapshotNetwork {
    /// Fraction of the strongest contacts that touch the wall and point down.
    pub fn frac_top(&self) -> f64 {
        self.top_wall_down as f64 / self.top.max(1) as f64
    }

    /// The same among all contacts (baseline).
    pub fn frac_all(&self) -> f64 {
        self.all_wall_down as f64 / self.contacts.max(1) as f64
    }

    /// Within one seed, how far the strongest contacts' fraction is from the baseline in
    /// binomial standard errors of a draw of `top` contacts at the baseline rate,
    /// (f_top − f_all)/√(f_all (1 − f_all)/top) (NaN when undefined).
    pub fn z_vs_baseline(&self) -> f64 {
        let p = self.frac_all();
        let se = (p * (1.0 - p) / self.top as f64).sqrt();
        if se > 0.0 {
            (self.frac_top() - p) / se
        } else {
            f64::NAN
        }
    }
}

/// The network numbers of a contact set with the given wall grains.
pub fn analyse(
    contacts: &[PairContact],
    wall: &HashSet<usize>,
    frac: f64,
) -> (usize, f64, usize, usize) {
    let top = strongest(contacts, frac);
    let threshold = top.last().map(|&k| contacts[k].force()).unwrap_or(f64::NAN);
    let top_down = top.iter().filter(|&&k| contacts[k].wall_down(wall)).count();
    let all_down = contacts.iter().filter(|c| c.wall_down(wall)).count();
    (top.len(), threshold, top_down, all_down)
}

/// The insertion a snapshot was taken after, from its first comment line
/// (`# simulated (3D DEM): … after insertion N (…`).
pub fn insertion_of(path: &Path) -> Result<Option<usize>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    Ok(text
        .lines()
        .take_while(|l| l.starts_with('#'))
        .find_map(|l| l.split("after insertion ").nth(1))
        .and_then(|r| r.split_whitespace().next())
        .and_then(|n| n.parse().ok()))
}

/// Why a run's snapshot at a height is not used: a file is missing, or the two files were
/// taken after different insertions (a run resumed with `output.contacts_at` newly set
/// writes contacts_h{H}.csv at its first settled record, not at H).
pub fn unusable(run: &Path, h: f64) -> Result<Option<String>> {
    let (pc, pw) = snapshot_files(run, h);
    for p in [&pc, &pw] {
        if !p.exists() {
            let name = p.file_name().map(|n| n.to_string_lossy().into_owned());
            return Ok(Some(format!("no {}", name.unwrap_or_default())));
        }
    }
    let (a, b) = (insertion_of(&pc)?, insertion_of(&pw)?);
    Ok(match (a, b) {
        (Some(a), Some(b)) if a != b => Some(format!(
            "contacts after insertion {a}, wall contacts after insertion {b}"
        )),
        _ => None,
    })
}

/// A snapshot's grain–grain contacts and wall grains (None: not usable, see [`unusable`]).
fn load(run: &Path, h: f64) -> Result<Option<(Vec<PairContact>, HashSet<usize>)>> {
    if unusable(run, h)?.is_some() {
        return Ok(None);
    }
    let (pc, pw) = snapshot_files(run, h);
    let wall = read_wall_snapshot(&pw)?.rows.iter().map(|r| r.id).collect();
    Ok(Some((read_pair_contacts(&pc)?, wall)))
}

fn numbers(
    run: &RunDir,
    h: f64,
    contacts: &[PairContact],
    wall: &HashSet<usize>,
) -> SnapshotNetwork {
    let (top, threshold, top_wall_down, all_wall_down) = analyse(contacts, wall, TOP_FRACTION);
    SnapshotNetwork {
        seed: run.seed,
        unfinished: run.unfinished,
        fill_height: h,
        contacts: contacts.len(),
        wall_grains: wall.len(),
        top,
        threshold,
        top_wall_down,
        all_wall_down,
    }
}

/// The snapshot of `run` at fill height `h`, if both files are there.
pub fn snapshot_network(run: &RunDir, h: f64) -> Result<Option<SnapshotNetwork>> {
    Ok(load(&run.path, h)?.map(|(c, w)| numbers(run, h, &c, &w)))
}

/// `contacts_h{H}.csv` and `wall_contacts_h{H}.csv` of a run folder.
pub fn snapshot_files(run: &Path, h: f64) -> (PathBuf, PathBuf) {
    (
        run.join(format!("contacts_h{h}.csv")),
        run.join(format!("wall_contacts_h{h}.csv")),
    )
}

/// One row of `network.csv`: a fill height, mean and standard error over seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct NetworkRow {
    /// Diameter \[σ\].
    pub diameter: f64,
    /// Fill height \[σ\].
    pub fill_height: f64,
    /// Seeds used.
    pub seeds: Vec<u64>,
    /// Mean number of strongest contacts per seed.
    pub top_contacts_mean: f64,
    /// Fraction of the strongest contacts touching the wall and pointing down: mean, s.e.
    pub frac_wall_down: (f64, f64),
    /// The same among all contacts: mean, s.e.
    pub baseline: (f64, f64),
}

/// The network study of one diameter.
#[derive(Debug, Clone, PartialEq)]
pub struct NetworkStudy {
    /// Ensemble folder.
    pub dir: PathBuf,
    /// Diameter \[σ\].
    pub diameter: f64,
    /// Per seed and fill height.
    pub snapshots: Vec<SnapshotNetwork>,
    /// Per fill height over seeds.
    pub rows: Vec<NetworkRow>,
    /// Runs of that D left out at some H: (seed, H, why).
    pub missing: Vec<(u64, f64, String)>,
}

/// The network study of `dir/D{diameter}/seed*` at the fill heights `heights` (with
/// `unfinished`, also the snapshots already written by runs still going). Seeds without the
/// files at a height are left out of that height (listed in `missing`).
pub fn network_study(
    dir: &Path,
    diameter: f64,
    heights: &[f64],
    unfinished: bool,
) -> Result<NetworkStudy> {
    let runs: Vec<RunDir> = ensemble_runs_with(dir, unfinished)?
        .into_iter()
        .filter(|r| (r.diameter - diameter).abs() < 1e-9)
        .collect();
    if runs.is_empty() {
        return Err(Error::input(
            dir.display().to_string(),
            format!("no run folders D{diameter}/seed*"),
            "give the ensemble folder holding D{D}/seed{S}/ (add --unfinished to read runs still going)",
        ));
    }
    let (mut snapshots, mut rows, mut missing) = (vec![], vec![], vec![]);
    for &h in heights {
        let mut at_h = vec![];
        for r in &runs {
            match snapshot_network(r, h)? {
                Some(s) => at_h.push(s),
                None => missing.push((r.seed, h, unusable(&r.path, h)?.unwrap_or_default())),
            }
        }
        if at_h.is_empty() {
            continue;
        }
        let top: Vec<f64> = at_h.iter().map(|s| s.top as f64).collect();
        let ft: Vec<f64> = at_h.iter().map(|s| s.frac_top()).collect();
        let fa: Vec<f64> = at_h.iter().map(|s| s.frac_all()).collect();
        let (fm, fs, _) = mean_se(&ft);
        let (bm, bs, _) = mean_se(&fa);
        rows.push(NetworkRow {
            diameter,
            fill_height: h,
            seeds: at_h.iter().map(|s| s.seed).collect(),
            top_contacts_mean: mean_se(&top).0,
            frac_wall_down: (fm, fs),
            baseline: (bm, bs),
        });
        snapshots.extend(at_h);
    }
    Ok(NetworkStudy {
        dir: dir.to_path_buf(),
        diameter,
        snapshots,
        rows,
        missing,
    })
}

const DEFINITION: &str = "# strongest = the ceil(5 %) largest grain-grain |F| = sqrt(fn^2 + ft^2) of the snapshot (contacts_h{H}.csv); wall-down = one grain of the contact is on the side wall (its id is in wall_contacts_h{H}.csv) and the other grain's centre is below that wall grain's centre (a contact of two wall grains at different heights counts); frac_wall_down = wall-down share of the strongest, baseline = wall-down share of all grain-grain contacts\n";

fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.4}")
    } else {
        String::new()
    }
}

impl NetworkStudy {
    fn provenance(&self) -> String {
        let seeds: std::collections::BTreeSet<(u64, bool)> = self
            .snapshots
            .iter()
            .map(|s| (s.seed, s.unfinished))
            .collect();
        let seeds: Vec<String> = seeds
            .iter()
            .map(|(s, u)| format!("seed{s}{}", if *u { " (unfinished run)" } else { "" }))
            .collect();
        let missing = if self.missing.is_empty() {
            "none".to_string()
        } else {
            self.missing
                .iter()
                .map(|(s, h, why)| format!("seed{s} h{h} ({why})"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        format!(
            "# simulated (3D DEM, native engine): force networks at D = {}σ from {} ({}); left out: {missing}\n{DEFINITION}",
            self.diameter,
            self.dir.display(),
            seeds.join(", ")
        )
    }

    /// `network.csv`: per fill height, mean and standard error over seeds (s.e. empty for one
    /// seed).
    pub fn csv(&self) -> String {
        let mut t = self.provenance();
        t.push_str("# mean and standard error over seeds; seeds = number of seeds\ndiameter_sigma,fill_height_sigma,seeds,top_contacts_mean,frac_wall_down_mean,frac_wall_down_se,baseline_mean,baseline_se\n");
        for r in &self.rows {
            t.push_str(&format!(
                "{},{},{},{:.1},{},{},{},{}\n",
                r.diameter,
                r.fill_height,
                r.seeds.len(),
                r.top_contacts_mean,
                num(r.frac_wall_down.0),
                num(r.frac_wall_down.1),
                num(r.baseline.0),
                num(r.baseline.1)
            ));
        }
        t
    }

    /// `network_seeds.csv`: the per-seed numbers behind `network.csv`, with the within-seed
    /// binomial z of the strongest contacts' fraction against the baseline.
    pub fn seeds_csv(&self) -> String {
        let mut t = self.provenance();
        t.push_str("diameter_sigma,fill_height_sigma,seed,unfinished,contacts,wall_grains,top_contacts,top_threshold_Mg,top_wall_down,all_wall_down,frac_wall_down,baseline,z_vs_baseline\n");
        for s in &self.snapshots {
            t.push_str(&format!(
                "{},{},{},{},{},{},{},{:.6},{},{},{},{},{}\n",
                self.diameter,
                s.fill_height,
                s.seed,
                s.unfinished,
                s.contacts,
                s.wall_grains,
                s.top,
                s.threshold,
                s.top_wall_down,
                s.all_wall_down,
                num(s.frac_top()),
                num(s.frac_all()),
                num(s.z_vs_baseline())
            ));
        }
        t
    }

    /// A plain-text summary, one line per fill height.
    pub fn report(&self) -> String {
        let mut t = String::new();
        for r in &self.rows {
            let pm = |(m, s): (f64, f64)| {
                if s.is_finite() {
                    format!("{m:.3} ± {s:.3}")
                } else {
                    format!("{m:.3} (one seed, no s.e.)")
                }
            };
            t.push_str(&format!(
                "D = {}σ, h = {}σ, seeds {:?}: {:.0} strongest contacts per seed; wall-down among them {} vs among all {}\n",
                r.diameter,
                r.fill_height,
                r.seeds,
                r.top_contacts_mean,
                pm(r.frac_wall_down),
                pm(r.baseline)
            ));
        }
        for n in &self.snapshots {
            t.push_str(&format!(
                "  seed {} h = {}σ: {} of {} strongest wall-down, {} of {} all; within-seed z vs baseline {:.2}\n",
                n.seed,
                n.fill_height,
                n.top_wall_down,
                n.top,
                n.all_wall_down,
                n.contacts,
                n.z_vs_baseline()
            ));
        }
        t
    }
}

/// One strongest contact as a segment in the (r, h) plane, r = distance of a centre from the
/// axis, h = its height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// (r, h) of grain i \[σ\].
    pub a: (f64, f64),
    /// (r, h) of grain j \[σ\].
    pub b: (f64, f64),
    /// |F| \[Mg\].
    pub force: f64,
    /// Touches the wall and points down from it.
    pub wall_down: bool,
}

/// The strongest [`TOP_FRACTION`] of a run's snapshot at fill height `h`, as segments, with
/// the snapshot's numbers.
pub fn strongest_segments(run: &RunDir, h: f64) -> Result<Option<(Vec<Segment>, SnapshotNetwork)>> {
    let Some((contacts, wall)) = load(&run.path, h)? else {
        return Ok(None);
    };
    let net = numbers(run, h, &contacts, &wall);
    let rh = |p: [f64; 3]| (p[0].hypot(p[1]), p[2]);
    let segs = strongest(&contacts, TOP_FRACTION)
        .into_iter()
        .map(|k| {
            let c = &contacts[k];
            Segment {
                a: rh(c.pos_i),
                b: rh(c.pos_j),
                force: c.force(),
                wall_down: c.wall_down(&wall),
            }
        })
        .collect();
    Ok(Some((segs, net)))
}

/// The run shown in the network figure and the heights it has: the seed of D with snapshots
/// at the most of `heights` (the lowest such seed), None when no seed has any.
pub fn figure_run(
    dir: &Path,
    diameter: f64,
    heights: &[f64],
    unfinished: bool,
) -> Result<Option<(RunDir, Vec<f64>)>> {
    let mut best: Option<(RunDir, Vec<f64>)> = None;
    for r in ensemble_runs_with(dir, unfinished)?
        .into_iter()
        .filter(|r| (r.diameter - diameter).abs() < 1e-9)
    {
        let hs: Vec<f64> = heights
            .iter()
            .copied()
            .filter(|&h| matches!(unusable(&r.path, h), Ok(None)))
            .collect();
        if !hs.is_empty() && best.as_ref().map(|b| hs.len() > b.1.len()).unwrap_or(true) {
            best = Some((r, hs));
        }
    }
    Ok(best)
}

/// What `figures::network3d::write_network` wrote (the numbers, the figure, the files).
#[derive(Debug, Clone)]
pub struct NetworkOutput {
    /// The numbers.
    pub study: NetworkStudy,
    /// Files written.
    pub files: Vec<PathBuf>,
    /// The seed drawn in the figure and its heights (None: no snapshot, no figure).
    pub figure: Option<(u64, Vec<f64>)>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pair_contacts_read_by_name_and_a_missing_column_names_file_and_column() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("contacts_h10.csv");
        let rows = "0,4,2.5e0,1.0e-1,1.0,2.0,0.5,1.5,2.5,0.4\n";
        std::fs::write(
            &path,
            format!("# pile top\ni,j,fn,ft,i_x,i_y,i_z,j_x,j_y,j_z\n{rows}"),
        )
        .unwrap();
        let c = read_pair_contacts(&path).unwrap();
        assert_eq!(c.len(), 1);
        assert_eq!((c[0].i, c[0].j, c[0].f_n, c[0].pos_j[2]), (0, 4, 2.5, 0.4));
        std::fs::write(&path, format!("i,j,fn,ft,i_x,i_y,i_z,j_x,j_y,z\n{rows}")).unwrap();
        let e = read_pair_contacts(&path).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("contacts_h10.csv") && msg.contains("no column 'j_z'"),
            "{msg}"
        );
        assert_eq!(e.exit_code(), 2);
    }

    fn c(i: usize, j: usize, f: f64, zi: f64, zj: f64) -> PairContact {
        PairContact {
            i,
            j,
            f_n: f,
            f_t: 0.0,
            pos_i: [0.0, 0.0, zi],
            pos_j: [1.0, 0.0, zj],
        }
    }

    #[test]
    fn strongest_takes_the_ceiling_of_the_share() {
        let v: Vec<PairContact> = (0..41).map(|k| c(k, k + 1, k as f64, 0.0, 0.0)).collect();
        // ceil(0.05 · 41) = 3: forces 40, 39, 38.
        assert_eq!(strongest(&v, 0.05), vec![40, 39, 38]);
        // 100 · 0.07 = 7.000000000000001 in floating point: still 7; one more contact makes 8.
        assert_eq!(super::super::network::top_count(100, 0.07), 7);
        assert_eq!(super::super::network::top_count(101, 0.07), 8);
        assert!(strongest(&[], 0.05).is_empty());
    }

    #[test]
    fn wall_down_needs_the_other_grain_below_the_wall_grain() {
        let wall: HashSet<usize> = [7].into_iter().collect();
        assert!(c(7, 1, 1.0, 5.0, 4.5).wall_down(&wall));
        assert!(c(1, 7, 1.0, 4.5, 5.0).wall_down(&wall));
        assert!(!c(7, 1, 1.0, 5.0, 5.5).wall_down(&wall));
        assert!(!c(2, 1, 1.0, 5.0, 4.0).wall_down(&wall));
    }
}

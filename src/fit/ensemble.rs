//! Ensembles of replicate runs (seeds) of one protocol: loading the sweep layout, the binned
//! m_a/m curve averaged over seeds, the exactly defined binned maximum, and the bin-by-bin
//! comparison of two ensembles.
//!
//! Layouts read: `DIR/D{D}/seed{S}/readings.csv` (a sweep over diameters), `janssen sweep`'s
//! default `DIR/container.diameter=D,seed=S/readings.csv` (one swept key), or
//! `DIR/seed{S}/readings.csv` (one ensemble, e.g. `data/dem3d/lammps-D4`), settled records only,
//! in the readings format `series,geometry,diameter_sigma,height_sigma,added_mass_M,apparent_mass_M`.
//!
//! The binned maximum, so that anyone can recompute it: bin the fill height
//! in 2σ bins from 4σ ([4,6), [6,8), …, [14,16)); per seed, the mean m_a/m of the records in
//! each bin, kept only for bins with at least 2 records; average the seeds bin by bin (the
//! seed-mean curve, with its standard error over seeds, sd/√n); `binned_max_mean` = the largest
//! bin of the seed-mean curve among the bins every seed has, minus 1; `binned_max_se` = the
//! standard error over seeds of that same bin; `h_at_max` = that bin's centre.

pub use super::readings::seed_from_name;
use super::readings::{self, fmt_size, ReadOptions, Series};
use super::stats;
use crate::continuum::Geometry;
use crate::error::{Error, Result};
use crate::io::typed::{self, fmt};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One replicate run: a seed's settled readings.
#[derive(Debug, Clone)]
pub struct Replicate {
    /// Label (`seed3`, or the series name when read from files without the layout).
    pub label: String,
    /// Seed number, when the folder or label says it.
    pub seed: Option<u64>,
    /// The readings (one series, reduced units).
    pub series: Series,
}

/// Replicates of one protocol in one column (same geometry and size).
#[derive(Debug, Clone)]
pub struct Ensemble {
    /// Geometry of the column.
    pub geometry: Geometry,
    /// Column size D (σ).
    pub diameter: f64,
    /// The replicates, by seed.
    pub replicates: Vec<Replicate>,
}

impl Ensemble {
    /// `D=4` style label.
    pub fn label(&self) -> String {
        format!("D={}", fmt_size(self.diameter))
    }

    /// The replicates whose seed satisfies `keep` (a label without a seed is never kept).
    pub fn subset(&self, keep: impl Fn(u64) -> bool) -> Ensemble {
        Ensemble {
            geometry: self.geometry,
            diameter: self.diameter,
            replicates: self
                .replicates
                .iter()
                .filter(|r| r.seed.map(&keep).unwrap_or(false))
                .cloned()
                .collect(),
        }
    }
}

/// Number after `prefix` in a folder name (`D4` → 4, `seed12` → 12).
fn number_after(name: &str, prefix: &str) -> Option<f64> {
    name.strip_prefix(prefix)?.parse::<f64>().ok()
}

fn sorted_dirs(dir: &Path) -> Result<Vec<PathBuf>> {
    let rd = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    let mut v: Vec<PathBuf> = rd
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.is_dir())
        .collect();
    v.sort();
    Ok(v)
}

/// Reads one replicate file (all its series must be one column; they are merged).
pub fn read_replicate(path: &Path, label: &str, seed: Option<u64>) -> Result<Replicate> {
    let r = readings::read_file(path, &ReadOptions::default(), false)?;
    let mut it = r.series.into_iter();
    let mut series = it.next().ok_or_else(|| {
        Error::input(
            path.display().to_string(),
            "no readings",
            "a replicate's readings.csv needs settled records",
        )
    })?;
    for s in it {
        if s.column != series.column {
            return Err(Error::input(
                path.display().to_string(),
                format!(
                    "series {} and {} are different columns; one replicate is one column",
                    series.name, s.name
                ),
                "give one file per seed",
            ));
        }
        series.points.extend(s.points);
    }
    let seed = seed.or_else(|| seed_from_name(&series.name));
    Ok(Replicate {
        label: label.to_string(),
        seed,
        series,
    })
}

/// Loads `DIR/D{D}/seed{S}/readings.csv` (one ensemble per D) or, when `dir` holds `seed{S}`
/// folders itself, `DIR/seed{S}/readings.csv` (one ensemble). Seeds are ordered by number.
pub fn load_dir(dir: &Path) -> Result<Vec<Ensemble>> {
    let subdirs = sorted_dirs(dir)?;
    let seed_dirs: Vec<&PathBuf> = subdirs
        .iter()
        .filter(|p| name_of(p).and_then(|n| number_after(&n, "seed")).is_some())
        .collect();
    let mut out = Vec::new();
    if !seed_dirs.is_empty() {
        out.push(load_seeds(dir, None)?);
    } else {
        let mut ds: Vec<(f64, &PathBuf)> = subdirs
            .iter()
            .filter_map(|p| Some((number_after(&name_of(p)?, "D")?, p)))
            .collect();
        ds.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (d, p) in ds {
            let e = load_seeds(p, Some(d))?;
            if !e.replicates.is_empty() {
                out.push(e);
            }
        }
        if out.is_empty() {
            out = load_sweep_default(dir, &subdirs)?;
        }
    }
    if out.is_empty() {
        return Err(Error::input(
            dir.display().to_string(),
            "no replicates found",
            "expected DIR/D{D}/seed{S}/readings.csv (sweep --layout 'D{container.diameter}/seed{seed}'), DIR/seed{S}/readings.csv, or janssen sweep's default DIR/container.diameter=D,seed=S/readings.csv",
        ));
    }
    Ok(out)
}

/// The `{prefix}{value}` folders of `dir` (e.g. `mu0.05`, `ke1e-8`) of a study, as
/// [`load_by_prefix`] reads them.
#[derive(Debug, Default)]
pub struct PrefixEnsembles {
    /// Each folder with a finished run, one ensemble of `seed{S}` runs of one column:
    /// (value, folder, ensemble), in directory order.
    pub found: Vec<(f64, PathBuf, Ensemble)>,
    /// The folders with no finished `seed{S}/readings.csv` yet (a sweep still running, whose
    /// only run is an unfinished `.tmp-seed{S}`): left out, in directory order.
    pub unfinished: Vec<PathBuf>,
}

/// The `{prefix}{value}` folders of `dir` (e.g. `mu0.05`, `ke1e-8`), each one ensemble of
/// `seed{S}` runs of one column. A folder without a finished `seed{S}` run is listed in
/// [`PrefixEnsembles::unfinished`] rather than failing the study. `what` names the study in
/// the error of a folder holding several columns.
pub fn load_by_prefix(dir: &Path, prefix: &str, what: &str) -> Result<PrefixEnsembles> {
    let rd = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    let mut out = Vec::new();
    let mut unfinished = Vec::new();
    for e in rd {
        let e = e.map_err(|e| Error::io(dir, e))?;
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(v) = name
            .strip_prefix(prefix)
            .and_then(|s| s.parse::<f64>().ok())
        else {
            continue;
        };
        let p = e.path();
        if !has_finished_seed(&p)? {
            unfinished.push(p);
            continue;
        }
        let mut ens = load_dir(&p)?;
        if ens.len() != 1 {
            return Err(Error::input(
                p.display().to_string(),
                format!("{} columns in one {what} folder", ens.len()),
                format!("one {prefix}{{value}} folder holds seed{{S}} runs of one column"),
            ));
        }
        out.push((v, p, ens.remove(0)));
    }
    unfinished.sort();
    Ok(PrefixEnsembles {
        found: out,
        unfinished,
    })
}

/// Whether `dir` holds a finished `seed{S}/readings.csv`.
fn has_finished_seed(dir: &Path) -> Result<bool> {
    Ok(sorted_dirs(dir)?.iter().any(|p| {
        name_of(p).and_then(|n| number_after(&n, "seed")).is_some()
            && p.join("readings.csv").is_file()
    }))
}

fn name_of(p: &Path) -> Option<String> {
    Some(p.file_name()?.to_string_lossy().into_owned())
}

/// The `seed{S}` folders of `dir` that hold a `readings.csv`.
fn load_seeds(dir: &Path, diameter: Option<f64>) -> Result<Ensemble> {
    let seeds: Vec<(u64, PathBuf)> = sorted_dirs(dir)?
        .into_iter()
        .filter_map(|p| {
            let s = name_of(&p)?.strip_prefix("seed")?.parse::<u64>().ok()?;
            let f = p.join("readings.csv");
            f.is_file().then_some((s, f))
        })
        .collect();
    load_seed_files(dir, seeds, diameter)
}

/// `janssen sweep`'s default layout, `DIR/key=value,seed=S/readings.csv` with one swept key:
/// one ensemble per value (sorted), the value checked against the readings' size when the key
/// is the container's size.
fn load_sweep_default(dir: &Path, subdirs: &[PathBuf]) -> Result<Vec<Ensemble>> {
    type Group = (String, f64, Vec<(u64, PathBuf)>);
    let mut groups: Vec<Group> = Vec::new();
    for p in subdirs {
        let Some(spec) = name_of(p).and_then(|n| crate::dem::sweep::parse_name(&n)) else {
            continue;
        };
        let f = p.join("readings.csv");
        if !f.is_file() {
            continue;
        }
        if spec.values.len() != 1 {
            return Err(Error::input(
                p.display().to_string(),
                format!(
                    "a sweep over {} parameters: an ensemble is the seeds of one value of one parameter",
                    spec.values.len()
                ),
                "sweep one parameter per folder, or lay the runs out as D{D}/seed{S} (sweep --layout 'D{container.diameter}/seed{seed}')",
            ));
        }
        let (key, v) = spec.values[0].clone();
        match groups.iter_mut().find(|g| g.0 == key && g.1 == v) {
            Some(g) => g.2.push((spec.seed, f)),
            None => groups.push((key, v, vec![(spec.seed, f)])),
        }
    }
    groups.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut out = Vec::new();
    for (key, v, seeds) in groups {
        let size_key = key == "container.diameter" || key == "container.width";
        let e = load_seed_files(dir, seeds, size_key.then_some(v))?;
        if !e.replicates.is_empty() {
            out.push(e);
        }
    }
    Ok(out)
}

/// Ensemble of the readings files `seeds` (seed, readings.csv), ordered by seed.
fn load_seed_files(
    dir: &Path,
    mut seeds: Vec<(u64, PathBuf)>,
    diameter: Option<f64>,
) -> Result<Ensemble> {
    seeds.sort_by_key(|s| s.0);
    let mut reps = Vec::new();
    for (s, f) in &seeds {
        reps.push(read_replicate(f, &format!("seed{s}"), Some(*s))?);
    }
    let Some(first) = reps.first() else {
        return Ok(Ensemble {
            geometry: Geometry::Cylinder,
            diameter: diameter.unwrap_or(f64::NAN),
            replicates: vec![],
        });
    };
    let column = first.series.column;
    for r in &reps {
        if r.series.column != column {
            return Err(Error::input(
                r.series.source.clone(),
                format!(
                    "{} is a {} of size {}σ but {} is a {} of size {}σ",
                    r.label,
                    r.series.column.geometry,
                    fmt_size(r.series.column.size),
                    first.label,
                    column.geometry,
                    fmt_size(column.size)
                ),
                "one ensemble folder holds one column",
            ));
        }
    }
    if let Some(d) = diameter {
        if (d - column.size).abs() > 1e-9 * d.max(1.0) {
            return Err(Error::input(
                dir.display().to_string(),
                format!(
                    "folder says D = {} but the readings say {}σ",
                    fmt_size(d),
                    fmt_size(column.size)
                ),
                "the D{D} folder and the readings' diameter_sigma must agree",
            ));
        }
    }
    Ok(Ensemble {
        geometry: column.geometry,
        diameter: column.size,
        replicates: reps,
    })
}

/// Groups series into ensembles: series with the same geometry and size are replicates.
pub fn group_series(series: &[Series]) -> Vec<Ensemble> {
    let mut out: Vec<Ensemble> = Vec::new();
    for s in series {
        let rep = Replicate {
            label: s.name.clone(),
            seed: seed_from_name(&s.name),
            series: s.clone(),
        };
        match out
            .iter_mut()
            .find(|e| e.geometry == s.column.geometry && e.diameter == s.column.size)
        {
            Some(e) => e.replicates.push(rep),
            None => out.push(Ensemble {
                geometry: s.column.geometry,
                diameter: s.column.size,
                replicates: vec![rep],
            }),
        }
    }
    out
}

/// Height bins [start + i·width, start + (i+1)·width) up to `stop`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bins {
    /// Lower edge of the first bin (σ).
    pub start: f64,
    /// Bin width (σ).
    pub width: f64,
    /// Upper edge of the last bin (σ).
    pub stop: f64,
    /// Fewest records a seed needs in a bin for that bin to count for the seed.
    pub min_records: usize,
}

impl Default for Bins {
    /// Issue 10's definition: 2σ bins from 4σ to 16σ, at least 2 records per seed and bin.
    fn default() -> Self {
        Bins {
            start: 4.0,
            width: 2.0,
            stop: 16.0,
            min_records: 2,
        }
    }
}

impl Bins {
    /// Number of bins.
    pub fn len(&self) -> usize {
        ((self.stop - self.start) / self.width + 1e-9)
            .floor()
            .max(0.0) as usize
    }
    /// True when there are no bins.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Lower edge of bin `i`.
    pub fn lo(&self, i: usize) -> f64 {
        self.start + i as f64 * self.width
    }
    /// Upper edge of bin `i`.
    pub fn hi(&self, i: usize) -> f64 {
        self.start + (i + 1) as f64 * self.width
    }
    /// Centre of bin `i`.
    pub fn centre(&self, i: usize) -> f64 {
        self.start + (i as f64 + 0.5) * self.width
    }
    /// The bin holding height `h` (lower edge included, upper excluded).
    pub fn index(&self, h: f64) -> Option<usize> {
        if h.is_nan() || h < self.start {
            return None;
        }
        let i = ((h - self.start) / self.width).floor() as usize;
        // Guard the edges against round-off: h must lie in [lo(i), hi(i)).
        let i = if h < self.lo(i) {
            i.checked_sub(1)?
        } else if h >= self.hi(i) {
            i + 1
        } else {
            i
        };
        (i < self.len()).then_some(i)
    }
    /// Checks the bins; errors name the flag.
    pub fn validate(&self) -> Result<()> {
        if !(self.width > 0.0 && self.start.is_finite() && self.stop > self.start)
            || self.is_empty()
        {
            return Err(Error::input(
                "--bins",
                format!(
                    "bins from {} to {} by {} are empty",
                    self.start, self.stop, self.width
                ),
                "e.g. --bins 4:16:2",
            ));
        }
        if self.min_records == 0 {
            return Err(Error::input("--min-records", "must be ≥ 1", "default 2"));
        }
        Ok(())
    }
}

/// One seed's binned curve.
#[derive(Debug, Clone, Serialize)]
pub struct SeedBins {
    /// Replicate label.
    pub label: String,
    /// Seed number.
    pub seed: Option<u64>,
    /// Records per bin.
    pub counts: Vec<usize>,
    /// Mean m_a/m per bin; None when the bin has fewer than `min_records` records.
    pub means: Vec<Option<f64>>,
}

/// Bins one seed's readings: mean m_a/m (apparent/added) per bin with ≥ `min_records` records.
pub fn seed_bins(rep: &Replicate, bins: &Bins) -> SeedBins {
    let n = bins.len();
    let mut sums = vec![0.0; n];
    let mut counts = vec![0usize; n];
    for p in &rep.series.points {
        if let Some(i) = bins.index(p.height) {
            sums[i] += p.apparent_mass / p.added_mass;
            counts[i] += 1;
        }
    }
    let means = (0..n)
        .map(|i| (counts[i] >= bins.min_records).then(|| sums[i] / counts[i] as f64))
        .collect();
    SeedBins {
        label: rep.label.clone(),
        seed: rep.seed,
        counts,
        means,
    }
}

/// One bin of the seed-mean curve.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct BinStat {
    /// Lower edge (σ).
    pub lo: f64,
    /// Upper edge (σ).
    pub hi: f64,
    /// Centre (σ).
    pub centre: f64,
    /// Seeds with this bin (≥ `min_records` records).
    pub seeds: usize,
    /// Records in the bin over those seeds.
    pub records: usize,
    /// Mean over seeds of the per-seed bin means (NaN when no seed has the bin).
    pub mean: f64,
    /// Standard deviation over seeds (None for fewer than 2 seeds).
    pub sd: Option<f64>,
    /// Standard error over seeds, sd/√seeds (None for fewer than 2 seeds).
    pub se: Option<f64>,
    /// Every seed of the ensemble has this bin.
    pub in_every_seed: bool,
}

/// The binned maximum of the seed-mean curve (module docs).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct BinnedMax {
    /// Index of the bin.
    pub bin: usize,
    /// Largest seed-mean bin (over bins every seed has) minus 1.
    pub mean: f64,
    /// Standard error over seeds of that bin (None with one seed: between-seed error unknown).
    pub se: Option<f64>,
    /// Centre of that bin (σ).
    pub h_at_max: f64,
    /// Seeds.
    pub seeds: usize,
}

/// The seed-mean binned curve of one ensemble.
#[derive(Debug, Clone, Serialize)]
pub struct BinnedCurve {
    /// Geometry.
    pub geometry: Geometry,
    /// Column size (σ).
    pub diameter: f64,
    /// Seeds in the ensemble.
    pub seeds: usize,
    /// The bins.
    pub bins: Bins,
    /// Seed-mean statistics per bin.
    pub stats: Vec<BinStat>,
    /// The per-seed curves.
    pub per_seed: Vec<SeedBins>,
}

/// Bins every seed of `ens` and averages the seeds bin by bin.
pub fn binned_curve(ens: &Ensemble, bins: &Bins) -> BinnedCurve {
    let per_seed: Vec<SeedBins> = ens.replicates.iter().map(|r| seed_bins(r, bins)).collect();
    let stats = (0..bins.len())
        .map(|i| {
            let v: Vec<f64> = per_seed.iter().filter_map(|s| s.means[i]).collect();
            let records = per_seed
                .iter()
                .filter(|s| s.means[i].is_some())
                .map(|s| s.counts[i])
                .sum();
            BinStat {
                lo: bins.lo(i),
                hi: bins.hi(i),
                centre: bins.centre(i),
                seeds: v.len(),
                records,
                mean: stats::mean(&v),
                sd: stats::sd(&v),
                se: stats::se(&v),
                in_every_seed: !per_seed.is_empty() && v.len() == per_seed.len(),
            }
        })
        .collect();
    BinnedCurve {
        geometry: ens.geometry,
        diameter: ens.diameter,
        seeds: per_seed.len(),
        bins: *bins,
        stats,
        per_seed,
    }
}

impl BinnedCurve {
    /// The binned maximum over the bins every seed has (None when no bin is shared by all).
    pub fn max(&self) -> Option<BinnedMax> {
        let (i, b) = self
            .stats
            .iter()
            .enumerate()
            .filter(|(_, b)| b.in_every_seed)
            .max_by(|a, b| a.1.mean.total_cmp(&b.1.mean))?;
        Some(BinnedMax {
            bin: i,
            mean: b.mean - 1.0,
            se: b.se,
            h_at_max: b.centre,
            seeds: self.seeds,
        })
    }
}

/// One bin of a comparison of two ensembles.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct BinComparison {
    /// Lower edge (σ).
    pub lo: f64,
    /// Upper edge (σ).
    pub hi: f64,
    /// Seed-mean m_a/m of ensemble A.
    pub mean_a: f64,
    /// Its standard error over seeds.
    pub se_a: f64,
    /// Seeds of A with the bin.
    pub seeds_a: usize,
    /// Seed-mean m_a/m of ensemble B.
    pub mean_b: f64,
    /// Its standard error.
    pub se_b: f64,
    /// Seeds of B with the bin.
    pub seeds_b: usize,
    /// mean_a − mean_b.
    pub diff: f64,
    /// Combined standard error √(se_a² + se_b²).
    pub se: f64,
    /// |diff|/se.
    pub z: f64,
    /// |z| ≤ the threshold.
    pub agree: bool,
}

/// Bin-by-bin comparison of two seed-mean curves (same bins): difference, combined standard
/// error √(se_a² + se_b²), |z| and agreement within `z_max` combined standard errors. Bins
/// where either side has fewer than 2 seeds (no standard error) are left out.
pub fn compare_curves(a: &BinnedCurve, b: &BinnedCurve, z_max: f64) -> Result<Vec<BinComparison>> {
    if a.bins != b.bins {
        return Err(Error::input(
            "compare",
            "the two curves use different bins",
            "bin both ensembles with the same --bins",
        ));
    }
    Ok(a.stats
        .iter()
        .zip(&b.stats)
        .filter_map(|(x, y)| {
            let (sa, sb) = (x.se?, y.se?);
            let diff = x.mean - y.mean;
            let se = (sa * sa + sb * sb).sqrt();
            let z = diff.abs() / se;
            Some(BinComparison {
                lo: x.lo,
                hi: x.hi,
                mean_a: x.mean,
                se_a: sa,
                seeds_a: x.seeds,
                mean_b: y.mean,
                se_b: sb,
                seeds_b: y.seeds,
                diff,
                se,
                z,
                agree: z <= z_max,
            })
        })
        .collect())
}

/// One row of `summary.csv`: the binned maximum and the replicate-aware fit's heights of one
/// ensemble, written and read back through this struct. Errors are None when unknown (a
/// single seed, or no fit); an unknown or undetermined value is an empty cell.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SummaryRow {
    /// Column size (σ).
    #[serde(serialize_with = "fmt::size")]
    pub diameter_sigma: f64,
    /// Seeds.
    pub seeds: usize,
    /// Binned maximum − 1 (module docs).
    #[serde(serialize_with = "fmt::fin_f6", deserialize_with = "typed::present")]
    pub binned_max_mean: Option<f64>,
    /// Its standard error over seeds.
    #[serde(serialize_with = "fmt::fin_f6", deserialize_with = "typed::present")]
    pub binned_max_se: Option<f64>,
    /// Centre of the maximum's bin (σ).
    #[serde(serialize_with = "fmt::fin_f6", deserialize_with = "typed::present")]
    pub h_at_max: Option<f64>,
    /// h_a from the replicate-aware fit (σ).
    #[serde(serialize_with = "fmt::fin_f6", deserialize_with = "typed::present")]
    pub h_a: Option<f64>,
    /// Its between-seed standard error.
    #[serde(serialize_with = "fmt::fin_f6", deserialize_with = "typed::present")]
    pub h_a_se: Option<f64>,
    /// h* (σ).
    #[serde(serialize_with = "fmt::fin_f6", deserialize_with = "typed::present")]
    pub h_star: Option<f64>,
    /// Its between-seed standard error.
    #[serde(serialize_with = "fmt::fin_f6", deserialize_with = "typed::present")]
    pub h_star_se: Option<f64>,
    /// h_d (σ).
    #[serde(serialize_with = "fmt::fin_f6", deserialize_with = "typed::present")]
    pub h_d: Option<f64>,
    /// Its between-seed standard error.
    #[serde(serialize_with = "fmt::fin_f6", deserialize_with = "typed::present")]
    pub h_d_se: Option<f64>,
    /// Why a height is left empty: `h_a: at bound`, `h_star: not determined …` (`; `-joined
    /// and quoted in the CSV). An undetermined value is never written as a number.
    #[serde(serialize_with = "flags_cell", deserialize_with = "flags_of_cell")]
    pub flags: Vec<String>,
}

/// The `flags` cell: empty, or the flags `; `-joined in double quotes (a `"` in a flag becomes
/// `'`), as the file has always been written (the row is written verbatim).
fn flags_cell<S: serde::Serializer>(
    flags: &[String],
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    if flags.is_empty() {
        s.serialize_str("")
    } else {
        s.collect_str(&format_args!("\"{}\"", flags.join("; ").replace('"', "'")))
    }
}

/// The flags of a `flags` cell (the reader has removed the quotes).
fn flags_of_cell<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<Vec<String>, D::Error> {
    let cell = String::deserialize(d)?;
    Ok(cell
        .split("; ")
        .filter(|f| !f.is_empty())
        .map(String::from)
        .collect())
}

/// What to do about a damaged ensemble table.
pub const TABLE_HINT: &str =
    "regenerate the table with janssen ensemble summary (or restore it from git)";

/// Reads `summary.csv` through [`SummaryRow`].
pub fn read_summary(path: &Path) -> Result<Vec<SummaryRow>> {
    typed::read_csv(path, TABLE_HINT)
}

/// A fitted value the data do not determine (at a bound, near-singular, or a between-seed
/// error above 100 %): written as an empty cell with its flag.
fn undetermined(flags: &[String]) -> bool {
    flags
        .iter()
        .any(|f| f.contains("at bound") || f.contains("not determined"))
}

/// The summary row of one ensemble from its binned curve and (optionally) its replicate fit.
pub fn summary_row(
    curve: &BinnedCurve,
    fit: Option<&super::replicates::ReplicateFit>,
) -> SummaryRow {
    let m = curve.max();
    let group = format!("D={}", fmt_size(curve.diameter));
    let q = |name: &str| {
        fit.and_then(|f| f.get(name, &group))
            .filter(|x| !undetermined(&x.flags))
    };
    let val = |name: &str| q(name).map(|x| x.value).filter(|v| v.is_finite());
    let se = |name: &str| q(name).and_then(|x| x.between.map(|b| b.se));
    let flags = ["h_a", "h_star", "h_d"]
        .iter()
        .filter_map(|n| {
            let x = fit.and_then(|f| f.get(n, &group))?;
            undetermined(&x.flags).then(|| format!("{n}: {}", x.flags.join(", ")))
        })
        .collect();
    SummaryRow {
        flags,
        diameter_sigma: curve.diameter,
        seeds: curve.seeds,
        binned_max_mean: m.map(|m| m.mean),
        binned_max_se: m.and_then(|m| m.se),
        h_at_max: m.map(|m| m.h_at_max),
        h_a: val("h_a"),
        h_a_se: se("h_a"),
        h_star: val("h_star"),
        h_star_se: se("h_star"),
        h_d: val("h_d"),
        h_d_se: se("h_d"),
    }
}

/// `summary.csv` text: header `diameter_sigma,seeds,binned_max_mean,binned_max_se,h_at_max,h_a,
/// h_a_se,h_star,h_star_se,h_d,h_d_se,flags`; unknown and undetermined values are empty cells,
/// `flags` says why (quoted, `; `-separated).
pub fn summary_csv(rows: &[SummaryRow]) -> Result<String> {
    let mut s = typed::csv_header(&SummaryRow::default())? + "\n";
    for r in rows {
        s.push_str(&typed::csv_line_verbatim(r)?);
        s.push('\n');
    }
    Ok(s)
}

/// One row of `summary_bins.csv`: one bin of one ensemble's seed-mean curve
/// ([`BinStat`]), written and read back through this struct.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct BinRow {
    /// Column size (σ).
    #[serde(rename = "diameter_sigma", serialize_with = "fmt::size")]
    pub diameter: f64,
    /// Lower edge (σ).
    #[serde(rename = "bin_lo_sigma", serialize_with = "fmt::size")]
    pub lo: f64,
    /// Upper edge (σ).
    #[serde(rename = "bin_hi_sigma", serialize_with = "fmt::size")]
    pub hi: f64,
    /// Centre (σ).
    #[serde(rename = "bin_centre_sigma", serialize_with = "fmt::size")]
    pub centre: f64,
    /// Seeds with this bin.
    pub seeds: usize,
    /// Records in the bin over those seeds.
    pub records: usize,
    /// Seed-mean m_a/m (None when no seed has the bin: an empty cell).
    #[serde(
        rename = "mean_ratio",
        serialize_with = "fmt::fin_f6",
        deserialize_with = "typed::present"
    )]
    pub mean: Option<f64>,
    /// Standard deviation over seeds.
    #[serde(
        rename = "sd_ratio",
        serialize_with = "fmt::fin_f6",
        deserialize_with = "typed::present"
    )]
    pub sd: Option<f64>,
    /// Standard error over seeds.
    #[serde(
        rename = "se_ratio",
        serialize_with = "fmt::fin_f6",
        deserialize_with = "typed::present"
    )]
    pub se: Option<f64>,
    /// Every seed has this bin (`1` / `0`).
    #[serde(serialize_with = "fmt::bit", deserialize_with = "typed::bit")]
    pub in_every_seed: bool,
}

/// Reads `summary_bins.csv` through [`BinRow`].
pub fn read_bins(path: &Path) -> Result<Vec<BinRow>> {
    typed::read_csv(path, TABLE_HINT)
}

/// Per-bin table of the seed-mean curves (`summary_bins.csv`, rows [`BinRow`]):
/// `diameter_sigma,bin_lo_sigma,bin_hi_sigma,bin_centre_sigma,seeds,records,mean_ratio,
/// sd_ratio,se_ratio,in_every_seed`.
pub fn bins_csv(curves: &[BinnedCurve]) -> Result<String> {
    let mut s = typed::csv_header(&BinRow::default())? + "\n";
    for c in curves {
        for b in &c.stats {
            let row = BinRow {
                diameter: c.diameter,
                lo: b.lo,
                hi: b.hi,
                centre: b.centre,
                seeds: b.seeds,
                records: b.records,
                mean: Some(b.mean),
                sd: b.sd,
                se: b.se,
                in_every_seed: b.in_every_seed,
            };
            s.push_str(&typed::csv_line(&row)?);
            s.push('\n');
        }
    }
    Ok(s)
}

/// One row of `summary_seeds.csv`: one seed's mean in one bin.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SeedBinRow {
    /// Column size (σ).
    #[serde(rename = "diameter_sigma", serialize_with = "fmt::size")]
    pub diameter: f64,
    /// The seed number, or the replicate's label when it has none.
    pub seed: String,
    /// Lower edge (σ).
    #[serde(rename = "bin_lo_sigma", serialize_with = "fmt::size")]
    pub lo: f64,
    /// Upper edge (σ).
    #[serde(rename = "bin_hi_sigma", serialize_with = "fmt::size")]
    pub hi: f64,
    /// Records of the seed in the bin.
    pub records: usize,
    /// Their mean m_a/m (empty when the bin has too few records).
    #[serde(
        rename = "mean_ratio",
        serialize_with = "fmt::fin_f6",
        deserialize_with = "typed::present"
    )]
    pub mean: Option<f64>,
}

/// Per-seed, per-bin means (`summary_seeds.csv`, rows [`SeedBinRow`]):
/// `diameter_sigma,seed,bin_lo_sigma,bin_hi_sigma,records,mean_ratio`.
pub fn seed_bins_csv(curves: &[BinnedCurve]) -> Result<String> {
    let mut s = typed::csv_header(&SeedBinRow::default())? + "\n";
    for c in curves {
        for p in &c.per_seed {
            for i in 0..c.bins.len() {
                let row = SeedBinRow {
                    diameter: c.diameter,
                    seed: p
                        .seed
                        .map(|x| x.to_string())
                        .unwrap_or_else(|| p.label.clone()),
                    lo: c.bins.lo(i),
                    hi: c.bins.hi(i),
                    records: p.counts[i],
                    mean: p.means[i],
                };
                s.push_str(&typed::csv_line(&row)?);
                s.push('\n');
            }
        }
    }
    Ok(s)
}

/// The readable table of a binned curve and its maximum.
pub fn curve_table(c: &BinnedCurve) -> String {
    let mut s = format!(
        "D = {}σ ({}), {} seed{}: seed-mean m_a/m in {}σ bins (seeds with ≥ {} records in the bin)\n",
        fmt_size(c.diameter),
        c.geometry,
        c.seeds,
        if c.seeds == 1 { "" } else { "s" },
        fmt_size(c.bins.width),
        c.bins.min_records
    );
    s.push_str("  bin/σ        seeds  records   mean m_a/m   s.e.     s.d.\n");
    for b in &c.stats {
        s.push_str(&format!(
            "  [{:>4},{:>4})  {:>5}  {:>7}   {:>10}  {:>7}  {:>7}{}\n",
            fmt_size(b.lo),
            fmt_size(b.hi),
            b.seeds,
            b.records,
            if b.mean.is_finite() {
                format!("{:.4}", b.mean)
            } else {
                "—".into()
            },
            b.se.map(|x| format!("{x:.4}"))
                .unwrap_or_else(|| "—".into()),
            b.sd.map(|x| format!("{x:.4}"))
                .unwrap_or_else(|| "—".into()),
            if b.in_every_seed {
                ""
            } else {
                "  (not in every seed: excluded from the maximum)"
            }
        ));
    }
    match c.max() {
        Some(m) => s.push_str(&format!(
            "  binned maximum − 1 = {:.4} ± {} at h = {}σ (bin [{}, {}))\n",
            m.mean,
            m.se.map(|x| format!("{x:.4}"))
                .unwrap_or_else(|| "? (1 seed: between-seed error unknown)".into()),
            fmt_size(m.h_at_max),
            fmt_size(c.bins.lo(m.bin)),
            fmt_size(c.bins.hi(m.bin))
        )),
        None => s.push_str("  no bin is shared by every seed: no binned maximum\n"),
    }
    s
}

/// The readable table of a comparison.
pub fn comparison_table(rows: &[BinComparison], name_a: &str, name_b: &str, z_max: f64) -> String {
    let mut s =
        format!("bin-by-bin comparison: A = {name_a}, B = {name_b} (agree: |z| ≤ {z_max})\n");
    s.push_str("  bin/σ        mean A ± s.e. (n)        mean B ± s.e. (n)         A − B   comb. s.e.    |z|  agree\n");
    for r in rows {
        s.push_str(&format!(
            "  [{:>4},{:>4})  {:.4} ± {:.4} ({:>2})   {:.4} ± {:.4} ({:>2})   {:+.4}     {:.4}  {:>5.2}  {}\n",
            fmt_size(r.lo),
            fmt_size(r.hi),
            r.mean_a,
            r.se_a,
            r.seeds_a,
            r.mean_b,
            r.se_b,
            r.seeds_b,
            r.diff,
            r.se,
            r.z,
            if r.agree { "yes" } else { "NO" }
        ));
    }
    let n_ok = rows.iter().filter(|r| r.agree).count();
    s.push_str(&format!(
        "  {n_ok} of {} bins agree within {z_max} combined s.e.\n",
        rows.len()
    ));
    s
}

/// `compare.csv` text.
pub fn comparison_csv(rows: &[BinComparison]) -> String {
    let mut s = String::from("bin_lo_sigma,bin_hi_sigma,mean_a,se_a,seeds_a,mean_b,se_b,seeds_b,diff,se_combined,abs_z,agree\n");
    for r in rows {
        s.push_str(&format!(
            "{},{},{:.6},{:.6},{},{:.6},{:.6},{},{:.6},{:.6},{:.4},{}\n",
            fmt_size(r.lo),
            fmt_size(r.hi),
            r.mean_a,
            r.se_a,
            r.seeds_a,
            r.mean_b,
            r.se_b,
            r.seeds_b,
            r.diff,
            r.se,
            r.z,
            u8::from(r.agree)
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_undetermined_height_is_an_empty_cell_with_its_flag_never_zero() {
        let row = SummaryRow {
            diameter_sigma: 4.0,
            seeds: 3,
            binned_max_mean: Some(0.03),
            binned_max_se: Some(0.01),
            h_at_max: Some(9.0),
            h_a: None,
            h_a_se: None,
            h_star: Some(10.5),
            h_star_se: Some(0.5),
            h_d: None,
            h_d_se: None,
            flags: vec!["h_a: at bound".into()],
        };
        let csv = summary_csv(std::slice::from_ref(&row)).unwrap();
        let line = csv.lines().nth(1).unwrap();
        assert_eq!(
            line,
            "4,3,0.030000,0.010000,9.000000,,,10.500000,0.500000,,,\"h_a: at bound\""
        );
        assert!(!csv.contains("0.000000"));
        let back: Vec<SummaryRow> = typed::parse_csv(&csv, "summary.csv", "").unwrap();
        assert_eq!(back, vec![row]);
        assert!(undetermined(&["at bound".into()]));
        assert!(!undetermined(&["relative error > 100%".into()]));
    }

    #[test]
    fn bin_edges_follow_the_definition() {
        let b = Bins::default();
        assert_eq!(b.len(), 6);
        assert_eq!(b.index(3.999), None);
        assert_eq!(b.index(4.0), Some(0));
        assert_eq!(b.index(5.999_999), Some(0));
        assert_eq!(b.index(6.0), Some(1));
        assert_eq!(b.index(15.99), Some(5));
        assert_eq!(b.index(16.0), None);
        assert_eq!((b.lo(5), b.hi(5), b.centre(5)), (14.0, 16.0, 15.0));
    }

    #[test]
    fn seed_from_series_name() {
        assert_eq!(seed_from_name("lammps3d_D4_seed12"), Some(12));
        assert_eq!(seed_from_name("D=4"), None);
    }
}

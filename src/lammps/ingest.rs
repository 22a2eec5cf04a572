//! Reading LAMMPS logs and dumps back into readings and wall-force profiles.
//!
//! A log of a deck from [`crate::lammps::deck3d`] holds one `JANSSEN_DECK` line (the deck's
//! parameters), one `JANSSEN_RECORD` line per insertion, one `JANSSEN_DUMP` line per wall-force
//! dump and a final `JANSSEN_DONE`. Only lines that *start* with these tags are read (LAMMPS also
//! echoes the `print` commands that make them, indented and unsubstituted).
//!
//! Readings (the fit toolkit's format, reduced units, M = g = 1):
//! `series,geometry,diameter_sigma,height_sigma,added_mass_M,apparent_mass_M` with
//! `geometry = cylinder`, `added_mass_M` = number of grains, `apparent_mass_M` = base force / g
//! and `height_sigma` = the pile top, max grain-centre z + 1/2 (the record's `top`).
//!
//! Wall-force profile: per dump, grains touching the side wall are binned by depth
//! `top − z` in 1σ bins; per bin, the mean vertical wall friction ⟨F_w⟩ (the z component of the
//! force the wall exerts, + = up = supportive, as in docs/physics.md §3) and the mean mobilisation
//! f_t/(μ f_n) with f_t = √(F_z² + F_φ²) and f_n the inward normal force.

use crate::continuum::Geometry;
use crate::error::{Error, Result};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

/// The deck parameters read from the log's `JANSSEN_DECK` line.
#[derive(Debug, Clone, PartialEq)]
pub struct DeckInfo {
    /// `cylinder` (3D decks) or `slot` (2D deposition decks from a DEM scene).
    pub geometry: Geometry,
    /// Cylinder diameter D, or slot width W (σ).
    pub diameter: f64,
    /// Target fill height (σ).
    pub height: f64,
    /// Friction coefficient μ.
    pub mu: f64,
    /// Insertion seed.
    pub seed: u32,
    /// Drop height (σ).
    pub drop_height: f64,
    /// Grains per insertion.
    pub chunk: usize,
    /// Equilibrium threshold on KE per grain (Mgσ).
    pub ke_threshold: f64,
    /// Cap on steps per insertion.
    pub max_steps: u64,
}

/// One insertion, at the end of its run (mechanical equilibrium unless `settled` is false).
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Line number in the log (1-based).
    pub line: usize,
    /// Insertion index (1-based).
    pub i: usize,
    /// Grains in the column.
    pub n: usize,
    /// Total vertical force of the floor on the grains (Mg), + = up.
    pub base_fz: f64,
    /// Total vertical force of the side wall on the grains (Mg), + = up (supportive).
    pub wall_fz: f64,
    /// Pile top: max grain-centre z + 1/2 (σ).
    pub top: f64,
    /// Steps run for this insertion.
    pub steps: u64,
    /// Whether the KE threshold was met (false: the step cap was hit first).
    pub settled: bool,
    /// Kinetic energy per grain at the record (Mgσ).
    pub kepg: f64,
    /// Insertion position x (σ) of the (first) inserted grain.
    pub x: f64,
    /// Insertion position y (σ).
    pub y: f64,
    /// Total grain mass (M) when the deck prints it (2D decks: polydisperse disks); else None
    /// and the mass is the grain count.
    pub mass: Option<f64>,
}

impl Record {
    /// Added mass (M): the printed total mass, else the grain count (grains of mass 1).
    pub fn added_mass(&self) -> f64 {
        self.mass.unwrap_or(self.n as f64)
    }

    /// Relative force-balance error |base + wall − n M g| / (n M g).
    pub fn balance_error(&self) -> f64 {
        let w = self.added_mass();
        (self.base_fz + self.wall_fz - w).abs() / w
    }
}

/// A `JANSSEN_DUMP` line: which dump was written at which fill.
#[derive(Debug, Clone, PartialEq)]
pub struct DumpRef {
    /// Line number in the log.
    pub line: usize,
    /// Dump file name (relative to the LAMMPS working folder).
    pub file: String,
    /// Requested fill height (σ).
    pub h: f64,
    /// Grains in the column.
    pub n: usize,
    /// Pile top when dumped (σ).
    pub top: f64,
}

/// Everything read from one log.
#[derive(Debug, Clone, PartialEq)]
pub struct Log {
    /// The deck's parameters.
    pub deck: DeckInfo,
    /// The LAMMPS version banner, e.g. `LAMMPS (29 Sep 2021 - Update 2)`, if present.
    pub version: Option<String>,
    /// Records in log order.
    pub records: Vec<Record>,
    /// Dumps in log order.
    pub dumps: Vec<DumpRef>,
    /// Whether the log has the final `JANSSEN_DONE` line (the deck reached its height).
    pub done: bool,
}

fn fields<'a>(rest: &'a str, loc: &str) -> Result<HashMap<&'a str, &'a str>> {
    let mut m = HashMap::new();
    for tok in rest.split_whitespace() {
        let (k, v) = tok.split_once('=').ok_or_else(|| {
            Error::input(
                loc,
                format!("token '{tok}' is not key=value"),
                "the line must look like JANSSEN_RECORD i=1 n=1 base_fz=1 ...",
            )
        })?;
        m.insert(k, v);
    }
    Ok(m)
}

fn get<T: std::str::FromStr>(m: &HashMap<&str, &str>, key: &str, loc: &str) -> Result<T> {
    let v = m.get(key).ok_or_else(|| {
        Error::input(
            loc,
            format!("missing field '{key}'"),
            "was the log written by a janssen deck of this version?",
        )
    })?;
    v.parse::<T>().map_err(|_| {
        Error::input(
            loc,
            format!("field {key}='{v}' is not a valid number"),
            "check the line; a truncated log can end in a partial line",
        )
    })
}

fn finite(x: f64, key: &str, loc: &str) -> Result<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(Error::input(
            loc,
            format!("field {key} = {x} is not finite"),
            "the simulation blew up; check the time step and the log",
        ))
    }
}

/// Parses a log's text; `name` is used in error locations (`name:line`).
pub fn parse_log(text: &str, name: &str) -> Result<Log> {
    let mut deck = None;
    let mut version = None;
    let mut records = Vec::new();
    let mut dumps = Vec::new();
    let mut done = false;
    for (k, line) in text.lines().enumerate() {
        let ln = k + 1;
        let loc = format!("{name}:{ln}");
        if version.is_none() && line.starts_with("LAMMPS (") {
            version = Some(line.trim().to_string());
        } else if let Some(rest) = line.strip_prefix("JANSSEN_DECK ") {
            let m = fields(rest, &loc)?;
            deck = Some(DeckInfo {
                geometry: match m.get("geometry") {
                    None => Geometry::Cylinder,
                    Some(g) => g.parse().map_err(|e: Error| match e {
                        Error::Input { message, hint, .. } => {
                            Error::input(&loc, format!("JANSSEN_DECK {message}"), hint)
                        }
                        e => e,
                    })?,
                },
                diameter: finite(get(&m, "diameter", &loc)?, "diameter", &loc)?,
                height: finite(get(&m, "height", &loc)?, "height", &loc)?,
                mu: finite(get(&m, "mu", &loc)?, "mu", &loc)?,
                seed: get(&m, "seed", &loc)?,
                drop_height: finite(get(&m, "drop_height", &loc)?, "drop_height", &loc)?,
                chunk: get(&m, "chunk", &loc)?,
                ke_threshold: finite(get(&m, "ke_threshold", &loc)?, "ke_threshold", &loc)?,
                max_steps: get(&m, "max_steps", &loc)?,
            });
        } else if let Some(rest) = line.strip_prefix("JANSSEN_RECORD ") {
            let m = fields(rest, &loc)?;
            let settled: u8 = get(&m, "settled", &loc)?;
            records.push(Record {
                line: ln,
                i: get(&m, "i", &loc)?,
                n: get(&m, "n", &loc)?,
                base_fz: finite(get(&m, "base_fz", &loc)?, "base_fz", &loc)?,
                wall_fz: finite(get(&m, "wall_fz", &loc)?, "wall_fz", &loc)?,
                top: finite(get(&m, "top", &loc)?, "top", &loc)?,
                steps: get(&m, "steps", &loc)?,
                settled: settled != 0,
                kepg: get(&m, "kepg", &loc)?,
                x: get(&m, "x", &loc)?,
                y: get(&m, "y", &loc)?,
                mass: match m.get("mass") {
                    Some(_) => Some(finite(get(&m, "mass", &loc)?, "mass", &loc)?),
                    None => None,
                },
            });
            if records.last().map(|r: &Record| r.n) == Some(0) {
                return Err(Error::input(
                    loc,
                    "record with n = 0 grains",
                    "a record is printed after at least one insertion",
                ));
            }
        } else if let Some(rest) = line.strip_prefix("JANSSEN_DUMP ") {
            let m = fields(rest, &loc)?;
            dumps.push(DumpRef {
                line: ln,
                file: get(&m, "file", &loc)?,
                h: get(&m, "h", &loc)?,
                n: get(&m, "n", &loc)?,
                top: get(&m, "top", &loc)?,
            });
        } else if line.starts_with("JANSSEN_DONE") {
            done = true;
        }
    }
    let deck = deck.ok_or_else(|| {
        Error::input(
            name,
            "no JANSSEN_DECK line: not a log of a janssen deck",
            "give the log.lammps (or captured screen output) of a deck from `janssen lammps deck`",
        )
    })?;
    if records.is_empty() {
        return Err(Error::input(
            name,
            "no JANSSEN_RECORD lines",
            "the run stopped before the first insertion settled; check the log for ERROR",
        ));
    }
    Ok(Log {
        deck,
        version,
        records,
        dumps,
        done,
    })
}

/// Reads and parses a log file.
pub fn parse_log_file(path: &Path) -> Result<Log> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_log(&text, &path.display().to_string())
}

/// Default series name: `lammps3d_D<D>_seed<S>`.
pub fn default_series(log: &Log) -> String {
    if log.deck.geometry == Geometry::Slot {
        format!("lammps2d_W{}_seed{}", log.deck.diameter, log.deck.seed)
    } else {
        format!("lammps3d_D{}_seed{}", log.deck.diameter, log.deck.seed)
    }
}

/// Summary numbers of a log (a NaN is written `null` and read back as NaN).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Summary {
    /// Number of records.
    pub records: usize,
    /// Records that met the KE threshold.
    pub settled: usize,
    /// Max relative force-balance error over settled records.
    #[serde(deserialize_with = "crate::io::typed::null_as_nan")]
    pub max_balance_error: f64,
    /// Max relative force-balance error over all records.
    #[serde(deserialize_with = "crate::io::typed::null_as_nan")]
    pub max_balance_error_all: f64,
    /// Median relative force-balance error over settled records (NaN if none).
    #[serde(deserialize_with = "crate::io::typed::null_as_nan")]
    pub median_balance_error: f64,
    /// Mean steps per inserted grain.
    #[serde(deserialize_with = "crate::io::typed::null_as_nan")]
    pub steps_per_grain: f64,
    /// Max of m_a/m over settled records (over all records if none settled).
    #[serde(deserialize_with = "crate::io::typed::null_as_nan")]
    pub max_ratio: f64,
    /// Height (σ) of that record.
    #[serde(deserialize_with = "crate::io::typed::null_as_nan")]
    pub max_ratio_height: f64,
    /// Grains in that record.
    pub max_ratio_n: usize,
}

/// What `janssen lammps ingest --json` prints about a log (keys sorted, as every JSON of the
/// project).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IngestReport {
    /// The log file.
    pub log: String,
    /// The series name given to its readings.
    pub series: String,
    /// The deck's geometry.
    pub geometry: Geometry,
    /// Its column size \[σ\].
    pub diameter_sigma: f64,
    /// Its friction coefficient.
    pub mu: f64,
    /// Its insertion seed.
    pub seed: u32,
    /// The run reached its end.
    pub done: bool,
    /// The LAMMPS version the log names.
    pub lammps_version: Option<String>,
    /// The log's summary numbers.
    pub summary: Summary,
    /// Records written to the readings.
    pub records_written: usize,
    /// Dumps read (None without `--dumps`).
    pub dumps: Option<usize>,
}

impl IngestReport {
    /// The report of `log` (read from `path`) with its readings named `series` and `dumps`
    /// dumps read.
    pub fn new(
        path: &Path,
        log: &Log,
        series: &str,
        summary: Summary,
        dumps: Option<usize>,
    ) -> IngestReport {
        IngestReport {
            log: path.display().to_string(),
            series: series.into(),
            geometry: log.deck.geometry,
            diameter_sigma: log.deck.diameter,
            mu: log.deck.mu,
            seed: log.deck.seed,
            done: log.done,
            lammps_version: log.version.clone(),
            summary,
            records_written: log.records.len(),
            dumps,
        }
    }

    /// The JSON text.
    pub fn text(&self) -> Result<String> {
        crate::io::typed::json_text(self)
    }
}

/// Computes the summary of a log.
pub fn summary(log: &Log) -> Summary {
    let r = &log.records;
    let settled: Vec<&Record> = r.iter().filter(|x| x.settled).collect();
    let maxe = |it: &mut dyn Iterator<Item = &Record>| {
        it.map(|x| x.balance_error()).fold(0.0_f64, f64::max)
    };
    // The maximum of m_a/m is taken over settled records (unsettled ones have grains in flight),
    // unless none settled.
    let pool: Vec<&Record> = if settled.is_empty() {
        r.iter().collect()
    } else {
        settled.clone()
    };
    let mut errs: Vec<f64> = settled.iter().map(|x| x.balance_error()).collect();
    errs.sort_by(|a, b| a.total_cmp(b));
    let median = if errs.is_empty() {
        f64::NAN
    } else {
        errs[errs.len() / 2]
    };
    let best = pool
        .iter()
        .copied()
        .max_by(|a, b| {
            (a.base_fz / a.added_mass())
                .partial_cmp(&(b.base_fz / b.added_mass()))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .expect("records are non-empty");
    let steps: u64 = r.iter().map(|x| x.steps).sum();
    let grains = r.last().map(|x| x.n).unwrap_or(1).max(1);
    Summary {
        records: r.len(),
        settled: settled.len(),
        max_balance_error: maxe(&mut settled.iter().copied()),
        max_balance_error_all: maxe(&mut r.iter()),
        median_balance_error: median,
        steps_per_grain: steps as f64 / grains as f64,
        max_ratio: best.base_fz / best.added_mass(),
        max_ratio_height: best.top,
        max_ratio_n: best.n,
    }
}

/// The readings CSV of a log (see the module docs); `source` names the log in the header.
pub fn readings_csv(log: &Log, source: &str, series: &str) -> Result<String> {
    if series.is_empty() || series.contains(',') || series.contains('"') {
        return Err(Error::input(
            "--series",
            format!("series name '{series}' is empty or contains ',' or '\"'"),
            "use letters, digits, '_' and '-'",
        ));
    }
    let d = &log.deck;
    let s = summary(log);
    let mut o = String::new();
    let what = if d.geometry == Geometry::Slot {
        "LAMMPS 2D sequential deposition in a slot (deck from a DEM scene)"
    } else {
        "LAMMPS 3D sequential deposition in a cylinder"
    };
    let _ = writeln!(
        o,
        "# simulated: {what}, log={source}, seed={}, D={} sigma, mu={}, drop_height={}, chunk={}",
        d.seed, d.diameter, d.mu, d.drop_height, d.chunk
    );
    let _ = writeln!(
        o,
        "# {}; reduced units sigma = M = g = 1; equilibrium: KE per grain < {:e} (cap {} steps); {} records, {} settled, {}",
        log.version.as_deref().unwrap_or("LAMMPS version unknown"),
        d.ke_threshold,
        d.max_steps,
        s.records,
        s.settled,
        if log.done { "target height reached" } else { "run incomplete (no JANSSEN_DONE)" }
    );
    let _ = writeln!(
        o,
        "{}",
        if d.geometry == Geometry::Slot {
            "# height_sigma = pile top = max disk-centre y + 0.5; added_mass_M = total disk mass; apparent_mass_M = floor force / g at the end of each insertion's run"
        } else {
            "# height_sigma = pile top = max grain-centre z + 0.5; added_mass_M = grains; apparent_mass_M = floor force / g at the end of each insertion's run"
        }
    );
    o.push_str("series,geometry,diameter_sigma,height_sigma,added_mass_M,apparent_mass_M\n");
    for r in &log.records {
        let _ = writeln!(
            o,
            "{series},{},{},{},{},{}",
            d.geometry,
            d.diameter,
            r.top,
            r.added_mass(),
            r.base_fz
        );
    }
    Ok(o)
}

/// One grain touching the side wall in a dump.
#[derive(Debug, Clone, PartialEq)]
pub struct WallContact {
    /// Atom id.
    pub id: u64,
    /// Centre height z (σ).
    pub z: f64,
    /// Vertical wall force on the grain (Mg), + = up.
    pub fz: f64,
    /// Inward normal wall force (Mg).
    pub fn_: f64,
    /// Azimuthal wall friction (Mg).
    pub fphi: f64,
}

/// One wall-force dump.
#[derive(Debug, Clone, PartialEq)]
pub struct Dump {
    /// File name as in the log.
    pub file: String,
    /// Requested fill height (σ).
    pub h: f64,
    /// Timestep of the dump.
    pub step: u64,
    /// Grains in the dump.
    pub grains: usize,
    /// Pile top from the dump: max(z + radius) (σ).
    pub top: f64,
    /// Grains touching the side wall.
    pub contacts: Vec<WallContact>,
}

/// Parses a `write_dump custom` file from the deck; `name` is used in error locations.
pub fn parse_dump(text: &str, name: &str, h: f64) -> Result<Dump> {
    let lines: Vec<&str> = text.lines().collect();
    let loc = |i: usize| format!("{name}:{}", i + 1);
    let bad = |i: usize, msg: String| {
        Error::input(
            loc(i),
            msg,
            "expected a dump written by the deck's write_dump custom line",
        )
    };
    let find = |tag: &str| lines.iter().position(|l| l.starts_with(tag));
    let ts = find("ITEM: TIMESTEP").ok_or_else(|| bad(0, "no ITEM: TIMESTEP".into()))?;
    let step: u64 = lines
        .get(ts + 1)
        .and_then(|l| l.trim().parse().ok())
        .ok_or_else(|| bad(ts + 1, "bad timestep".into()))?;
    let na =
        find("ITEM: NUMBER OF ATOMS").ok_or_else(|| bad(0, "no ITEM: NUMBER OF ATOMS".into()))?;
    let grains: usize = lines
        .get(na + 1)
        .and_then(|l| l.trim().parse().ok())
        .ok_or_else(|| bad(na + 1, "bad number of atoms".into()))?;
    let ah = find("ITEM: ATOMS").ok_or_else(|| bad(0, "no ITEM: ATOMS".into()))?;
    let cols: Vec<&str> = lines[ah]["ITEM: ATOMS".len()..]
        .split_whitespace()
        .collect();
    let col = |c: &str| {
        cols.iter()
            .position(|x| *x == c)
            .ok_or_else(|| bad(ah, format!("column '{c}' missing")))
    };
    let (ci, cz, cr, cc, cfz, cfn, cfp) = (
        col("id")?,
        col("z")?,
        col("radius")?,
        col("f_side[1]")?,
        col("f_side[4]")?,
        col("v_fn")?,
        col("v_fphi")?,
    );
    let mut top = f64::NEG_INFINITY;
    let mut contacts = Vec::new();
    let mut count = 0;
    for (i, l) in lines.iter().enumerate().skip(ah + 1) {
        if l.trim().is_empty() {
            continue;
        }
        let v: Vec<&str> = l.split_whitespace().collect();
        if v.len() != cols.len() {
            return Err(bad(
                i,
                format!("{} values for {} columns", v.len(), cols.len()),
            ));
        }
        let num = |c: usize| -> Result<f64> {
            v[c].parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| bad(i, format!("'{}' is not a finite number", v[c])))
        };
        let z = num(cz)?;
        top = top.max(z + num(cr)?);
        count += 1;
        if num(cc)? != 0.0 {
            contacts.push(WallContact {
                id: v[ci]
                    .parse()
                    .map_err(|_| bad(i, format!("bad atom id '{}'", v[ci])))?,
                z,
                fz: num(cfz)?,
                fn_: num(cfn)?,
                fphi: num(cfp)?,
            });
        }
    }
    if count != grains {
        return Err(bad(
            na + 1,
            format!("header says {grains} atoms, file has {count}"),
        ));
    }
    Ok(Dump {
        file: name.to_string(),
        h,
        step,
        grains,
        top,
        contacts,
    })
}

/// Reads the dumps named in the log from `dir`.
pub fn read_dumps(log: &Log, dir: &Path) -> Result<Vec<Dump>> {
    if log.dumps.is_empty() {
        return Err(Error::input(
            "--dumps",
            "the log names no dumps (no JANSSEN_DUMP lines)",
            "make the deck with --dump-heights, or drop --dumps/--profile-out",
        ));
    }
    log.dumps
        .iter()
        .map(|d| {
            let p = dir.join(&d.file);
            let text = std::fs::read_to_string(&p).map_err(|e| Error::io(&p, e))?;
            let mut dump = parse_dump(&text, &p.display().to_string(), d.h)?;
            dump.file = d.file.clone();
            Ok(dump)
        })
        .collect()
}

/// One depth bin of a wall-force profile.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileBin {
    /// Depth range [lo, hi) below the pile top (σ).
    pub depth_lo: f64,
    /// Upper end of the depth range (σ).
    pub depth_hi: f64,
    /// Wall-touching grains in the bin.
    pub contacts: usize,
    /// Mean vertical wall friction per wall-touching grain (Mg), + = up (supportive).
    pub mean_fw: f64,
    /// Standard error of that mean (Mg); 0 for one contact.
    pub sem_fw: f64,
    /// Mean of f_t/(μ f_n) over contacts with f_n > 0 (NaN if none or μ = 0).
    pub mobilisation: f64,
}

/// Bins a dump's wall contacts by depth (1σ bins from the top).
pub fn profile(dump: &Dump, mu: f64) -> Vec<ProfileBin> {
    let mut bins: Vec<Vec<&WallContact>> = Vec::new();
    for c in &dump.contacts {
        let depth = (dump.top - c.z).max(0.0);
        let k = depth.floor() as usize;
        if bins.len() <= k {
            bins.resize(k + 1, Vec::new());
        }
        bins[k].push(c);
    }
    bins.iter()
        .enumerate()
        .filter(|(_, b)| !b.is_empty())
        .map(|(k, b)| {
            let n = b.len() as f64;
            let mean = b.iter().map(|c| c.fz).sum::<f64>() / n;
            let sem = if b.len() > 1 {
                (b.iter().map(|c| (c.fz - mean).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt()
            } else {
                0.0
            };
            let ratios: Vec<f64> = b
                .iter()
                .filter(|c| c.fn_ > 0.0 && mu > 0.0)
                .map(|c| (c.fz * c.fz + c.fphi * c.fphi).sqrt() / (mu * c.fn_))
                .collect();
            let mob = if ratios.is_empty() {
                f64::NAN
            } else {
                ratios.iter().sum::<f64>() / ratios.len() as f64
            };
            ProfileBin {
                depth_lo: k as f64,
                depth_hi: k as f64 + 1.0,
                contacts: b.len(),
                mean_fw: mean,
                sem_fw: sem,
                mobilisation: mob,
            }
        })
        .collect()
}

/// The wall-force profile CSV of all dumps.
pub fn profile_csv(log: &Log, dumps: &[Dump], source: &str) -> Result<String> {
    let d = &log.deck;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "# simulated: LAMMPS 3D sequential deposition in a cylinder, log={source}, seed={}, D={} sigma, mu={}; wall forces from fix wall/gran contacts",
        d.seed, d.diameter, d.mu
    );
    let _ = writeln!(
        o,
        "# depth = top - z (top = max z + radius in the dump), 1 sigma bins; mean_fw_Mg = mean vertical side-wall force per wall-touching grain, + = up (supportive), - = compressive; mobilisation = mean f_t/(mu f_n), f_t = sqrt(F_z^2 + F_phi^2)"
    );
    o.push_str("dump,fill_height_sigma,top_sigma,grains,depth_lo_sigma,depth_hi_sigma,depth_mid_sigma,wall_contacts,mean_fw_Mg,sem_fw_Mg,mobilisation\n");
    for dump in dumps {
        for b in profile(dump, d.mu) {
            let _ = writeln!(
                o,
                "{},{},{},{},{},{},{},{},{},{},{}",
                dump.file,
                dump.h,
                dump.top,
                dump.grains,
                b.depth_lo,
                b.depth_hi,
                0.5 * (b.depth_lo + b.depth_hi),
                b.contacts,
                b.mean_fw,
                b.sem_fw,
                b.mobilisation
            );
        }
    }
    Ok(o)
}

#[cfg(test)]
mod tests {
    use super::*;

    const LOG: &str = "LAMMPS (29 Sep 2021 - Update 2)\n\
  print \"JANSSEN_RECORD i=${i} n=$(count(all))\"\n\
JANSSEN_DECK geometry=cylinder diameter=4 height=20 mu=0.2 seed=7 drop_height=0 chunk=1 ke_threshold=1e-8 check_every=1000 max_steps=100000\n\
JANSSEN_RECORD i=1 n=1 base_fz=0.999999999 wall_fz=0 top=1.0 steps=3000 settled=1 kepg=1e-9 x=0.1 y=0.2\n\
JANSSEN_RECORD i=2 n=2 base_fz=2.1 wall_fz=-0.1 top=1.7 steps=100000 settled=0 kepg=1e-4 x=0.3 y=-0.2\n\
JANSSEN_DUMP file=wall_h1.dump h=1 i=2 n=2 top=1.7\n";

    #[test]
    fn log_parses_and_echoed_prints_are_ignored() {
        let log = parse_log(LOG, "log").unwrap();
        assert_eq!(log.records.len(), 2);
        assert_eq!(log.deck.seed, 7);
        assert!(!log.records[1].settled);
        assert_eq!(log.records[1].line, 5);
        assert!(!log.done);
        let s = summary(&log);
        // The unsettled record (m_a/m = 1.05) does not count for the maximum.
        assert!((s.max_ratio - 0.999999999).abs() < 1e-15);
        assert_eq!(s.max_ratio_n, 1);
        assert_eq!(s.settled, 1);
        assert!(s.max_balance_error < 1e-8);
    }

    #[test]
    fn bad_field_names_file_and_line() {
        let bad = LOG.replace("base_fz=2.1", "base_fz=abc");
        let e = parse_log(&bad, "run.log").unwrap_err().to_string();
        assert!(e.starts_with("run.log:5:"), "{e}");
        let e = parse_log("nothing here\n", "x.log").unwrap_err();
        assert_eq!(e.exit_code(), 2);
    }

    #[test]
    fn profile_bins_by_depth_with_signs() {
        let text = "ITEM: TIMESTEP\n5000\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS ff ff ff\n-3 3\n-3 3\n-1 25\n\
ITEM: ATOMS id x y z radius f_side[1] f_side[2] f_side[3] f_side[4] v_fn v_fphi\n\
1 1.5 0 0.5 0.5 1 -1 0 0.1 1 0\n2 -1.5 0 0.6 0.5 1 1 0 0.3 1 0\n3 0 0 2.5 0.5 0 0 0 0 0 0\n";
        let d = parse_dump(text, "d", 3.0).unwrap();
        assert_eq!(d.top, 3.0);
        assert_eq!(d.contacts.len(), 2);
        let p = profile(&d, 0.2);
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].depth_lo, 2.0);
        assert!((p[0].mean_fw - 0.2).abs() < 1e-12);
        assert!((p[0].mobilisation - 1.0).abs() < 1e-12);
    }
}

//! Where a deposition's steps go: the summary of the `anatomy.csv` that a run writes with
//! `[output] anatomy = true` (one row per relaxation: the fall of the new grains, their
//! bounces, the tail; when each candidate equilibrium rule first held; who holds the energy
//! left at the end). Per run: the share of relaxations that hit the step cap, the median
//! steps of each phase, and per candidate rule the share of relaxations in which it held
//! and what the run would cost under it (each relaxation stopped at the first check at which
//! the rule held, or at the cap), relative to what it cost.

use crate::dem::protocols::relax::{CLASSES, PROBES};
use crate::error::{Error, Result};
use crate::io::write_atomic;
use std::path::{Path, PathBuf};

/// One row of `anatomy.csv`, by column name.
#[derive(Debug, Clone)]
struct Row {
    steps: u64,
    settled: u8,
    fall: Option<u64>,
    bounces: Option<u64>,
    rest: std::collections::BTreeMap<String, String>,
}

/// The anatomy of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunAnatomy {
    /// Run folder.
    pub dir: PathBuf,
    /// Relaxations.
    pub relaxations: usize,
    /// Share of relaxations stopped at the cap.
    pub capped: f64,
    /// Share of all steps spent in capped relaxations.
    pub capped_steps: f64,
    /// Median steps of the fall (until a new grain first touches anything).
    pub fall: f64,
    /// Median steps from the end of the fall to the end of the bounces (translational KE per
    /// grain below 1e-6); relaxations whose bounces never ended are left out.
    pub bounces: f64,
    /// Median steps from the end of the bounces to the end of the relaxation (settled ones).
    pub tail: f64,
    /// Per candidate rule ([`PROBES`]): (share of relaxations in which it held, cost of the
    /// run under it relative to the run's cost, median steps when it held).
    pub probes: Vec<(String, f64, f64, f64)>,
    /// Mean shares of the residual KE at the cap: per class ([`CLASSES`]) translational and
    /// rotational.
    pub residual: Vec<(String, f64, f64)>,
    /// Median translational and rotational KE per grain at the cap.
    pub residual_ke: (f64, f64),
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Reads and summarises `dir/anatomy.csv`; `check_every` rounds a rule's first observation up
/// to the check at which the relaxation would have stopped.
pub fn run_anatomy(dir: &Path, check_every: u64) -> Result<RunAnatomy> {
    let path = dir.join("anatomy.csv");
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    let mut rd = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let bad = |k: usize, what: String| {
        Error::input(
            format!("{}: row {}", path.display(), k + 1),
            what,
            "anatomy.csv is written by a deposition with [output] anatomy = true",
        )
    };
    let head = rd
        .headers()
        .map_err(|e| bad(0, format!("no header: {e}")))?
        .clone();
    for key in ["steps", "settled", "fall", "bounces"] {
        if !head.iter().any(|h| h == key) {
            return Err(bad(0, format!("no column {key}")));
        }
    }
    let mut rows: Vec<Row> = vec![];
    for (k, rec) in rd.records().enumerate() {
        let rec = rec.map_err(|e| bad(k, e.to_string()))?;
        let rest: std::collections::BTreeMap<String, String> = head
            .iter()
            .zip(rec.iter())
            .map(|(h, v)| (h.to_string(), v.to_string()))
            .collect();
        let int = |key: &str| -> Result<Option<u64>> {
            match rest.get(key).map(|v| v.as_str()) {
                None | Some("") => Ok(None),
                Some(v) => v
                    .parse()
                    .map(Some)
                    .map_err(|_| bad(k, format!("{key} = {v:?} is not a step count"))),
            }
        };
        rows.push(Row {
            steps: int("steps")?.unwrap_or(0),
            settled: int("settled")?.unwrap_or(0) as u8,
            fall: int("fall")?,
            bounces: int("bounces")?,
            rest,
        });
    }
    if rows.is_empty() {
        return Err(Error::input(
            path.display().to_string(),
            "no relaxations",
            "let the run record at least one insertion",
        ));
    }
    let n = rows.len();
    let total: f64 = rows.iter().map(|r| r.steps as f64).sum();
    let cap: Vec<&Row> = rows.iter().filter(|r| r.settled == 0).collect();
    let cap_steps: f64 = cap.iter().map(|r| r.steps as f64).sum();
    let max_steps = rows.iter().map(|r| r.steps).max().unwrap_or(0);
    let num = |r: &Row, k: &str| -> Option<f64> { r.rest.get(k).and_then(|v| v.parse().ok()) };
    let mut probes = vec![];
    for (name, _) in PROBES {
        let key = format!("met_{name}");
        let met: Vec<f64> = rows.iter().filter_map(|r| num(r, &key)).collect();
        let cost: f64 = rows
            .iter()
            .map(|r| match num(r, &key) {
                Some(s) => ((s / check_every as f64).ceil() * check_every as f64).max(s),
                None => r.steps.max(max_steps) as f64,
            })
            .sum();
        probes.push((
            name.to_string(),
            met.len() as f64 / n as f64,
            cost / total,
            median(met),
        ));
    }
    let residual = CLASSES
        .iter()
        .map(|c| {
            let m = |k: String| {
                if cap.is_empty() {
                    f64::NAN
                } else {
                    cap.iter().filter_map(|r| num(r, &k)).sum::<f64>() / cap.len() as f64
                }
            };
            (
                c.to_string(),
                m(format!("share_{c}_trans")),
                m(format!("share_{c}_rot")),
            )
        })
        .collect();
    Ok(RunAnatomy {
        dir: dir.to_path_buf(),
        relaxations: n,
        capped: cap.len() as f64 / n as f64,
        capped_steps: cap_steps / total,
        fall: median(
            rows.iter()
                .filter_map(|r| r.fall.map(|f| f as f64))
                .collect(),
        ),
        bounces: median(
            rows.iter()
                .filter_map(|r| Some((r.bounces? - r.fall?) as f64))
                .collect(),
        ),
        tail: median(
            rows.iter()
                .filter(|r| r.settled == 1)
                .filter_map(|r| Some(r.steps.saturating_sub(r.bounces?) as f64))
                .collect(),
        ),
        probes,
        residual,
        residual_ke: (
            median(cap.iter().filter_map(|r| num(r, "ke_trans")).collect()),
            median(cap.iter().filter_map(|r| num(r, "ke_rot")).collect()),
        ),
    })
}

/// The anatomy of several runs as a Markdown report (phases, candidate rules, residual).
pub fn report(runs: &[RunAnatomy]) -> String {
    let mut t = String::from("| run | relaxations | capped | steps in capped | fall | bounces | tail (settled) |\n|---|---|---|---|---|---|---|\n");
    for r in runs {
        t.push_str(&format!(
            "| {} | {} | {:.0} % | {:.0} % | {:.0} | {:.0} | {:.0} |\n",
            r.dir.display(),
            r.relaxations,
            100.0 * r.capped,
            100.0 * r.capped_steps,
            r.fall,
            r.bounces,
            r.tail
        ));
    }
    t.push_str("\nCandidate rules: share of relaxations in which the rule held before the cap; cost of the run under the rule relative to its cost under its own rule; median steps when it held.\n\n| rule |");
    for r in runs {
        t.push_str(&format!(" {} |", r.dir.display()));
    }
    t.push_str("\n|---|");
    t.push_str(&"---|".repeat(runs.len()));
    t.push('\n');
    for (k, (name, _)) in PROBES.iter().enumerate() {
        t.push_str(&format!("| {name} |"));
        for r in runs {
            let (_, held, cost, med) = &r.probes[k];
            t.push_str(&format!(
                " {:.0} % held, cost {:.2}, median {:.0} |",
                100.0 * held,
                cost,
                med
            ));
        }
        t.push('\n');
    }
    t.push_str("\nAt the cap: mean share of the residual kinetic energy (translational / rotational) by class; median KE per grain.\n\n| run | ");
    t.push_str(&CLASSES.join(" | "));
    t.push_str(" | KE per grain (trans, rot) |\n|---|");
    t.push_str(&"---|".repeat(CLASSES.len() + 1));
    t.push('\n');
    for r in runs {
        t.push_str(&format!("| {} |", r.dir.display()));
        for (_, a, b) in &r.residual {
            t.push_str(&format!(" {:.2} / {:.2} |", a, b));
        }
        t.push_str(&format!(
            " {:.1e}, {:.1e} |\n",
            r.residual_ke.0, r.residual_ke.1
        ));
    }
    t
}

/// Summarises the runs, writes the report to `out` (Markdown) and returns it.
pub fn anatomy_report(dirs: &[PathBuf], check_every: u64, out: Option<&Path>) -> Result<String> {
    let runs = dirs
        .iter()
        .map(|d| run_anatomy(d, check_every))
        .collect::<Result<Vec<_>>>()?;
    let text = report(&runs);
    if let Some(p) = out {
        write_atomic(p, text.as_bytes())?;
    }
    Ok(text)
}

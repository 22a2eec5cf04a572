//! Replicate-aware fits: series with the same geometry and size are replicates (seeds) of one
//! protocol, and the stated uncertainties include the scatter between them.
//!
//! Method: **cluster bootstrap over replicates**. The replicates of each column are pooled into
//! one series and fitted once (the estimate); then, B times, each column's replicates are drawn
//! with replacement (whole seeds, never single readings), pooled and refitted from the estimate
//! by Levenberg–Marquardt. The standard error of a quantity is the standard deviation of its
//! bootstrap values times √(G/(G − 1)) (G replicates of that column: the bootstrap variance of a
//! mean is (G − 1)/G of the usual s²/G), and its intervals are estimate ± t_{G−1} · s.e. with
//! Student's t for G − 1 degrees of freedom. A parameter shared by K columns with N seeds in all
//! uses N/(N − K) and N − K degrees of freedom.
//!
//! Why this and not a fit of the binned seed means weighted by their standard errors: a seed's
//! deviation from the ensemble mean is correlated along the column (a seed with an early wedge
//! stays high over several σ), so neighbouring bins of the seed-mean curve are correlated and a
//! weighted fit that treats them as independent understates the errors of level-like quantities
//! (the excess, F_c); its weights are also themselves estimated from a few seeds each. Resampling
//! whole seeds keeps any correlation inside a seed as it is, needs no binning, works unchanged
//! for joint fits across diameters and for non-linear derived quantities (h_d, the excess). The
//! twin experiment ([`super::twin`], `janssen ensemble twin`) checks the coverage of these
//! intervals on synthetic replicates with such correlated deviations.
//!
//! One replicate of a column: nothing to resample, so the between-seed error is unknown. The
//! fit then reports "between-seed scatter unknown (1 replicate)" and no interval; the
//! within-fit standard error it still shows is only a lower bound.

use super::fitter::{self, FitConfig, FitResult};
use super::models::LawKind;
use super::problem::{FitProblem, Layout, Role};
use super::readings::{fmt_size, seed_from_name, Series};
use super::reverse;
use super::solvers;
use super::stats;
use crate::error::{Error, Result};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::fmt::Write as _;

/// Text shown instead of an interval when a column has a single replicate.
pub const SINGLE_REPLICATE: &str = "between-seed scatter unknown (1 replicate)";

/// Settings of a replicate-aware fit.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ReplicateSettings {
    /// Cluster-bootstrap replicates B.
    pub bootstrap: usize,
    /// Seed of the resampling.
    pub seed: u64,
    /// Also fit every seed alone (for the between-seed / single-fit error ratio).
    pub single_fits: bool,
    /// Threads for the bootstrap refits (0: all cores). The draws come from one RNG in
    /// order and the refits are collected in order, so the result is the same bytes
    /// whatever the thread count.
    #[serde(skip)]
    pub threads: usize,
    /// Show a progress bar over the bootstrap refits (stderr).
    #[serde(skip)]
    pub progress: bool,
}

impl Default for ReplicateSettings {
    fn default() -> Self {
        ReplicateSettings {
            bootstrap: 200,
            seed: 1,
            single_fits: true,
            threads: 0,
            progress: false,
        }
    }
}

/// `f` over `items` on up to `threads` threads (0: all cores), results in input order.
fn map_ordered<T: Sync, R: Send>(
    items: &[T],
    threads: usize,
    f: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    let threads = match threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    }
    .clamp(1, items.len().max(1));
    if threads == 1 {
        return items.iter().map(&f).collect();
    }
    let chunk = items.len().div_ceil(threads);
    std::thread::scope(|sc| {
        let handles: Vec<_> = items
            .chunks(chunk)
            .map(|c| sc.spawn(|| c.iter().map(&f).collect::<Vec<R>>()))
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    })
}

/// A column and its replicates.
#[derive(Debug, Clone, Serialize)]
pub struct Group {
    /// Label of the pooled series (`D=4`).
    pub name: String,
    /// Geometry.
    pub geometry: crate::continuum::Geometry,
    /// Size (σ).
    pub size: f64,
    /// Names of the replicate series.
    pub replicates: Vec<String>,
    /// Readings over all replicates.
    pub n: usize,
}

/// The between-seed uncertainty of a quantity, from the cluster bootstrap.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Between {
    /// Standard error: bootstrap sd × √(G/(G − 1)).
    pub se: f64,
    /// Degrees of freedom of the t quantiles (G − 1, or N − K for shared parameters).
    pub dof: f64,
    /// estimate − t_{dof}(0.8413) · se.
    pub lo68: f64,
    /// estimate + t_{dof}(0.8413) · se.
    pub hi68: f64,
    /// estimate − t_{dof}(0.975) · se.
    pub lo95: f64,
    /// estimate + t_{dof}(0.975) · se.
    pub hi95: f64,
    /// Raw standard deviation of the bootstrap values.
    pub boot_sd: f64,
    /// Bootstrap values used (finite refits).
    pub boot_n: usize,
    /// 2.5% percentile of the bootstrap values (for information; too narrow with few seeds).
    pub pct_lo95: f64,
    /// 97.5% percentile of the bootstrap values.
    pub pct_hi95: f64,
}

/// One fitted or derived quantity with its within-fit and between-seed errors.
#[derive(Debug, Clone, Serialize)]
pub struct Quantity {
    /// Parameter name (`xi`, `h_a`, `h_star`, `f_c`, `k`, ...) or derived (`h_d`, `excess`).
    pub name: String,
    /// The column (`D=4`) for per-column quantities; None for a parameter shared by all.
    pub group: Option<String>,
    /// Estimate from the pooled fit.
    pub value: f64,
    /// The pooled fit's own standard error (readings treated as independent).
    pub within_se: Option<f64>,
    /// Replicates behind it (the fewest over the columns for a shared parameter).
    pub replicates: usize,
    /// Between-seed uncertainty; None when unknown (a single replicate) or not bootstrapped.
    pub between: Option<Between>,
    /// Flags (`between-seed scatter unknown (1 replicate)`, identifiability flags of the fit).
    pub flags: Vec<String>,
}

/// A quantity fitted seed by seed.
#[derive(Debug, Clone, Serialize)]
pub struct Scatter {
    /// Quantity name.
    pub name: String,
    /// Column.
    pub group: String,
    /// Seeds fitted alone (successfully).
    pub seeds: usize,
    /// Per-seed estimates, in replicate order.
    pub values: Vec<f64>,
    /// Each single-seed fit's own standard error.
    pub own_se: Vec<f64>,
    /// Mean of the per-seed estimates.
    pub mean: f64,
    /// Standard deviation of the per-seed estimates (the scatter between seeds).
    pub sd_between: Option<f64>,
    /// Median of the single fits' own standard errors.
    pub median_own_se: f64,
    /// sd_between / median_own_se: how much larger the real scatter is than a single run's fit
    /// error.
    pub ratio: Option<f64>,
}

/// A finished replicate-aware fit.
#[derive(Debug, Clone, Serialize)]
pub struct ReplicateFit {
    /// Method name.
    pub method: String,
    /// Settings.
    pub settings: ReplicateSettings,
    /// The law.
    pub law: LawKind,
    /// The columns and their replicates.
    pub groups: Vec<Group>,
    /// The pooled fit (one series per column).
    pub pooled: FitResult,
    /// Quantities with both kinds of error.
    pub quantities: Vec<Quantity>,
    /// Bootstrap refits that failed (left out).
    pub bootstrap_failed: usize,
    /// Seed-by-seed fits, per quantity and column.
    pub scatter: Vec<Scatter>,
    /// Warnings for the reader.
    pub warnings: Vec<String>,
}

/// The keys of a replicate fit's JSON report (a [`ReplicateFit`], or a list of them, as
/// `janssen ensemble fit --out` and `janssen ensemble summary --json` write it) that a model is
/// built from, read by name: a missing key is an input error naming it.
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
pub struct ReplicateReportIn {
    /// The columns ([`Group`]).
    pub groups: Vec<GroupIn>,
    /// The pooled fit ([`FitResult`]).
    pub pooled: PooledIn,
}

/// A column of the report ([`Group`]).
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
pub struct GroupIn {
    /// Label of the pooled series (`D=4`).
    pub name: String,
    /// Size (σ).
    pub size: f64,
}

/// The pooled fit of the report ([`FitResult`]): its fixed and fitted parameters.
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
pub struct PooledIn {
    /// Fixed parameters (name, value; a NaN was written `null`).
    pub fixed: Vec<(String, Option<f64>)>,
    /// Fitted parameters.
    pub params: Vec<PooledParamIn>,
}

/// A fitted parameter of the report ([`fitter::Estimate`]).
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
pub struct PooledParamIn {
    /// Parameter name.
    pub name: String,
    /// Series of a per-series entry (None for a shared parameter).
    #[serde(default)]
    pub series: Option<String>,
    /// Best value (a NaN was written `null`).
    #[serde(deserialize_with = "crate::io::typed::present")]
    pub value: Option<f64>,
}

/// What to do about a damaged replicate-fit report.
pub const REPORT_HINT: &str = "give the JSON report of janssen ensemble fit --out";

/// Reads a replicate fit's JSON report: one fit, or a list of fits.
pub fn read_reports(path: &std::path::Path) -> Result<Vec<ReplicateReportIn>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let origin = path.display().to_string();
    if text.trim_start().starts_with('[') {
        crate::io::typed::parse_json(&text, &origin, REPORT_HINT)
    } else {
        Ok(vec![crate::io::typed::parse_json(
            &text,
            &origin,
            REPORT_HINT,
        )?])
    }
}

impl ReplicateFit {
    /// The quantity `name` of column `group` (a shared parameter matches every column).
    pub fn get(&self, name: &str, group: &str) -> Option<&Quantity> {
        self.quantities
            .iter()
            .find(|q| q.name == name && q.group.as_deref() == Some(group))
            .or_else(|| {
                self.quantities
                    .iter()
                    .find(|q| q.name == name && q.group.is_none())
            })
    }
}

/// Where a quantity comes from.
#[derive(Debug, Clone)]
enum Source {
    /// θ entry.
    Theta(usize),
    /// Law parameter `param` of group `g` when it is fixed (no error).
    Derived(&'static str),
}

#[derive(Debug, Clone)]
struct QDef {
    name: String,
    group: Option<usize>,
    source: Source,
}

/// Groups series by (geometry, size), in order of first appearance: the member indices.
pub fn group_indices(series: &[Series]) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = Vec::new();
    for (i, s) in series.iter().enumerate() {
        match out.iter_mut().find(|g| series[g[0]].column == s.column) {
            Some(g) => g.push(i),
            None => out.push(vec![i]),
        }
    }
    out
}

/// The replicates `members` of one column as one series named `D=<size>`.
fn pool(series: &[Series], members: &[usize]) -> Series {
    let first = &series[members[0]];
    let mut s = Series {
        name: format!("D={}", fmt_size(first.column.size)),
        column: first.column,
        points: Vec::new(),
        source: first.source.clone(),
        heights_derived: first.heights_derived,
        masses_derived: first.masses_derived,
        grain: None,
    };
    for &m in members {
        s.points.extend_from_slice(&series[m].points);
    }
    s
}

fn quantity_defs(kind: LawKind, layout: &Layout, groups: usize) -> Vec<QDef> {
    let mut v = Vec::new();
    for (i, (pi, s)) in layout.origin.iter().enumerate() {
        v.push(QDef {
            name: layout.params[*pi].name.to_string(),
            group: *s,
            source: Source::Theta(i),
        });
    }
    if kind == LawKind::Reverse {
        for g in 0..groups {
            // Fixed h_a / h* still belong in the table (with no error of their own).
            for p in ["h_a", "h_star"] {
                let fixed = layout
                    .params
                    .iter()
                    .any(|q| q.name == p && q.role == Role::Fixed);
                if fixed {
                    v.push(QDef {
                        name: p.into(),
                        group: Some(g),
                        source: Source::Derived(p),
                    });
                }
            }
            for d in ["h_d", "excess"] {
                v.push(QDef {
                    name: d.into(),
                    group: Some(g),
                    source: Source::Derived(d),
                });
            }
        }
    }
    v
}

/// Value of quantity `q` at θ.
fn evaluate(q: &QDef, theta: &[f64], layout: &Layout, pooled: &[Series], rtol: f64) -> Option<f64> {
    match &q.source {
        Source::Theta(i) => Some(theta[*i]),
        Source::Derived(what) => {
            let g = q.group?;
            let mut t = theta.to_vec();
            layout.project(&mut t);
            let values = layout.values(&t, g);
            match *what {
                "h_a" | "h_star" => {
                    let i = layout.params.iter().position(|p| p.name == *what)?;
                    Some(values[i])
                }
                _ => {
                    let c = reverse::summary(&values, &pooled[g].column, rtol)?;
                    match *what {
                        "h_d" => c.h_d,
                        "excess" => Some(c.excess),
                        _ => None,
                    }
                }
            }
        }
    }
}

/// Within-fit standard error of quantity `q` from a fit's table.
fn within_se(q: &QDef, fit: &FitResult, series_name: &str) -> Option<f64> {
    match &q.source {
        Source::Theta(i) => fit.params.get(*i).map(|p| p.se),
        Source::Derived(what) => match *what {
            "h_a" | "h_star" => Some(0.0),
            _ => fit
                .derived
                .iter()
                .find(|d| d.name == *what && d.series == series_name)
                .and_then(|d| d.se),
        },
    }
}

/// Fits `kind` to `series` treating series of the same column as replicates (module docs).
/// `cfg.starts.per_series` has one entry per input series; its `bootstrap` is ignored (the
/// cluster bootstrap of `rs` replaces the pairs bootstrap).
pub fn fit_replicates(
    kind: LawKind,
    series: &[Series],
    cfg: &FitConfig,
    rs: &ReplicateSettings,
) -> Result<ReplicateFit> {
    if series.is_empty() {
        return Err(Error::input(
            "readings",
            "no series to fit",
            "give readings files",
        ));
    }
    let members = group_indices(series);
    let pooled: Vec<Series> = members.iter().map(|m| pool(series, m)).collect();
    let mut pcfg = cfg.clone();
    pcfg.bootstrap = 0;
    pcfg.starts.per_series = members
        .iter()
        .map(|m| cfg.starts.per_series[m[0]])
        .collect();
    let main = fitter::fit(kind, &pooled, &pcfg)?;
    let layout = main
        .layout
        .clone()
        .ok_or_else(|| Error::runtime("fit returned no layout"))?;
    let theta = main.outcome.theta.clone();
    let defs = quantity_defs(kind, &layout, pooled.len());
    let sizes: Vec<usize> = members.iter().map(|m| m.len()).collect();
    let mut warnings = Vec::new();
    for (g, m) in members.iter().enumerate() {
        if m.len() == 1 {
            warnings.push(format!(
                "{}: {SINGLE_REPLICATE}; its errors below are the single fit's own and understate the real uncertainty",
                pooled[g].name
            ));
        }
    }

    // Cluster bootstrap over replicates.
    let law = kind.build(cfg.rtol);
    let mut samples: Vec<Vec<f64>> = vec![Vec::new(); defs.len()];
    let mut failed = 0;
    let resample = sizes.iter().any(|&g| g >= 2) && rs.bootstrap > 0 && !theta.is_empty();
    if resample {
        let mut rng = ChaCha8Rng::seed_from_u64(rs.seed);
        // every draw first, from the one RNG in order; then the refits, in parallel
        let draws: Vec<Vec<usize>> = (0..rs.bootstrap)
            .map(|_| {
                members
                    .iter()
                    .flat_map(|m| {
                        (0..m.len())
                            .map(|_| m[rng.gen_range(0..m.len())])
                            .collect::<Vec<_>>()
                    })
                    .collect()
            })
            .collect();
        let pb = if rs.progress {
            indicatif::ProgressBar::new(draws.len() as u64).with_message("cluster bootstrap")
        } else {
            indicatif::ProgressBar::hidden()
        };
        let refit = |flat: &Vec<usize>| -> Option<Vec<Option<f64>>> {
            let mut at = 0;
            let drawn: Vec<Series> = members
                .iter()
                .map(|m| {
                    let pick = &flat[at..at + m.len()];
                    at += m.len();
                    pool(series, pick)
                })
                .collect();
            let prob = FitProblem::new(law.as_ref(), drawn, layout.clone(), cfg.loss, cfg.rtol);
            let out = match solvers::refine(&prob, &theta, cfg.solver.tol, cfg.solver.lm_iters) {
                Ok((t, c, _, _)) if c.is_finite() => {
                    let mut t = t;
                    layout.project(&mut t);
                    Some(
                        defs.iter()
                            .map(|q| evaluate(q, &t, &layout, &pooled, cfg.rtol))
                            .collect(),
                    )
                }
                _ => None,
            };
            pb.inc(1);
            out
        };
        for r in map_ordered(&draws, rs.threads, refit) {
            match r {
                Some(vals) => {
                    for (s, v) in samples.iter_mut().zip(vals) {
                        if let Some(v) = v.filter(|v| v.is_finite()) {
                            s.push(v);
                        }
                    }
                }
                None => failed += 1,
            }
        }
        pb.finish_and_clear();
    }

    let total: usize = sizes.iter().sum();
    let quantities = defs
        .iter()
        .enumerate()
        .map(|(k, q)| {
            let value = evaluate(q, &theta, &layout, &pooled, cfg.rtol).unwrap_or(f64::NAN);
            let (g_count, factor, dof, unknown) = match q.group {
                Some(g) => {
                    let n = sizes[g] as f64;
                    (sizes[g], n / (n - 1.0), n - 1.0, sizes[g] < 2)
                }
                None => {
                    let kk = sizes.len() as f64;
                    let n = total as f64;
                    (
                        *sizes.iter().min().unwrap_or(&0),
                        n / (n - kk),
                        n - kk,
                        sizes.iter().any(|&s| s < 2),
                    )
                }
            };
            let gname = q.group.map(|g| pooled[g].name.clone());
            let mut flags = Vec::new();
            if let Source::Theta(i) = q.source {
                flags.extend(main.params[i].flags.iter().cloned());
            }
            let between = if unknown {
                flags.insert(0, SINGLE_REPLICATE.to_string());
                None
            } else {
                let s = &samples[k];
                (s.len() >= 2).then(|| {
                    let boot_sd = stats::sd(s).unwrap_or(f64::NAN);
                    let se = boot_sd * factor.sqrt();
                    let t68 = stats::t_quantile(0.5 + 0.5 * stats::ONE_SIGMA, dof);
                    let t95 = stats::t_quantile(0.975, dof);
                    let iv = super::uncertainty::interval(s);
                    Between {
                        se,
                        dof,
                        lo68: value - t68 * se,
                        hi68: value + t68 * se,
                        lo95: value - t95 * se,
                        hi95: value + t95 * se,
                        boot_sd,
                        boot_n: s.len(),
                        pct_lo95: iv.map(|i| i.lo95).unwrap_or(f64::NAN),
                        pct_hi95: iv.map(|i| i.hi95).unwrap_or(f64::NAN),
                    }
                })
            };
            if let Some(b) = &between {
                if b.se.is_nan() || b.se > value.abs() {
                    flags.push("between-seed s.e. > 100% (not determined by these columns)".into());
                }
            }
            let within = within_se(q, &main, gname.as_deref().unwrap_or(&pooled[0].name));
            Quantity {
                name: q.name.clone(),
                group: gname,
                value,
                within_se: within,
                replicates: g_count,
                between,
                flags,
            }
        })
        .collect();

    // Every seed alone: the scatter between seeds against a single fit's own error.
    let mut scatter = Vec::new();
    if rs.single_fits {
        let mut scfg = cfg.clone();
        scfg.bootstrap = 0;
        scfg.predict_diameters.clear();
        for (g, m) in members.iter().enumerate() {
            if m.len() < 2 {
                continue;
            }
            let mut fits = Vec::new();
            for &i in m {
                scfg.starts.per_series = vec![cfg.starts.per_series[i]];
                if let Ok(f) = fitter::fit(kind, std::slice::from_ref(&series[i]), &scfg) {
                    fits.push((i, f));
                }
            }
            let mut names: Vec<String> = Vec::new();
            for q in &defs {
                if (q.group.is_none() || q.group == Some(g)) && !names.contains(&q.name) {
                    names.push(q.name.clone());
                }
            }
            for name in names {
                let mut values = Vec::new();
                let mut own = Vec::new();
                for (i, f) in &fits {
                    let sname = &series[*i].name;
                    let (v, se) = if let Some(p) = f.params.iter().find(|p| p.name == name) {
                        (Some(p.value), Some(p.se))
                    } else if let Some(d) = f
                        .derived
                        .iter()
                        .find(|d| d.name == name && &d.series == sname)
                    {
                        (Some(d.value), d.se)
                    } else {
                        (None, None)
                    };
                    if let (Some(v), Some(se)) = (v, se) {
                        if v.is_finite() && se.is_finite() {
                            values.push(v);
                            own.push(se);
                        }
                    }
                }
                if values.is_empty() {
                    continue;
                }
                let sd_between = stats::sd(&values);
                let median_own_se = stats::median(&own);
                scatter.push(Scatter {
                    name,
                    group: pooled[g].name.clone(),
                    seeds: values.len(),
                    mean: stats::mean(&values),
                    ratio: sd_between
                        .filter(|_| median_own_se > 0.0)
                        .map(|s| s / median_own_se),
                    values,
                    own_se: own,
                    sd_between,
                    median_own_se,
                });
            }
        }
    }

    let groups = members
        .iter()
        .zip(&pooled)
        .map(|(m, p)| Group {
            name: p.name.clone(),
            geometry: p.column.geometry,
            size: p.column.size,
            replicates: m.iter().map(|&i| series[i].name.clone()).collect(),
            n: p.points.len(),
        })
        .collect();
    Ok(ReplicateFit {
        method: "cluster bootstrap over replicates (whole seeds resampled per column), s.e. × √(G/(G−1)), Student-t intervals".into(),
        settings: *rs,
        law: kind,
        groups,
        pooled: main,
        quantities,
        bootstrap_failed: failed,
        scatter,
        warnings,
    })
}

fn num(v: f64) -> String {
    if !v.is_finite() {
        "—".into()
    } else if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-3 {
        format!("{v:.3e}")
    } else {
        format!("{v:.4}")
    }
}

/// The readable report of a replicate-aware fit.
pub fn report(r: &ReplicateFit) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "replicate-aware fit, law {}: {}", r.law.name(), r.method);
    let _ = writeln!(
        s,
        "  cluster bootstrap: B = {} (seed {}), {} refits failed",
        r.settings.bootstrap, r.settings.seed, r.bootstrap_failed
    );
    for g in &r.groups {
        let seeds: Vec<String> = g
            .replicates
            .iter()
            .map(|n| match seed_from_name(n) {
                Some(k) => format!("seed{k}"),
                None => n.clone(),
            })
            .collect();
        let _ = writeln!(
            s,
            "  {} {} {}σ: {} replicate{} ({}), {} readings{}",
            g.name,
            g.geometry,
            fmt_size(g.size),
            g.replicates.len(),
            if g.replicates.len() == 1 { "" } else { "s" },
            seeds.join(", "),
            g.n,
            if g.replicates.len() == 1 {
                format!(" — {SINGLE_REPLICATE}")
            } else {
                String::new()
            }
        );
    }
    for w in &r.warnings {
        let _ = writeln!(s, "  WARNING: {w}");
    }
    let _ = writeln!(
        s,
        "  pooled fit: χ² = {}, reduced χ² = {} (n = {}, p = {}){}",
        num(r.pooled.outcome.chi2),
        num(r.pooled.reduced_chi2),
        r.pooled.n,
        r.pooled.p,
        if r.pooled.outcome.converged {
            ""
        } else {
            ", NOT converged"
        }
    );
    let _ = writeln!(
        s,
        "  {:<8} {:<7} {:>10} {:>11} {:>4} {:>25} {:>11} {:>7}  flags",
        "quantity",
        "column",
        "value",
        "between se",
        "dof",
        "95% interval (t)",
        "within se",
        "ratio"
    );
    for q in &r.quantities {
        let (bse, dof, iv, ratio) = match &q.between {
            Some(b) => (
                num(b.se),
                format!("{:.0}", b.dof),
                format!("[{}, {}]", num(b.lo95), num(b.hi95)),
                q.within_se
                    .filter(|w| *w > 0.0)
                    .map(|w| format!("{:.1}", b.se / w))
                    .unwrap_or_else(|| "—".into()),
            ),
            None => ("—".into(), "—".into(), "none".into(), "—".into()),
        };
        let _ = writeln!(
            s,
            "  {:<8} {:<7} {:>10} {:>11} {:>4} {:>25} {:>11} {:>7}  {}",
            q.name,
            q.group.as_deref().unwrap_or("shared"),
            num(q.value),
            bse,
            dof,
            iv,
            q.within_se.map(num).unwrap_or_else(|| "—".into()),
            ratio,
            q.flags.join("; ")
        );
    }
    let _ = writeln!(
        s,
        "  (between se: cluster bootstrap; within se: the pooled fit's own covariance error; ratio = between/within)"
    );
    if !r.scatter.is_empty() {
        let _ = writeln!(
            s,
            "  seed by seed (each seed fitted alone): scatter between seeds vs a single fit's own error"
        );
        let _ = writeln!(
            s,
            "  {:<8} {:<7} {:>5} {:>10} {:>10} {:>12} {:>7}  per-seed values",
            "quantity", "column", "seeds", "mean", "sd seeds", "median own", "ratio"
        );
        for c in &r.scatter {
            let vals: Vec<String> = c.values.iter().map(|v| num(*v)).collect();
            let _ = writeln!(
                s,
                "  {:<8} {:<7} {:>5} {:>10} {:>10} {:>12} {:>7}  {}",
                c.name,
                c.group,
                c.seeds,
                num(c.mean),
                c.sd_between.map(num).unwrap_or_else(|| "—".into()),
                num(c.median_own_se),
                c.ratio
                    .map(|x| format!("{x:.1}"))
                    .unwrap_or_else(|| "—".into()),
                vals.join(" ")
            );
        }
    }
    s
}

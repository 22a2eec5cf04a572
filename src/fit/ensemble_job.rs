//! Whole ensemble jobs, from folders of replicate runs to tables and reports: the binned
//! summary with replicate-aware heights per diameter ([`summarise`]), replicate-aware fits per
//! diameter or jointly across diameters ([`fit_dir`]), and the bin-by-bin comparison of two
//! ensembles ([`compare_dirs`]). `janssen ensemble` parses its arguments into an
//! [`EnsembleFitSpec`] and calls one of these; the files are written here, atomically.

use crate::continuum::{Geometry, Params};
use crate::error::{Error, Result};
use crate::fit::ensemble::{self, BinComparison, BinnedCurve, Bins, Ensemble, SummaryRow};
use crate::fit::fitter::{self, FitConfig, StartValues};
use crate::fit::loss::Loss;
use crate::fit::models::LawKind;
use crate::fit::nc;
use crate::fit::problem::{Choices, Weights};
use crate::fit::readings::{fmt_size, Series};
use crate::fit::replicates::{self, ReplicateFit, ReplicateSettings};
use crate::fit::solvers::SolverSettings;
use crate::io::write_atomic;
use std::path::{Path, PathBuf};

/// What a replicate-aware ensemble fit holds, frees and how hard it searches.
#[derive(Debug, Clone, PartialEq)]
pub struct EnsembleFitSpec {
    /// Start values (the paper's simulation set unless changed).
    pub start: Params,
    /// Parameters held fixed: at their start value (`None`) or at a value.
    pub fix: Vec<(String, Option<f64>)>,
    /// Normally fixed parameters to fit as well (phi, a, b).
    pub free: Vec<String>,
    /// Nelder–Mead starts of the pooled fit.
    pub starts: usize,
    /// Nelder–Mead iterations per start.
    pub nm_iters: u64,
    /// Cluster-bootstrap replicates.
    pub bootstrap: usize,
    /// Seed of the starts and of the resampling.
    pub seed: u64,
    /// Relative tolerance of the continuum solver.
    pub rtol: f64,
    /// Also fit every seed alone (the between-seed / single-fit error ratio).
    pub single_fits: bool,
    /// Measured wall contacts (diameter_sigma,n_c_per_sigma,n_c_se): fit a, b of n_c(D) to
    /// them first and hold them there.
    pub nc: Option<PathBuf>,
    /// Show progress bars over the bootstrap refits (stderr).
    pub progress: bool,
}

impl Default for EnsembleFitSpec {
    fn default() -> Self {
        EnsembleFitSpec {
            start: Params::default(),
            fix: vec![],
            free: vec![],
            starts: 8,
            nm_iters: 100,
            bootstrap: 200,
            seed: 1,
            rtol: 1e-8,
            single_fits: true,
            nc: None,
            progress: false,
        }
    }
}

impl EnsembleFitSpec {
    /// The fit configuration for `n_series` replicates with `per_series` parameters per
    /// series (start values: [`EnsembleFitSpec::start`], fixed values applied).
    pub fn config(&self, per_series: &[String], n_series: usize) -> Result<FitConfig> {
        let mut p = self.start;
        for (n, v) in &self.fix {
            if let Some(v) = v {
                p.set(n, *v)?;
            }
        }
        let choices = Choices {
            free: self.free.clone(),
            fix: self.fix.clone(),
            per_series: per_series.to_vec(),
        };
        fitter::check_names(&choices)?;
        if !(self.rtol > 0.0 && self.rtol < 1e-2) {
            return Err(Error::input("--rtol", "must be in (0, 1e-2)", "e.g. 1e-8"));
        }
        Ok(FitConfig {
            choices,
            starts: StartValues {
                per_series: vec![p; n_series],
                z0: p.h_star,
            },
            loss: Loss::default(),
            // the twin experiment validated these intervals with absolute weights
            weights: Some(Weights::Absolute),
            solver: SolverSettings {
                starts: self.starts,
                seed: self.seed,
                nm_iters: self.nm_iters,
                refine: 2,
                tol: 1e-10,
                lm_iters: 200,
            },
            rtol: self.rtol,
            bootstrap: 0,
            bootstrap_seed: self.seed,
            predict_diameters: vec![],
        })
    }

    /// The replicate settings (bootstrap size, seed, single fits).
    pub fn settings(&self) -> ReplicateSettings {
        ReplicateSettings {
            bootstrap: self.bootstrap,
            seed: self.seed,
            single_fits: self.single_fits,
            threads: 0,
            progress: self.progress,
        }
    }

    /// With [`EnsembleFitSpec::nc`] set: fits a, b of n_c(D) to the measured points, holds
    /// them at the fitted values (replacing any fixed a, b) and returns the n_c report.
    pub fn apply_nc(&mut self, geometry: Geometry) -> Result<Option<String>> {
        let Some(path) = self.nc.clone() else {
            return Ok(None);
        };
        let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
        let pts = nc::parse_points(&text, &path.display().to_string())?;
        let f = nc::fit_nc(geometry, &pts)?;
        self.fix.retain(|(n, _)| n != "a" && n != "b");
        self.fix.push(("a".into(), Some(f.a)));
        self.fix.push(("b".into(), Some(f.b)));
        Ok(Some(nc::report(&f, &pts, geometry)))
    }
}

fn series_of(e: &Ensemble) -> Vec<Series> {
    e.replicates.iter().map(|r| r.series.clone()).collect()
}

fn geometry_of(ens: &[Ensemble]) -> Geometry {
    ens.first()
        .map(|e| e.geometry)
        .unwrap_or(Geometry::Cylinder)
}

/// `NAME_{suffix}.csv` next to `out` (`summary.csv` → `summary_bins.csv`).
pub fn sibling(out: &Path, suffix: &str) -> PathBuf {
    let stem = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "summary".into());
    out.with_file_name(format!("{stem}_{suffix}.csv"))
}

/// Writes a JSON report atomically.
pub fn write_json<T: serde::Serialize>(path: &Path, v: &T) -> Result<()> {
    let json = serde_json::to_string_pretty(v)
        .map_err(|e| Error::runtime(format!("cannot serialize the report: {e}")))?;
    write_atomic(path, json.as_bytes())
}

/// What [`summarise`] found and wrote.
#[derive(Debug, Clone)]
pub struct Summary {
    /// The n_c fit's report (with [`EnsembleFitSpec::nc`]).
    pub nc_report: Option<String>,
    /// The binned seed-mean curve per diameter.
    pub curves: Vec<BinnedCurve>,
    /// The replicate fit per diameter (empty without fits).
    pub fits: Vec<ReplicateFit>,
    /// One summary row per diameter.
    pub rows: Vec<SummaryRow>,
    /// The files written.
    pub files: Vec<PathBuf>,
}

impl Summary {
    /// Per diameter: the binned curve and the replicate fit's report.
    pub fn details(&self) -> String {
        let mut t = String::new();
        for (i, c) in self.curves.iter().enumerate() {
            t.push_str(&ensemble::curve_table(c));
            if let Some(f) = self.fits.get(i) {
                t.push_str(&replicates::report(f));
            }
            t.push('\n');
        }
        t
    }

    /// The summary table (the CSV as written).
    pub fn table(&self) -> Result<String> {
        ensemble::summary_csv(&self.rows)
    }
}

/// The binned maximum per diameter and, with `fit`, the replicate-aware heights, from a folder
/// of `D{D}/seed{S}/readings.csv` (or `seed{S}/readings.csv`). Writes `out` (summary.csv),
/// its `_bins.csv` and `_seeds.csv` siblings, and with `json` the fits' JSON report.
pub fn summarise(
    dir: &Path,
    bins: &Bins,
    fit: Option<&EnsembleFitSpec>,
    out: &Path,
    json: Option<&Path>,
) -> Result<Summary> {
    let ens = ensemble::load_dir(dir)?;
    let mut spec = fit.cloned();
    let nc_report = match spec.as_mut() {
        Some(s) => s.apply_nc(geometry_of(&ens))?,
        None => None,
    };
    let (mut curves, mut rows, mut fits) = (vec![], vec![], vec![]);
    for e in &ens {
        let c = ensemble::binned_curve(e, bins);
        let f = match &spec {
            Some(s) => {
                let series = series_of(e);
                let cfg = s.config(&[], series.len())?;
                Some(replicates::fit_replicates(
                    LawKind::Reverse,
                    &series,
                    &cfg,
                    &s.settings(),
                )?)
            }
            None => None,
        };
        rows.push(ensemble::summary_row(&c, f.as_ref()));
        fits.extend(f);
        curves.push(c);
    }
    write_atomic(out, ensemble::summary_csv(&rows)?.as_bytes())?;
    let bins_out = sibling(out, "bins");
    write_atomic(&bins_out, ensemble::bins_csv(&curves)?.as_bytes())?;
    let seeds_out = sibling(out, "seeds");
    write_atomic(&seeds_out, ensemble::seed_bins_csv(&curves)?.as_bytes())?;
    let mut files = vec![out.to_path_buf(), bins_out, seeds_out];
    if let Some(j) = json {
        write_json(j, &fits)?;
        files.push(j.to_path_buf());
    }
    Ok(Summary {
        nc_report,
        curves,
        fits,
        rows,
        files,
    })
}

/// Replicate-aware fits of the ensembles in `dir`: one per diameter, or with `joint` one fit
/// across all diameters with `per_series` parameters per diameter (the paper's fit: shared
/// ξ, h_a, h*, F_c; k per D). Returns the n_c report (with [`EnsembleFitSpec::nc`]) and the
/// fits; with `out`, writes their JSON report.
pub fn fit_dir(
    dir: &Path,
    joint: bool,
    per_series: &[String],
    spec: &EnsembleFitSpec,
    out: Option<&Path>,
) -> Result<(Option<String>, Vec<ReplicateFit>)> {
    let ens = ensemble::load_dir(dir)?;
    let mut spec = spec.clone();
    let nc_report = spec.apply_nc(geometry_of(&ens))?;
    // one fit of every diameter together, or one fit per diameter
    let groups: Vec<(Vec<Series>, &[String])> = if joint {
        vec![(ens.iter().flat_map(series_of).collect(), per_series)]
    } else {
        ens.iter().map(|e| (series_of(e), &[][..])).collect()
    };
    let fits = groups
        .iter()
        .map(|(s, per)| {
            let cfg = spec.config(per, s.len())?;
            replicates::fit_replicates(LawKind::Reverse, s, &cfg, &spec.settings())
        })
        .collect::<Result<Vec<_>>>()?;
    if let Some(p) = out {
        write_json(p, &fits)?;
    }
    Ok((nc_report, fits))
}

/// How to split one ensemble into two halves for [`compare_dirs`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Split {
    /// Odd seeds (1, 3, 5, …) against even seeds (2, 4, 6, …).
    OddEven,
}

impl std::str::FromStr for Split {
    type Err = Error;
    fn from_str(s: &str) -> Result<Split> {
        match s.trim() {
            "odd-even" => Ok(Split::OddEven),
            other => Err(Error::input(
                "--split",
                format!("unknown split '{other}'"),
                "allowed: odd-even",
            )),
        }
    }
}

/// Two ensembles compared bin by bin.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// Names of A and B (folders, or "… odd seeds").
    pub names: [String; 2],
    /// Seed labels of A and B.
    pub seeds: [Vec<String>; 2],
    /// Agreement threshold in combined standard errors.
    pub z_max: f64,
    /// One row per bin both have.
    pub rows: Vec<BinComparison>,
}

impl Comparison {
    /// The seeds line and the bin-by-bin table.
    pub fn report(&self) -> String {
        format!(
            "A: {} ({} seeds: {}); B: {} ({} seeds: {})\n{}",
            self.names[0],
            self.seeds[0].len(),
            self.seeds[0].join(","),
            self.names[1],
            self.seeds[1].len(),
            self.seeds[1].join(","),
            ensemble::comparison_table(&self.rows, &self.names[0], &self.names[1], self.z_max)
        )
    }
}

fn pick(ens: Vec<Ensemble>, d: Option<f64>, what: &str) -> Result<Ensemble> {
    let n = ens.len();
    let mut it = ens
        .into_iter()
        .filter(|e| d.map(|d| (e.diameter - d).abs() < 1e-9).unwrap_or(true));
    let first = it.next();
    if it.next().is_some() || (first.is_none() && d.is_none() && n > 1) {
        return Err(Error::input(
            "--diameter",
            format!("{what} holds several diameters"),
            "choose one with --diameter D",
        ));
    }
    first.ok_or_else(|| {
        Error::input(
            "--diameter",
            format!("{what} has no ensemble at that diameter"),
            "check --diameter",
        )
    })
}

/// Compares ensemble `a` with `b` (or two halves of `a` with `split`) bin by bin at one
/// diameter; with `out`, writes the comparison CSV.
pub fn compare_dirs(
    a: &Path,
    b: Option<&Path>,
    split: Option<Split>,
    diameter: Option<f64>,
    bins: &Bins,
    z_max: f64,
    out: Option<&Path>,
) -> Result<Comparison> {
    let ea = pick(ensemble::load_dir(a)?, diameter, &a.display().to_string())?;
    let (x, y, na, nb) = match (b, split) {
        (Some(b), None) => {
            let eb = pick(ensemble::load_dir(b)?, diameter, &b.display().to_string())?;
            (ea, eb, a.display().to_string(), b.display().to_string())
        }
        (None, Some(Split::OddEven)) => (
            ea.subset(|s| s % 2 == 1),
            ea.subset(|s| s % 2 == 0),
            format!("{} odd seeds", a.display()),
            format!("{} even seeds", a.display()),
        ),
        _ => {
            return Err(Error::input(
                "compare",
                "give two ensembles, or one with --split odd-even",
                "e.g. janssen ensemble compare data/dem3d/lammps-D4 --split odd-even",
            ))
        }
    };
    if (x.diameter - y.diameter).abs() > 1e-9 {
        return Err(Error::input(
            "compare",
            format!(
                "A is D = {}σ but B is D = {}σ",
                fmt_size(x.diameter),
                fmt_size(y.diameter)
            ),
            "compare ensembles of the same column (--diameter D)",
        ));
    }
    let rows = ensemble::compare_curves(
        &ensemble::binned_curve(&x, bins),
        &ensemble::binned_curve(&y, bins),
        z_max,
    )?;
    if let Some(p) = out {
        write_atomic(p, ensemble::comparison_csv(&rows).as_bytes())?;
    }
    let labels = |e: &Ensemble| e.replicates.iter().map(|r| r.label.clone()).collect();
    Ok(Comparison {
        names: [na, nb],
        seeds: [labels(&x), labels(&y)],
        z_max,
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_values_become_start_values_and_nc_replaces_a_b() {
        let mut spec = EnsembleFitSpec {
            fix: vec![("xi".into(), Some(5.6)), ("a".into(), Some(9.0))],
            ..EnsembleFitSpec::default()
        };
        let cfg = spec.config(&["k".into()], 3).unwrap();
        assert_eq!(cfg.starts.per_series.len(), 3);
        assert_eq!(cfg.starts.per_series[0].xi, 5.6);
        assert_eq!(cfg.starts.per_series[0].a, 9.0);
        assert_eq!(cfg.choices.per_series, vec!["k".to_string()]);
        // an unknown name is an input error, not a silently ignored choice
        spec.fix.push(("zeta".into(), None));
        assert_eq!(spec.config(&[], 1).unwrap_err().exit_code(), 2);
        spec.fix.pop();
        // n_c points from a + b law: the fit recovers them and replaces the fixed a
        let dir = std::env::temp_dir().join(format!("janssen-ncspec-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (a, b) = (0.8, 0.7);
        let mut t = String::from("diameter_sigma,n_c_per_sigma,n_c_se\n");
        for d in [3.0, 4.0, 5.0, 6.0, 8.0] {
            let col = crate::continuum::geometry::Column {
                geometry: Geometry::Cylinder,
                size: d,
            };
            let v = col.contacts_per_height(a, b);
            t.push_str(&format!("{d},{v},{}\n", 0.01 * v));
        }
        std::fs::write(dir.join("nc.csv"), t).unwrap();
        spec.nc = Some(dir.join("nc.csv"));
        assert!(spec.apply_nc(Geometry::Cylinder).unwrap().is_some());
        let fixed: Vec<_> = spec
            .fix
            .iter()
            .filter(|(n, _)| n == "a" || n == "b")
            .collect();
        assert_eq!(fixed.len(), 2, "{fixed:?}");
        let get = |n: &str| fixed.iter().find(|(m, _)| m == n).unwrap().1.unwrap();
        assert!((get("a") - a).abs() < 1e-6 && (get("b") - b).abs() < 1e-5);
        std::fs::remove_dir_all(&dir).ok();
    }
}

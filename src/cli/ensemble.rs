//! `janssen ensemble`: ensembles of replicate runs (seeds). `summary` (the binned maximum and
//! the replicate-aware heights per diameter → summary.csv), `compare` (two ensembles bin by
//! bin), `fit` (replicate-aware fits per diameter or jointly across diameters), `twin` (the
//! coverage twin experiment), `nc` (a, b of n_c(D) from measured wall contacts), `mechanism`
//! (the 3D wall tables) and `network` (the 3D force networks). Also the
//! `janssen fit --replicates` mode ([`run_fit_replicates`]).

use crate::cli::util::parse_assignment;
use crate::continuum::{Geometry, Params};
use crate::error::{Error, Result};
use crate::fit::ensemble::{self, Bins, Ensemble};
use crate::fit::fitter::{self, FitConfig, StartValues};
use crate::fit::loss::Loss;
use crate::fit::models::LawKind;
use crate::fit::nc;
use crate::fit::problem::Choices;
use crate::fit::readings::{fmt_size, Readings, Series};
use crate::fit::replicates::{self, ReplicateFit, ReplicateSettings};
use crate::fit::solvers::SolverSettings;
use crate::fit::twin::{self, TwinSpec};
use crate::io::write_atomic;
use std::path::{Path, PathBuf};

/// Arguments of `janssen ensemble`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// What to do.
    #[command(subcommand)]
    pub command: Sub,
}

/// `janssen ensemble` subcommands.
#[derive(Debug, clap::Subcommand)]
pub enum Sub {
    /// Binned maximum and replicate-aware h_a, h*, h_d per diameter → summary.csv (+ per-bin tables).
    Summary(SummaryArgs),
    /// Compare two ensembles bin by bin (difference, combined s.e., |z|), or two halves of one.
    Compare(CompareArgs),
    /// Replicate-aware fit of ensembles (cluster bootstrap over seeds), per diameter or joint.
    Fit(EnsembleFitArgs),
    /// Twin experiment: coverage of the replicate-aware intervals on synthetic replicates.
    Twin(TwinArgs),
    /// Fit a, b of n_c(D) (paper Eq. S-ncd) to measured wall contacts per unit height.
    Nc(NcArgs),
    /// 3D force networks at one D (paper Fig. 2c, d): the strongest 5 % of grain–grain forces
    /// and the share of them leaving the wall downward, per seed and over seeds (network.csv).
    Network(NetworkArgs),
    /// The 3D mechanism from the runs' snapshots: wall friction and mobilisation by depth
    /// (fw_profile.csv), rotation vs translation at the wall (rotation.csv), n_c per D (nc.csv).
    Mechanism(MechanismArgs),
    /// The 3D ensemble figures (Figs. 2a, 3a, 4 analogues) and the slope of ln(excess) vs ln D.
    Figures(FiguresArgs),
    /// The equilibrium threshold study: cost against the change of the binned curve, from
    /// DIR/ke{KE}/seed{S}/ (threshold.csv, threshold_bins.csv).
    Threshold(ThresholdArgs),
    /// The friction sweep: binned curves and maxima per μ from DIR/mu{μ}/seed{S}/
    /// (summary.csv, summary_bins.csv).
    Friction(ThresholdArgs),
}

/// Arguments of `janssen ensemble threshold` and `janssen ensemble friction`.
#[derive(Debug, clap::Args)]
pub struct ThresholdArgs {
    /// Folder with ke{KE}/seed{S}/ (threshold) or mu{μ}/seed{S}/ (friction) runs.
    pub dir: PathBuf,
    /// Bins START:STOP:WIDTH in σ.
    #[arg(long, default_value = "4:16:2")]
    pub bins: String,
    /// Fewest records a seed needs in a bin.
    #[arg(long, default_value_t = 2)]
    pub min_records: usize,
    /// Output folder (default DIR).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Arguments of `janssen ensemble figures`.
#[derive(Debug, clap::Args)]
pub struct FiguresArgs {
    /// Ensemble folder with summary.csv and summary_bins.csv (janssen ensemble summary).
    pub dir: PathBuf,
    /// A LAMMPS ensemble folder to overlay (its summary_bins.csv).
    #[arg(long)]
    pub lammps: Option<PathBuf>,
    /// fw_profile.csv (janssen ensemble mechanism) for the wall-friction figure.
    #[arg(long)]
    pub fw: Option<PathBuf>,
    /// The joint fit's JSON report (janssen ensemble fit --joint --out): model lines.
    #[arg(long)]
    pub fits: Option<PathBuf>,
    /// Friction sweep folder with summary_bins.csv (janssen ensemble friction).
    #[arg(long)]
    pub friction: Option<PathBuf>,
    /// threshold.csv (janssen ensemble threshold).
    #[arg(long)]
    pub threshold: Option<PathBuf>,
    /// Output folder for the SVGs.
    #[arg(long)]
    pub out: PathBuf,
}

/// Arguments of `janssen ensemble network`.
#[derive(Debug, clap::Args)]
pub struct NetworkArgs {
    /// Ensemble folder with D{D}/seed{S}/contacts_h{H}.csv and wall_contacts_h{H}.csv.
    pub dir: PathBuf,
    /// Column diameter [σ].
    #[arg(long, default_value_t = 8.0)]
    pub diameter: f64,
    /// Fill heights of the snapshots [σ] (paper: the anomaly and the Janssen regime).
    #[arg(long, default_value = "10,16")]
    pub heights: String,
    /// Also read the snapshots already written by runs still going (`.tmp-seed{S}` folders).
    #[arg(long)]
    pub unfinished: bool,
    /// Output folder (network.csv, network_seeds.csv, network-D{D}.svg).
    #[arg(long)]
    pub out: PathBuf,
}

/// Arguments of `janssen ensemble mechanism`.
#[derive(Debug, clap::Args)]
pub struct MechanismArgs {
    /// Ensemble folder with D{D}/seed{S}/ runs (e.g. data/dem3d/sweep-diameter).
    pub dir: PathBuf,
    /// Fill heights of the snapshots [σ].
    #[arg(long, default_value = "6,8,10,12,14,16")]
    pub heights: String,
    /// Wall friction coefficient (mobilisation = |f_t|/(mu |f_n|)).
    #[arg(long, default_value_t = 0.2)]
    pub mu: f64,
    /// Output folder (fw_profile.csv, rotation.csv, nc.csv).
    #[arg(long)]
    pub out: PathBuf,
    /// Also a friction sweep folder with mu{μ}/seed{S}/ runs at one diameter
    /// (→ fw_profile_mu.csv, mobilisation with each folder's μ).
    #[arg(long)]
    pub friction: Option<PathBuf>,
    /// Column diameter of the friction sweep [σ].
    #[arg(long, default_value_t = 4.0)]
    pub friction_diameter: f64,
    /// A replicate fit's JSON report (janssen ensemble fit --joint --out): compare its
    /// piecewise ⟨F_w⟩ with the measured wall friction zone by zone (→ fw_band.csv).
    #[arg(long)]
    pub fits: Option<PathBuf>,
}

/// Options of the replicate-aware fits shared by `summary` and `fit`.
#[derive(Debug, Clone, clap::Args)]
pub struct FitOpts {
    /// Hold a parameter at its start value or at VALUE: NAME[=VALUE]. Repeatable.
    #[arg(long, value_name = "NAME[=VALUE]")]
    pub fix: Vec<String>,
    /// Start value NAME=VALUE (xi, h_a, h_star, f_c, k, phi, a, b). Repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Also fit these normally fixed parameters (phi, a, b).
    #[arg(long, value_name = "NAME")]
    pub free: Vec<String>,
    /// Nelder–Mead starts of the pooled fit.
    #[arg(long, default_value_t = 8)]
    pub starts: usize,
    /// Nelder–Mead iterations per start.
    #[arg(long, default_value_t = 100)]
    pub nm_iters: u64,
    /// Cluster-bootstrap replicates.
    #[arg(long, default_value_t = 200)]
    pub bootstrap: usize,
    /// Seed of the starts and of the resampling.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Relative tolerance of the continuum solver.
    #[arg(long, default_value_t = 1e-8)]
    pub rtol: f64,
    /// Skip the seed-by-seed fits (the between-seed / single-fit error ratio).
    #[arg(long)]
    pub no_single: bool,
    /// Measured wall contacts (diameter_sigma,n_c_per_sigma,n_c_se): fit a, b of n_c(D) first
    /// and hold them there.
    #[arg(long)]
    pub nc: Option<PathBuf>,
}

/// With `--nc`: fits a, b of n_c(D) to the measured points and holds them there.
fn apply_nc(opts: &mut FitOpts, g: Geometry, quiet: bool) -> Result<()> {
    let Some(path) = opts.nc.clone() else {
        return Ok(());
    };
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    let pts = nc::parse_points(&text, &path.display().to_string())?;
    let f = nc::fit_nc(g, &pts)?;
    if !quiet {
        print!("{}", nc::report(&f, &pts, g));
    }
    opts.fix
        .retain(|x| !(x.starts_with("a=") || x.starts_with("b=")));
    opts.fix.push(format!("a={}", f.a));
    opts.fix.push(format!("b={}", f.b));
    Ok(())
}

/// Arguments of `janssen ensemble summary`.
#[derive(Debug, clap::Args)]
pub struct SummaryArgs {
    /// Folder with D{D}/seed{S}/readings.csv, or one ensemble folder with seed{S}/readings.csv.
    pub dir: PathBuf,
    /// summary.csv to write (default DIR/summary.csv); the per-bin tables go next to it as
    /// NAME_bins.csv and NAME_seeds.csv.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Bins START:STOP:WIDTH in σ (issue 10: 4:16:2).
    #[arg(long, default_value = "4:16:2")]
    pub bins: String,
    /// Fewest records a seed needs in a bin.
    #[arg(long, default_value_t = 2)]
    pub min_records: usize,
    /// Binned maxima only: no fits (the height columns stay empty).
    #[arg(long)]
    pub no_fit: bool,
    /// Write the replicate fits' JSON report here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Fit options.
    #[command(flatten)]
    pub fit: FitOpts,
}

/// Arguments of `janssen ensemble compare`.
#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    /// Ensemble A (folder as for `summary`).
    pub a: PathBuf,
    /// Ensemble B; omit with --split.
    pub b: Option<PathBuf>,
    /// Compare two halves of A instead: odd-even (seeds 1,3,5,… against 2,4,6,…).
    #[arg(long)]
    pub split: Option<String>,
    /// Only this diameter (σ) when the folders hold several.
    #[arg(long)]
    pub diameter: Option<f64>,
    /// Agreement threshold in combined standard errors.
    #[arg(long, default_value_t = 2.0)]
    pub z_max: f64,
    /// Bins START:STOP:WIDTH in σ.
    #[arg(long, default_value = "4:16:2")]
    pub bins: String,
    /// Fewest records a seed needs in a bin.
    #[arg(long, default_value_t = 2)]
    pub min_records: usize,
    /// Write the comparison CSV here.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Arguments of `janssen ensemble fit`.
#[derive(Debug, clap::Args)]
pub struct EnsembleFitArgs {
    /// Folder with D{D}/seed{S}/readings.csv or seed{S}/readings.csv.
    pub dir: PathBuf,
    /// One joint fit across all diameters (shared ξ, h_a, h*, F_c; --per-series k) instead of
    /// one fit per diameter.
    #[arg(long)]
    pub joint: bool,
    /// Per-diameter parameters of the joint fit.
    #[arg(long, value_name = "NAME", default_value = "k")]
    pub per_series: Vec<String>,
    /// Write the JSON report here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Fit options.
    #[command(flatten)]
    pub fit: FitOpts,
}

/// Arguments of `janssen ensemble twin`.
#[derive(Debug, clap::Args)]
pub struct TwinArgs {
    /// Synthetic ensembles.
    #[arg(long, default_value_t = 200)]
    pub trials: usize,
    /// Replicates per ensemble.
    #[arg(long, default_value_t = 6)]
    pub seeds: usize,
    /// Cluster-bootstrap replicates per ensemble.
    #[arg(long, default_value_t = 100)]
    pub bootstrap: usize,
    /// Column diameter (σ).
    #[arg(long, default_value_t = 4.0)]
    pub diameter: f64,
    /// Reading heights START:STOP:SPACING (σ).
    #[arg(long, default_value = "1:16.5:0.25")]
    pub heights: String,
    /// White record-to-record noise on m_a/m.
    #[arg(long, default_value_t = 0.02)]
    pub white: f64,
    /// Per-seed correlated deviation of m_a/m (s.d.).
    #[arg(long, default_value_t = 0.03)]
    pub correlated: f64,
    /// Correlation length of that deviation (σ).
    #[arg(long, default_value_t = 3.0)]
    pub corr_length: f64,
    /// True parameter NAME=VALUE (default: the paper's simulation set). Repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Hold these at their true value in the fits.
    #[arg(long, value_name = "NAME")]
    pub fix: Vec<String>,
    /// Random seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Write the JSON result here.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Arguments of `janssen ensemble nc`.
#[derive(Debug, clap::Args)]
pub struct NcArgs {
    /// CSV with diameter_sigma,n_c_per_sigma,n_c_se.
    pub file: PathBuf,
    /// Geometry (sets the perimeter P in σ n_c = a P/(1 + b/D)).
    #[arg(long, default_value = "cylinder")]
    pub geometry: String,
}

/// Runs `janssen ensemble`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    match args.command {
        Sub::Summary(a) => summary(a, quiet),
        Sub::Compare(a) => compare(a, quiet),
        Sub::Fit(a) => fit(a, quiet),
        Sub::Twin(a) => run_twin(a, quiet),
        Sub::Nc(a) => run_nc(a, quiet),
        Sub::Network(a) => run_network(a, quiet),
        Sub::Mechanism(a) => run_mechanism(a),
        Sub::Figures(a) => run_figures(a),
        Sub::Threshold(a) => run_threshold(a, quiet),
        Sub::Friction(a) => run_friction(a, quiet),
    }
}

fn parse_bins(text: &str, min_records: usize) -> Result<Bins> {
    let v: Vec<f64> = text
        .split(':')
        .map(|p| p.trim().parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| Error::input("--bins", format!("bad bins '{text}'"), "e.g. --bins 4:16:2"))?;
    if v.len() != 3 {
        return Err(Error::input(
            "--bins",
            format!("bad bins '{text}'"),
            "START:STOP:WIDTH, e.g. --bins 4:16:2",
        ));
    }
    let b = Bins {
        start: v[0],
        stop: v[1],
        width: v[2],
        min_records,
    };
    b.validate()?;
    Ok(b)
}

fn split_names(v: &[String]) -> Vec<String> {
    v.iter()
        .flat_map(|s| s.split(','))
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect()
}

/// A fit configuration from the ensemble options (start values: the paper's simulation set,
/// then `--set` and `--fix NAME=VALUE`).
fn fit_config(o: &FitOpts, per_series: &[String], n_series: usize) -> Result<FitConfig> {
    let mut p = Params::default();
    for s in &o.set {
        let (n, v) = parse_assignment(s, "--set")?;
        p.set(&n, v)?;
    }
    let mut fix = Vec::new();
    for f in &o.fix {
        if f.contains('=') {
            let (n, v) = parse_assignment(f, "--fix")?;
            p.set(&n, v)?;
            fix.push((n, Some(v)));
        } else {
            fix.push((f.trim().to_string(), None));
        }
    }
    let choices = Choices {
        free: split_names(&o.free),
        fix,
        per_series: split_names(per_series),
    };
    fitter::check_names(&choices)?;
    if !(o.rtol > 0.0 && o.rtol < 1e-2) {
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
        weights: Some(crate::fit::problem::Weights::Absolute),
        solver: SolverSettings {
            starts: o.starts,
            seed: o.seed,
            nm_iters: o.nm_iters,
            refine: 2,
            tol: 1e-10,
            lm_iters: 200,
        },
        rtol: o.rtol,
        bootstrap: 0,
        bootstrap_seed: o.seed,
        predict_diameters: vec![],
    })
}

fn settings(o: &FitOpts) -> ReplicateSettings {
    ReplicateSettings {
        bootstrap: o.bootstrap,
        seed: o.seed,
        single_fits: !o.no_single,
    }
}

fn series_of(e: &Ensemble) -> Vec<Series> {
    e.replicates.iter().map(|r| r.series.clone()).collect()
}

fn sibling(out: &Path, suffix: &str) -> PathBuf {
    let stem = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "summary".into());
    out.with_file_name(format!("{stem}_{suffix}.csv"))
}

fn summary(a: SummaryArgs, quiet: bool) -> Result<()> {
    let bins = parse_bins(&a.bins, a.min_records)?;
    let ens = ensemble::load_dir(&a.dir)?;
    let mut a = a;
    let g = ens
        .first()
        .map(|e| e.geometry)
        .unwrap_or(Geometry::Cylinder);
    apply_nc(&mut a.fit, g, quiet)?;
    let mut curves = Vec::new();
    let mut rows = Vec::new();
    let mut fits: Vec<ReplicateFit> = Vec::new();
    for e in &ens {
        let c = ensemble::binned_curve(e, &bins);
        if !quiet {
            print!("{}", ensemble::curve_table(&c));
        }
        let f = if a.no_fit {
            None
        } else {
            let s = series_of(e);
            let cfg = fit_config(&a.fit, &[], s.len())?;
            let f = replicates::fit_replicates(LawKind::Reverse, &s, &cfg, &settings(&a.fit))?;
            if !quiet {
                print!("{}", replicates::report(&f));
            }
            Some(f)
        };
        rows.push(ensemble::summary_row(&c, f.as_ref()));
        if let Some(f) = f {
            fits.push(f);
        }
        curves.push(c);
        if !quiet {
            println!();
        }
    }
    let out = a.out.unwrap_or_else(|| a.dir.join("summary.csv"));
    write_atomic(&out, ensemble::summary_csv(&rows).as_bytes())?;
    let bins_out = sibling(&out, "bins");
    write_atomic(&bins_out, ensemble::bins_csv(&curves).as_bytes())?;
    let seeds_out = sibling(&out, "seeds");
    write_atomic(&seeds_out, ensemble::seed_bins_csv(&curves).as_bytes())?;
    if let Some(j) = &a.json {
        write_json(j, &fits)?;
    }
    if !quiet {
        print!("{}", ensemble::summary_csv(&rows));
        println!(
            "wrote {}, {}, {}",
            out.display(),
            bins_out.display(),
            seeds_out.display()
        );
    }
    Ok(())
}

fn write_json<T: serde::Serialize>(path: &Path, v: &T) -> Result<()> {
    let json = serde_json::to_string_pretty(v)
        .map_err(|e| Error::runtime(format!("cannot serialize the report: {e}")))?;
    write_atomic(path, json.as_bytes())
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

fn compare(a: CompareArgs, quiet: bool) -> Result<()> {
    let bins = parse_bins(&a.bins, a.min_records)?;
    let ea = pick(
        ensemble::load_dir(&a.a)?,
        a.diameter,
        &a.a.display().to_string(),
    )?;
    let (x, y, na, nb) = match (&a.b, a.split.as_deref()) {
        (Some(b), None) => {
            let eb = pick(ensemble::load_dir(b)?, a.diameter, &b.display().to_string())?;
            (ea, eb, a.a.display().to_string(), b.display().to_string())
        }
        (None, Some("odd-even")) => {
            let odd = ea.subset(|s| s % 2 == 1);
            let even = ea.subset(|s| s % 2 == 0);
            (
                odd,
                even,
                format!("{} odd seeds", a.a.display()),
                format!("{} even seeds", a.a.display()),
            )
        }
        (None, Some(other)) => {
            return Err(Error::input(
                "--split",
                format!("unknown split '{other}'"),
                "allowed: odd-even",
            ))
        }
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
    let ca = ensemble::binned_curve(&x, &bins);
    let cb = ensemble::binned_curve(&y, &bins);
    let rows = ensemble::compare_curves(&ca, &cb, a.z_max)?;
    if !quiet {
        let seeds = |e: &Ensemble| {
            e.replicates
                .iter()
                .map(|r| r.label.clone())
                .collect::<Vec<_>>()
                .join(",")
        };
        println!(
            "A: {} ({} seeds: {}); B: {} ({} seeds: {})",
            na,
            x.replicates.len(),
            seeds(&x),
            nb,
            y.replicates.len(),
            seeds(&y)
        );
        print!("{}", ensemble::comparison_table(&rows, &na, &nb, a.z_max));
    }
    if let Some(out) = &a.out {
        write_atomic(out, ensemble::comparison_csv(&rows).as_bytes())?;
        if !quiet {
            println!("wrote {}", out.display());
        }
    }
    Ok(())
}

fn fit(a: EnsembleFitArgs, quiet: bool) -> Result<()> {
    let ens = ensemble::load_dir(&a.dir)?;
    let mut opts = a.fit.clone();
    let g = ens
        .first()
        .map(|e| e.geometry)
        .unwrap_or(Geometry::Cylinder);
    apply_nc(&mut opts, g, quiet)?;
    let mut reports = Vec::new();
    if a.joint {
        let s: Vec<Series> = ens.iter().flat_map(series_of).collect();
        let cfg = fit_config(&opts, &a.per_series, s.len())?;
        let f = replicates::fit_replicates(LawKind::Reverse, &s, &cfg, &settings(&opts))?;
        if !quiet {
            print!("{}", replicates::report(&f));
        }
        reports.push(f);
    } else {
        for e in &ens {
            let s = series_of(e);
            let cfg = fit_config(&opts, &[], s.len())?;
            let f = replicates::fit_replicates(LawKind::Reverse, &s, &cfg, &settings(&opts))?;
            if !quiet {
                print!("{}", replicates::report(&f));
                println!();
            }
            reports.push(f);
        }
    }
    if let Some(out) = &a.out {
        write_json(out, &reports)?;
        if !quiet {
            println!("wrote {}", out.display());
        }
    }
    Ok(())
}

fn run_twin(a: TwinArgs, quiet: bool) -> Result<()> {
    let h = crate::cli::util::parse_step_range(&a.heights, "--heights")?;
    let (h_min, h_max) = (h[0], *h.last().expect("non-empty range"));
    let spacing = if h.len() > 1 { h[1] - h[0] } else { 1.0 };
    let mut truth = Params::default();
    for s in &a.set {
        let (n, v) = parse_assignment(s, "--set")?;
        truth.set(&n, v)?;
    }
    let spec = TwinSpec {
        truth,
        geometry: Geometry::Cylinder,
        diameter: a.diameter,
        seeds: a.seeds,
        h_min,
        h_max,
        spacing,
        white: a.white,
        correlated: a.correlated,
        corr_length: a.corr_length,
        trials: a.trials,
        bootstrap: a.bootstrap,
        seed: a.seed,
        fix: split_names(&a.fix),
        ..TwinSpec::default()
    };
    let r = twin::run_twin(&spec)?;
    if !quiet {
        print!("{}", twin::report(&r));
    }
    if let Some(out) = &a.out {
        write_json(out, &r)?;
        if !quiet {
            println!("wrote {}", out.display());
        }
    }
    Ok(())
}

fn run_nc(a: NcArgs, quiet: bool) -> Result<()> {
    let g: Geometry = a.geometry.parse().map_err(|_| {
        Error::input(
            "--geometry",
            format!("unknown geometry '{}'", a.geometry),
            "allowed: cylinder, slot, square",
        )
    })?;
    let text = std::fs::read_to_string(&a.file).map_err(|e| Error::io(&a.file, e))?;
    let pts = nc::parse_points(&text, &a.file.display().to_string())?;
    let f = nc::fit_nc(g, &pts)?;
    if !quiet {
        print!("{}", nc::report(&f, &pts, g));
    }
    Ok(())
}

fn run_network(a: NetworkArgs, quiet: bool) -> Result<()> {
    let heights = crate::ranges::parse_list(&a.heights, "--heights", false)?;
    let o = crate::dem::studies::network3d::write_network(
        &a.dir,
        a.diameter,
        &heights,
        a.unfinished,
        &a.out,
    )?;
    if !quiet {
        print!("{}", o.study.report());
        match &o.figure {
            Some((s, hs)) => println!("figure: seed {s}, heights {hs:?}"),
            None => println!("no figure: no seed has a snapshot at these heights"),
        }
        for f in &o.files {
            println!("wrote {}", f.display());
        }
    }
    Ok(())
}

/// `janssen fit --replicates`: the replicate-aware fit of the readings `janssen fit` read, with
/// its configuration (`bootstrap` cluster-bootstrap replicates; 0 means 200).
pub fn run_fit_replicates(
    law: LawKind,
    readings: &Readings,
    cfg: &FitConfig,
    bootstrap: usize,
    seed: u64,
    out: Option<&Path>,
    quiet: bool,
) -> Result<()> {
    let rs = ReplicateSettings {
        bootstrap: if bootstrap == 0 { 200 } else { bootstrap },
        seed,
        single_fits: true,
    };
    let f = replicates::fit_replicates(law, &readings.series, cfg, &rs)?;
    if !quiet {
        print!("{}", crate::fit::report::data_header(readings));
        print!("{}", replicates::report(&f));
    }
    if let Some(p) = out {
        write_json(p, &f)?;
        if !quiet {
            println!("wrote {}", p.display());
        }
    }
    Ok(())
}

fn run_mechanism(a: MechanismArgs) -> Result<()> {
    use crate::dem::studies::mechanism;
    let heights = crate::ranges::parse_list(&a.heights, "--heights", false)?;
    std::fs::create_dir_all(&a.out).map_err(|e| Error::io(&a.out, e))?;
    let fw = mechanism::fw_profile(&a.dir, &heights, a.mu)?;
    write_atomic(a.out.join("fw_profile.csv"), fw.as_bytes())?;
    let rot = mechanism::rotation_table(&a.dir, &heights)?;
    write_atomic(a.out.join("rotation.csv"), rot.as_bytes())?;
    let adds = mechanism::seed_additions(&a.dir, &heights)?;
    write_atomic(
        a.out.join("rotation_by_diameter.csv"),
        mechanism::rotation_by_diameter_rows(&adds).as_bytes(),
    )?;
    write_atomic(
        a.out.join("rotation_bins.csv"),
        mechanism::rotation_bins_rows(&adds).as_bytes(),
    )?;
    println!("wrote rotation_by_diameter.csv, rotation_bins.csv (rotation vs translation)");
    let hmax = heights.iter().cloned().fold(0.0, f64::max);
    let nc = mechanism::nc_points(&a.dir, hmax)?;
    write_atomic(a.out.join("nc.csv"), nc.as_bytes())?;
    if let Some(f) = &a.fits {
        let params = crate::dem::studies::ensemble3d::fitted_params(f)?;
        let t = crate::dem::studies::band::fw_zones(&a.dir, &heights, &params, a.mu)?;
        write_atomic(a.out.join("fw_band.csv"), t.as_bytes())?;
        println!("wrote {}", a.out.join("fw_band.csv").display());
        print!("{t}");
    }
    if let Some(f) = &a.friction {
        let t = mechanism::fw_profile_mu(f, a.friction_diameter, &heights)?;
        write_atomic(a.out.join("fw_profile_mu.csv"), t.as_bytes())?;
        println!("wrote {}", a.out.join("fw_profile_mu.csv").display());
    }
    println!(
        "wrote {} ({} rows), rotation.csv, nc.csv",
        a.out.join("fw_profile.csv").display(),
        fw.lines()
            .filter(|l| !l.starts_with('#'))
            .count()
            .saturating_sub(1)
    );
    print!("{rot}");
    Ok(())
}

fn run_figures(a: FiguresArgs) -> Result<()> {
    let inputs = crate::dem::studies::ensemble3d::Inputs {
        dir: a.dir,
        lammps: a.lammps,
        fw: a.fw,
        fits: a.fits,
        friction: a.friction,
        threshold: a.threshold,
    };
    let fit = crate::dem::studies::ensemble3d::figures(&inputs, &a.out)?;
    match fit {
        Some((c, s, se, n)) => println!(
            "ln(excess) vs ln D over {n} diameters: slope {s:.3} ± {se:.3} (c = {c:.4}); -1 is {} two standard errors",
            if (s + 1.0).abs() <= 2.0 * se { "within" } else { "outside" }
        ),
        None => println!("fewer than two diameters with a positive excess: no slope"),
    }
    println!("wrote figures into {}", a.out.display());
    Ok(())
}

/// Writes a study's two tables into `--out` (default DIR) and prints the first.
fn write_tables(
    a: &ThresholdArgs,
    names: [&str; 2],
    tables: (String, String),
    quiet: bool,
) -> Result<()> {
    let out = a.out.clone().unwrap_or_else(|| a.dir.clone());
    std::fs::create_dir_all(&out).map_err(|e| Error::io(&out, e))?;
    write_atomic(out.join(names[0]), tables.0.as_bytes())?;
    write_atomic(out.join(names[1]), tables.1.as_bytes())?;
    print!("{}", tables.0);
    if !quiet {
        println!("wrote {}, {}", out.join(names[0]).display(), names[1]);
    }
    Ok(())
}

fn run_threshold(a: ThresholdArgs, quiet: bool) -> Result<()> {
    use crate::dem::studies::threshold;
    let bins = parse_bins(&a.bins, a.min_records)?;
    let tables = threshold::tables(&threshold::load(&a.dir, &bins)?);
    write_tables(&a, ["threshold.csv", "threshold_bins.csv"], tables, quiet)
}

fn run_friction(a: ThresholdArgs, quiet: bool) -> Result<()> {
    use crate::dem::studies::friction;
    let bins = parse_bins(&a.bins, a.min_records)?;
    let tables = friction::tables(&friction::load(&a.dir, &bins)?);
    write_tables(&a, ["summary.csv", "summary_bins.csv"], tables, quiet)
}

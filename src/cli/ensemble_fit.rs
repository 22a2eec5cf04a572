//! `janssen ensemble summary`, `compare` and `fit`: the replicate-aware fits of ensembles
//! ([`janssen::fit::ensemble_job`]).

use crate::cli::ensemble_bins::{split_names, BinArgs};
use crate::cli::util::parse_assignment;
use janssen::continuum::Params;
use janssen::error::Result;
use janssen::fit::ensemble_job::{self, EnsembleFitSpec, Split};
use janssen::fit::replicates;
use std::path::PathBuf;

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

impl FitOpts {
    /// The library's fit specification (NAME=VALUE flags parsed).
    pub fn spec(&self, quiet: bool) -> Result<EnsembleFitSpec> {
        let mut start = Params::default();
        for s in &self.set {
            let (n, v) = parse_assignment(s, "--set")?;
            start.set(&n, v)?;
        }
        let mut fix = Vec::new();
        for f in &self.fix {
            if f.contains('=') {
                let (n, v) = parse_assignment(f, "--fix")?;
                start.set(&n, v)?;
                fix.push((n, Some(v)));
            } else {
                fix.push((f.trim().to_string(), None));
            }
        }
        Ok(EnsembleFitSpec {
            start,
            fix,
            free: split_names(&self.free),
            starts: self.starts,
            nm_iters: self.nm_iters,
            bootstrap: self.bootstrap,
            seed: self.seed,
            rtol: self.rtol,
            single_fits: !self.no_single,
            nc: self.nc.clone(),
            progress: !quiet,
        })
    }
}

/// Arguments of `janssen ensemble summary`.
#[derive(Debug, clap::Args)]
pub struct SummaryArgs {
    /// Folder with D{D}/seed{S}/readings.csv, `janssen sweep`'s default key=value,seed=S/
    /// folders, or one ensemble folder with seed{S}/readings.csv.
    pub dir: PathBuf,
    /// summary.csv to write (default DIR/summary.csv); the per-bin tables go next to it as
    /// NAME_bins.csv and NAME_seeds.csv.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Height bins.
    #[command(flatten)]
    pub bins: BinArgs,
    /// Binned maxima only: no fits (the height columns stay empty).
    #[arg(long)]
    pub no_fit: bool,
    /// Write the replicate fits' JSON report here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Also draw m_a/m against h per diameter (seed means ± s.e., the bins every seed has)
    /// into this SVG.
    #[arg(long)]
    pub svg: Option<PathBuf>,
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
    pub split: Option<Split>,
    /// Only this diameter (σ) when the folders hold several.
    #[arg(long)]
    pub diameter: Option<f64>,
    /// Agreement threshold in combined standard errors.
    #[arg(long, default_value_t = 2.0)]
    pub z_max: f64,
    /// Height bins.
    #[command(flatten)]
    pub bins: BinArgs,
    /// Write the comparison CSV here.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Arguments of `janssen ensemble fit`.
#[derive(Debug, clap::Args)]
pub struct EnsembleFitArgs {
    /// Folder with D{D}/seed{S}/readings.csv, `janssen sweep`'s default key=value,seed=S/
    /// folders, or seed{S}/readings.csv.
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

/// Runs `janssen ensemble summary`.
pub fn summary(a: SummaryArgs, quiet: bool) -> Result<()> {
    let bins = a.bins.bins()?;
    let spec = if a.no_fit {
        None
    } else {
        Some(a.fit.spec(quiet)?)
    };
    let out = a.out.clone().unwrap_or_else(|| a.dir.join("summary.csv"));
    let s = ensemble_job::summarise(&a.dir, &bins, spec.as_ref(), &out, a.json.as_deref())?;
    if !quiet {
        print!("{}", s.nc_report.as_deref().unwrap_or(""));
        print!("{}", s.details());
    }
    print!("{}", s.table()?);
    if let Some(svg) = &a.svg {
        janssen::figures::ensemble3d::summary_figure(&ensemble_job::sibling(&out, "bins"), svg)?;
    }
    if !quiet {
        let mut names: Vec<String> = s.files.iter().map(|f| f.display().to_string()).collect();
        names.extend(a.svg.iter().map(|f| f.display().to_string()));
        println!("wrote {}", names.join(", "));
    }
    Ok(())
}

/// Runs `janssen ensemble compare`.
pub fn compare(a: CompareArgs, quiet: bool) -> Result<()> {
    let bins = a.bins.bins()?;
    let c = ensemble_job::compare_dirs(
        &a.a,
        a.b.as_deref(),
        a.split,
        a.diameter,
        &bins,
        a.z_max,
        a.out.as_deref(),
    )?;
    print!("{}", c.report());
    if let (Some(out), false) = (&a.out, quiet) {
        println!("wrote {}", out.display());
    }
    Ok(())
}

/// Runs `janssen ensemble fit`.
pub fn fit(a: EnsembleFitArgs, quiet: bool) -> Result<()> {
    let spec = a.fit.spec(quiet)?;
    let per_series = if a.joint {
        split_names(&a.per_series)
    } else {
        vec![]
    };
    let (nc_report, fits) =
        ensemble_job::fit_dir(&a.dir, a.joint, &per_series, &spec, a.out.as_deref())?;
    if !quiet {
        print!("{}", nc_report.as_deref().unwrap_or(""));
    }
    for f in &fits {
        print!("{}", replicates::report(f));
        if !a.joint {
            println!();
        }
    }
    if let (Some(out), false) = (&a.out, quiet) {
        println!("wrote {}", out.display());
    }
    Ok(())
}

//! `janssen ensemble twin` (the coverage twin experiment, [`janssen::fit::twin`]), `nc` (a, b
//! of n_c(D), [`janssen::fit::nc`]) and the `janssen fit --replicates` mode
//! ([`run_fit_replicates`]).

use crate::cli::ensemble_bins::split_names;
use crate::cli::util::parse_assignment;
use janssen::continuum::{Geometry, Params};
use janssen::error::{Error, Result};
use janssen::fit::ensemble_job;
use janssen::fit::fitter::FitConfig;
use janssen::fit::models::LawKind;
use janssen::fit::nc;
use janssen::fit::readings::Readings;
use janssen::fit::replicates::{self, ReplicateSettings};
use janssen::fit::twin::{self, TwinSpec};
use std::path::{Path, PathBuf};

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
    #[arg(long, value_enum, ignore_case = true, default_value_t = Geometry::Cylinder)]
    pub geometry: Geometry,
}

/// Runs `janssen ensemble twin`.
pub fn run_twin(a: TwinArgs, quiet: bool) -> Result<()> {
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
    print!("{}", twin::report(&r));
    if let Some(out) = &a.out {
        ensemble_job::write_json(out, &r)?;
        if !quiet {
            println!("wrote {}", out.display());
        }
    }
    Ok(())
}

/// Runs `janssen ensemble nc`.
pub fn run_nc(a: NcArgs) -> Result<()> {
    let g = a.geometry;
    let text = std::fs::read_to_string(&a.file).map_err(|e| Error::io(&a.file, e))?;
    let pts = nc::parse_points(&text, &a.file.display().to_string())?;
    let f = nc::fit_nc(g, &pts)?;
    print!("{}", nc::report(&f, &pts, g));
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
        threads: 0,
        progress: !quiet,
    };
    let f = replicates::fit_replicates(law, &readings.series, cfg, &rs)?;
    if !quiet {
        print!("{}", janssen::fit::report::data_header(readings));
    }
    print!("{}", replicates::report(&f));
    if let Some(p) = out {
        ensemble_job::write_json(p, &f)?;
        if !quiet {
            println!("wrote {}", p.display());
        }
    }
    Ok(())
}

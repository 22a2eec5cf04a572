//! `janssen ensemble`: ensembles of replicate runs (seeds). `summary` (the binned maximum and
//! the replicate-aware heights per diameter → summary.csv), `compare` (two ensembles bin by
//! bin), `fit` (replicate-aware fits per diameter or jointly across diameters), `twin` (the
//! coverage twin experiment), `nc` (a, b of n_c(D) from measured wall contacts), `mechanism`
//! (the 3D wall tables) and `network` (the 3D force networks). Also the
//! `janssen fit --replicates` mode ([`run_fit_replicates`]).

use crate::cli::util::parse_assignment;
use janssen::continuum::{Geometry, Params};
use janssen::error::{Error, Result};
use janssen::fit::ensemble::Bins;
use janssen::fit::ensemble_job::{self, EnsembleFitSpec, Split};
use janssen::fit::fitter::FitConfig;
use janssen::fit::models::LawKind;
use janssen::fit::nc;
use janssen::fit::readings::Readings;
use janssen::fit::replicates::{self, ReplicateSettings};
use janssen::fit::twin::{self, TwinSpec};
use janssen::io::write_atomic;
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
    /// Where the steps of depositions go (fall, bounces, tail; candidate equilibrium rules;
    /// residual energy at the cap), from runs made with `--set output.anatomy=true`.
    Anatomy(AnatomyArgs),
}

/// Arguments of `janssen ensemble threshold` and `janssen ensemble friction`.
#[derive(Debug, clap::Args)]
pub struct ThresholdArgs {
    /// Folder with ke{KE}/seed{S}/ (threshold) or mu{μ}/seed{S}/ (friction) runs.
    pub dir: PathBuf,
    /// Height bins.
    #[command(flatten)]
    pub bins: BinArgs,
    /// Output folder (default DIR).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// threshold: folder prefix of the levels (`ke` for ke{KE}/, `tol` for the force-balance
    /// rules' tol{TOL}/).
    #[arg(long, default_value = "ke")]
    pub prefix: String,
}

/// Arguments of `janssen ensemble anatomy`.
#[derive(Debug, clap::Args)]
pub struct AnatomyArgs {
    /// Run folders with anatomy.csv (a deposition with `--set output.anatomy=true`).
    #[arg(required = true)]
    pub runs: Vec<PathBuf>,
    /// Steps between equilibrium checks of the runs (rounds each rule's first observation up).
    #[arg(long, default_value_t = 1000)]
    pub check_every: u64,
    /// Write the Markdown report here too.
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

impl FitOpts {
    /// The library's fit specification (NAME=VALUE flags parsed).
    fn spec(&self, quiet: bool) -> Result<EnsembleFitSpec> {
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
    /// Geometry (sets the perimeter P in σ n_c = a P/(1 + b/D)): cylinder, slot, square.
    #[arg(long, default_value = "cylinder")]
    pub geometry: Geometry,
}

/// Runs `janssen ensemble`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    match args.command {
        Sub::Summary(a) => summary(a, quiet),
        Sub::Compare(a) => compare(a, quiet),
        Sub::Fit(a) => fit(a, quiet),
        Sub::Twin(a) => run_twin(a, quiet),
        Sub::Nc(a) => run_nc(a),
        Sub::Network(a) => run_network(a, quiet),
        Sub::Mechanism(a) => run_mechanism(a, quiet),
        Sub::Figures(a) => run_figures(a, quiet),
        Sub::Threshold(a) => run_threshold(a, quiet),
        Sub::Friction(a) => run_friction(a, quiet),
        Sub::Anatomy(a) => {
            let t = janssen::analysis::anatomy::anatomy_report(
                &a.runs,
                a.check_every,
                a.out.as_deref(),
            )?;
            print!("{t}");
            Ok(())
        }
    }
}

/// The height bins of the ensemble subcommands.
#[derive(Debug, Clone, clap::Args)]
pub struct BinArgs {
    /// Height bins START:STOP:WIDTH in σ: 2σ bins from 4σ to 16σ, as in the shipped summaries.
    #[arg(
        long = "bins",
        value_name = "START:STOP:WIDTH",
        default_value = "4:16:2"
    )]
    pub spec: String,
    /// Fewest records a seed needs in a bin.
    #[arg(long, default_value_t = 2)]
    pub min_records: usize,
}

impl BinArgs {
    /// The bins, validated.
    fn bins(&self) -> Result<Bins> {
        let text = &self.spec;
        let v: Vec<f64> = text
            .split(':')
            .map(|p| p.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| {
                Error::input("--bins", format!("bad bins '{text}'"), "e.g. --bins 4:16:2")
            })?;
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
            min_records: self.min_records,
        };
        b.validate()?;
        Ok(b)
    }
}

fn split_names(v: &[String]) -> Vec<String> {
    v.iter()
        .flat_map(|s| s.split(','))
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect()
}

fn summary(a: SummaryArgs, quiet: bool) -> Result<()> {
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
    print!("{}", s.table());
    if !quiet {
        let names: Vec<String> = s.files.iter().map(|f| f.display().to_string()).collect();
        println!("wrote {}", names.join(", "));
    }
    Ok(())
}

fn compare(a: CompareArgs, quiet: bool) -> Result<()> {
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

fn fit(a: EnsembleFitArgs, quiet: bool) -> Result<()> {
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
    print!("{}", twin::report(&r));
    if let Some(out) = &a.out {
        ensemble_job::write_json(out, &r)?;
        if !quiet {
            println!("wrote {}", out.display());
        }
    }
    Ok(())
}

fn run_nc(a: NcArgs) -> Result<()> {
    let g = a.geometry;
    let text = std::fs::read_to_string(&a.file).map_err(|e| Error::io(&a.file, e))?;
    let pts = nc::parse_points(&text, &a.file.display().to_string())?;
    let f = nc::fit_nc(g, &pts)?;
    print!("{}", nc::report(&f, &pts, g));
    Ok(())
}

fn run_network(a: NetworkArgs, quiet: bool) -> Result<()> {
    let heights = janssen::ranges::parse_list(&a.heights, "--heights", false)?;
    let o = janssen::figures::network3d::write_network(
        &a.dir,
        a.diameter,
        &heights,
        a.unfinished,
        &a.out,
    )?;
    print!("{}", o.study.report());
    if !quiet {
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

fn run_mechanism(a: MechanismArgs, quiet: bool) -> Result<()> {
    let say = |t: String| {
        if !quiet {
            println!("{t}");
        }
    };
    use janssen::analysis::mechanism;
    let heights = janssen::ranges::parse_list(&a.heights, "--heights", false)?;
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
    say("wrote rotation_by_diameter.csv, rotation_bins.csv (rotation vs translation)".into());
    let hmax = heights.iter().cloned().fold(0.0, f64::max);
    let nc = mechanism::nc_points(&a.dir, hmax)?;
    write_atomic(a.out.join("nc.csv"), nc.as_bytes())?;
    if let Some(f) = &a.fits {
        let params = janssen::analysis::ensemble3d::fitted_params(f)?;
        let t = janssen::analysis::band::fw_zones(&a.dir, &heights, &params, a.mu)?;
        write_atomic(a.out.join("fw_band.csv"), t.as_bytes())?;
        say(format!("wrote {}", a.out.join("fw_band.csv").display()));
        print!("{t}");
    }
    if let Some(f) = &a.friction {
        let t = mechanism::fw_profile_mu(f, a.friction_diameter, &heights)?;
        write_atomic(a.out.join("fw_profile_mu.csv"), t.as_bytes())?;
        say(format!(
            "wrote {}",
            a.out.join("fw_profile_mu.csv").display()
        ));
    }
    say(format!(
        "wrote {} ({} rows), rotation.csv, nc.csv",
        a.out.join("fw_profile.csv").display(),
        fw.lines()
            .filter(|l| !l.starts_with('#'))
            .count()
            .saturating_sub(1)
    ));
    print!("{rot}");
    Ok(())
}

fn run_figures(a: FiguresArgs, quiet: bool) -> Result<()> {
    let inputs = janssen::figures::ensemble3d::Inputs {
        dir: a.dir,
        lammps: a.lammps,
        fw: a.fw,
        fits: a.fits,
        friction: a.friction,
        threshold: a.threshold,
    };
    let fit = janssen::figures::ensemble3d::figures(&inputs, &a.out)?;
    match fit {
        Some((c, s, se, n)) => println!(
            "ln(excess) vs ln D over {n} diameters: slope {s:.3} ± {se:.3} (c = {c:.4}); -1 is {} two standard errors",
            if (s + 1.0).abs() <= 2.0 * se { "within" } else { "outside" }
        ),
        None => println!("fewer than two diameters with a positive excess: no slope"),
    }
    if !quiet {
        println!("wrote figures into {}", a.out.display());
    }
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
    use janssen::analysis::threshold;
    let bins = a.bins.bins()?;
    let name = if a.prefix == "tol" {
        "force_tol"
    } else {
        "ke_per_grain"
    };
    let tables = threshold::tables_named(&threshold::load_prefix(&a.dir, &a.prefix, &bins)?, name);
    write_tables(&a, ["threshold.csv", "threshold_bins.csv"], tables, quiet)
}

fn run_friction(a: ThresholdArgs, quiet: bool) -> Result<()> {
    use janssen::analysis::friction;
    let bins = a.bins.bins()?;
    let tables = friction::tables(&friction::load(&a.dir, &bins)?);
    write_tables(&a, ["summary.csv", "summary_bins.csv"], tables, quiet)
}

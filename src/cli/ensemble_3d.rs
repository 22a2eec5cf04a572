//! `janssen ensemble mechanism`, `network`, `figures`, `threshold` and `anatomy`:
//! the 3D studies ([`janssen::analysis`]) and their figures ([`janssen::figures`]).

use crate::cli::ensemble_bins::BinArgs;
use janssen::analysis::mechanism_tables::{write_mechanism_tables, MechanismSpec};
use janssen::error::{Error, Result};
use janssen::io::write_atomic;
use std::path::PathBuf;

/// Arguments of `janssen ensemble threshold`.
#[derive(Debug, clap::Args)]
pub struct ThresholdArgs {
    /// Folder with ke{KE}/seed{S}/ (or, with `--prefix tol`, tol{TOL}/seed{S}/) runs.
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

/// Runs `janssen ensemble network`.
pub fn run_network(a: NetworkArgs, quiet: bool) -> Result<()> {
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

/// Runs `janssen ensemble mechanism`.
pub fn run_mechanism(a: MechanismArgs, quiet: bool) -> Result<()> {
    let say = |t: String| {
        if !quiet {
            println!("{t}");
        }
    };
    let spec = MechanismSpec {
        dir: a.dir,
        heights: janssen::ranges::parse_list(&a.heights, "--heights", false)?,
        mu: a.mu,
        out: a.out,
        fits: a.fits,
        friction: a.friction,
        friction_diameter: a.friction_diameter,
    };
    let t = write_mechanism_tables(&spec)?;
    say("wrote rotation_by_diameter.csv, rotation_bins.csv (rotation vs translation)".into());
    if let Some(band) = &t.fw_band {
        say(format!("wrote {}", spec.out.join("fw_band.csv").display()));
        print!("{band}");
    }
    if t.fw_profile_mu {
        say(format!(
            "wrote {}",
            spec.out.join("fw_profile_mu.csv").display()
        ));
    }
    say(format!(
        "wrote {} ({} rows), rotation.csv, nc.csv",
        spec.out.join("fw_profile.csv").display(),
        t.fw_profile_rows()
    ));
    print!("{}", t.rotation);
    Ok(())
}

/// Runs `janssen ensemble figures`.
pub fn run_figures(a: FiguresArgs, quiet: bool) -> Result<()> {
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
    dir: &std::path::Path,
    out: Option<&std::path::Path>,
    names: [&str; 2],
    tables: (String, String),
    quiet: bool,
) -> Result<()> {
    let out = out.unwrap_or(dir).to_path_buf();
    std::fs::create_dir_all(&out).map_err(|e| Error::io(&out, e))?;
    write_atomic(out.join(names[0]), tables.0.as_bytes())?;
    write_atomic(out.join(names[1]), tables.1.as_bytes())?;
    print!("{}", tables.0);
    if !quiet {
        println!("wrote {}, {}", out.join(names[0]).display(), names[1]);
    }
    Ok(())
}

/// Runs `janssen ensemble threshold`.
pub fn run_threshold(a: ThresholdArgs, quiet: bool) -> Result<()> {
    use janssen::analysis::threshold;
    let bins = a.bins.bins()?;
    let name = if a.prefix == "tol" {
        "force_tol"
    } else {
        "ke_per_grain"
    };
    let tables = threshold::tables_named(&threshold::load_prefix(&a.dir, &a.prefix, &bins)?, name)?;
    write_tables(
        &a.dir,
        a.out.as_deref(),
        ["threshold.csv", "threshold_bins.csv"],
        tables,
        quiet,
    )
}

/// Runs `janssen ensemble anatomy`.
pub fn run_anatomy(a: AnatomyArgs) -> Result<()> {
    let t = janssen::analysis::anatomy::anatomy_report(&a.runs, a.check_every, a.out.as_deref())?;
    print!("{t}");
    Ok(())
}

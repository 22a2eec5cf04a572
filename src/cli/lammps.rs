//! `janssen lammps`: write LAMMPS input decks (`deck`) and read LAMMPS logs and dumps back
//! (`ingest`) into the fit toolkit's readings format and wall-force profiles.

use crate::cli::util::parse_list;
use crate::error::{Error, Result};
use crate::io::write_atomic;
use crate::lammps::deck3d::Deck3d;
use crate::lammps::ingest;
use std::path::PathBuf;

/// Arguments of `janssen lammps`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// What to do.
    #[command(subcommand)]
    pub command: Sub,
}

/// `janssen lammps` subcommands.
#[derive(Debug, clap::Subcommand)]
pub enum Sub {
    /// Write a LAMMPS input deck: 3D sequential deposition in a cylinder, or a 2D DEM scene (--scene).
    Deck(DeckArgs),
    /// Read a LAMMPS log (and wall-force dumps) back into readings and wall-force profiles.
    Ingest(IngestArgs),
    /// Figures of ingested runs: m_a/m vs h, and ⟨F_w⟩ vs depth from the dumps next to each log.
    Plot(PlotArgs),
}

/// Arguments of `janssen lammps plot`.
#[derive(Debug, clap::Args)]
pub struct PlotArgs {
    /// LAMMPS logs of janssen decks (their dumps are read from the log's folder).
    #[arg(required = true)]
    pub logs: Vec<PathBuf>,
    /// m_a/m vs h figure (SVG).
    #[arg(long)]
    pub out: PathBuf,
    /// ⟨F_w⟩ vs depth figure (SVG), from every dump named in the logs.
    #[arg(long)]
    pub fw_out: Option<PathBuf>,
}

/// Arguments of `janssen lammps deck`.
#[derive(Debug, clap::Args)]
pub struct DeckArgs {
    /// Cylinder diameter D in grain diameters (3D deck).
    #[arg(long)]
    pub diameter: Option<f64>,
    /// Target fill height H in grain diameters (3D deck).
    #[arg(long)]
    pub height: Option<f64>,
    /// Friction coefficient, grain–grain and grain–wall.
    #[arg(long, default_value_t = 0.2)]
    pub mu: f64,
    /// Seed of the insertion positions (LAMMPS random()).
    #[arg(long, default_value_t = 1)]
    pub seed: u32,
    /// Gap between the pile top and an inserted grain's bottom, in grain diameters.
    #[arg(long, default_value_t = 0.0)]
    pub drop_height: f64,
    /// Grains inserted per cycle.
    #[arg(long, default_value_t = 1)]
    pub chunk: usize,
    /// Fill heights at which to dump per-grain wall forces: `5,10,20` or `START:STOP:N`.
    #[arg(long)]
    pub dump_heights: Option<String>,
    /// Equilibrium threshold on kinetic energy per grain (protocol: 1e-8).
    #[arg(long, default_value_t = 1e-8)]
    pub ke_threshold: f64,
    /// Steps between equilibrium checks.
    #[arg(long, default_value_t = 1000)]
    pub check_every: u64,
    /// Cap on steps per insertion (protocol: 100000).
    #[arg(long, default_value_t = 100_000)]
    pub max_steps: u64,
    /// Deck from a DEM scene file (2D slot or 3D cylinder): a run scene's initial state run for
    /// `protocol.steps` steps with the same law, walls, gravity, dt and fix order as `janssen
    /// simulate` (in.deck + scene.data); a deposit scene's sequential deposition with the
    /// engine's insertions (in.deposit). `--out` is then a folder.
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// With --scene, 3D: cut the domain along z only and balance it (`processors 1 1 *`,
    /// `balance`/`fix balance ... shift z 20 1.0`), LAMMPS's best set-up for a narrow column
    /// under `mpirun` (harmless serially).
    #[arg(long)]
    pub column_decomposition: bool,
    /// Scene overrides for --scene: section.key=value (TOML syntax), repeatable.
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    /// Output deck (stand-alone 3D deck) or folder (--scene; default lammps-scene).
    #[arg(long, default_value = "in.deposit")]
    pub out: PathBuf,
}

/// Arguments of `janssen lammps ingest`.
#[derive(Debug, clap::Args)]
pub struct IngestArgs {
    /// LAMMPS log (or captured screen output) with JANSSEN_RECORD lines.
    pub log: PathBuf,
    /// Folder holding the wall-force dumps named in the log's JANSSEN_DUMP lines.
    #[arg(long)]
    pub dumps: Option<PathBuf>,
    /// Readings CSV to write.
    #[arg(long)]
    pub out: PathBuf,
    /// Wall-force profile CSV (⟨F_w⟩ and f_t/(μ f_n) vs depth); needs --dumps.
    #[arg(long)]
    pub profile_out: Option<PathBuf>,
    /// Series name in the readings (default lammps3d_D<D>_seed<S>).
    #[arg(long)]
    pub series: Option<String>,
    /// Keep only records that met the equilibrium threshold (drop those that hit the step cap).
    #[arg(long)]
    pub settled_only: bool,
}

/// Runs `janssen lammps`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    match args.command {
        Sub::Deck(a) => run_deck(a, quiet),
        Sub::Ingest(a) => run_ingest(a, quiet),
        Sub::Plot(a) => run_plot(a, quiet),
    }
}

fn run_deck(a: DeckArgs, quiet: bool) -> Result<()> {
    // ---- decks from a DEM scene (2D or 3D, run or deposit) ----
    if let Some(scene_path) = &a.scene {
        if a.diameter.is_some() || a.height.is_some() {
            return Err(Error::input(
                "--scene",
                "--scene writes the deck of the scene; --diameter/--height are for the stand-alone cylinder deposition deck",
                "give either --scene SCENE or --diameter D --height H",
            ));
        }
        let scene = crate::dem::Scene::load(scene_path, &a.set)?;
        let dir = if a.out.as_os_str() == "in.deposit" {
            PathBuf::from("lammps-scene")
        } else {
            a.out.clone()
        };
        let cmd = format!(
            "janssen lammps deck --scene {} --out {}{}{}",
            scene_path.display(),
            dir.display(),
            a.set
                .iter()
                .map(|s| format!(" --set {s}"))
                .collect::<String>(),
            if a.column_decomposition {
                " --column-decomposition"
            } else {
                ""
            }
        );
        let deck = crate::lammps::deck_for_scene(&scene, &dir, &cmd, a.column_decomposition)?;
        if !quiet {
            println!("wrote {} ({})", deck.path.display(), deck.summary);
        }
        return Ok(());
    }
    // ---- 3D cylinder deposition ----
    let diameter = a.diameter.ok_or_else(|| {
        Error::input(
            "--diameter",
            "missing cylinder diameter",
            "give --diameter D (grain diameters), e.g. --diameter 4",
        )
    })?;
    let height = a.height.ok_or_else(|| {
        Error::input(
            "--height",
            "missing target fill height",
            "give --height H (grain diameters), e.g. --height 20",
        )
    })?;
    let dump_heights = match &a.dump_heights {
        Some(t) => parse_list(t, "--dump-heights", false)?,
        None => Vec::new(),
    };
    let command = std::iter::once("janssen".to_string())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ");
    let deck = Deck3d {
        diameter,
        height,
        mu: a.mu,
        seed: a.seed,
        drop_height: a.drop_height,
        chunk: a.chunk,
        dump_heights,
        ke_threshold: a.ke_threshold,
        check_every: a.check_every,
        max_steps: a.max_steps,
        command,
    };
    let text = deck.render()?;
    write_atomic(&a.out, text.as_bytes())?;
    if !quiet {
        println!(
            "wrote {} (D = {} σ, H = {} σ, μ = {}, seed {}, at most {} insertions); run: lmp -in {}",
            a.out.display(),
            deck.diameter,
            deck.height,
            deck.mu,
            deck.seed,
            deck.max_cycles(),
            a.out.display()
        );
    }
    Ok(())
}

fn run_ingest(a: IngestArgs, quiet: bool) -> Result<()> {
    let mut log = ingest::parse_log_file(&a.log)?;
    let s = ingest::summary(&log);
    if a.settled_only {
        log.records.retain(|r| r.settled);
        if log.records.is_empty() {
            return Err(Error::input(
                a.log.display().to_string(),
                "no record met the equilibrium threshold",
                "drop --settled-only, or rerun with a larger --max-steps",
            ));
        }
    }
    let series = a
        .series
        .clone()
        .unwrap_or_else(|| ingest::default_series(&log));
    let source = if a.settled_only {
        format!("{} (settled records only)", a.log.display())
    } else {
        a.log.display().to_string()
    };
    let csv = ingest::readings_csv(&log, &source, &series)?;
    write_atomic(&a.out, csv.as_bytes())?;
    if !quiet {
        println!(
            "{}: {} records ({} settled), settled |base + wall − n|/n: median {:.2e}, max {:.2e}; {:.0} steps per grain; max m_a/m (settled) = {:.4} at h = {:.3} σ (n = {}) -> {}{}",
            a.log.display(),
            s.records,
            s.settled,
            s.median_balance_error,
            s.max_balance_error,
            s.steps_per_grain,
            s.max_ratio,
            s.max_ratio_height,
            s.max_ratio_n,
            a.out.display(),
            if a.settled_only {
                format!(" ({} settled records)", log.records.len())
            } else {
                String::new()
            }
        );
    }
    match (&a.dumps, &a.profile_out) {
        (Some(dir), Some(out)) => {
            let dumps = ingest::read_dumps(&log, dir)?;
            let csv = ingest::profile_csv(&log, &dumps, &a.log.display().to_string())?;
            write_atomic(out, csv.as_bytes())?;
            if !quiet {
                println!(
                    "{} dumps from {} -> {}",
                    dumps.len(),
                    dir.display(),
                    out.display()
                );
            }
            Ok(())
        }
        (None, Some(_)) => Err(Error::input(
            "--profile-out",
            "a wall-force profile needs the dumps",
            "add --dumps DIR (the folder where LAMMPS ran)",
        )),
        (Some(_), None) => Err(Error::input(
            "--dumps",
            "dumps given but nowhere to write the profile",
            "add --profile-out fw.csv",
        )),
        (None, None) => Ok(()),
    }
}

fn run_plot(a: PlotArgs, quiet: bool) -> Result<()> {
    use crate::plot::lammps::{ratio_vs_height, wall_force_vs_depth, ProfileSeries, RatioSeries};
    let mut ratios = Vec::new();
    let mut profiles = Vec::new();
    for path in &a.logs {
        let log = ingest::parse_log_file(path)?;
        let d = &log.deck;
        ratios.push(RatioSeries {
            label: format!("D = {}σ, μ = {}, seed {}", d.diameter, d.mu, d.seed),
            points: log
                .records
                .iter()
                .map(|r| (r.top, r.base_fz / r.added_mass(), r.settled))
                .collect(),
        });
        if a.fw_out.is_some() && !log.dumps.is_empty() {
            let dir = path.parent().unwrap_or(std::path::Path::new("."));
            let dir = if dir.as_os_str().is_empty() {
                std::path::Path::new(".")
            } else {
                dir
            };
            for dump in ingest::read_dumps(&log, dir)? {
                profiles.push(ProfileSeries {
                    label: format!("D = {}σ, h = {:.1}σ", d.diameter, dump.top),
                    points: ingest::profile(&dump, d.mu)
                        .iter()
                        .map(|b| (0.5 * (b.depth_lo + b.depth_hi), b.mean_fw, b.sem_fw))
                        .collect(),
                });
            }
        }
    }
    ratio_vs_height(&a.out, &ratios)?;
    if !quiet {
        println!("wrote {}", a.out.display());
    }
    if let Some(out) = &a.fw_out {
        if profiles.is_empty() {
            return Err(Error::input(
                "--fw-out",
                "none of the logs names a wall-force dump",
                "make the decks with --dump-heights and keep the dumps next to the logs",
            ));
        }
        wall_force_vs_depth(out, &profiles)?;
        if !quiet {
            println!("wrote {}", out.display());
        }
    }
    Ok(())
}

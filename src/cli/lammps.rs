//! `janssen lammps`: write LAMMPS input decks (`deck`) and read LAMMPS logs and dumps back
//! (`ingest`) into the fit toolkit's readings format and wall-force profiles.

use crate::cli::util::{parse_range, Text};
use janssen::error::{Error, Result};
use janssen::io::output::{check_dir_path, check_distinct, write_all, Output};
use janssen::lammps::deck3d::Deck3d;
use janssen::lammps::ingest;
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
    /// m_a/m vs h figure (SVG); `-` for stdout.
    #[arg(long)]
    pub out: PathBuf,
    /// ⟨F_w⟩ vs depth figure (SVG), from every dump named in the logs; `-` for stdout.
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
    /// Grains inserted per cycle (with --scene: the scene's protocol.chunk, the engine's
    /// chunked insertions).
    #[arg(long, default_value_t = 1)]
    pub chunk: usize,
    /// Fill heights (σ) at which to dump per-grain wall forces: a list 5,10,20 or
    /// START:STOP:step=S, START:STOP:n=N.
    #[arg(long)]
    pub dump_heights: Option<String>,
    /// Equilibrium threshold on kinetic energy per grain (protocol: 1e-8).
    #[arg(long, default_value = "1e-8")]
    pub ke_threshold: f64,
    /// Steps between equilibrium checks.
    #[arg(long, default_value_t = 1000)]
    pub check_every: u64,
    /// Cap on steps per insertion (protocol: 100000).
    #[arg(long, default_value_t = 100_000)]
    pub max_steps: u64,
    /// Rolling resistance with this rolling friction coefficient μ_r (`pair_style granular`
    /// … `rolling sds k_t γ_t/2 μ_r`; off by default, the paper's law has none).
    #[arg(long)]
    pub mu_r: Option<f64>,
    /// Twisting resistance (`twisting marshall`; off by default).
    #[arg(long)]
    pub twisting: bool,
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
    /// The deck: a file (stand-alone cylinder deposition; default in.deposit; `-` for stdout)
    /// or, with --scene, a folder (default lammps-scene).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Arguments of `janssen lammps ingest`.
#[derive(Debug, clap::Args)]
pub struct IngestArgs {
    /// LAMMPS log (or captured screen output) with JANSSEN_RECORD lines.
    pub log: PathBuf,
    /// Folder holding the wall-force dumps named in the log's JANSSEN_DUMP lines.
    #[arg(long)]
    pub dumps: Option<PathBuf>,
    /// The readings CSV (series,geometry,diameter_sigma,height_sigma,added_mass_M,
    /// apparent_mass_M); `-` for stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Wall-force profile CSV (⟨F_w⟩ and f_t/(μ f_n) vs depth); needs --dumps; `-` for stdout.
    #[arg(long)]
    pub profile_out: Option<PathBuf>,
    /// Print the log's summary as JSON on stdout instead of text.
    #[arg(long)]
    pub json: bool,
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
        let dir = a
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("lammps-scene"));
        check_dir_path("--out", &dir)?;
        // --chunk with --scene: the scene's protocol.chunk (the engine's chunk insertions)
        let mut sets = a.set.clone();
        if a.chunk != 1 {
            sets.push(format!("protocol.chunk={}", a.chunk));
        }
        let scene = janssen::dem::Scene::load(scene_path, &sets)?;
        let cmd = format!(
            "janssen lammps deck --scene {} --out {}{}{}",
            scene_path.display(),
            dir.display(),
            sets.iter()
                .map(|s| format!(" --set {s}"))
                .collect::<String>(),
            if a.column_decomposition {
                " --column-decomposition"
            } else {
                ""
            }
        );
        let deck = janssen::lammps::deck_for_scene(&scene, &dir, &cmd, a.column_decomposition)?;
        if !quiet {
            println!("wrote {} ({})", deck.path.display(), deck.summary);
        }
        return Ok(());
    }
    // ---- 3D cylinder deposition ----
    let out = Output::file(
        "--out",
        a.out
            .as_deref()
            .unwrap_or(std::path::Path::new("in.deposit")),
    )?;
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
        Some(t) => parse_range(t, "--dump-heights")?,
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
        mu_r: a.mu_r,
        twisting: a.twisting,
    };
    let text = deck.render()?;
    out.write(text.as_bytes())?;
    Text {
        to_stderr: out.is_stdout(),
        quiet,
    }
    .chatter(&format!(
        "wrote {} (D = {} σ, H = {} σ, μ = {}, seed {}, at most {} insertions); run: lmp -in {}\n",
        out.describe(),
        deck.diameter,
        deck.height,
        deck.mu,
        deck.seed,
        deck.max_cycles(),
        out.describe()
    ));
    Ok(())
}

fn run_ingest(a: IngestArgs, quiet: bool) -> Result<()> {
    let out = Output::optional("--out", a.out.as_ref())?;
    let profile_out = Output::optional("--profile-out", a.profile_out.as_ref())?;
    let outs: Vec<&Output> = out.iter().chain(profile_out.iter()).collect();
    check_distinct(&outs)?;
    if a.json && outs.iter().any(|o| o.is_stdout()) {
        return Err(Error::input(
            "--json",
            "--json prints on stdout, and so does an output given as -",
            "send the other output to a file, or drop --json",
        ));
    }
    match (&a.dumps, &profile_out) {
        (None, Some(_)) => {
            return Err(Error::input(
                "--profile-out",
                "a wall-force profile needs the dumps",
                "add --dumps DIR (the folder where LAMMPS ran)",
            ))
        }
        (Some(_), None) => {
            return Err(Error::input(
                "--dumps",
                "dumps given but nowhere to write the profile",
                "add --profile-out fw.csv",
            ))
        }
        _ => {}
    }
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
    let dumps = match &a.dumps {
        Some(dir) => Some(ingest::read_dumps(&log, dir)?),
        None => None,
    };
    let text = Text {
        to_stderr: outs.iter().any(|o| o.is_stdout()),
        quiet,
    };
    if a.json {
        let v = serde_json::json!({
            "log": a.log.display().to_string(),
            "series": series,
            "geometry": log.deck.geometry,
            "diameter_sigma": log.deck.diameter,
            "mu": log.deck.mu,
            "seed": log.deck.seed,
            "done": log.done,
            "lammps_version": log.version,
            "summary": s,
            "records_written": log.records.len(),
            "dumps": dumps.as_ref().map(|d| d.len()),
        });
        crate::cli::util::print_out(&format!(
            "{}\n",
            serde_json::to_string_pretty(&v).expect("json")
        ));
    } else {
        text.result(&format!(
            "{}: {} records ({} settled), settled |base + wall − n|/n: median {:.2e}, max {:.2e}; {:.0} steps per grain; max m_a/m (settled) = {:.4} at h = {:.3} σ (n = {}){}{}\n",
            a.log.display(),
            s.records,
            s.settled,
            s.median_balance_error,
            s.max_balance_error,
            s.steps_per_grain,
            s.max_ratio,
            s.max_ratio_height,
            s.max_ratio_n,
            out.as_ref().map(|o| format!(" -> {}", o.describe())).unwrap_or_default(),
            if a.settled_only {
                format!(" ({} settled records)", log.records.len())
            } else {
                String::new()
            }
        ));
        if let (Some(d), Some(dir), Some(p)) = (&dumps, &a.dumps, &profile_out) {
            text.result(&format!(
                "{} dumps from {} -> {}\n",
                d.len(),
                dir.display(),
                p.describe()
            ));
        }
    }
    let mut items = Vec::new();
    if let Some(o) = &out {
        items.push((o, Ok(csv.into_bytes())));
    }
    if let (Some(o), Some(d)) = (&profile_out, &dumps) {
        items.push((
            o,
            ingest::profile_csv(&log, d, &a.log.display().to_string()).map(String::into_bytes),
        ));
    }
    write_all(items)?;
    Ok(())
}

fn run_plot(a: PlotArgs, quiet: bool) -> Result<()> {
    use janssen::plot::lammps::{
        ratio_vs_height_svg, wall_force_vs_depth_svg, ProfileSeries, RatioSeries,
    };
    let out = Output::file("--out", &a.out)?;
    let fw_out = Output::optional("--fw-out", a.fw_out.as_ref())?;
    let outs: Vec<&Output> = std::iter::once(&out).chain(fw_out.iter()).collect();
    check_distinct(&outs)?;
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
    if fw_out.is_some() && profiles.is_empty() {
        return Err(Error::input(
            "--fw-out",
            "none of the logs names a wall-force dump",
            "make the decks with --dump-heights and keep the dumps next to the logs",
        ));
    }
    let mut items = vec![(&out, ratio_vs_height_svg(&ratios).map(String::into_bytes))];
    if let Some(o) = &fw_out {
        items.push((
            o,
            wall_force_vs_depth_svg(&profiles).map(String::into_bytes),
        ));
    }
    let text = Text {
        to_stderr: outs.iter().any(|o| o.is_stdout()),
        quiet,
    };
    for w in write_all(items)? {
        text.chatter(&format!("wrote {w}\n"));
    }
    Ok(())
}

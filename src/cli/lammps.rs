//! `janssen lammps`: write LAMMPS input decks (`deck`) and read LAMMPS logs and dumps back
//! (`ingest`, `plot`: in `lammps_read`) into the fit toolkit's readings format, wall-force
//! profiles and figures.

use crate::cli::lammps_batch::{self, BatchArgs};
use crate::cli::lammps_read::{self, IngestArgs, PlotArgs};
use crate::cli::util::{parse_range, Text};
use janssen::error::{Error, Result};
use janssen::io::output::{check_dir_path, Output};
use janssen::lammps::deck3d::Deck3d;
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
    /// An ensemble of depositions for a cluster: one deck per seed, a Slurm job array and a
    /// sequential script; `janssen lammps ingest DIR` reads the finished tasks back.
    Batch(BatchArgs),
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

/// Runs `janssen lammps`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    match args.command {
        Sub::Deck(a) => run_deck(a, quiet),
        Sub::Ingest(a) => lammps_read::run_ingest(a, quiet),
        Sub::Plot(a) => lammps_read::run_plot(a, quiet),
        Sub::Batch(a) => lammps_batch::run_batch(a, quiet),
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

//! `janssen simulate SCENE --out DIR [--set section.key=value]... [--threads N] [--resume]`:
//! runs a DEM scene (2D disks or 3D spheres, from its `dimension`) through
//! [`janssen::dem::simulate::simulate`] and prints the result.

use janssen::dem::scene::Scene;
use janssen::dem::simulate::{simulate, SimOptions};
use janssen::error::{Error, Result};
use std::path::PathBuf;

/// Arguments of `janssen simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scene file (TOML), e.g. models/scenes/pile.toml or models/scenes/deposit3d-small.toml.
    pub scene: PathBuf,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Override a scene value: --set section.key=value (TOML syntax), repeatable.
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    /// Resume a killed `deposit` run from OUT/checkpoint.bin (a finished run is left as is).
    #[arg(long)]
    pub resume: bool,
    /// Engine threads (default: all cores; 1 = serial). Every count gives the same bytes.
    #[arg(long)]
    pub threads: Option<usize>,
    /// When a deposition writes its checkpoint.
    #[command(flatten)]
    pub checkpoint: CheckpointArgs,
    /// Print the run summary (summary.json) on stdout as JSON.
    #[arg(long)]
    pub json: bool,
    /// Also write a LAMMPS deck (DIR/in.deck + data) that runs protocol.steps steps from the
    /// scene's initial state with the same law, fixes and order (for comparisons and speed).
    #[arg(long, value_name = "DIR")]
    pub lammps_deck: Option<PathBuf>,
}

/// All cores of this machine.
pub fn default_threads() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}

/// Runs `janssen simulate`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    let scene = Scene::load(&args.scene, &args.set)?;
    let threads = args.threads.unwrap_or_else(default_threads);
    if threads == 0 || threads > 1024 {
        return Err(Error::input(
            "--threads",
            format!("{threads} threads"),
            "give 1 (serial) up to the number of cores, e.g. --threads 2",
        ));
    }
    if let Some(dir) = &args.lammps_deck {
        let deck = janssen::lammps::scene_deck(&scene, dir)?;
        if !quiet {
            println!("wrote {}", deck.display());
        }
    }
    let rep = simulate(
        &scene,
        &SimOptions {
            out: args.out.clone(),
            resume: args.resume,
            threads,
            quiet,
            checkpoint: args.checkpoint.policy(),
        },
    )?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&rep.summary).unwrap_or_default()
        );
    } else {
        for l in &rep.lines {
            println!("{l}");
        }
    }
    for n in &rep.notes {
        eprintln!("{n}");
    }
    Ok(())
}

/// Checkpoint cadence of a deposition (`simulate`, `sweep`).
#[derive(Debug, Clone, clap::Args)]
pub struct CheckpointArgs {
    /// Write the checkpoint after every N relaxations (0 = by time only). A killed run resumes
    /// from its last checkpoint with the same bytes as an uninterrupted one.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub checkpoint_every: usize,
    /// Write the checkpoint at the first relaxation T seconds after the last one.
    #[arg(long, value_name = "T", default_value_t = 30.0)]
    pub checkpoint_seconds: f64,
}

impl CheckpointArgs {
    /// The library's policy.
    pub fn policy(&self) -> janssen::dem::simulate::CheckpointPolicy {
        janssen::dem::simulate::CheckpointPolicy {
            every_insertions: self.checkpoint_every,
            every_seconds: self.checkpoint_seconds,
        }
    }
}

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

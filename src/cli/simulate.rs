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
    /// Replace the run already in OUT (finished or killed): the new run is built beside it and
    /// takes its place, so no file of the old run is left. Without it such a folder is refused.
    #[arg(long, conflicts_with = "resume")]
    pub force: bool,
    /// Engine threads (default: all cores on an idle machine, 1 when other jobs already keep
    /// the cores busy; at most the cores). Every count gives the same bytes.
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

/// The cores of this machine.
pub fn cores() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}

/// Runnable processes over the last minute (/proc/loadavg), None where unavailable.
pub fn load_average() -> Option<f64> {
    std::fs::read_to_string("/proc/loadavg")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// Default engine threads for `jobs` runs at once: the cores shared between the jobs, or one
/// per job when other work already keeps the cores busy (load average ≥ cores − ½): the
/// engine's threads meet at spin barriers every step, and a thread waiting for a core that
/// another job holds stalls the others. Measured on this project's 2-core machine at load
/// average 12 (column500.toml, 500 spheres, 4000 steps): 1 thread 0.73 and 0.89 s, 2 threads
/// 6.9 and 5.7 s of wall time (docs/fitting-scale.md).
pub fn default_threads_for(jobs: usize) -> usize {
    let cores = cores();
    let busy = load_average().is_some_and(|l| l >= cores as f64 - 0.5);
    if busy {
        1
    } else {
        (cores / jobs.max(1)).max(1)
    }
}

/// Checks `--threads`: 0 is refused, more than the cores is clamped to the cores with a note
/// (spin barriers on more threads than cores only wait). Returns (threads, note).
pub fn check_threads(requested: Option<usize>, jobs: usize) -> Result<(usize, Option<String>)> {
    let Some(t) = requested else {
        return Ok((default_threads_for(jobs), None));
    };
    if t == 0 {
        return Err(Error::input(
            "--threads",
            "0 threads",
            "give 1 (serial) up to the number of cores, e.g. --threads 2",
        ));
    }
    let cores = cores();
    let per_job = (cores / jobs.max(1)).max(1);
    if t > per_job {
        return Ok((
            per_job,
            Some(format!(
                "note: --threads {t} is more than the {cores} cores of this machine allow{}; using {per_job}",
                if jobs > 1 { format!(" for {jobs} jobs") } else { String::new() }
            )),
        ));
    }
    Ok((t, None))
}

/// Runs `janssen simulate`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    janssen::io::output::check_dir_path("--out", &args.out)?;
    let scene = Scene::load(&args.scene, &args.set)?;
    let (threads, note) = check_threads(args.threads, 1)?;
    if let Some(n) = note {
        eprintln!("{n}");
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
            force: args.force,
            threads,
            quiet,
            checkpoint: args.checkpoint.policy(),
            draw_snapshot: Some(janssen::plot::dem::snapshot),
        },
    )?;
    if args.json {
        print!("{}", rep.summary.text()?);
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

//! `janssen lammps batch`: an ensemble of LAMMPS depositions as a Slurm job array and a
//! sequential script ([`janssen::lammps::batch`]); `janssen lammps ingest DIR` reads it back.

use janssen::error::{Error, Result};
use janssen::lammps::batch::{self, BatchSpec, TaskState};
use std::path::{Path, PathBuf};

/// Arguments of `janssen lammps batch`.
#[derive(Debug, clap::Args)]
pub struct BatchArgs {
    /// The 3D deposit scene (e.g. models/scenes/deposit3d-balanced.toml).
    pub scene: PathBuf,
    /// Scene overrides section.key=value (TOML syntax), repeatable (e.g. container.diameter=29).
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    /// Seeds 1..N, one task each.
    #[arg(long, conflicts_with = "seed_list")]
    pub seeds: Option<u64>,
    /// Or these seeds: 3,5,8.
    #[arg(long, value_delimiter = ',')]
    pub seed_list: Vec<u64>,
    /// MPI tasks per seed (`mpirun -np`).
    #[arg(long, default_value_t = 2)]
    pub np: usize,
    /// Slurm wall-time limit per task.
    #[arg(long, default_value = "48:00:00")]
    pub time: String,
    /// Slurm partition.
    #[arg(long)]
    pub partition: Option<String>,
    /// Slurm job name.
    #[arg(long, default_value = "janssen")]
    pub job_name: String,
    /// The batch folder (seed{S}/in.deposit, seeds.txt, jobs.sbatch, run-all.sh).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `janssen lammps batch`.
pub fn run_batch(a: BatchArgs, quiet: bool) -> Result<()> {
    let seeds: Vec<u64> = match a.seeds {
        Some(n) => (1..=n).collect(),
        None => a.seed_list.clone(),
    };
    let spec = BatchSpec {
        scene: a.scene.clone(),
        sets: a.set.clone(),
        seeds,
        np: a.np,
        time: a.time.clone(),
        partition: a.partition.clone(),
        job_name: a.job_name.clone(),
    };
    let f = batch::write_batch(&spec, &a.out)?;
    if !quiet {
        println!(
            "wrote {} decks under {}; run them with `sbatch {}` on a Slurm cluster or `{}` here, then `janssen lammps ingest {}`",
            f.decks.len(),
            a.out.display(),
            f.sbatch.display(),
            f.run_all.display(),
            a.out.display()
        );
    }
    Ok(())
}

/// `janssen lammps ingest DIR` on a batch folder: every finished task into
/// seed{S}/readings.csv + run.json; prints one line per seed.
pub fn run_ingest_batch(dir: &Path) -> Result<()> {
    if !dir.join("seeds.txt").exists() {
        return Err(Error::input(
            dir.display().to_string(),
            "a folder, but not a batch folder (no seeds.txt)",
            "give a LAMMPS log file, or a folder written by janssen lammps batch",
        ));
    }
    let (mut new, mut done, mut open) = (0, 0, vec![]);
    for (seed, st) in batch::ingest_batch(dir)? {
        match st {
            TaskState::Ingested(r) => {
                new += 1;
                println!(
                    "seed {seed}: ingested, {} grains, {}/{} records settled{}",
                    r.grains,
                    r.records_settled,
                    r.records,
                    r.wall_seconds
                        .map(|w| format!(", {w} s wall on {} MPI tasks", r.mpi_tasks.unwrap_or(1)))
                        .unwrap_or_default()
                );
            }
            TaskState::Done => done += 1,
            TaskState::Unfinished => open.push(seed.to_string()),
        }
    }
    println!(
        "{new} ingested now, {done} ingested before, {} unfinished{}",
        open.len(),
        if open.is_empty() {
            String::new()
        } else {
            format!(" (seeds {})", open.join(","))
        }
    );
    Ok(())
}

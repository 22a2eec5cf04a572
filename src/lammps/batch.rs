//! Runs that outgrow one machine: an ensemble of LAMMPS depositions as a job array.
//!
//! [`write_batch`] writes, for a deposit scene and a list of seeds, one folder per seed with its
//! deck (`seed{S}/in.deposit`, the engine's insertions, column decomposition for `mpirun`), and
//! two ways to run them: `jobs.sbatch`, a Slurm job array (`sbatch jobs.sbatch`: one task per
//! seed, `mpirun` inside), and `run-all.sh`, the same tasks one after another on one machine.
//! A task that finished leaves `seed{S}/log.lammps` ending in `JANSSEN_DONE`; both scripts skip
//! seeds that are done, so either can be resubmitted after a failure.
//!
//! [`ingest_batch`] turns every finished task into `seed{S}/readings.csv` (settled records)
//! and `seed{S}/run.json` ([`BatchRun`]), the layout of the native ensembles, so that
//! `janssen ensemble summary DIR` reads a LAMMPS batch as it reads a sweep. Tasks not finished
//! are listed, never half-ingested.

use crate::dem::Scene;
use crate::error::{Error, Result};
use crate::io::atomic::write_atomic;
use crate::lammps::{deck_for_scene, ingest};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// What [`write_batch`] is asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchSpec {
    /// The deposit scene file.
    pub scene: PathBuf,
    /// Its overrides (`section.key=value`).
    pub sets: Vec<String>,
    /// The seeds, one task each.
    pub seeds: Vec<u64>,
    /// MPI tasks per seed (`mpirun -np`).
    pub np: usize,
    /// Slurm wall-time limit per task (`--time`, e.g. `48:00:00`).
    pub time: String,
    /// Slurm partition, if the cluster needs one.
    pub partition: Option<String>,
    /// Job name.
    pub job_name: String,
}

/// One finished task, as `seed{S}/run.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchRun {
    /// Always `lammps`.
    pub engine: String,
    /// The log's LAMMPS banner.
    pub engine_version: String,
    /// This program's version.
    pub janssen_version: String,
    /// The scene's name.
    pub scene: String,
    /// Seed.
    pub seed: u64,
    /// Geometry of the deck.
    pub geometry: String,
    /// Column size \[σ\].
    pub diameter_sigma: f64,
    /// Records (relaxations) in the log.
    pub records: usize,
    /// Records that met the deck's equilibrium rule.
    pub records_settled: usize,
    /// records_settled / records.
    pub settled_fraction: f64,
    /// Grains at the end.
    pub grains: usize,
    /// Steps per inserted grain (all records).
    pub steps_per_grain: f64,
    /// MPI tasks the log says it ran on (`Loop time of … on N procs`), when it says.
    pub mpi_tasks: Option<usize>,
    /// Wall time of the task from the log (`Total wall time: h:mm:ss`) \[s\], when present.
    pub wall_seconds: Option<f64>,
    /// Commands that made the folder.
    pub commands: Vec<String>,
}

/// The files [`write_batch`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchFiles {
    /// The Slurm job array.
    pub sbatch: PathBuf,
    /// The sequential script.
    pub run_all: PathBuf,
    /// The decks, one per seed.
    pub decks: Vec<PathBuf>,
}

/// The deck command recorded in `seed{S}/in.deposit` and `run.json`.
fn deck_command(spec: &BatchSpec, seed: u64) -> String {
    let mut c = format!(
        "janssen lammps deck --scene {} --column-decomposition --set seed={seed}",
        spec.scene.display()
    );
    for s in &spec.sets {
        let _ = write!(c, " --set {s}");
    }
    c + &format!(" --out seed{seed}")
}

/// One task's shell body (run from the batch folder, `$S` the seed, `$NP` the MPI tasks):
/// skip a finished seed, run LAMMPS in its folder, say whether it finished.
const TASK: &str = r#"run_seed() {
  S=$1
  if grep -qs '^JANSSEN_DONE' "seed$S/log.lammps"; then echo "seed $S: done already"; return 0; fi
  ( cd "seed$S" && ${MPIRUN:-mpirun} -np "$NP" ${LMP:-lmp} -in in.deposit -log log.lammps < /dev/null > screen.out 2>&1 )
  if grep -qs '^JANSSEN_DONE' "seed$S/log.lammps"; then echo "seed $S: finished"; else echo "seed $S: FAILED (see seed$S/screen.out)"; return 1; fi
}
"#;

/// Writes the batch into `out` (module docs); `out` may exist (decks are rewritten, logs kept).
pub fn write_batch(spec: &BatchSpec, out: &Path) -> Result<BatchFiles> {
    if spec.seeds.is_empty() {
        return Err(Error::input(
            "--seeds",
            "no seeds",
            "give --seeds N (seeds 1..N) or --seed-list 3,5,8",
        ));
    }
    if spec.np == 0 {
        return Err(Error::input("--np", "0 MPI tasks", "give --np 1 or more"));
    }
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let mut decks = vec![];
    for &seed in &spec.seeds {
        let mut sets = spec.sets.clone();
        sets.push(format!("seed={seed}"));
        let scene = Scene::load(&spec.scene, &sets)?;
        if scene.dimension != crate::dem::Dimension::Three {
            return Err(Error::input(
                spec.scene.display().to_string(),
                "a batch is a 3D cylinder deposition (mpirun splits the column along z)",
                "give a 3D deposit scene, e.g. models/scenes/deposit3d-balanced.toml",
            ));
        }
        let dir = out.join(format!("seed{seed}"));
        let deck = deck_for_scene(&scene, &dir, &deck_command(spec, seed), true)?;
        decks.push(deck.path);
    }
    let seeds_txt: String = spec.seeds.iter().map(|s| format!("{s}\n")).collect();
    write_atomic(out.join("seeds.txt"), seeds_txt.as_bytes())?;
    let mut sb = format!(
        "#!/bin/bash\n# Slurm job array: one task per line of seeds.txt ({n} seeds), {np} MPI tasks each.\n# Submit from this folder: sbatch jobs.sbatch. Resubmitting skips finished seeds.\n# Afterwards, on any machine with janssen: janssen lammps ingest <this folder>\n#SBATCH --job-name={job}\n#SBATCH --array=1-{n}\n#SBATCH --ntasks={np}\n#SBATCH --time={time}\n#SBATCH --output=slurm-%A_%a.out\n",
        n = spec.seeds.len(),
        np = spec.np,
        job = spec.job_name,
        time = spec.time
    );
    if let Some(p) = &spec.partition {
        let _ = writeln!(sb, "#SBATCH --partition={p}");
    }
    sb.push_str("set -u\ncd \"$SLURM_SUBMIT_DIR\"\nNP=${SLURM_NTASKS:-");
    let _ = writeln!(sb, "{}}}", spec.np);
    sb.push_str(TASK);
    sb.push_str("run_seed \"$(sed -n \"${SLURM_ARRAY_TASK_ID}p\" seeds.txt)\"\n");
    let mut ra = format!(
        "#!/bin/bash\n# The tasks of jobs.sbatch one after another on this machine, {np} MPI tasks each\n# (MPIRUN, LMP and NP override mpirun, lmp and the task count). Rerunning skips finished seeds.\n# Afterwards: janssen lammps ingest <this folder>\nset -u\ncd \"$(dirname \"$0\")\"\nNP=${{NP:-{np}}}\n",
        np = spec.np
    );
    ra.push_str(TASK);
    ra.push_str("status=0\nwhile read -r S; do run_seed \"$S\" || status=1; done < seeds.txt\nexit $status\n");
    let sbatch = out.join("jobs.sbatch");
    let run_all = out.join("run-all.sh");
    write_atomic(&sbatch, sb.as_bytes())?;
    write_atomic(&run_all, ra.as_bytes())?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        for p in [&sbatch, &run_all] {
            std::fs::set_permissions(p, std::fs::Permissions::from_mode(0o755))
                .map_err(|e| Error::io(p, e))?;
        }
    }
    Ok(BatchFiles {
        sbatch,
        run_all,
        decks,
    })
}

/// What [`ingest_batch`] did with one seed folder.
#[derive(Debug, Clone, PartialEq)]
pub enum TaskState {
    /// Ingested now: readings.csv and run.json written.
    Ingested(Box<BatchRun>),
    /// Had a run.json already (left as it is).
    Done,
    /// No finished log yet (not run, running, or failed).
    Unfinished,
}

/// Seconds of a `h:mm:ss` wall time.
fn hms(s: &str) -> Option<f64> {
    let v: Vec<f64> = s
        .trim()
        .split(':')
        .map(|x| x.parse::<f64>().ok())
        .collect::<Option<_>>()?;
    Some(v.iter().fold(0.0, |a, x| a * 60.0 + x))
}

/// `Loop time of … on N procs` and `Total wall time: h:mm:ss` from a log's text.
fn log_cost(text: &str) -> (Option<usize>, Option<f64>) {
    let procs = text
        .lines()
        .filter_map(|l| l.strip_prefix("Loop time of "))
        .filter_map(|r| r.split(" on ").nth(1))
        .filter_map(|r| r.split_whitespace().next()?.parse::<usize>().ok())
        .next_back();
    let wall = text
        .lines()
        .filter_map(|l| l.strip_prefix("Total wall time:"))
        .filter_map(hms)
        .next_back();
    (procs, wall)
}

/// Ingests one finished task folder (module docs).
pub fn ingest_task(dir: &Path, seed: u64, scene: &str, command: &str) -> Result<TaskState> {
    if dir.join("run.json").exists() {
        return Ok(TaskState::Done);
    }
    let log_path = dir.join("log.lammps");
    let Ok(text) = std::fs::read_to_string(&log_path) else {
        return Ok(TaskState::Unfinished);
    };
    let mut log = ingest::parse_log(&text, &log_path.display().to_string())?;
    if !log.done {
        return Ok(TaskState::Unfinished);
    }
    let s = ingest::summary(&log);
    let grains = log.records.last().map(|r| r.n).unwrap_or(0);
    log.records.retain(|r| r.settled);
    if log.records.is_empty() {
        return Err(Error::input(
            log_path.display().to_string(),
            "no record met the deck's equilibrium rule",
            "rerun the seed with a larger protocol.max_steps",
        ));
    }
    let series = ingest::default_series(&log);
    let csv = ingest::readings_csv(
        &log,
        &format!("{} (settled records only)", log_path.display()),
        &series,
    )?;
    let (mpi_tasks, wall_seconds) = log_cost(&text);
    let run = BatchRun {
        engine: "lammps".into(),
        engine_version: log.version.clone().unwrap_or_default(),
        janssen_version: env!("CARGO_PKG_VERSION").into(),
        scene: scene.into(),
        seed,
        geometry: log.deck.geometry.to_string(),
        diameter_sigma: log.deck.diameter,
        records: s.records,
        records_settled: s.settled,
        settled_fraction: s.settled as f64 / s.records.max(1) as f64,
        grains,
        steps_per_grain: s.steps_per_grain,
        mpi_tasks,
        wall_seconds,
        commands: vec![
            command.to_string(),
            "mpirun -np NP lmp -in in.deposit -log log.lammps (jobs.sbatch or run-all.sh)".into(),
            format!(
                "janssen lammps ingest {}",
                dir.parent().unwrap_or(dir).display()
            ),
        ],
    };
    write_atomic(dir.join("readings.csv"), csv.as_bytes())?;
    let json = serde_json::to_string_pretty(&run).map_err(|e| {
        Error::input(
            dir.display().to_string(),
            format!("run.json: {e}"),
            "report this as a bug",
        )
    })?;
    write_atomic(dir.join("run.json"), format!("{json}\n").as_bytes())?;
    Ok(TaskState::Ingested(Box::new(run)))
}

/// Ingests every `seed{S}/` of a batch folder (module docs); returns (seed, state) by seed.
pub fn ingest_batch(dir: &Path) -> Result<Vec<(u64, TaskState)>> {
    let seeds_txt = dir.join("seeds.txt");
    let text = std::fs::read_to_string(&seeds_txt).map_err(|e| Error::io(&seeds_txt, e))?;
    let mut out = vec![];
    for (k, line) in text.lines().enumerate() {
        let seed: u64 = line.trim().parse().map_err(|_| {
            Error::input(
                format!("{}:{}", seeds_txt.display(), k + 1),
                format!("`{line}` is not a seed"),
                "seeds.txt holds one seed per line, as janssen lammps batch writes it",
            )
        })?;
        let task = dir.join(format!("seed{seed}"));
        let deck = task.join("in.deposit");
        let head = std::fs::read_to_string(&deck).unwrap_or_default();
        let command = head
            .lines()
            .find_map(|l| l.strip_prefix("# made by: "))
            .unwrap_or("janssen lammps batch")
            .to_string();
        let scene = head
            .lines()
            .find_map(|l| l.split("scene '").nth(1)?.split('\'').next())
            .unwrap_or("")
            .to_string();
        out.push((seed, ingest_task(&task, seed, &scene, &command)?));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_cost_reads_the_last_loop_and_the_wall_time() {
        let t = "Loop time of 1.5 on 1 procs for 10 steps\nLoop time of 2.5 on 2 procs for 10 steps with 50 atoms\nTotal wall time: 1:02:03\n";
        assert_eq!(log_cost(t), (Some(2), Some(3723.0)));
        assert_eq!(log_cost("nothing"), (None, None));
    }
}

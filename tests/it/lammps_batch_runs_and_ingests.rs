//! The cluster path end to end on a small column: `janssen lammps batch` writes one deck per
//! seed, a Slurm job array and a sequential script; the script runs both seeds with
//! `mpirun -np 2 lmp`; `janssen lammps ingest DIR` turns each finished task into
//! `seed{S}/readings.csv` + `run.json`, which the ensemble tools read as they read a native
//! sweep. Without `lmp`/`mpirun` the run is skipped with a reason (and fails under CI=true).

use crate::common::{janssen, mpirun_lmp_or_skip};
use janssen::fit::ensemble::load_dir;
use janssen::lammps::batch::BatchRun;

fn is_root() -> bool {
    std::fs::read_to_string("/proc/self/status")
        .map(|t| {
            t.lines()
                .any(|l| l.starts_with("Uid:") && l.split_whitespace().nth(1) == Some("0"))
        })
        .unwrap_or(false)
}

#[test]
fn a_batch_writes_an_array_job_and_its_tasks_come_back_as_an_ensemble() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("batch");
    let o = janssen(&[
        "lammps",
        "batch",
        "models/scenes/deposit3d-small.toml",
        "--set",
        "container.diameter=3",
        "--set",
        "protocol.target_height=1.5",
        "--seeds",
        "2",
        "--np",
        "2",
        "--time",
        "1:00:00",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let sb = std::fs::read_to_string(out.join("jobs.sbatch")).unwrap();
    for line in [
        "#SBATCH --array=1-2",
        "#SBATCH --ntasks=2",
        "#SBATCH --time=1:00:00",
    ] {
        assert!(sb.contains(line), "{line} missing from\n{sb}");
    }
    assert_eq!(
        std::fs::read_to_string(out.join("seeds.txt")).unwrap(),
        "1\n2\n"
    );
    for s in [1, 2] {
        let deck = std::fs::read_to_string(out.join(format!("seed{s}/in.deposit"))).unwrap();
        assert!(deck.contains(&format!("seed {s}")), "seed {s} deck");
        assert!(deck.contains("processors 1 1 *"), "column decomposition");
    }
    // nothing run yet: nothing to ingest, and it says so
    let o = janssen(&["lammps", "ingest", out.to_str().unwrap()]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("2 unfinished (seeds 1,2)"));

    if !mpirun_lmp_or_skip("a_batch_writes_an_array_job_and_its_tasks_come_back_as_an_ensemble") {
        return;
    }
    let mpirun = if is_root() {
        "mpirun --allow-run-as-root"
    } else {
        "mpirun"
    };
    let run = || {
        std::process::Command::new("bash")
            .arg(out.join("run-all.sh"))
            .env("MPIRUN", mpirun)
            .env("OMP_NUM_THREADS", "1")
            .output()
            .unwrap()
    };
    let r = run();
    let text = String::from_utf8_lossy(&r.stdout).to_string();
    assert!(r.status.success(), "{text}");
    assert!(
        text.contains("seed 1: finished") && text.contains("seed 2: finished"),
        "{text}"
    );
    let o = janssen(&["lammps", "ingest", out.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(o.status.success(), "{text}");
    assert!(
        text.contains("2 ingested now, 0 ingested before, 0 unfinished"),
        "{text}"
    );
    for s in [1u64, 2] {
        let j = std::fs::read_to_string(out.join(format!("seed{s}/run.json"))).unwrap();
        let r: BatchRun = serde_json::from_str(&j).unwrap();
        assert_eq!((r.seed, r.diameter_sigma, r.mpi_tasks), (s, 3.0, Some(2)));
        assert_eq!(r.engine, "lammps");
        assert!(r.grains >= 3 && r.records == r.grains, "{r:?}");
    }
    // rerunning skips the finished seeds; ingesting again leaves them as they are
    let r = run();
    assert!(String::from_utf8_lossy(&r.stdout).contains("seed 1: done already"));
    let o = janssen(&["lammps", "ingest", out.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("0 ingested now, 2 ingested before"));
    // the batch is an ensemble of two seeds of one column
    let ens = load_dir(&out).unwrap();
    assert_eq!(ens.len(), 1);
    assert_eq!(ens[0].diameter, 3.0);
    assert_eq!(ens[0].replicates.len(), 2);
}

//! A `deposit` run killed with SIGKILL mid-run and continued with `--resume` must end with a
//! per-insertion CSV (and final state) byte-identical to an uninterrupted run: the checkpoint
//! stores the exact state (floats as bits, forces, pair and wall shear history) and insertion n
//! draws from an RNG derived from (seed, n) only. The per-insertion files are appended, and
//! checkpoints are written every K relaxations: a kill between checkpoints leaves rows the
//! checkpoint does not know, which the resumed run cuts away and writes again. The same holds
//! for chunked deposition (several grains per relaxation) and for the streamed wall force
//! (`fw_bins.csv`, `fw_stream.csv`, `wall_track.csv`).

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_janssen");
const SETS: [&str; 4] = [
    "--set=protocol.n_insert=30",
    "--set=protocol.max_steps=30000",
    "--set=protocol.ke_per_disk=1e-12",
    "--set=protocol.check_every=500",
];

fn simulate(out: &Path, resume: bool) -> Command {
    simulate_with(out, resume, &[])
}

fn simulate_with(out: &Path, resume: bool, extra: &[&str]) -> Command {
    let mut c = Command::new(BIN);
    c.args([
        "--quiet",
        "simulate",
        "models/scenes/deposit-small.toml",
        "--out",
    ])
    .arg(out)
    .args(SETS)
    .args(extra);
    if resume {
        c.arg("--resume");
    }
    c
}

fn rows(p: &Path) -> usize {
    std::fs::read_to_string(p)
        .map(|t| {
            t.lines()
                .filter(|l| !l.starts_with('#'))
                .count()
                .saturating_sub(1)
        })
        .unwrap_or(0)
}

/// Runs the scene to the end, and again killed after `kill_at` records and resumed; returns
/// the two folders' summaries after checking that `files` are byte-identical.
fn kill_and_resume(extra: &[&str], records: usize, kill_at: usize) -> [serde_json::Value; 2] {
    let dir = tempfile::tempdir().unwrap();
    let (full, cut) = (dir.path().join("full"), dir.path().join("cut"));
    let st = simulate_with(&full, false, extra).status().unwrap();
    assert!(st.success());
    assert_eq!(rows(&full.join("deposit.csv")), records);

    let mut child = simulate_with(&cut, false, extra).spawn().unwrap();
    let t0 = Instant::now();
    while rows(&cut.join("deposit.csv")) < kill_at {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "run did not progress"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL on Unix
    child.wait().unwrap();
    let done = rows(&cut.join("deposit.csv"));
    assert!(
        done < records,
        "the run finished before it was killed ({done} rows)"
    );

    let st = simulate_with(&cut, true, extra).status().unwrap();
    assert!(st.success());
    for f in [
        "deposit.csv",
        "readings.csv",
        "deposit_wall_contacts.csv",
        "final.csv",
        "fw_bins.csv",
        "fw_stream.csv",
        "wall_track.csv",
    ] {
        if !full.join(f).exists() {
            assert!(!cut.join(f).exists(), "{f} only in the resumed run");
            continue;
        }
        let a = std::fs::read(full.join(f)).unwrap();
        let b = std::fs::read(cut.join(f)).unwrap();
        assert!(
            a == b,
            "{f} differs after kill at {done} records + resume ({extra:?})"
        );
    }
    // the run's accounting covers the whole run, not only the resuming process: every
    // relaxation is counted once, so the settled fraction equals the uninterrupted run's
    let json = |p: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p.join("summary.json")).unwrap()).unwrap()
    };
    let (a, b) = (json(&full), json(&cut));
    for key in [
        "relaxations",
        "settled_fraction",
        "steps",
        "steps_per_grain",
        "insertions",
        "capped",
    ] {
        assert_eq!(a[key], b[key], "summary.json {key} after kill + resume");
    }
    assert!(b["cpu_seconds"].as_f64().unwrap() > 0.0);
    assert!(b.get("missing_snapshots").is_none(), "nothing was lost");
    let csv = std::fs::read_to_string(full.join("deposit.csv")).unwrap();
    assert!(csv.starts_with("# janssen deposit: scene=deposit-small seed=11 (simulated, 2D DEM)\n# geometry=slot diameter_sigma=5\nn,height_sigma,added_mass_M,apparent_mass_M,wall_friction_M,kinetic_energy,steps\n"));
    [a, b]
}

#[test]
fn killed_and_resumed_deposit_matches_uninterrupted() {
    // a checkpoint after every relaxation: the kill loses at most the running one
    let [_, b] = kill_and_resume(&["--checkpoint-every=1"], 30, 5);
    assert_eq!(b["relaxations"], 30);
}

#[test]
fn kill_between_sparse_checkpoints_resumes_byte_identically() {
    // checkpoints every 4 relaxations: rows after the last one are cut and redone
    let [_, b] = kill_and_resume(&["--checkpoint-every=4"], 30, 7);
    assert_eq!(b["relaxations"], 30);
}

#[test]
fn wall_stream_and_track_resume_byte_identically() {
    // the streamed wall force and the tracked grains are appended files too
    let stream = [
        "--set=output.wall_stream=true",
        "--set=output.wall_track_every=2",
        "--checkpoint-every=3",
    ];
    let [_, b] = kill_and_resume(&stream, 30, 8);
    assert_eq!(b["relaxations"], 30);
}

#[test]
fn killed_chunked_deposit_resumes_byte_identically() {
    // 3 grains per relaxation: 30 grains in 10 records
    let [a, b] = kill_and_resume(&["--set=protocol.chunk=3", "--checkpoint-every=2"], 10, 3);
    assert_eq!(b["relaxations"], 10);
    assert_eq!(a["insertions"], 30);
}

#[test]
fn resume_refuses_a_different_scene() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let mut c = simulate(&out, false);
    c.arg("--set=protocol.n_insert=3");
    assert!(c.status().unwrap().success());
    let st = Command::new(BIN)
        .args([
            "--quiet",
            "simulate",
            "models/scenes/deposit-small.toml",
            "--resume",
            "--set=material.mu=0.5",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&st.stderr).contains("different scene"));
}

#[test]
fn a_snapshot_lost_before_the_resume_is_reported_not_silently_skipped() {
    // An unfinished folder committed without a snapshot written before its checkpoint: the
    // resumed run cannot write it again (the state has moved on), so it says so on stderr and
    // lists it in summary.json (a resumed folder with nothing lost has no such key: above).
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let extra = [
        "--set=output.wall_contacts_at=[1]",
        "--set=output.contacts_at=[]",
        "--set=protocol.target_height=2.5",
        "--checkpoint-every=1",
    ];
    let snap = out.join("wall_contacts_h1.csv");
    let scene = |resume: bool| {
        let mut c = Command::new(BIN);
        c.args([
            "--quiet",
            "simulate",
            "models/scenes/deposit3d-small.toml",
            "--out",
        ])
        .arg(&out)
        .args(extra);
        if resume {
            c.arg("--resume");
        }
        c
    };
    let mut child = scene(false).spawn().unwrap();
    let t0 = Instant::now();
    while !(out.join("wall_contacts_h1_next.csv").exists()
        && rows(&out.join("deposit.csv")) >= rows_at_least(&snap) + 3)
    {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "run did not progress"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !out.join("summary.json").exists(),
        "finished before the kill"
    );
    std::fs::remove_file(&snap).unwrap();
    let run = scene(true).output().unwrap();
    assert!(run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.contains("wall_contacts_h1.csv") && err.contains("missing_snapshots"),
        "{err}"
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        s["missing_snapshots"],
        serde_json::json!(["wall_contacts_h1.csv"])
    );
    assert!(
        !snap.exists(),
        "a snapshot of a later state must not stand in for it"
    );
}

/// The insertion number recorded in a snapshot's comment line (0 while it is not written).
fn rows_at_least(snap: &Path) -> usize {
    std::fs::read_to_string(snap)
        .ok()
        .and_then(|t| {
            let l = t.lines().next()?;
            let rest = l.split("after insertion ").nth(1)?;
            rest.split_whitespace().next()?.parse().ok()
        })
        .unwrap_or(usize::MAX - 3)
}

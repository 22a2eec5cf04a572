//! Threads and progress that tell the truth: `--threads` above the cores is clamped with a
//! note and the summary records the threads the engine used (a small pile runs serially, and
//! the run says so); a run whose stderr is a log file prints progress lines; a killed and
//! resumed deposition says it resumed and reports this process's time apart from the total.

use crate::common::janssen;
use std::process::{Command, Stdio};

fn summary(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn threads_above_the_cores_are_clamped_and_a_small_pile_says_it_ran_serially() {
    let cores = std::thread::available_parallelism().unwrap().get();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let r = janssen(&[
        "simulate",
        "models/scenes/deposit-small.toml",
        "--out",
        out.to_str().unwrap(),
        "--threads",
        "1000",
        "--set",
        "protocol.n_insert=2",
        "--set",
        "protocol.max_steps=20000",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(
        err.contains("--threads 1000 is more than") && err.contains(&format!("using {cores}")),
        "{err}"
    );
    let s = summary(&out);
    assert_eq!(s["threads_requested"], cores);
    // two disks are far below the engine's parallel threshold: serial, and said so
    assert_eq!(s["threads"], 1);
    let said = String::from_utf8_lossy(&r.stdout);
    if cores > 1 {
        assert!(said.contains("requested, but piles under"), "{said}");
    }
    let r = janssen(&[
        "simulate",
        "models/scenes/deposit-small.toml",
        "--out",
        dir.path().join("zero").to_str().unwrap(),
        "--threads",
        "0",
    ]);
    assert_eq!(r.status.code(), Some(2));
}

#[test]
fn a_run_logging_to_a_file_prints_progress_lines() {
    let dir = tempfile::tempdir().unwrap();
    let r = Command::new(env!("CARGO_BIN_EXE_janssen"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("JANSSEN_LOG_EVERY", "1")
        .args([
            "simulate",
            "models/scenes/column500.toml",
            "--threads",
            "1",
            "--set",
            "protocol.steps=60000",
            "--out",
        ])
        .arg(dir.path().join("c"))
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let err = String::from_utf8_lossy(&r.stderr);
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("run: ")).collect();
    assert!(!lines.is_empty(), "no progress line in: {err}");
    assert!(lines[0].contains("/60000 after"), "{err}");
}

#[test]
fn a_resumed_run_says_so_and_separates_its_time() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cut");
    let args = |resume: bool| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_janssen"));
        c.current_dir(env!("CARGO_MANIFEST_DIR")).args([
            "simulate",
            "models/scenes/deposit-small.toml",
            "--threads",
            "1",
            "--set",
            "protocol.n_insert=30",
            // a checkpoint after every relaxation (the default is every 30 s)
            "--checkpoint-every",
            "1",
            "--out",
        ]);
        c.arg(&out);
        if resume {
            c.arg("--resume");
        }
        c
    };
    let mut child = args(false)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // kill it once a few insertions are checkpointed
    let t0 = std::time::Instant::now();
    loop {
        let rows = std::fs::read_to_string(out.join("deposit.csv"))
            .map(|t| t.lines().filter(|l| !l.starts_with('#')).count())
            .unwrap_or(0);
        if rows > 4 && out.join("checkpoint.bin").exists() {
            break;
        }
        assert!(t0.elapsed().as_secs() < 120, "no checkpoint");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        out.join("checkpoint.bin").exists(),
        "the run finished before it was killed: nothing to resume"
    );
    // without --resume the checkpoint is kept and the folder refused
    let r = args(false).output().unwrap();
    assert_eq!(r.status.code(), Some(2));
    assert!(out.join("checkpoint.bin").exists());
    let r = args(true).output().unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let said = String::from_utf8_lossy(&r.stdout);
    assert!(
        said.contains("in this process after a resume") && said.contains("in total"),
        "{said}"
    );
    let s = summary(&out);
    assert_eq!(s["resumed"], true);
    let (this, total) = (
        s["wall_seconds_this_process"].as_f64().unwrap(),
        s["wall_seconds"].as_f64().unwrap(),
    );
    assert!(
        this > 0.0 && this < total,
        "this process {this} s, total {total} s"
    );
}

#[test]
fn a_deposition_counts_its_progress_towards_the_target_height() {
    // the run ends at its target height long before n_insert (30): the progress says how far
    // the pile top is, not how many of n_insert are in
    let dir = tempfile::tempdir().unwrap();
    let r = Command::new(env!("CARGO_BIN_EXE_janssen"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        // a line per record (not per second: on a fast machine the run ends within a second)
        .env("JANSSEN_LOG_EVERY", "0")
        .args([
            "simulate",
            "models/scenes/deposit-small.toml",
            "--threads",
            "1",
            "--set",
            "protocol.target_height=6",
            "--out",
        ])
        .arg(dir.path().join("d"))
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let err = String::from_utf8_lossy(&r.stderr);
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("deposit: ")).collect();
    assert!(!lines.is_empty(), "no progress line in: {err}");
    for l in lines {
        assert!(l.contains("σ of 6σ") && !l.contains("/30"), "{l}");
    }
}

//! A friction sweep still running: a `mu{μ}` folder whose only run is an unfinished
//! `.tmp-seed{S}` is left out of `janssen ensemble friction` (and named on stderr) instead of
//! failing the whole table, the finished folders give the same table as without it, and a
//! sweep with no finished run at all is an input error (exit 2) that says so.

use crate::common::janssen;
use std::path::Path;

fn seed(dir: &Path, mu: &str, name: &str, from: &str) {
    let d = dir.join(format!("mu{mu}")).join(name);
    std::fs::create_dir_all(&d).unwrap();
    std::fs::copy(from, d.join("readings.csv")).unwrap();
}

fn friction(dir: &Path) -> std::process::Output {
    let out = dir.join("tables");
    janssen(&[
        "ensemble",
        "friction",
        dir.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ])
}

const A: &str = "data/dem3d/sweep-mu-D8/mu0.05/seed1/readings.csv";
const B: &str = "data/dem3d/sweep-mu-D8/mu0.1/seed1/readings.csv";

#[test]
fn an_unfinished_mu_folder_is_left_out_and_named() {
    let t = tempfile::tempdir().unwrap();
    let done = t.path().join("done");
    let running = t.path().join("running");
    for d in [&done, &running] {
        seed(d, "0.05", "seed1", A);
        seed(d, "0.1", "seed1", B);
    }
    // An unfinished run holds records too; they must not count as a finished seed.
    seed(&running, "0.2", ".tmp-seed1", A);
    let r0 = friction(&done);
    assert!(
        r0.status.success(),
        "{}",
        String::from_utf8_lossy(&r0.stderr)
    );
    let r = friction(&running);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let table = String::from_utf8_lossy(&r.stdout);
    assert_eq!(table, String::from_utf8_lossy(&r0.stdout));
    let rows: Vec<&str> = table.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows.len(), 3, "{table}");
    assert!(rows[1].starts_with("0.05,8,1,"), "{table}");
    assert!(rows[2].starts_with("0.1,8,1,"), "{table}");
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains("mu0.2") && err.contains("finished"), "{err}");
    assert!(!String::from_utf8_lossy(&r0.stderr).contains("left out"));
}

#[test]
fn a_sweep_with_no_finished_run_is_an_input_error() {
    let t = tempfile::tempdir().unwrap();
    seed(t.path(), "0.2", ".tmp-seed1", A);
    let r = friction(t.path());
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains("unfinished"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

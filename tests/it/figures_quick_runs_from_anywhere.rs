//! `janssen figures --quick` works from any folder: run from an empty folder outside the
//! checkout it finds the shipped models and data in the source tree, makes every figure, writes
//! only under `--out`, and its index is a well-formed table. A failing job (a broken input under
//! `--root`) prints one line, its row says FAILED on one line, the other jobs still run, and
//! the command exits 1. (The time it takes is measured in the README, not asserted here.)

use std::path::Path;
use std::process::Command;

fn table_rows(md: &str) -> Vec<&str> {
    md.lines().filter(|l| l.starts_with("| ")).collect()
}

/// Every table line has the 5 cells of the header.
fn assert_well_formed(md: &str) {
    let rows = table_rows(md);
    assert!(rows.len() >= 2, "{md}");
    for r in rows {
        assert_eq!(r.matches('|').count(), 6, "malformed row: {r}");
    }
}

#[test]
fn quick_from_an_empty_folder_outside_the_checkout() {
    let cwd = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_janssen"))
        .args(["figures", "--quick", "--out", "figs"])
        .current_dir(cwd.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success(),
        "{err}\n{}",
        String::from_utf8_lossy(&o.stdout)
    );
    let names: Vec<String> = std::fs::read_dir(cwd.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["figs"], "only --out is written");
    let figs = cwd.path().join("figs");
    for f in [
        "README.md",
        "predict-paper-simulation-D8.svg",
        "scaling-paper-simulation.svg",
        "fit-example.svg",
        "accuracy-dem.svg",
        "accuracy-continuum.svg",
        "fit-lammps3d.svg",
        "dem2d-fig3b-wedge.svg",
        "dem2d-fig4-excess-vs-width.svg",
        "dem3d-fig4b-wedge.svg",
    ] {
        assert!(figs.join(f).is_file(), "{f} missing");
    }
    assert!(!figs.join(".fresh-dem2d").exists());
    let md = std::fs::read_to_string(figs.join("README.md")).unwrap();
    assert_well_formed(&md);
    assert!(!md.contains("FAILED"), "{md}");
    assert!(
        md.contains("timings: a re-run changes these numbers"),
        "{md}"
    );
    let svg = std::fs::read_to_string(figs.join("accuracy-dem.svg")).unwrap();
    assert!(
        svg.contains("timing on this machine"),
        "the timing figure says so"
    );
    // again into the same folder (as the README's main job does on the shipped figures/):
    // the pile run it holds is replaced, not refused
    let o = Command::new(env!("CARGO_BIN_EXE_janssen"))
        .args(["figures", "--quick", "--out", "figs"])
        .current_dir(cwd.path())
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "second run: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn a_failing_job_is_one_line_and_the_index_stays_a_table() {
    let root = tempfile::tempdir().unwrap();
    let src = Path::new(env!("CARGO_MANIFEST_DIR"));
    copy(&src.join("models"), &root.path().join("models"));
    std::fs::create_dir_all(root.path().join("data")).unwrap();
    // A header that matches no layout: its error message has several lines.
    std::fs::write(root.path().join("data/synthetic-reverse.csv"), "a;b\n1;2\n").unwrap();
    let out = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_janssen"))
        .args(["figures", "--quick", "--root"])
        .arg(root.path())
        .arg("--out")
        .arg(out.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    let failed: Vec<&str> = err.lines().filter(|l| l.contains("FAILED")).collect();
    assert_eq!(failed.len(), 1, "{err}");
    assert!(failed[0].contains("fit-example.svg"), "{err}");
    assert!(failed[0].contains("matches no accepted layout"), "{err}");
    let md = std::fs::read_to_string(out.path().join("README.md")).unwrap();
    assert_well_formed(&md);
    let row = table_rows(&md)
        .into_iter()
        .find(|r| r.contains("fit-example.svg"))
        .unwrap();
    assert!(row.contains("FAILED:"), "{row}");
    // The other jobs ran.
    assert!(out.path().join("predict-paper-simulation-D8.svg").is_file());
    assert!(
        md.contains("skipped"),
        "jobs whose inputs are absent are skipped: {md}"
    );
}

fn copy(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let (s, d) = (e.path(), to.join(e.file_name()));
        if s.is_dir() {
            copy(&s, &d);
        } else {
            std::fs::copy(&s, &d).unwrap();
        }
    }
}

//! Outputs lose nothing: a FIFO stays a FIFO and receives the SVG; `/dev/null` stays a device;
//! `-` writes to stdout (and the text report moves to stderr); an output that is a folder, or
//! that cannot be written, exits 2 before any work and leaves nothing behind; when one of several
//! outputs fails the others are still written and the error names the one that failed;
//! `--quiet` hides the chatter but never the results.

use std::os::unix::fs::FileTypeExt;
use std::path::Path;
use std::process::{Command, Output};

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/synthetic-reverse.csv");

fn janssen(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_janssen"))
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap()
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_fifo_stays_a_fifo_and_receives_the_svg() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fig.svg");
    if !Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .map(|s| s.success())
        .unwrap_or(false)
    {
        eprintln!("skipped: mkfifo not available");
        return;
    }
    let f = fifo.clone();
    let reader = std::thread::spawn(move || std::fs::read_to_string(f).unwrap());
    let o = janssen(
        &[
            "fit",
            DATA,
            "--law",
            "janssen",
            "--svg",
            fifo.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = reader.join().unwrap();
    assert!(
        svg.contains("<svg") && svg.trim_end().ends_with("</svg>"),
        "{svg:.200}"
    );
    let ft = std::fs::symlink_metadata(&fifo).unwrap().file_type();
    assert!(ft.is_fifo(), "the FIFO was replaced");
    assert_eq!(names(dir.path()), ["fig.svg"], "no temporary file left");
}

#[test]
fn dev_null_stays_a_device() {
    let dir = tempfile::tempdir().unwrap();
    let o = janssen(
        &["fit", DATA, "--law", "janssen", "--svg", "/dev/null"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let ft = std::fs::metadata("/dev/null").unwrap().file_type();
    assert!(ft.is_char_device());
}

#[test]
fn dash_writes_to_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let o = janssen(
        &[
            "predict",
            "--model",
            concat!(env!("CARGO_MANIFEST_DIR"), "/models/paper-simulation.toml"),
            "--diameter",
            "8",
            "--heights",
            "1:3:step=1",
            "--out",
            "-",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.starts_with("h_over_sigma,m_over_M,ma_over_M,ma_over_m\n"),
        "{out}"
    );
    assert_eq!(out.lines().count(), 4, "{out}");
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("max m_a/m"),
        "report on stderr"
    );
    assert!(names(dir.path()).is_empty(), "no file named '-'");
    let o = janssen(
        &["fit", DATA, "--law", "janssen", "--out", "-", "--quiet"],
        dir.path(),
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["fits"][0]["law"], "janssen");
    assert!(names(dir.path()).is_empty());
    // Two outputs on stdout is an input error.
    let o = janssen(&["fit", DATA, "--out", "-", "--svg", "-"], dir.path());
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn a_folder_or_unwritable_output_exits_2_before_work_with_no_leftovers() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("figs")).unwrap();
    std::fs::write(dir.path().join("file"), b"x").unwrap();
    for (args, flag) in [
        (vec!["--svg", "figs", "--out", "r.json"], "--svg"),
        (vec!["--out", "r.json", "--curve", "file/c.csv"], "--curve"),
        (vec!["--out", "/proc/janssen-r.json"], "--out"),
        (vec!["--out", "figs/"], "--out"),
    ] {
        let mut a = vec!["fit", DATA, "--starts", "50", "--nm-iters", "5000"];
        a.extend(&args);
        let t = std::time::Instant::now();
        let o = janssen(&a, dir.path());
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.starts_with(&format!("error: {flag}")),
            "{args:?}: {err}"
        );
        // Refused before the (deliberately long) fit started: no report line on stdout.
        assert!(
            o.stdout.is_empty(),
            "{args:?} did work: {}",
            String::from_utf8_lossy(&o.stdout)
        );
        assert!(t.elapsed().as_secs_f64() < 5.0);
        assert_eq!(
            names(dir.path()),
            ["figs", "file"],
            "{args:?} left something"
        );
        assert!(names(&dir.path().join("figs")).is_empty());
    }
}

#[test]
fn one_failed_output_does_not_stop_the_others() {
    if !Path::new("/dev/full").exists() {
        eprintln!("skipped: no /dev/full");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let o = janssen(
        &[
            "fit",
            DATA,
            "--law",
            "janssen",
            "--svg",
            "/dev/full",
            "--out",
            "r.json",
            "--curve",
            "c.csv",
        ],
        dir.path(),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("1 of 3 outputs failed"), "{err}");
    assert!(err.contains("--svg /dev/full"), "{err}");
    assert!(
        err.contains("written: ") && err.contains("r.json") && err.contains("c.csv"),
        "{err}"
    );
    assert_eq!(names(dir.path()), ["c.csv", "r.json"]);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("r.json")).unwrap()).unwrap();
    assert_eq!(v["fits"][0]["law"], "janssen");
}

#[test]
fn quiet_hides_chatter_not_results() {
    let dir = tempfile::tempdir().unwrap();
    let o = janssen(
        &["--quiet", "fit", DATA, "--law", "janssen", "--svg", "f.svg"],
        dir.path(),
    );
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success());
    assert!(
        out.contains("law janssen:") && out.contains("\n  k "),
        "{out}"
    );
    assert!(!out.contains("wrote"), "{out}");
    let o = janssen(
        &["fit", DATA, "--law", "janssen", "--svg", "f.svg"],
        dir.path(),
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("wrote f.svg"));
}

#[test]
fn a_closed_stdout_pipe_is_not_a_panic() {
    // `janssen fit … | head -1`: the reader goes away before the report is printed.
    let dir = tempfile::tempdir().unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_janssen"))
        .args(["fit", DATA, "--law", "janssen"])
        .current_dir(dir.path())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(o.status.code(), Some(0), "{err}");
}

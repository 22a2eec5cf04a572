//! How `janssen fit` scales with the number of readings: synthetic readings of one 16σ cylinder
//! (`janssen synth`, 2% noise, with a std column) from 10³ to 10⁷ rows, each fitted by the
//! binary with its default settings (4 Nelder–Mead starts, Levenberg–Marquardt). Prints rows,
//! wall and CPU seconds (CPU is what a busy machine does not distort), peak resident memory
//! (MB; both polled from /proc every 20 ms) and both per row. Goal: linear in
//! rows, 10⁶ rows well under a minute. `FIT_SCALE_MAX=100000` stops earlier (the 10⁷ file is
//! 0.7 GB); `FIT_SCALE_DIR` is where the files go (default: the system temp folder).
//! Results are in docs/fitting-scale.md.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_janssen");

/// Peak resident set (kB) of a running process, from /proc/PID/status.
fn vm_hwm(pid: u32) -> Option<u64> {
    let s = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    s.lines()
        .find(|l| l.starts_with("VmHWM:"))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}

/// CPU seconds (user + system) of a running process, from /proc/PID/stat.
fn cpu_seconds(pid: u32) -> Option<f64> {
    let s = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    let f: Vec<&str> = s[s.rfind(')')? + 2..].split_whitespace().collect();
    let t = |k: usize| f.get(k).and_then(|v| v.parse::<f64>().ok());
    Some((t(11)? + t(12)?) / 100.0)
}

/// Runs the binary, returning (wall seconds, CPU seconds, peak MB).
fn measure(args: &[&str]) -> (f64, f64, f64) {
    let t0 = Instant::now();
    let mut child = Command::new(BIN)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("run janssen");
    let pid = child.id();
    let (mut peak, mut cpu) = (0, 0.0f64);
    loop {
        if let Some(k) = vm_hwm(pid) {
            peak = peak.max(k);
        }
        if let Some(c) = cpu_seconds(pid) {
            cpu = cpu.max(c);
        }
        match child.try_wait().expect("wait") {
            Some(status) => {
                assert!(status.success(), "janssen {args:?} failed");
                break;
            }
            None => std::thread::sleep(Duration::from_millis(20)),
        }
    }
    (t0.elapsed().as_secs_f64(), cpu, peak as f64 / 1024.0)
}

fn synth(rows: usize, path: &Path) {
    let model = concat!(env!("CARGO_MANIFEST_DIR"), "/models/paper-simulation.toml");
    let heights = format!("1:60:n={rows}");
    let status = Command::new(BIN)
        .args(["synth", "--model", model, "--diameters", "16", "--heights"])
        .arg(&heights)
        .arg("--out")
        .arg(path)
        .arg("--quiet")
        .status()
        .expect("run janssen synth");
    assert!(status.success());
}

fn main() {
    let max: usize = std::env::var("FIT_SCALE_MAX")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000_000);
    let dir = std::env::var("FIT_SCALE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|_| std::env::temp_dir());
    println!("| rows | wall seconds | CPU seconds | peak MB | CPU µs per row | kB per row |");
    println!("|---:|---:|---:|---:|---:|---:|");
    let mut rows = 1000;
    while rows <= max {
        let file = dir.join(format!("janssen-fit-scale-{rows}.csv"));
        synth(rows, &file);
        let report = dir.join(format!("janssen-fit-scale-{rows}.json"));
        let (s, cpu, mb) = measure(&[
            "fit",
            file.to_str().unwrap_or_default(),
            "--quiet",
            "--out",
            report.to_str().unwrap_or_default(),
        ]);
        println!(
            "| {rows} | {s:.2} | {cpu:.2} | {mb:.0} | {:.1} | {:.2} |",
            cpu / rows as f64 * 1e6,
            mb * 1024.0 / rows as f64
        );
        let _ = std::fs::remove_file(&file);
        let _ = std::fs::remove_file(&report);
        rows *= 10;
    }
}

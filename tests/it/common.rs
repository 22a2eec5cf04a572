//! Helpers shared by the integration tests: run the binary, read CSVs, small DEM scenes, and the
//! one gate of every test that needs `lmp` (or `mpirun`).
#![allow(dead_code)]

use std::process::{Command, Output};

/// Runs `janssen ARGS` from the repository root.
pub fn janssen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_janssen"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run janssen")
}

/// Runs `janssen ARGS --set S1 --set S2 ...` from the repository root.
pub fn janssen_sets(args: &[&str], sets: &[&str]) -> Output {
    let mut all = args.to_vec();
    for s in sets {
        all.extend(["--set", s]);
    }
    janssen(&all)
}

/// Reads a numeric CSV (header + rows); "none" cells become NaN.
pub fn read_csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).expect("csv");
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(|s| s.to_string())
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|c| c.trim().parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows)
}

use janssen::dem::{Engine, Scene};

/// Parses an inline scene (panics on error: test scenes are fixed).
pub fn scene(text: &str) -> Scene {
    Scene::parse(text, "test.toml", &[]).unwrap()
}

/// Head-on collision of two diameter-1 disks of areal density 1 (docs/physics.md §4 protocol:
/// start in touching contact, relative speed 1, γ_t = 0); returns e_n = −Δv_after/Δv_before.
pub fn disk_disk_restitution(dt: f64) -> f64 {
    let t = format!(
        "[container]\nside_walls=false\nbottom=false\n[material]\ndensity=1.0\ngamma_t=0.0\nmu=0.0\n\
         [effects]\ngravity=false\nfriction=false\nwall_friction=false\n[integrator]\ndt={dt}\nmax_dt_fraction=0.5\n\
         [[particles]]\nx=0.0\ny=5.0\nvx=0.5\n[[particles]]\nx=1.0\ny=5.0\nvx=-0.5\n"
    );
    let mut e = Engine::from_scene(&scene(&t)).unwrap();
    e.run((0.02 / dt) as u64);
    assert!(e.x[1] - e.x[0] > 1.0, "disks must have separated");
    -(e.vx[0] - e.vx[1])
}

/// A disk of diameter 1 and areal density 1 hitting the floor at speed 1 from a gap of 0.1.
pub fn disk_wall_restitution(dt: f64) -> f64 {
    let t = format!(
        "[container]\nside_walls=false\nbottom=true\n[material]\ndensity=1.0\ngamma_t=0.0\nmu=0.0\n\
         [effects]\ngravity=false\nfriction=false\nwall_friction=false\n[integrator]\ndt={dt}\nmax_dt_fraction=0.5\n\
         [[particles]]\nx=0.0\ny=0.6\nvy=-1.0\n"
    );
    let mut e = Engine::from_scene(&scene(&t)).unwrap();
    e.run((0.12 / dt) as u64);
    assert!(e.y[0] > 0.5, "disk must have left the floor");
    e.vy[0]
}

/// Whether `CI=true` (then a missing reference tool is a failure, not a skip).
fn in_ci() -> bool {
    std::env::var("CI").map(|v| v == "true").unwrap_or(false)
}

/// The gate of a test that needs `tool`: true when `available`; otherwise panics under `CI=true`
/// (the validation must run in CI) or prints why `test` is skipped and returns false.
fn tool_or_skip(test: &str, tool: &str, available: bool) -> bool {
    if available {
        return true;
    }
    if in_ci() {
        panic!("{test}: CI=true but `{tool}` is not on PATH (install Debian's lammps)");
    }
    eprintln!("SKIPPED {test}: `{tool}` is not on PATH (install Debian's lammps to run it)");
    false
}

/// Whether the test may use `lmp` (Debian LAMMPS): true when `lmp -h` runs; otherwise prints why
/// `test` is skipped and returns false, or panics when `CI=true`. Every test that runs `lmp`
/// starts with `if !lmp_or_skip("name") { return; }`.
pub fn lmp_or_skip(test: &str) -> bool {
    tool_or_skip(test, "lmp", janssen::lammps::lmp::lmp_available())
}

/// As [`lmp_or_skip`], for a test that runs `mpirun -np 2 lmp` (Debian's lammps depends on an
/// MPI, so CI has `mpirun` too).
pub fn mpirun_lmp_or_skip(test: &str) -> bool {
    let mpirun = std::process::Command::new("mpirun")
        .arg("--version")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .map(|s| s.success())
        .unwrap_or(false);
    lmp_or_skip(test) && tool_or_skip(test, "mpirun", mpirun)
}

/// The values of a deck's `variable NAME index …` line (the insertion lists).
pub fn index_list(deck: &str, name: &str) -> Vec<f64> {
    let key = format!("variable {name} index ");
    let line = deck
        .lines()
        .find(|l| l.starts_with(&key))
        .unwrap_or_else(|| panic!("no {key}"));
    line[key.len()..]
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect()
}

//! Helpers shared by the integration tests: run the binary, read CSVs, small DEM scenes.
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

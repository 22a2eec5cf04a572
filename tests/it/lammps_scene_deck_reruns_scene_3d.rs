//! `janssen lammps deck --scene` of a 3D run scene writes a deck (spheres in a cylinder, same
//! law, walls, dt and fix order as the engine) that ends where `janssen simulate` ends, to
//! round-off (< 1e-10 in every position, velocity and spin), here on the shipped oblique
//! spinning collision (models/scenes/collision3d.toml) and on 10 000 steps of the shipped
//! 500-sphere column restarted from its CSV (shear histories re-mobilised from zero). The
//! column's `--column-decomposition` deck (`processors 1 1 *`, `balance … shift z`) run by
//! `mpirun -np 2 lmp` ends there too: the decomposition changes only the order of the sums.

use crate::common::{janssen_sets, lmp_or_skip, mpirun_lmp_or_skip};
use crate::common3d::*;

/// Whether `mpirun` is on PATH.
/// Runs the deck in `dir` with `mpirun -np 2 lmp`.
fn run_mpirun(dir: &std::path::Path) {
    let mut cmd = std::process::Command::new("mpirun");
    // Open MPI refuses to run as root unless told to.
    let root = std::fs::read_to_string("/proc/self/status")
        .map(|t| {
            t.lines()
                .any(|l| l.starts_with("Uid:") && l.split_whitespace().nth(1) == Some("0"))
        })
        .unwrap_or(false);
    if root {
        cmd.arg("--allow-run-as-root");
    }
    let o = cmd
        .args([
            "-np",
            "2",
            "lmp",
            "-in",
            "in.deck",
            "-log",
            "log.lammps",
            "-screen",
            "none",
        ])
        .current_dir(dir)
        .env("OMP_NUM_THREADS", "1")
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "mpirun: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn deck_then_simulate(scene: &str, sets: &[&str], mpi: bool) -> (f64, f64, f64, usize) {
    let dir = tempfile::tempdir().unwrap();
    let deck_dir = dir.path().join("deck");
    let mut args = vec![
        "--quiet",
        "lammps",
        "deck",
        "--scene",
        scene,
        "--out",
        deck_dir.to_str().unwrap(),
    ];
    if mpi {
        args.push("--column-decomposition");
    }
    let o = janssen_sets(&args, sets);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let deck = std::fs::read_to_string(deck_dir.join("in.deck")).unwrap();
    for must in [
        "dimension 3",
        "gran/hooke/history",
        "fix integ all nve/sphere\n",
        "vector 0 0 -1",
    ] {
        assert!(
            deck.contains(must) || (must == "vector 0 0 -1" && !deck.contains("gravity")),
            "deck lacks {must}"
        );
    }
    assert!(!deck.contains("enforce2d") && !deck.contains("disc"));
    assert_eq!(
        mpi,
        deck.contains("processors 1 1 *\n") && deck.contains("balance 1.0 shift z 20 1.0\n")
    );
    if !lmp_or_skip("lammps_scene_deck_reruns_scene_3d") {
        return (0.0, 0.0, 0.0, 0);
    }
    if mpi {
        run_mpirun(&deck_dir);
    } else {
        janssen::lammps::lmp::run_lmp(&deck_dir).unwrap();
    }
    let frame = janssen::lammps::lmp::read_last_frame_3d(&deck_dir.join("dump.lammpstrj")).unwrap();
    let sim = dir.path().join("sim");
    let o = janssen_sets(
        &[
            "--quiet",
            "simulate",
            scene,
            "--threads",
            "1",
            "--out",
            sim.to_str().unwrap(),
        ],
        sets,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(sim.join("final.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "id,x,y,z,vx,vy,vz,omega_x,omega_y,omega_z,diameter,mass"
    );
    let sim_rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .skip(1)
                .take(9)
                .map(|c| c.parse().unwrap())
                .collect()
        })
        .collect();
    let (dx, dv, dw) = max_diff(&frame.rows, &sim_rows);
    (dx, dv, dw, sim_rows.len())
}

#[test]
fn scene_deck_of_a_3d_run_scene_ends_where_simulate_ends() {
    for (scene, sets) in [
        ("models/scenes/collision3d.toml", vec![]),
        ("models/scenes/column500.toml", vec!["protocol.steps=10000"]),
    ] {
        let (dx, dv, dw, n) = deck_then_simulate(scene, &sets, false);
        eprintln!("{scene} {sets:?}: {n} spheres, max |Δx| = {dx:e}, |Δv| = {dv:e}, |Δω| = {dw:e}");
        assert!(
            dx < 1e-10 && dv < 1e-10 && dw < 1e-10,
            "{scene}: {dx:e} {dv:e} {dw:e}"
        );
    }
}

#[test]
fn column_deck_under_mpirun_ends_where_simulate_ends() {
    if !mpirun_lmp_or_skip("column_deck_under_mpirun_ends_where_simulate_ends") {
        return;
    }
    let (dx, dv, dw, n) = deck_then_simulate(
        "models/scenes/column500.toml",
        &["protocol.steps=2000"],
        true,
    );
    eprintln!("column500, mpirun -np 2, 2000 steps: {n} spheres, max |Δx| = {dx:e}, |Δv| = {dv:e}, |Δω| = {dw:e}");
    assert!(
        dx < 1e-10 && dv < 1e-10 && dw < 1e-10,
        "{dx:e} {dv:e} {dw:e}"
    );
}

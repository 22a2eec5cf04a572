//! `janssen lammps deck --scene` writes a 2D LAMMPS deck of a DEM scene; when `lmp` is on PATH the
//! deck runs and ends where `janssen simulate` ends (same law, walls, dt and fix order), here on
//! the shipped collision scene. Without `lmp` the run part is skipped with a printed reason (and fails under CI=true).

use crate::common::{janssen, lmp_or_skip};

#[test]
fn scene_deck_runs_and_matches_simulate() {
    let dir = tempfile::tempdir().unwrap();
    let deck_dir = dir.path().join("deck");
    let o = janssen(&[
        "lammps",
        "deck",
        "--scene",
        "models/scenes/collision.toml",
        "--out",
        deck_dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let deck = std::fs::read_to_string(deck_dir.join("in.deck")).unwrap();
    for must in [
        "dimension",
        "gran/hooke/history",
        "nve/sphere",
        "disc",
        "enforce2d",
    ] {
        assert!(deck.contains(must), "deck lacks {must}");
    }
    // 3D and 2D flags do not mix.
    let o = janssen(&[
        "lammps",
        "deck",
        "--scene",
        "models/scenes/collision.toml",
        "--diameter",
        "4",
    ]);
    assert_eq!(o.status.code(), Some(2));
    if !lmp_or_skip("lammps_scene_deck_reruns_scene") {
        return;
    }
    janssen::lammps::deck2d::run_lmp(&deck_dir).unwrap();
    let frame = janssen::lammps::deck2d::read_last_frame(&deck_dir.join("dump.lammpstrj")).unwrap();
    let sim = dir.path().join("sim");
    let o = janssen(&[
        "simulate",
        "models/scenes/collision.toml",
        "--out",
        sim.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(sim.join("final.csv")).unwrap();
    let mut worst = 0.0f64;
    for (k, line) in text.lines().skip(1).enumerate() {
        let v: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        let a = frame.atoms[k];
        worst = worst.max((v[1] - a[0]).abs()).max((v[2] - a[1]).abs());
    }
    assert_eq!(frame.atoms.len(), text.lines().count() - 1);
    assert!(worst < 1e-10, "max position difference {worst:e}");
}

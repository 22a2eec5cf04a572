//! A 2D deposition scene written as a LAMMPS deck (`janssen lammps deck --scene`) inserts the
//! same disks at the same x as `janssen simulate` (the insertion RNG is the engine's), so the
//! total mass after every insertion agrees to print precision; the log ingests into slot
//! readings that `janssen fit` accepts. The LAMMPS part is skipped with a reason without `lmp` (and fails under CI=true).

use crate::common::{janssen, lmp_or_skip};

#[test]
fn deposition_deck_matches_the_engine_insertions() {
    let dir = tempfile::tempdir().unwrap();
    let deck = dir.path().join("deck");
    let n = "6";
    let o = janssen(&[
        "lammps",
        "deck",
        "--scene",
        "models/scenes/deposit-small.toml",
        "--set",
        &format!("protocol.n_insert={n}"),
        "--set",
        "protocol.max_steps=30000",
        "--out",
        deck.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(deck.join("in.deposit")).unwrap();
    for must in [
        "dimension 2",
        "xplane 0.0 5 contacts",
        "yplane 0.0 NULL contacts",
        "nve/sphere disc",
        "enforce2d",
        "variable ds index",
    ] {
        assert!(text.contains(must), "deck lacks {must}");
    }
    // The engine's own run of the same scene.
    let sim = dir.path().join("sim");
    let o = janssen(&[
        "simulate",
        "models/scenes/deposit-small.toml",
        "--set",
        &format!("protocol.n_insert={n}"),
        "--set",
        "protocol.max_steps=30000",
        "--out",
        sim.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let dem: Vec<f64> = std::fs::read_to_string(sim.join("deposit.csv"))
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('n'))
        .map(|l| l.split(',').nth(2).unwrap().parse().unwrap())
        .collect();
    assert_eq!(dem.len(), 6);
    if !lmp_or_skip("lammps_deposit2d_deck_reruns_deposition") {
        return;
    }
    let st = std::process::Command::new("lmp")
        .args(["-in", "in.deposit", "-log", "log.lammps", "-screen", "none"])
        .current_dir(&deck)
        .status()
        .unwrap();
    assert!(st.success());
    let log = deck.join("log.lammps");
    let lmp_mass: Vec<f64> = std::fs::read_to_string(&log)
        .unwrap()
        .lines()
        .filter(|l| l.starts_with("JANSSEN_RECORD"))
        .map(|l| l.split("mass=").nth(1).unwrap().trim().parse().unwrap())
        .collect();
    assert_eq!(lmp_mass.len(), dem.len());
    for (a, b) in lmp_mass.iter().zip(&dem) {
        assert!((a - b).abs() < 1e-5, "LAMMPS mass {a} vs engine {b}");
    }
    let readings = dir.path().join("r.csv");
    let o = janssen(&[
        "lammps",
        "ingest",
        log.to_str().unwrap(),
        "--out",
        readings.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r = std::fs::read_to_string(&readings).unwrap();
    assert!(r.starts_with("# simulated: LAMMPS 2D sequential deposition in a slot"));
    assert!(r.contains("lammps2d_W5_seed11,slot,5,"));
    let o = janssen(&["fit", readings.to_str().unwrap(), "--law", "hydrostatic"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

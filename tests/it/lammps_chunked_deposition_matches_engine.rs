//! Chunked deposition (`[protocol] chunk = k`: k non-overlapping grains inserted together,
//! then one relaxation) under the `force_balance` equilibrium rule, run by the engine and by
//! the LAMMPS deck of the same scene (`janssen lammps deck --scene`). The deck places every
//! grain of a chunk at the engine's offset above (pile top + drop height) and halts each run
//! with the same per-grain force and torque balance, so lmp records one line per chunk with
//! the same grain count and mass, and the first chunk (three spheres falling onto the bare
//! floor) ends in the same state to round-off: same steps, same base force, same top.
//! Without `lmp` the LAMMPS part is skipped with a reason (and fails under CI=true).

use crate::common::{index_list, janssen_sets, lmp_or_skip};
use janssen::dem::dim::Three;
use janssen::dem::protocols::deposit::{chunk_offsets, insertion, DepositParams};

const SCENE: &str = "models/scenes/deposit3d-small.toml";
const SETS: [&str; 6] = [
    "protocol.n_insert=9",
    "protocol.chunk=3",
    "protocol.max_steps=40000",
    "protocol.equilibrium=\"force_balance\"",
    "protocol.force_tol=0.05",
    "output.contacts_at=[]",
];

#[test]
fn chunk_offsets_stack_grains_without_overlap() {
    // two grains at the same spot are stacked one diameter apart; a third 0.6σ away rests on
    // the one below it at the touching distance; a grain far away stays at R
    let g = [
        (1.0, [0.0, 0.0]),
        (1.0, [0.0, 0.0]),
        (1.0, [0.6, 0.0]),
        (1.0, [3.0, 0.0]),
    ];
    let off = chunk_offsets::<Three>(&g);
    assert_eq!(off[0], 0.5);
    assert_eq!(off[1], 1.5);
    assert!((off[2] - (1.5 + 0.8)).abs() < 1e-15, "{off:?}");
    assert_eq!(off[3], 0.5);
    for i in 0..g.len() {
        for j in 0..i {
            let dx = g[i].1[0] - g[j].1[0];
            let dz = off[i] - off[j];
            assert!(
                dx * dx + dz * dz >= 1.0 - 1e-12,
                "grains {j} and {i} overlap"
            );
        }
    }
}

#[test]
fn chunked_deck_matches_the_engine() {
    let dir = tempfile::tempdir().unwrap();
    let deck_dir = dir.path().join("deck");
    let o = janssen_sets(
        &[
            "lammps",
            "deck",
            "--scene",
            SCENE,
            "--out",
            deck_dir.to_str().unwrap(),
        ],
        &SETS,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(deck_dir.join("in.deposit")).unwrap();
    for must in [
        "fix eq all halt 1000 v_imb < 5e-2",
        "variable fr atom sqrt(fx*fx+fy*fy+fz*fz)/(mass*1)",
        "chunk=3",
        "equilibrium=force_balance",
        "variable j loop ${ks}",
    ] {
        assert!(text.contains(must), "deck lacks {must}");
    }
    // the deck's offsets are the engine's
    let sets: Vec<String> = SETS.iter().map(|s| s.to_string()).collect();
    let scene = janssen::dem::Scene::load(SCENE, &sets).unwrap();
    let p = DepositParams::from_scene(&scene);
    let os = index_list(&text, "os");
    for c in 0..3 {
        let grains: Vec<_> = (3 * c..3 * c + 3)
            .map(|k| insertion::<Three>(&p, scene.container.diameter, k))
            .collect();
        let off = chunk_offsets::<Three>(&grains);
        assert_eq!(&os[3 * c..3 * c + 3], &off[..], "chunk {c}");
    }
    let sim = dir.path().join("sim");
    let o = janssen_sets(
        &[
            "--quiet",
            "simulate",
            SCENE,
            "--threads",
            "1",
            "--out",
            sim.to_str().unwrap(),
        ],
        &SETS,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let dem: Vec<Vec<f64>> = std::fs::read_to_string(sim.join("deposit.csv"))
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('n'))
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(dem.len(), 3, "one record per chunk");
    assert_eq!(
        dem.iter().map(|r| r[0]).collect::<Vec<_>>(),
        [3.0, 6.0, 9.0]
    );
    if !lmp_or_skip("lammps_chunked_deposition_matches_engine") {
        return;
    }
    janssen::lammps::lmp::run_lmp_deck(&deck_dir, "in.deposit").unwrap();
    let log = std::fs::read_to_string(deck_dir.join("log.lammps")).unwrap();
    let records: Vec<&str> = log
        .lines()
        .filter(|l| l.starts_with("JANSSEN_RECORD"))
        .collect();
    assert_eq!(records.len(), 3, "{log}");
    let field = |r: &str, k: &str| -> f64 {
        r.split_whitespace()
            .find_map(|t| t.strip_prefix(&format!("{k}=")))
            .unwrap()
            .parse()
            .unwrap()
    };
    for (r, d) in records.iter().zip(&dem) {
        eprintln!(
            "lmp n {} base {} top {} steps {} settled {} | engine n {} base {} top {} steps {}",
            field(r, "n"),
            field(r, "base_fz"),
            field(r, "top"),
            field(r, "steps"),
            field(r, "settled"),
            d[0],
            d[3],
            d[1],
            d[6]
        );
        assert_eq!(field(r, "n"), d[0]);
        assert!((field(r, "mass") - d[2]).abs() < 1e-9);
    }
    // the first chunk: three spheres on the bare floor, same state to round-off
    let (r, d) = (records[0], &dem[0]);
    assert_eq!(field(r, "steps"), d[6], "steps of the first relaxation");
    assert!((field(r, "base_fz") - d[3]).abs() < 1e-6, "base force");
    assert!((field(r, "top") - d[1]).abs() < 1e-6, "top");
}

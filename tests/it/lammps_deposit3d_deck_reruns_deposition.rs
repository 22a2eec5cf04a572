//! A 3D deposition scene written as a LAMMPS deck (`janssen lammps deck --scene`) inserts the
//! same spheres at the same horizontal positions as `janssen simulate`: the deck lists the
//! positions the engine's insertion RNG gives ([`insertion`], the function the engine's
//! `insert` calls) in full precision, and lmp reports inserting exactly those. The equilibrium
//! rule is the engine's (KE per grain, translational + rotational, below the threshold every
//! `check_every` steps, at most `max_steps`), so the total mass after every insertion agrees;
//! the log ingests into cylinder readings that `janssen fit` accepts. Without `lmp` the LAMMPS
//! part is skipped with a reason (and fails under CI=true).

use crate::common::{index_list, janssen, janssen_sets, lmp_or_skip};
use janssen::dem::dim::Three;
use janssen::dem::protocols::deposit::{insertion, DepositParams};

const SCENE: &str = "models/scenes/deposit3d-small.toml";
const SETS: [&str; 2] = ["protocol.n_insert=6", "protocol.max_steps=30000"];

#[test]
fn deposition_deck_matches_the_engine_insertions() {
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
        "dimension 3",
        "zcylinder 2 contacts",
        "zplane 0.0 NULL contacts",
        "fix integ all nve/sphere\n",
        "vector 0 0 -1",
        "fix eq all halt 1000 v_kepg < 1e-8",
        "run 30000",
        "JANSSEN_DECK geometry=cylinder diameter=4 height=8 ",
    ] {
        assert!(text.contains(must), "deck lacks {must}");
    }
    // The deck's insertion list is the engine's, bit for bit.
    let sets: Vec<String> = SETS.iter().map(|s| s.to_string()).collect();
    let scene = janssen::dem::Scene::load(SCENE, &sets).unwrap();
    let p = DepositParams::from_scene(&scene);
    let (xs, ys, ds) = (
        index_list(&text, "xs"),
        index_list(&text, "ys"),
        index_list(&text, "ds"),
    );
    assert_eq!(xs.len(), 6);
    for k in 0..6 {
        let (d, xy) = insertion::<Three>(&p, scene.container.diameter, k);
        assert_eq!([xs[k], ys[k], ds[k]], [xy[0], xy[1], d], "insertion {k}");
        assert!(xy[0].hypot(xy[1]) <= 1.5, "inside the insertion disc");
    }
    // The engine's own run of the same scene.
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
    assert_eq!(dem.len(), 6);
    if !lmp_or_skip("lammps_deposit3d_deck_reruns_deposition") {
        return;
    }
    janssen::lammps::lmp::run_lmp_deck(&deck_dir, "in.deposit").unwrap();
    let log = deck_dir.join("log.lammps");
    let records: Vec<String> = std::fs::read_to_string(&log)
        .unwrap()
        .lines()
        .filter(|l| l.starts_with("JANSSEN_RECORD"))
        .map(String::from)
        .collect();
    assert_eq!(records.len(), dem.len());
    let field = |r: &str, k: &str| -> f64 {
        r.split_whitespace()
            .find_map(|t| t.strip_prefix(&format!("{k}=")))
            .unwrap()
            .parse()
            .unwrap()
    };
    for (k, (r, d)) in records.iter().zip(&dem).enumerate() {
        assert_eq!(
            [field(r, "x"), field(r, "y")],
            [xs[k], ys[k]],
            "lmp inserted elsewhere"
        );
        let (m_lmp, m_dem) = (field(r, "mass"), d[2]);
        eprintln!(
            "insertion {}: lmp mass {m_lmp}, base {:.6}, top {:.4}, steps {}; engine mass {m_dem}, base {:.6}, top {:.4}, steps {}",
            k + 1, field(r, "base_fz"), field(r, "top"), field(r, "steps"), d[3], d[1], d[6]
        );
        assert!(
            (m_lmp - m_dem).abs() < 1e-9,
            "LAMMPS mass {m_lmp} vs engine {m_dem}"
        );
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
    assert!(
        r.starts_with("# simulated: LAMMPS 3D sequential deposition in a cylinder"),
        "{r}"
    );
    assert!(r.contains("lammps3d_D4_seed1,cylinder,4,"), "{r}");
    let o = janssen(&["fit", readings.to_str().unwrap(), "--law", "hydrostatic"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

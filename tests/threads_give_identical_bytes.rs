//! The engine's result does not depend on the thread count: pair forces are computed in
//! parallel into per-pair slots and every grain sums its own in a fixed order, so
//! `janssen simulate --threads 1` and `--threads 2` write the same `final.csv` bytes (17
//! significant digits), for disks in a slot and for spheres in a cylinder (a falling,
//! colliding pile and the shipped settled 500-sphere column).

mod common;
#[path = "common3d/mod.rs"]
mod common3d;
use common::janssen;
use common3d::*;

fn final_csv(scene: &str, threads: &str, sets: &[&str]) -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut args = vec![
        "--quiet",
        "simulate",
        scene,
        "--out",
        out.to_str().unwrap(),
        "--threads",
        threads,
    ];
    for s in sets {
        args.extend(["--set", s]);
    }
    let o = janssen(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::read(out.join("final.csv")).unwrap()
}

fn same_bytes(what: &str, scene: &str, sets: &[&str]) {
    let a = final_csv(scene, "1", sets);
    let b = final_csv(scene, "2", sets);
    let first = String::from_utf8_lossy(&a)
        .lines()
        .nth(1)
        .unwrap_or("")
        .to_string();
    eprintln!(
        "{what}: {} bytes, identical = {}; first row {first}",
        a.len(),
        a == b
    );
    assert!(a.len() > 100);
    assert!(
        a == b,
        "{what}: --threads 1 and 2 wrote different final.csv"
    );
}

#[test]
fn two_dimensional_pile_same_bytes_for_one_and_two_threads() {
    same_bytes(
        "2D pile (60 disks, 20000 steps)",
        "models/scenes/pile.toml",
        &[
            "protocol.kind=\"run\"",
            "protocol.steps=20000",
            "output.contacts=false",
            "output.snapshot=false",
        ],
    );
}

#[test]
fn three_dimensional_piles_same_bytes_for_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("pile3d.toml");
    let header = "dimension = 3\n[container]\nkind = \"cylinder\"\ndiameter = 5.0\n\
        [material]\nmu = 0.3\n[protocol]\nkind = \"run\"\nsteps = 20000\n\
        [output]\ncontacts = false\nsnapshot = false\n";
    std::fs::write(
        &path,
        scene_text(header, &loose_pile(5.0, 6, 1.21, 0.2, 0.5, 2.0, 3)),
    )
    .unwrap();
    same_bytes(
        "3D falling pile (54 spheres, 20000 steps)",
        path.to_str().unwrap(),
        &[],
    );
    same_bytes(
        "3D column500 (500 spheres, 3000 steps)",
        "models/scenes/column500.toml",
        &["protocol.steps=3000"],
    );
}

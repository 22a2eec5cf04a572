//! The engine's result does not depend on the thread count: pair forces are computed in
//! parallel into per-pair slots and every grain sums its own in a fixed order, so
//! `janssen simulate --threads 1` and `--threads 2` write the same `final.csv` bytes (17
//! significant digits), for a relaxed pile of disks in a slot (about 100 contacts) and for the
//! shipped settled column of 500 spheres in a cylinder (about 1200 contacts).

use crate::common::janssen_sets;

fn simulate(scene: &str, threads: &str, out: &std::path::Path, sets: &[&str]) {
    let o = janssen_sets(
        &[
            "--quiet",
            "simulate",
            scene,
            "--out",
            out.to_str().unwrap(),
            "--threads",
            threads,
        ],
        sets,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn same_bytes(what: &str, scene: &str, sets: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("t1"), dir.path().join("t2"));
    simulate(scene, "1", &a, sets);
    simulate(scene, "2", &b, sets);
    let (a, b) = (
        std::fs::read(a.join("final.csv")).unwrap(),
        std::fs::read(b.join("final.csv")).unwrap(),
    );
    eprintln!(
        "{what}: final.csv {} bytes, identical for 1 and 2 threads: {}",
        a.len(),
        a == b
    );
    assert!(a.len() > 1000);
    assert!(
        a == b,
        "{what}: --threads 1 and 2 wrote different final.csv"
    );
}

#[test]
fn relaxed_disk_pile_same_bytes_for_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let relaxed = dir.path().join("relaxed");
    simulate(
        "models/scenes/pile.toml",
        "1",
        &relaxed,
        &["output.snapshot=false", "output.contacts=false"],
    );
    let csv = format!("particles_csv=\"{}\"", relaxed.join("final.csv").display());
    same_bytes(
        "2D relaxed pile (60 disks, 2000 steps)",
        "models/scenes/pile.toml",
        &[
            &csv,
            "generator.n=0",
            "protocol.kind=\"run\"",
            "protocol.steps=2000",
            "output.snapshot=false",
            "output.contacts=false",
        ],
    );
}

#[test]
fn sphere_column_same_bytes_for_one_and_two_threads() {
    same_bytes(
        "3D column500 (500 spheres, 1000 steps)",
        "models/scenes/column500.toml",
        &["protocol.steps=1000"],
    );
}

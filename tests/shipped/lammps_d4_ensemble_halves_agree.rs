//! The shipped LAMMPS cross-check ensemble at D = 4σ (`data/dem3d/lammps-D4`, issue 10 item 3):
//! every seed folder holds settled readings in the readings format and a run.json with the
//! fields other tools read; the shipped summary.csv matches the binned maximum recomputed from
//! the readings; and two halves of the same ensemble (odd against even seeds) agree bin by bin
//! within 2 combined standard errors, as they must if the seeds are exchangeable replicates.

use janssen::fit::ensemble::{self, Bins};
use std::path::PathBuf;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/dem3d/lammps-D4")
}

#[test]
fn shipped_seeds_have_the_layout() {
    let ens = ensemble::load_dir(&dir()).unwrap();
    assert_eq!(ens.len(), 1);
    let e = &ens[0];
    assert_eq!(e.diameter, 4.0);
    assert!(e.replicates.len() >= 6, "{} seeds", e.replicates.len());
    for r in &e.replicates {
        let s = r.seed.unwrap();
        let folder = dir().join(format!("seed{s}"));
        let text = std::fs::read_to_string(folder.join("readings.csv")).unwrap();
        let header = text.lines().find(|l| !l.starts_with('#')).unwrap();
        assert_eq!(
            header,
            "series,geometry,diameter_sigma,height_sigma,added_mass_M,apparent_mass_M"
        );
        assert!(text.contains("settled records only"));
        let run: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(folder.join("run.json")).unwrap())
                .unwrap();
        assert_eq!(run["engine"], "lammps");
        assert_eq!(run["threads"], 1);
        assert_eq!(run["seed"], s);
        for k in [
            "engine_version",
            "cpu_seconds",
            "wall_seconds",
            "steps_per_grain",
            "settled_fraction",
            "commands",
        ] {
            assert!(!run[k].is_null(), "seed{s}: run.json lacks {k}");
        }
        assert!(run["final_top_sigma"].as_f64().unwrap() >= 16.0);
        assert!(folder.join("in.deposit").is_file());
        assert!(folder.join("log.lammps.gz").is_file() || folder.join("log.lammps").is_file());
    }
}

#[test]
fn shipped_summary_matches_its_definition() {
    let ens = ensemble::load_dir(&dir()).unwrap();
    let c = ensemble::binned_curve(&ens[0], &Bins::default());
    let m = c.max().unwrap();
    let text = std::fs::read_to_string(dir().join("summary.csv")).unwrap();
    let row: Vec<&str> = text.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(row[0], "4");
    assert_eq!(row[1].parse::<usize>().unwrap(), ens[0].replicates.len());
    let f = |i: usize| row[i].parse::<f64>().unwrap();
    assert!((f(2) - m.mean).abs() < 1e-6);
    assert!((f(3) - m.se.unwrap()).abs() < 1e-6);
    assert_eq!(f(4), m.h_at_max);
    // The heights come from the replicate fit and carry between-seed errors; nothing flagged.
    assert_eq!(row.len(), 12);
    for (i, cell) in row.iter().enumerate().take(11).skip(5) {
        assert!(cell.parse::<f64>().unwrap().is_finite(), "column {i}");
    }
    assert_eq!(row[11], "", "flags");
}

#[test]
fn odd_and_even_seeds_agree_bin_by_bin() {
    let ens = ensemble::load_dir(&dir()).unwrap();
    let e = &ens[0];
    let odd = e.subset(|s| s % 2 == 1);
    let even = e.subset(|s| s % 2 == 0);
    assert!(odd.replicates.len() >= 3 && even.replicates.len() >= 3);
    let b = Bins::default();
    let rows = ensemble::compare_curves(
        &ensemble::binned_curve(&odd, &b),
        &ensemble::binned_curve(&even, &b),
        2.0,
    )
    .unwrap();
    print!(
        "{}",
        ensemble::comparison_table(&rows, "odd seeds", "even seeds", 2.0)
    );
    assert_eq!(rows.len(), b.len());
    for r in &rows {
        assert!(r.agree, "bin [{}, {}): |z| = {:.2}", r.lo, r.hi, r.z);
    }
}

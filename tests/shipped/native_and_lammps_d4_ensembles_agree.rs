//! Issue 10 item 3 on the shipped data: the native engine's D = 4σ ensemble
//! (`data/dem3d/sweep-diameter/D4`) and the LAMMPS ensemble of the same protocol
//! (`data/dem3d/lammps-D4`) agree bin by bin within two combined standard errors, and the
//! shipped `sweep-diameter/summary.csv` holds the binned maximum recomputed from the readings.
//! A native engine whose contact law, integration or deposition protocol drifted from LAMMPS
//! by more than the seed scatter would fail the first test once its runs were regenerated.

use crate::data;
use janssen::fit::ensemble::{self, Bins};

#[test]
fn native_and_lammps_agree_bin_by_bin_at_d4() {
    let native = ensemble::load_dir(&data("sweep-diameter")).unwrap();
    let n4 = native.iter().find(|e| e.diameter == 4.0).unwrap();
    let lmp = ensemble::load_dir(&data("lammps-D4")).unwrap();
    assert!(n4.replicates.len() >= 6 && lmp[0].replicates.len() >= 6);
    let b = Bins::default();
    let rows = ensemble::compare_curves(
        &ensemble::binned_curve(n4, &b),
        &ensemble::binned_curve(&lmp[0], &b),
        2.0,
    )
    .unwrap();
    print!(
        "{}",
        ensemble::comparison_table(&rows, "native", "LAMMPS", 2.0)
    );
    assert_eq!(rows.len(), b.len());
    for r in &rows {
        // the standard errors are those of ensembles of ≥ 6 seeds, not a wide window
        assert!(r.se < 0.035, "bin [{}, {}): se {}", r.lo, r.hi, r.se);
        assert!(r.agree, "bin [{}, {}): |z| = {:.2}", r.lo, r.hi, r.z);
    }
}

#[test]
fn shipped_diameter_summary_matches_its_definition() {
    let ens = ensemble::load_dir(&data("sweep-diameter")).unwrap();
    let text = std::fs::read_to_string(data("sweep-diameter/summary.csv")).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    assert_eq!(
        lines.next().unwrap(),
        "diameter_sigma,seeds,binned_max_mean,binned_max_se,h_at_max,h_a,h_a_se,h_star,h_star_se,h_d,h_d_se,flags"
    );
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), ens.len());
    for (e, row) in ens.iter().zip(&rows) {
        let m = ensemble::binned_curve(e, &Bins::default()).max().unwrap();
        assert_eq!(row[0].parse::<f64>().unwrap(), e.diameter);
        assert_eq!(row[1].parse::<usize>().unwrap(), e.replicates.len());
        assert!((row[2].parse::<f64>().unwrap() - m.mean).abs() < 1e-6);
        if let Some(se) = m.se {
            assert!((row[3].parse::<f64>().unwrap() - se).abs() < 1e-6);
        }
        assert_eq!(row[4].parse::<f64>().unwrap(), m.h_at_max);
    }
}

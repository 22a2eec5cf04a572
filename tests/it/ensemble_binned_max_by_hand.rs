//! The binned maximum of issue 10 (item 2), recomputed by hand on a three-seed fixture: 2σ
//! bins from 4σ to 16σ; per seed the mean m_a/m of the records in each bin, only bins with at
//! least 2 records; seeds averaged bin by bin; the maximum over bins every seed has, minus 1;
//! its standard error over seeds; the bin centre. The fixture is built so that each rule
//! matters: seed 1 has a single record in [10,12) (dropped), which removes that bin — the
//! highest of the seed-mean curve — from the maximum; records at 3.9σ and 16σ lie outside the
//! bins.

use janssen::fit::ensemble::{self, Bins};
use std::fmt::Write as _;
use std::process::Command;

const SEEDS: [&[(f64, f64)]; 3] = [
    &[
        (3.9, 3.0),
        (4.0, 1.00),
        (5.5, 1.02),
        (6.0, 1.04),
        (7.9, 1.06),
        (8.5, 1.10),
        (9.0, 1.08),
        (9.99, 1.12),
        (11.0, 1.00),
        (12.0, 0.95),
        (13.0, 0.97),
        (15.0, 0.90),
        (15.5, 0.92),
        (16.0, 5.0),
    ],
    &[
        (4.5, 1.00),
        (5.0, 1.00),
        (6.5, 1.08),
        (7.0, 1.10),
        (8.1, 1.02),
        (9.5, 1.04),
        (10.5, 1.30),
        (11.5, 1.30),
        (12.5, 0.99),
        (13.5, 1.01),
        (14.5, 0.90),
        (15.0, 0.90),
    ],
    &[
        (4.2, 1.02),
        (4.4, 1.02),
        (6.1, 1.06),
        (6.2, 1.06),
        (8.2, 1.05),
        (8.3, 1.07),
        (10.1, 1.20),
        (10.2, 1.20),
        (12.1, 0.98),
        (12.2, 1.00),
        (14.1, 0.95),
        (14.2, 0.95),
    ],
];

fn write_fixture(root: &std::path::Path) {
    for (s, pts) in SEEDS.iter().enumerate() {
        let dir = root.join(format!("D4/seed{}", s + 1));
        std::fs::create_dir_all(&dir).unwrap();
        let mut t = String::from("# synthetic fixture\nseries,geometry,diameter_sigma,height_sigma,added_mass_M,apparent_mass_M\n");
        for (h, r) in pts.iter() {
            let m = 10.0 * h;
            writeln!(t, "fix_seed{},cylinder,4,{h},{m},{}", s + 1, m * r).unwrap();
        }
        std::fs::write(dir.join("readings.csv"), t).unwrap();
    }
}

#[test]
fn binned_maximum_matches_the_hand_computation() {
    let tmp = tempfile::tempdir().unwrap();
    write_fixture(tmp.path());
    let ens = ensemble::load_dir(tmp.path()).unwrap();
    assert_eq!(ens.len(), 1);
    assert_eq!(ens[0].diameter, 4.0);
    assert_eq!(ens[0].replicates.len(), 3);
    let c = ensemble::binned_curve(&ens[0], &Bins::default());

    // Per-seed bin means by hand (None: fewer than 2 records).
    let want: [[Option<f64>; 6]; 3] = [
        [
            Some(1.01),
            Some(1.05),
            Some(1.10),
            None,
            Some(0.96),
            Some(0.91),
        ],
        [
            Some(1.00),
            Some(1.09),
            Some(1.03),
            Some(1.30),
            Some(1.00),
            Some(0.90),
        ],
        [
            Some(1.02),
            Some(1.06),
            Some(1.06),
            Some(1.20),
            Some(0.99),
            Some(0.95),
        ],
    ];
    for (s, row) in want.iter().enumerate() {
        for (i, w) in row.iter().enumerate() {
            let got = c.per_seed[s].means[i];
            match (got, w) {
                (Some(g), Some(w)) => {
                    assert!((g - w).abs() < 1e-12, "seed {s} bin {i}: {g} vs {w}")
                }
                (None, None) => {}
                _ => panic!("seed {s} bin {i}: {got:?} vs {w:?}"),
            }
        }
    }
    // The single record of seed 1 in [10,12) is counted but the bin is dropped for that seed.
    assert_eq!(c.per_seed[0].counts[3], 1);
    assert_eq!(c.stats[3].seeds, 2);
    assert!(!c.stats[3].in_every_seed);
    assert!((c.stats[3].mean - 1.25).abs() < 1e-12);

    // Seed-mean curve and its maximum over bins every seed has: [6,8) at 1.0666…, not [10,12).
    let means = [1.01, 3.2 / 3.0, 3.19 / 3.0, 1.25, 2.95 / 3.0, 0.92];
    for (i, m) in means.iter().enumerate() {
        assert!((c.stats[i].mean - m).abs() < 1e-12, "bin {i}");
    }
    let m = c.max().unwrap();
    assert_eq!(m.bin, 1);
    assert!((m.mean - (3.2 / 3.0 - 1.0)).abs() < 1e-12, "{}", m.mean);
    // s.e. over seeds of [6,8): values 1.05, 1.09, 1.06.
    let mu = 3.2 / 3.0;
    let var = ((1.05f64 - mu).powi(2) + (1.09f64 - mu).powi(2) + (1.06f64 - mu).powi(2)) / 2.0;
    let se = (var / 3.0).sqrt();
    assert!((m.se.unwrap() - se).abs() < 1e-12);
    assert!((se - 0.012_018_5).abs() < 1e-6);
    assert_eq!(m.h_at_max, 7.0);

    // The command writes the same numbers into summary.csv (no fits: heights empty).
    let out = tmp.path().join("summary.csv");
    let o = Command::new(env!("CARGO_BIN_EXE_janssen"))
        .args(["--quiet", "ensemble", "summary"])
        .arg(tmp.path())
        .args(["--no-fit", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success());
    let text = std::fs::read_to_string(&out).unwrap();
    // --quiet hides the chatter, never the result: the table is printed as written
    let printed = String::from_utf8_lossy(&o.stdout);
    assert_eq!(printed, text);
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "diameter_sigma,seeds,binned_max_mean,binned_max_se,h_at_max,h_a,h_a_se,h_star,h_star_se,h_d,h_d_se,flags"
    );
    assert_eq!(
        lines.next().unwrap(),
        "4,3,0.066667,0.012019,7.000000,,,,,,,"
    );
    let bins = std::fs::read_to_string(tmp.path().join("summary_bins.csv")).unwrap();
    assert!(bins.contains("\n4,10,12,11,2,"), "{bins}");
    assert!(bins.lines().nth(4).unwrap().ends_with(",0"), "{bins}");
}

#[test]
fn one_seed_gives_a_maximum_without_an_error() {
    let tmp = tempfile::tempdir().unwrap();
    write_fixture(tmp.path());
    let ens = ensemble::load_dir(&tmp.path().join("D4")).unwrap();
    let one = ens[0].subset(|s| s == 2);
    let c = ensemble::binned_curve(&one, &Bins::default());
    let m = c.max().unwrap();
    // With one seed every bin it has counts: [10,12) at 1.30 is the maximum, with no s.e.
    assert_eq!(m.bin, 3);
    assert!((m.mean - 0.30).abs() < 1e-12);
    assert!(m.se.is_none());
}

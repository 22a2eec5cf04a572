//! `janssen ensemble fc` on a constructed sweep whose answer is known by hand: two diameters,
//! two seeds each, a wall-friction profile of −F in a band 2–8σ deep (+0.3 Mg below, +0.01 Mg
//! above), n_c wall contacts per σ, weight λ per unit height. The measured band, F_c with its
//! seed error, n_c, λ, Eq. maxan's |F_c| n_c (1 − 2/8)/λ, and the test of a D-independent F_c
//! must come out as constructed; a bad --band is an input error (exit 2).

use crate::common::{janssen, read_csv};
use std::fmt::Write as _;
use std::path::Path;

const BINS: &str =
    "n,height_sigma,settled,depth_lo,depth_hi,contacts,sum_ft_up,sum_ft_up_sq,sum_fn";

/// One run: 3 settled records at fill 12σ (and one unsettled record that must be ignored),
/// column `d`, `nc` contacts per 1σ bin, band friction `fc`; readings with λ = `lambda` (m = λ h).
fn run(dir: &Path, d: f64, nc: u64, fc: f64, lambda: f64) {
    std::fs::create_dir_all(dir).unwrap();
    let mut t = format!("# constructed (test)\n{BINS}\n");
    for (rec, settled) in [(1, 1), (2, 1), (3, 0), (4, 1)] {
        for d in 0..12 {
            let f = if settled == 0 {
                100.0
            } else if d < 2 {
                0.01
            } else if d < 8 {
                fc
            } else {
                0.3
            };
            let c = nc as f64;
            let _ = writeln!(
                t,
                "{rec},12.0,{settled},{d},{},{nc},{},{},{}",
                d + 1,
                f * c,
                f * f * c,
                c
            );
        }
    }
    std::fs::write(dir.join("fw_bins.csv"), t).unwrap();
    let mut r = String::from(
        "# constructed (test)\nseries,geometry,diameter_sigma,height_sigma,added_mass_M,apparent_mass_M\n",
    );
    for k in 1..=24 {
        let h = 0.5 * k as f64;
        let _ = writeln!(r, "s,cylinder,{d},{h},{},{}", lambda * h, lambda * h);
    }
    std::fs::write(dir.join("readings.csv"), r).unwrap();
    std::fs::write(dir.join("run.json"), "{}\n").unwrap();
}

#[test]
fn a_constructed_band_gives_f_c_n_c_and_the_predicted_excess_by_hand() {
    let tmp = tempfile::tempdir().unwrap();
    let sw = tmp.path().join("sweep");
    // D = 4σ: F = −0.10, −0.12; D = 8σ: the same F, twice the contacts, four times λ
    run(&sw.join("D4/seed1"), 4.0, 10, -0.10, 10.0);
    run(&sw.join("D4/seed2"), 4.0, 10, -0.12, 10.0);
    run(&sw.join("D8/seed1"), 8.0, 20, -0.10, 40.0);
    run(&sw.join("D8/seed2"), 8.0, 20, -0.12, 40.0);
    let out = tmp.path().join("out");
    let o = janssen(&[
        "ensemble",
        "fc",
        sw.to_str().unwrap(),
        "--min-diameter",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (h, rows) = read_csv(&out.join("fc_by_diameter.csv"));
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    assert_eq!(rows.len(), 2);
    for (r, d, nc, pred) in [
        (&rows[0], 4.0, 10.0, 0.11 * 10.0 * 0.75 / 10.0),
        (&rows[1], 8.0, 20.0, 0.11 * 20.0 * 0.75 / 40.0),
    ] {
        assert_eq!(r[col("diameter_sigma")], d);
        assert_eq!(
            (r[col("band_lo")], r[col("band_hi")]),
            (2.0, 8.0),
            "measured band"
        );
        assert_eq!(r[col("seeds")], 2.0);
        assert!((r[col("f_c")] + 0.11).abs() < 1e-9, "{}", r[col("f_c")]);
        // two seeds 0.02 apart: s.d. 0.02/√2, s.e. 0.01
        assert!(
            (r[col("f_c_se")] - 0.01).abs() < 1e-9,
            "{}",
            r[col("f_c_se")]
        );
        assert!((r[col("n_c")] - nc).abs() < 1e-9);
        assert!(
            (r[col("predicted_excess")] - pred).abs() < 1e-9,
            "{}",
            r[col("predicted_excess")]
        );
    }
    let text = String::from_utf8_lossy(&o.stdout);
    // the same F_c at both D: χ² = 0, p = 1, slope 0
    assert!(
        text.contains("χ² against a constant = 0.00 for 1 dof, P(χ² larger) = 1.000"),
        "{text}"
    );
    assert!(
        text.contains("slope of ln|F_c| on ln D = -0.00")
            || text.contains("slope of ln|F_c| on ln D = 0.00"),
        "{text}"
    );

    let bad = janssen(&[
        "ensemble",
        "fc",
        sw.to_str().unwrap(),
        "--band",
        "8",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--band"));
}

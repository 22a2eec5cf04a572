//! The strength of the anomaly falls as 1/D: over D = 50…10⁵σ the log–log slope of
//! max(m_a/m) − 1 against D printed by `janssen scaling` is within 0.01 of −1 (Eq. maxan:
//! excess ∝ n_c(D)/D² with n_c ∝ D/(1 + b/D)), and every row's excess equals Eq. maxan.

use crate::common::{janssen, read_csv};

#[test]
fn slope_is_minus_one_and_rows_match_maxan() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.csv");
    let o = janssen(&[
        "scaling",
        "--model",
        "models/paper-simulation.toml",
        "--diameters",
        "50:100000:log=25",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let line = text
        .lines()
        .find(|l| l.starts_with("log-log slope"))
        .expect("slope line");
    let slope: f64 = line
        .split_whitespace()
        .nth(6)
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("cannot parse slope from: {line}"));
    assert!((slope + 1.0).abs() < 0.01, "slope {slope}");
    let (header, rows) = read_csv(&out);
    assert_eq!(
        header,
        [
            "diameter_over_sigma",
            "max_ratio",
            "excess",
            "excess_analytic",
            "h_star",
            "h_d"
        ]
    );
    assert_eq!(rows.len(), 25);
    for r in &rows {
        assert!(r[2] > 0.0, "excess must not cancel to 0 at D = {}", r[0]);
        assert!(
            ((r[2] - r[3]) / r[3]).abs() < 1e-10,
            "D = {}: {} vs {}",
            r[0],
            r[2],
            r[3]
        );
        // h_d barely depends on D (paper Fig. 2b).
        assert!(r[5] > 10.5 && r[5] < 14.0, "h_d = {}", r[5]);
    }
    // Local slope between the last two points: −1 to 1e-4 (b/D → 0).
    let n = rows.len();
    let local = (rows[n - 1][2] / rows[n - 2][2]).ln() / (rows[n - 1][0] / rows[n - 2][0]).ln();
    assert!((local + 1.0).abs() < 1e-4, "local slope {local}");
}

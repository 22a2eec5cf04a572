//! `janssen predict` with the paper's simulation set (φ = 0.6) against formulas written out here,
//! independently of the library: the closed form Σ = ρz + C max(0, z − h_a) up to h*, and above h*
//! the integrating-factor solution Σ(u) = e^{−G(u)} [Σ* + ρ ∫₀ᵘ e^{G(s)} ds] by composite
//! Simpson with 40 000 panels (error < 1e-13 here). Also max(m_a/m) − 1 = Eq. maxan.

use crate::common::{janssen, read_csv};
use std::f64::consts::PI;

const XI: f64 = 5.6;
const HA: f64 = 5.6;
const HS: f64 = 10.5;
const FC: f64 = -0.36;
const K: f64 = 0.14;
const PHI: f64 = 0.6;

fn consts(d: f64) -> (f64, f64, f64) {
    let rho = PHI / (PI / 6.0);
    let nc = 0.8 * PI * d / (1.0 + 0.9 / d);
    let c_band = -nc * FC / (PI * d * d / 4.0);
    let c_deep = 4.0 / d * K;
    (rho, c_band, c_deep)
}

fn independent_ratio(d: f64, h: f64) -> f64 {
    let (rho, cb, c) = consts(d);
    if h <= HS {
        return (rho * h + cb * (h - HA).max(0.0)) / (rho * h);
    }
    let s_star = rho * HS + cb * (HS - HA);
    let g = |u: f64| c * (u - XI * (1.0 - (-u / XI).exp()));
    let u = h - HS;
    let n = 40_000;
    let dh = u / n as f64;
    let mut acc = 0.0;
    for i in 0..=n {
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        acc += w * (g(i as f64 * dh) - g(u)).exp();
    }
    let integral = acc * dh / 3.0;
    let sigma = s_star * (-g(u)).exp() + rho * integral;
    sigma / (rho * h)
}

#[test]
fn curve_matches_closed_form_and_independent_solution() {
    let dir = tempfile::tempdir().unwrap();
    for d in [4.0, 8.0, 16.0, 29.0] {
        let out = dir.path().join(format!("c{d}.csv"));
        let o = janssen(&[
            "predict",
            "--model",
            "models/paper-simulation.toml",
            "--diameter",
            &d.to_string(),
            "--heights",
            "0.25:40:step=0.25",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let (header, rows) = read_csv(&out);
        assert_eq!(
            header,
            ["h_over_sigma", "m_over_M", "ma_over_M", "ma_over_m"]
        );
        assert_eq!(rows.len(), 160);
        let (mut worst_closed, mut worst_deep) = (0.0f64, 0.0f64);
        for r in &rows {
            let (h, ratio) = (r[0], r[3]);
            let want = independent_ratio(d, h);
            let err = ((ratio - want) / want).abs();
            if h <= HS {
                worst_closed = worst_closed.max(err);
            } else {
                worst_deep = worst_deep.max(err);
            }
            // The CSV is self-consistent: m_a/m = ma/m.
            assert!((r[2] / r[1] - ratio).abs() < 1e-12 * ratio);
        }
        assert!(
            worst_closed < 1e-12,
            "D={d}: closed form off by {worst_closed:e}"
        );
        assert!(
            worst_deep < 1e-9,
            "D={d}: deep column off by {worst_deep:e}"
        );
    }
}

#[test]
fn maximum_equals_eq_maxan() {
    for d in [4.0, 8.0, 16.0, 29.0] {
        let o = janssen(&[
            "predict",
            "--model",
            "models/paper-simulation.toml",
            "--diameter",
            &d.to_string(),
            "--json",
        ]);
        assert!(o.status.success());
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let (rho, _, _) = consts(d);
        let nc = 0.8 * PI * d / (1.0 + 0.9 / d);
        // Paper Eq. (maxan), as printed: 4|F_c| n_c /(π ρ g D²) (1 − h_a/h*).
        let maxan = 4.0 * FC.abs() * nc / (PI * rho * d * d) * (1.0 - HA / HS);
        let excess = v["max_ratio"].as_f64().unwrap() - 1.0;
        assert!(
            ((excess - maxan) / maxan).abs() < 1e-10,
            "D={d}: {excess} vs {maxan}"
        );
        assert!(((v["excess"].as_f64().unwrap() - maxan) / maxan).abs() < 1e-12);
        assert_eq!(v["h_star"].as_f64().unwrap(), HS);
        for key in ["h_d", "m_inf", "solver", "evaluations", "seconds"] {
            assert!(!v[key].is_null(), "missing {key}");
        }
        // h_d is where m_a/m returns to 1: check it with the independent solution.
        let hd = v["h_d"].as_f64().unwrap();
        assert!(
            (independent_ratio(d, hd) - 1.0).abs() < 1e-9,
            "D={d}: h_d={hd}"
        );
    }
}

//! `janssen fit` says what it did to the readings and where it went beyond them: `--bin N`
//! averages runs of N readings and the report (text and JSON) states it with the counts; the
//! deep-column mass m∞ of a column filled only to a few ξ is flagged as an extrapolation; a
//! long logger file (2·10⁴ readings, the dense-heights path of the solver) fits to the same
//! parameters as its binned version within their standard errors.

use crate::common::janssen;
use serde_json::Value;

fn ok(o: &std::process::Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).to_string()
}

fn synth(path: &str, heights: &str) {
    ok(&janssen(&[
        "synth",
        "--model",
        "models/paper-simulation.toml",
        "--diameters",
        "16",
        "--heights",
        heights,
        "--out",
        path,
        "--quiet",
    ]));
}

fn value(report: &Value, name: &str) -> (f64, f64) {
    let p = report["fits"][0]["params"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == name)
        .unwrap();
    (p["value"].as_f64().unwrap(), p["se"].as_f64().unwrap())
}

#[test]
fn binning_is_stated_and_a_long_file_agrees_with_its_bins() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("long.csv");
    let c = csv.to_str().unwrap();
    synth(c, "1:60:n=20000");
    let full: Value =
        serde_json::from_str(&ok(&janssen(&["fit", c, "--json", "--quiet"]))).unwrap();
    let text = ok(&janssen(&["fit", c, "--bin", "100", "--quiet"]));
    assert!(
        text.contains("readings binned") && text.contains("20000 → 200"),
        "{text}"
    );
    let binned: Value = serde_json::from_str(&ok(&janssen(&[
        "fit", c, "--bin", "100", "--json", "--quiet",
    ])))
    .unwrap();
    assert_eq!(binned["n_readings"], 200);
    assert!(binned["notes"]
        .as_array()
        .unwrap()
        .iter()
        .any(|n| n.as_str().unwrap().contains("binned")));
    for name in ["xi", "h_a", "h_star", "f_c", "k"] {
        let (a, sa) = value(&full, name);
        let (b, sb) = value(&binned, name);
        assert!(
            (a - b).abs() < 3.0 * (sa * sa + sb * sb).sqrt(),
            "{name}: {a} ± {sa} (every reading) vs {b} ± {sb} (binned)"
        );
    }
}

#[test]
fn m_inf_beyond_the_data_is_flagged() {
    let dir = tempfile::tempdir().unwrap();
    let short = dir.path().join("short.csv");
    let tall = dir.path().join("tall.csv");
    synth(short.to_str().unwrap(), "1:20:step=0.5");
    synth(tall.to_str().unwrap(), "1:400:step=2");
    let s = ok(&janssen(&["fit", short.to_str().unwrap(), "--quiet"]));
    assert!(
        s.contains("note: m_inf of series") && s.contains("extrapolated"),
        "{s}"
    );
    let t = ok(&janssen(&["fit", tall.to_str().unwrap(), "--quiet"]));
    assert!(!t.contains("extrapolated"), "{t}");
}

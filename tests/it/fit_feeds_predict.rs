//! A fit feeds a prediction: the JSON report of a lab fit (readings in mm and g, k per
//! diameter) is a model for `janssen predict --model fit.json`. At a diameter the fit did not
//! see, the prediction's excess max(m_a/m) − 1 equals the fit's own `predicted_excess`; at each
//! fitted diameter the prediction's deep-column mass m∞ (which depends on that diameter's k)
//! equals the fit's `m_inf` of that series — so the per-diameter k and the lab units survive.

use crate::common::janssen;
use serde_json::Value;

fn ok(o: &std::process::Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).to_string()
}

fn derived<'a>(fit: &'a Value, name: &str, series: &str) -> &'a Value {
    fit["fits"][0]["derived"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["name"] == name && d["series"] == series)
        .unwrap_or_else(|| panic!("no {name} for {series}"))
}

#[test]
fn a_lab_fit_report_predicts_what_the_fit_predicted() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("lab.csv");
    let report = dir.path().join("fit.json");
    let (c, r) = (csv.to_str().unwrap(), report.to_str().unwrap());
    ok(&janssen(&[
        "synth",
        "--model",
        "models/paper-experiment.toml",
        "--diameters-mm",
        "49.1,172",
        "--heights",
        "1:60:step=1",
        "--noise",
        "0.01",
        "--out",
        c,
        "--quiet",
    ]));
    ok(&janssen(&[
        "fit",
        c,
        "--model",
        "models/paper-experiment.toml",
        "--per-series",
        "k",
        "--starts",
        "0",
        "--predict-diameter-mm",
        "100",
        "--out",
        r,
        "--quiet",
    ]));
    let fit: Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let ks: Vec<f64> = fit["fits"][0]["params"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["name"] == "k")
        .map(|p| p["value"].as_f64().unwrap())
        .collect();
    assert_eq!(ks.len(), 2, "k per diameter");
    assert!((ks[0] - ks[1]).abs() > 0.01, "the two k differ: {ks:?}");

    // the diameter the fit did not see
    let want = derived(&fit, "predicted_excess", "D=100mm")["value"]
        .as_f64()
        .unwrap();
    let p: Value = serde_json::from_str(&ok(&janssen(&[
        "predict",
        "--model",
        r,
        "--diameter-mm",
        "100",
        "--json",
    ])))
    .unwrap();
    let got = p["excess"].as_f64().unwrap();
    assert!(
        (got - want).abs() <= 1e-8 * want.abs(),
        "predict {got} vs fit {want}"
    );
    assert_eq!(p["lab"]["diameter_mm"].as_f64(), Some(100.0));

    // each fitted diameter: m∞ carries that diameter's k
    for s in fit["series"].as_array().unwrap() {
        let name = s["name"].as_str().unwrap();
        let mm = s["size_mm"].as_f64().unwrap();
        let want = derived(&fit, "m_inf", name)["value"].as_f64().unwrap();
        let p: Value = serde_json::from_str(&ok(&janssen(&[
            "predict",
            "--model",
            r,
            "--diameter-mm",
            &mm.to_string(),
            "--json",
        ])))
        .unwrap();
        let got = p["m_inf"].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-6 * want,
            "{name}: predict m_inf {got} vs fit {want}"
        );
    }

    // scaling reads the same report
    ok(&janssen(&[
        "scaling",
        "--model",
        r,
        "--diameters-mm",
        "49.1,100,172",
    ]));
}

#[test]
fn a_report_that_cannot_be_a_model_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, "{\"fits\": []}").unwrap();
    let o = janssen(&[
        "predict",
        "--model",
        bad.to_str().unwrap(),
        "--diameter",
        "8",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("not a fit report") && e.contains("janssen fit --out"),
        "{e}"
    );
    std::fs::write(&bad, "{\"fits\": [").unwrap();
    let o = janssen(&[
        "predict",
        "--model",
        bad.to_str().unwrap(),
        "--diameter",
        "8",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

//! Model comparison picks the law that made the data: on readings synthesized with the
//! reverse model, `--compare` prefers `reverse` by ΔAIC > 10 over every other law; on readings
//! synthesized with plain Janssen it does not prefer `reverse` (its four extra parameters buy
//! no χ² worth their AIC penalty). Runs the real binary: synth → fit --compare --out JSON.

use std::path::Path;
use std::process::Command;

fn janssen(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_janssen"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap();
    let so = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{args:?}: {}\n{so}",
        String::from_utf8_lossy(&out.stderr)
    );
    so
}

fn compare(law: &str, seed: &str, dir: &Path) -> serde_json::Value {
    let csv = dir.join(format!("{law}.csv"));
    let json = dir.join(format!("{law}.json"));
    janssen(&[
        "synth",
        "--model",
        "models/paper-experiment.toml",
        "--law",
        law,
        "--diameters",
        "8.27,16,28.96",
        "--heights",
        "1:60:step=1",
        "--noise",
        "0.02",
        "--realizations",
        "3",
        "--seed",
        seed,
        "--out",
        csv.to_str().unwrap(),
    ]);
    janssen(&[
        "fit",
        csv.to_str().unwrap(),
        "--compare",
        "--per-series",
        "k",
        "--rtol",
        "1e-8",
        "--out",
        json.to_str().unwrap(),
        "--quiet",
    ]);
    serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap()
}

#[test]
fn reverse_data_prefer_reverse_by_more_than_10() {
    let dir = tempfile::tempdir().unwrap();
    let r = compare("reverse", "11", dir.path());
    let c = &r["comparison"];
    eprintln!("{}", serde_json::to_string_pretty(&c["rows"]).unwrap());
    assert_eq!(c["preferred"], "reverse");
    let next = c["delta_aic_next"].as_f64().unwrap();
    assert!(next > 10.0, "ΔAIC to the next law {next}");
    // The report carries the solver's work.
    let ev = r["fits"][3]["outcome"]["cost_evaluations"]
        .as_u64()
        .unwrap();
    assert!(ev > 0);
}

#[test]
fn janssen_data_do_not_prefer_reverse() {
    let dir = tempfile::tempdir().unwrap();
    let r = compare("janssen", "12", dir.path());
    let c = &r["comparison"];
    eprintln!("{}", serde_json::to_string_pretty(&c["rows"]).unwrap());
    assert_ne!(c["preferred"], "reverse");
    let rev = c["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|row| row["law"] == "reverse")
        .unwrap();
    assert!(rev["delta_aic"].as_f64().unwrap() > 0.0);
    // The reverse fit to Janssen data cannot determine its band parameters: flagged.
    let fit = &r["fits"][3];
    assert_eq!(fit["law"], "reverse");
    let flagged: Vec<&str> = fit["params"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| {
            p["flags"]
                .as_array()
                .unwrap()
                .iter()
                .any(|f| f.as_str().unwrap().contains("not determined"))
        })
        .map(|p| p["label"].as_str().unwrap())
        .collect();
    eprintln!("flagged: {flagged:?}");
    assert!(
        flagged.contains(&"f_c") || flagged.contains(&"h_a"),
        "{flagged:?}"
    );
    // ... while the per-series k stay well determined.
    for p in fit["params"].as_array().unwrap() {
        if p["name"] == "k" {
            assert!(p["flags"].as_array().unwrap().is_empty(), "{p}");
        }
    }
}

//! The fit reads every producer's format: 2D DEM per-insertion CSVs (geometry and width from
//! their comment lines, one series per file), the LAMMPS ingest CSV (geometry column, no std:
//! unweighted, errors scaled by reduced χ²), and lab-unit scale readings without heights
//! (grain from the model file, heights derived with φ and said so in the report).

use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_janssen"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A Janssen column, m_a/m = (λ/h)(1 − e^{−h/λ}), λ = A/(P k), with a deterministic ±1% wiggle.
fn janssen_ratio(h: f64, p_over_a: f64, k: f64, i: usize) -> f64 {
    let lam = 1.0 / (p_over_a * k);
    lam / h * (1.0 - (-h / lam).exp()) * (1.0 + 0.01 * ((i as f64) * 2.39).sin())
}

fn report(json: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap()
}

#[test]
fn dem_files_are_one_slot_series_each() {
    let dir = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    for (w, seed) in [(10.0, 1), (20.0, 2)] {
        let mut s = format!(
            "# janssen deposit: scene=channel seed={seed} (simulated, 2D DEM)\n# geometry=slot diameter_sigma={w}\nn,height_sigma,added_mass_M,apparent_mass_M,wall_friction_M,kinetic_energy,steps\n"
        );
        let rho_a = 0.8 / (std::f64::consts::PI / 4.0) * w;
        for i in 1..=80 {
            let h = 0.5 * i as f64;
            let m = rho_a * h;
            let ma = m * janssen_ratio(h, 2.0 / w, 0.2, i);
            let _ = writeln!(s, "{i},{h},{m},{ma},{},1e-9,60000", m - ma);
        }
        let p = dir.path().join(format!("dem-w{w}.csv"));
        std::fs::write(&p, s).unwrap();
        files.push(p.display().to_string());
    }
    let json = dir.path().join("r.json");
    let (code, out, err) = run(&[
        "fit",
        &files[0],
        &files[1],
        "--law",
        "janssen",
        "--per-series",
        "k",
        "--out",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("simulated, 2D DEM"), "{out}");
    let r = report(&json);
    let series = r["series"].as_array().unwrap();
    assert_eq!(series.len(), 2);
    assert_eq!(series[0]["geometry"], "slot");
    assert_eq!(series[0]["name"], "dem-w10");
    assert_eq!(series[1]["size"], 20.0);
    assert_eq!(r["weighted"], false);
    assert!(r["notes"][0].as_str().unwrap().contains("wall_friction_M"));
    for e in r["fits"][0]["params"].as_array().unwrap() {
        let k = e["value"].as_f64().unwrap();
        assert!((k - 0.2).abs() < 0.01, "k = {k}");
    }
    // A --geometry flag that contradicts the file's comment is an error naming the line.
    let (code, _, err) = run(&["fit", &files[0], "--geometry", "cylinder"]);
    assert_eq!(code, 2);
    assert!(err.contains("dem-w10.csv:2"), "{err}");
}

#[test]
fn lammps_ingest_and_lab_files_fit() {
    let dir = tempfile::tempdir().unwrap();
    // LAMMPS ingest: series,geometry,diameter_sigma,height_sigma,added_mass_M,apparent_mass_M
    let mut s = String::from("# janssen lammps ingest (simulated, 3D DEM)\nseries,geometry,diameter_sigma,height_sigma,added_mass_M,apparent_mass_M\n");
    let rho = 0.6 / (std::f64::consts::PI / 6.0);
    for d in [6.0, 12.0] {
        let a = std::f64::consts::PI * d * d / 4.0;
        for i in 1..=40 {
            let h = i as f64;
            let _ = writeln!(
                s,
                "run-D{d},cylinder,{d},{h},{},{}",
                rho * a * h,
                rho * a * h * janssen_ratio(h, 4.0 / d, 0.1, i)
            );
        }
    }
    let lmp = dir.path().join("lammps.csv");
    std::fs::write(&lmp, s).unwrap();
    let (code, out, err) = run(&["fit", lmp.to_str().unwrap(), "--law", "janssen"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("errors scaled by reduced χ²"), "{out}");
    assert!(out.contains("run-D6"), "{out}");

    // Lab units, no heights: grain from the model file, heights derived with φ.
    let g = (5.94_f64, 112.6_f64);
    let mut s = String::from(
        "# lab readings (made up for the test)\nseries,diameter_mm,added_mass_g,apparent_mass_g\n",
    );
    let d = 49.1 / g.0;
    let a = std::f64::consts::PI * d * d / 4.0;
    for i in 1..=40 {
        let h = i as f64;
        let m = rho * a * h;
        let ma = m * janssen_ratio(h, 4.0 / d, 0.1, i);
        let _ = writeln!(s, "small,49.1,{},{}", m * g.1 / 1000.0, ma * g.1 / 1000.0);
    }
    let lab = dir.path().join("lab.csv");
    std::fs::write(&lab, s).unwrap();
    let (code, _, err) = run(&["fit", lab.to_str().unwrap(), "--law", "janssen"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--grain-diameter-mm"), "{err}");
    let json = dir.path().join("lab.json");
    let (code, out, err) = run(&[
        "fit",
        lab.to_str().unwrap(),
        "--law",
        "janssen",
        "--model",
        "models/paper-experiment.toml",
        "--out",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("heights derived from added masses"), "{out}");
    let r = report(&json);
    assert_eq!(r["series"][0]["heights_derived"], true);
    let k = r["fits"][0]["params"][0]["value"].as_f64().unwrap();
    assert!((k - 0.1).abs() < 0.005, "k = {k}");
}

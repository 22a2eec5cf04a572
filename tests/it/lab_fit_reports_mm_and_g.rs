//! The lab user's path, end to end through the binary: three cylinders' scale readings in mm
//! and g *without* a std column (made by `janssen synth --diameters-mm ... --no-std` from the
//! paper's experimental set, 1.5 % noise growing with the load plus a 0.05 g scale
//! resolution) are fitted with the reverse law. The report gives h* in mm and m∞ in g beside
//! σ and M, the JSON carries `value_lab/se_lab/unit_lab` for every entry, the curves CSV and
//! the figure are in mm, the series are named by their diameter in mm, the weighting is
//! `relative` and said so, and every fitted parameter comes back within three standard errors
//! of the truth.

use crate::common::janssen;
use janssen::continuum::ModelFile;
use janssen::units::Grain;

const MODEL: &str = "models/paper-experiment.toml";

#[test]
fn lab_fit_reports_mm_and_g_and_recovers_the_truth() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).display().to_string();
    let o = janssen(&[
        "synth",
        "--model",
        MODEL,
        "--diameters-mm",
        "49.1,95,172",
        "--heights",
        "1:60:step=1",
        "--noise",
        "0.015",
        "--noise-abs",
        "0.05",
        "--no-std",
        "--realizations",
        "2",
        "--seed",
        "5",
        "--out",
        &p("lab.csv"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(p("lab.csv")).unwrap();
    assert!(csv.contains("\nseries,geometry,diameter_mm,height_mm,added_mass_g,apparent_mass_g\n"));
    let o = janssen(&[
        "fit",
        &p("lab.csv"),
        "--model",
        MODEL,
        "--per-series",
        "k",
        "--out",
        &p("r.json"),
        "--svg",
        &p("r.svg"),
        "--curve",
        &p("c.csv"),
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(text.contains("relative weights"), "{text}");
    assert!(text.contains("D=49.1mm"), "{text}");
    let hstar_line = text
        .lines()
        .find(|l| l.trim_start().starts_with("h_star "))
        .unwrap();
    assert!(
        hstar_line.ends_with("mm") || hstar_line.contains(" mm "),
        "{hstar_line}"
    );
    let minf_line = text
        .lines()
        .find(|l| l.trim_start().starts_with("m_inf"))
        .unwrap();
    assert!(minf_line.trim_end().ends_with(" g"), "{minf_line}");

    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(p("r.json")).unwrap()).unwrap();
    assert_eq!(r["units"], "lab");
    assert_eq!(r["weights"], "relative");
    let g = Grain::PAPER;
    let fit = &r["fits"][0];
    let model = ModelFile::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/paper-experiment.toml"
    ))
    .unwrap();
    let sizes: Vec<(String, f64)> = r["series"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            (
                s["name"].as_str().unwrap().to_string(),
                s["size"].as_f64().unwrap(),
            )
        })
        .collect();
    assert_eq!(sizes[0].0, "D=49.1mm");
    for e in fit["params"].as_array().unwrap() {
        let name = e["name"].as_str().unwrap();
        let (v, se) = (e["value"].as_f64().unwrap(), e["se"].as_f64().unwrap());
        let size = match e["series"].as_str() {
            Some(s) => sizes.iter().find(|x| x.0 == s).unwrap().1,
            None => sizes[0].1,
        };
        let truth = model.params_for(size).unwrap().get(name).unwrap();
        eprintln!("{}: {v:.4} ± {se:.4} (truth {truth:.4})", e["label"]);
        assert!(
            se > 0.0 && (v - truth).abs() < 3.0 * se,
            "{}: {v} ± {se}, truth {truth}",
            e["label"]
        );
        let unit = e["unit_lab"].as_str().unwrap();
        let want = match name {
            "xi" | "h_a" | "h_star" => "mm",
            "f_c" => "g",
            _ => "",
        };
        assert_eq!(unit, want, "{name}");
        let lab = e["value_lab"].as_f64().unwrap();
        let expect = match want {
            "mm" => g.sigma_to_mm(v),
            "g" => g.m_to_g(v),
            _ => v,
        };
        assert!(
            (lab - expect).abs() <= 1e-12 * expect.abs().max(1.0),
            "{name}: {lab} vs {expect}"
        );
        assert!(e["se_lab"].as_f64().unwrap() > 0.0);
    }
    let derived = fit["derived"].as_array().unwrap();
    let minf = derived.iter().find(|d| d["name"] == "m_inf").unwrap();
    assert_eq!(minf["unit_lab"], "g");
    assert!(
        (minf["value_lab"].as_f64().unwrap() - g.m_to_g(minf["value"].as_f64().unwrap())).abs()
            < 1e-9
    );
    let hs = derived.iter().find(|d| d["name"] == "h_star").unwrap();
    assert_eq!(hs["unit_lab"], "mm");

    let curves = std::fs::read_to_string(p("c.csv")).unwrap();
    assert!(
        curves.contains(",diameter_mm,height_mm,added_mass_g,apparent_mass_g\n"),
        "{curves:.300}"
    );
    let svg = std::fs::read_to_string(p("r.svg")).unwrap();
    assert!(
        svg.contains("relative weights"),
        "figure title names the weighting"
    );
    assert!(svg.contains("mm"), "figure axis in mm");
    assert!(svg.contains("D=172mm"), "series labelled by diameter in mm");
}

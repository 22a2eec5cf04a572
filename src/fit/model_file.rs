//! A fit feeds a prediction: the JSON report of `janssen fit --out` read back as a model file
//! (the reverse law's fitted and fixed parameters, a per-series k as `[k_by_diameter]` keyed by
//! the series' sizes in σ, the geometry of the series and, for lab readings, the grain), so
//! `janssen predict --model fit.json` and `janssen scaling --model fit.json` need no hand-copied
//! TOML. [`load_model`] takes either form.

use crate::continuum::{Geometry, ModelFile};
use crate::error::{Error, Result};
use crate::io::typed;
use crate::units::Grain;
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::Path;

/// Loads a model: a `models/*.toml` file, or the JSON report of `janssen fit` (a file whose
/// first non-blank character is `{`).
pub fn load_model(path: &Path) -> Result<ModelFile> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        Error::input(
            path.display().to_string(),
            format!("cannot read the model file: {e}"),
            "give a model file (models/*.toml) or a fit report (janssen fit --out fit.json)",
        )
    })?;
    if text.trim_start().starts_with('{') {
        let origin = path.display().to_string();
        // a missing key is named (serde's "missing field `fits`") at the file and line
        let r: FitReportIn = serde_json::from_str(&text).map_err(|e| {
            Error::input(
                format!("{origin}:{}", e.line()),
                format!("not a fit report: {e}"),
                "give the report written by janssen fit --out FILE.json, or a TOML model file",
            )
        })?;
        model_from_report(&r, &origin)
    } else {
        ModelFile::load(path)
    }
}

/// The keys of a fit report (`fit::report::Report`, written by `janssen fit --out`) that a
/// model is built from, read by name: a missing key is an input error naming it.
#[derive(Debug, Clone, serde::Deserialize)]
struct FitReportIn {
    program: String,
    files: Vec<String>,
    series: Vec<SeriesIn>,
    fits: Vec<FitIn>,
    comparison: Option<ComparisonIn>,
}

/// A series of the report (`fit::report::SeriesInfo`).
#[derive(Debug, Clone, serde::Deserialize)]
struct SeriesIn {
    name: String,
    #[serde(deserialize_with = "typed::null_as_nan")]
    size: f64,
    geometry: String,
}

/// A fit of the report (`fit::fitter::FitResult`).
#[derive(Debug, Clone, serde::Deserialize)]
struct FitIn {
    law: String,
    params: Vec<ParamIn>,
    fixed: Vec<(String, f64)>,
    grain: Option<Grain>,
}

/// A fitted parameter (`fit::fitter::Estimate`).
#[derive(Debug, Clone, serde::Deserialize)]
struct ParamIn {
    name: String,
    series: Option<String>,
    value: f64,
}

/// The comparison part of the report (`fit::report::Comparison`).
#[derive(Debug, Clone, serde::Deserialize)]
struct ComparisonIn {
    preferred: String,
}

/// The model a fit report describes (the preferred law with `--compare`, which must be the
/// reverse law).
pub fn from_fit_report(v: &Value, origin: &str) -> Result<ModelFile> {
    let r: FitReportIn = serde_json::from_value(v.clone()).map_err(|e| {
        Error::input(
            origin,
            format!("not a fit report: {e}"),
            "give the report written by janssen fit --out FILE.json",
        )
    })?;
    model_from_report(&r, origin)
}

fn model_from_report(v: &FitReportIn, origin: &str) -> Result<ModelFile> {
    let bad = |what: &str| {
        Error::input(
            origin,
            format!("not a fit report: {what}"),
            "give the report written by janssen fit --out FILE.json",
        )
    };
    let fit = match &v.comparison {
        Some(c) => v.fits.iter().find(|f| f.law == c.preferred),
        None => v.fits.first(),
    }
    .ok_or_else(|| bad("the `fits` list is empty"))?;
    let law = fit.law.as_str();
    if law != "reverse" {
        return Err(Error::input(
            format!("{origin}: law"),
            format!("the fit is of the {law} law; a prediction needs the reverse law's parameters"),
            "fit with --law reverse (the default), then predict from that report",
        ));
    }
    let series: Vec<(String, f64, String)> = v
        .series
        .iter()
        .map(|s| (s.name.clone(), s.size, s.geometry.clone()))
        .collect();
    let geometry: Geometry = series
        .first()
        .map(|s| s.2.parse())
        .transpose()?
        .unwrap_or_default();
    let mut global: BTreeMap<String, f64> = BTreeMap::new();
    let mut per_series: BTreeMap<String, BTreeMap<String, f64>> = BTreeMap::new();
    for (name, value) in &fit.fixed {
        global.insert(name.clone(), *value);
    }
    for p in &fit.params {
        let (name, value) = (p.name.clone(), p.value);
        match p.series.as_deref() {
            Some(s) => {
                let size = series
                    .iter()
                    .find(|x| x.0 == s)
                    .map(|x| x.1)
                    .ok_or_else(|| bad(&format!("series '{s}' is not in the `series` list")))?;
                per_series
                    .entry(name)
                    .or_default()
                    .insert(format!("{size}"), value);
            }
            None => {
                global.insert(name, value);
            }
        }
    }
    if let Some(name) = per_series.keys().find(|n| n.as_str() != "k") {
        return Err(Error::input(
            format!("{origin}: {name}"),
            format!("{name} was fitted per series; a model file holds one {name} for every size (only k may vary with the size)"),
            format!("refit with {name} shared (drop it from --per-series), or write the model file by hand"),
        ));
    }
    let need = |n: &str| {
        global.get(n).copied().ok_or_else(|| {
            Error::input(
                format!("{origin}: {n}"),
                format!("the fit report gives no value of {n}"),
                "fit the reverse law (janssen fit --law reverse --out fit.json)",
            )
        })
    };
    let grain: Option<Grain> = fit.grain;
    let files = &v.files;
    let k_by_diameter = per_series.remove("k");
    let m = ModelFile {
        name: format!("fit of {}", files.join(", ")),
        description: format!(
            "reverse law fitted by janssen fit to {} ({}); read from the fit report {origin}",
            files.join(", "),
            v.program
        ),
        geometry,
        xi: need("xi")?,
        h_a: need("h_a")?,
        h_star: need("h_star")?,
        f_c: need("f_c")?,
        k: if k_by_diameter.is_some() {
            None
        } else {
            Some(need("k")?)
        },
        k_by_diameter: k_by_diameter.clone(),
        phi: need("phi")?,
        a: need("a")?,
        b: need("b")?,
        anomaly_min_diameter: need("anomaly_min_diameter")?,
        grain,
        notes: match k_by_diameter {
            Some(_) => vec!["k was fitted per series: between the fitted sizes it is interpolated in ln D, outside it is held at the end value".into()],
            None => vec![],
        },
    };
    // the same checks as a TOML model file
    let text =
        toml::to_string(&m).map_err(|e| Error::runtime(format!("model from {origin}: {e}")))?;
    ModelFile::parse(&text, origin)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fit_report_without_a_key_names_the_key() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("fit.json");
        let report = r#"{"program": "janssen", "files": ["r.csv"],
            "series": [{"name": "D8", "size": 8.0}],
            "fits": [{"law": "reverse", "params": [], "fixed": [], "grain": null}],
            "comparison": null}"#;
        std::fs::write(&path, report).unwrap();
        let e = load_model(&path).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("fit.json") && msg.contains("missing field `geometry`"),
            "{msg}"
        );
        assert_eq!(e.exit_code(), 2);
    }
}

//! A fit feeds a prediction: the JSON report of `janssen fit --out` read back as a model file
//! (the reverse law's fitted and fixed parameters, a per-series k as `[k_by_diameter]` keyed by
//! the series' sizes in σ, the geometry of the series and, for lab readings, the grain), so
//! `janssen predict --model fit.json` and `janssen scaling --model fit.json` need no hand-copied
//! TOML. [`load_model`] takes either form.

use crate::continuum::{Geometry, ModelFile};
use crate::error::{Error, Result};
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
        let v: Value = serde_json::from_str(&text).map_err(|e| {
            Error::input(
                format!("{origin}:{}", e.line()),
                format!("not a valid JSON fit report: {e}"),
                "give the report written by janssen fit --out FILE.json, or a TOML model file",
            )
        })?;
        from_fit_report(&v, &origin)
    } else {
        ModelFile::load(path)
    }
}

/// The model a fit report describes (the preferred law with `--compare`, which must be the
/// reverse law).
pub fn from_fit_report(v: &Value, origin: &str) -> Result<ModelFile> {
    let bad = |what: &str| {
        Error::input(
            origin,
            format!("not a fit report: {what}"),
            "give the report written by janssen fit --out FILE.json",
        )
    };
    let fits = v
        .get("fits")
        .and_then(Value::as_array)
        .ok_or_else(|| bad("no `fits` list"))?;
    let preferred = v
        .get("comparison")
        .and_then(|c| c.get("preferred"))
        .and_then(Value::as_str);
    let fit = match preferred {
        Some(law) => fits
            .iter()
            .find(|f| f.get("law").and_then(Value::as_str) == Some(law)),
        None => fits.first(),
    }
    .ok_or_else(|| bad("the `fits` list is empty"))?;
    let law = fit.get("law").and_then(Value::as_str).unwrap_or("?");
    if law != "reverse" {
        return Err(Error::input(
            format!("{origin}: law"),
            format!("the fit is of the {law} law; a prediction needs the reverse law's parameters"),
            "fit with --law reverse (the default), then predict from that report",
        ));
    }
    let series: Vec<(String, f64, String)> = v
        .get("series")
        .and_then(Value::as_array)
        .ok_or_else(|| bad("no `series` list"))?
        .iter()
        .map(|s| {
            (
                s["name"].as_str().unwrap_or_default().to_string(),
                s["size"].as_f64().unwrap_or(f64::NAN),
                s["geometry"].as_str().unwrap_or("cylinder").to_string(),
            )
        })
        .collect();
    let geometry: Geometry = series
        .first()
        .map(|s| s.2.parse())
        .transpose()?
        .unwrap_or_default();
    let mut global: BTreeMap<String, f64> = BTreeMap::new();
    let mut per_series: BTreeMap<String, BTreeMap<String, f64>> = BTreeMap::new();
    for (name, value) in fit
        .get("fixed")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
        .filter_map(|p| Some((p.get(0)?.as_str()?.to_string(), p.get(1)?.as_f64()?)))
    {
        global.insert(name, value);
    }
    for p in fit
        .get("params")
        .and_then(Value::as_array)
        .ok_or_else(|| bad("no `params` in the fit"))?
    {
        let name = p["name"].as_str().unwrap_or_default().to_string();
        let value = p["value"]
            .as_f64()
            .ok_or_else(|| bad("a parameter without a value"))?;
        match p.get("series").and_then(Value::as_str) {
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
    let grain: Option<Grain> = fit
        .get("grain")
        .filter(|g| !g.is_null())
        .map(|g| serde_json::from_value(g.clone()))
        .transpose()
        .map_err(|e| bad(&format!("unreadable grain: {e}")))?;
    let files: Vec<String> = v
        .get("files")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
        .filter_map(|f| f.as_str().map(String::from))
        .collect();
    let k_by_diameter = per_series.remove("k");
    let m = ModelFile {
        name: format!("fit of {}", files.join(", ")),
        description: format!(
            "reverse law fitted by janssen fit to {} ({}); read from the fit report {origin}",
            files.join(", "),
            v.get("program").and_then(Value::as_str).unwrap_or("janssen")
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

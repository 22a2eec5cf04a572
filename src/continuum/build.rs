//! Building a model from a model file: a column size, a geometry and parameter overrides give a
//! validated [`Model`], with notes on how k was found and what was overridden. `predict`,
//! `scaling`, `accuracy continuum` and the model figures all build their models here.

use super::geometry::{Column, Geometry};
use super::model::Model;
use super::params::{KSource, ModelFile};
use crate::error::{Error, Result};
use std::path::Path;

/// What to build: the column and the parameter overrides (`NAME = VALUE`, names of
/// [`super::Params::NAMES`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelSpec {
    /// Column size D (W, L) in σ.
    pub size: f64,
    /// Geometry; None: the model file's.
    pub geometry: Option<Geometry>,
    /// Parameter overrides, applied in order.
    pub overrides: Vec<(String, f64)>,
}

/// A model built from a model file, with notes on how.
#[derive(Debug, Clone)]
pub struct Built {
    /// The model.
    pub model: Model,
    /// The file it came from.
    pub file: ModelFile,
    /// How k was obtained.
    pub k_source: KSource,
    /// Human-readable notes (k interpolation, suppression, overrides).
    pub notes: Vec<String>,
}

/// Loads the model file at `path` and builds `spec` from it.
///
/// ```
/// use janssen::continuum::{load_and_build, ModelSpec, Solver};
/// use std::path::Path;
///
/// // The paper's experimental set at the 49.1 mm cylinder (8.27σ): k from its table.
/// let spec = ModelSpec { size: 8.27, ..ModelSpec::default() };
/// let built = load_and_build(Path::new("models/paper-experiment.toml"), &spec)?;
/// assert_eq!(built.model.params.k, 0.12);
/// let s = built.model.summary(&Solver::default())?;
/// assert!(s.max_ratio > 1.19 && s.max_ratio < 1.21, "{}", s.max_ratio);
/// assert!(s.h_d.unwrap() > s.h_star);
/// # Ok::<(), janssen::Error>(())
/// ```
pub fn load_and_build(path: &Path, spec: &ModelSpec) -> Result<Built> {
    let file = ModelFile::load(path)?;
    build(file, &path.display().to_string(), spec)
}

/// Builds `spec` from a loaded model file (`origin` names it in messages). Errors: an unknown
/// override name (location `parameter 'NAME'`, listing the allowed names), a size that is not
/// positive (location `diameter`), parameters out of range after the overrides (location
/// `origin (parameter NAME)`).
pub fn build(file: ModelFile, origin: &str, spec: &ModelSpec) -> Result<Built> {
    let size = spec.size;
    let geometry = spec.geometry.unwrap_or_else(|| file.geometry());
    let column = Column::new(geometry, size)?;
    let mut params = file.params_for(size)?;
    let (_, mut k_source) = file.k_for(size)?;
    let mut notes = Vec::new();
    for (name, value) in &spec.overrides {
        params.set(name, *value)?;
        if name == "k" {
            k_source = KSource::Single;
        }
        notes.push(format!("{name} = {value} (override)"));
    }
    params.validate().map_err(|e| match e {
        Error::Input {
            location,
            message,
            hint,
        } => Error::input(format!("{origin} ({location})"), message, hint),
        other => other,
    })?;
    match k_source {
        KSource::Interpolated => notes.push(format!(
            "k = {:.4} interpolated in ln D from the model's [k_by_diameter] table",
            params.k
        )),
        KSource::Clamped => notes.push(format!(
            "k = {:.4}: D = {}σ is outside the [k_by_diameter] table; held at the nearest entry",
            params.k,
            short(size)
        )),
        _ => {}
    }
    let model = Model::new(params, column)?;
    if model.profile().suppressed {
        notes.push(format!(
            "D = {}σ < anomaly_min_diameter = {}σ: no wedge can form, F_c taken as 0 (paper SM)",
            short(size),
            params.anomaly_min_diameter
        ));
    }
    Ok(Built {
        model,
        file,
        k_source,
        notes,
    })
}

/// A size for notes: at most 4 decimals, no trailing zeros.
fn short(x: f64) -> String {
    let t = format!("{x:.4}");
    t.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    const SIM: &str = "name='s'\nxi=5.6\nh_a=5.6\nh_star=10.5\nf_c=-0.36\nk=0.14\nphi=0.6\n";

    #[test]
    fn overrides_and_suppression_are_noted() {
        let f = ModelFile::parse(SIM, "m.toml").unwrap();
        let spec = ModelSpec {
            size: 1.5,
            geometry: Some(Geometry::Slot),
            overrides: vec![("k".into(), 0.2)],
        };
        let b = build(f.clone(), "m.toml", &spec).unwrap();
        assert_eq!(b.model.params.k, 0.2);
        assert_eq!(b.model.column.geometry, Geometry::Slot);
        assert!(b.notes.iter().any(|n| n.contains("anomaly_min_diameter")));
        let bad = ModelSpec {
            size: 8.0,
            overrides: vec![("h_a".into(), 20.0)],
            ..ModelSpec::default()
        };
        let e = build(f.clone(), "m.toml", &bad).unwrap_err().to_string();
        assert!(e.starts_with("m.toml (parameter h_a)"), "{e}");
        let e = build(f, "m.toml", &ModelSpec::default()).unwrap_err();
        assert_eq!(e.exit_code(), 2);
    }
}

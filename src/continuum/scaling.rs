//! The 1/D law: max(m_a/m) and its excess over 1 against column size, and the log–log slope of
//! the excess (paper Eq. maxan predicts −1 for D ≫ bσ: excess ∝ n_c(D)/D²).

use super::build::{build, ModelSpec};
use super::params::ModelFile;
use super::solve::Solver;
use super::Geometry;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// One row of the scaling table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// D/σ.
    pub diameter: f64,
    /// max(m_a/m).
    pub max_ratio: f64,
    /// max(m_a/m) − 1 from the deviation Δ(h*).
    pub excess: f64,
    /// Eq. maxan.
    pub excess_analytic: f64,
    /// h* (σ).
    pub h_star: f64,
    /// h_d (σ), None when it never returns to 1.
    pub h_d: Option<f64>,
    /// F_c taken as 0 because D < anomaly_min_diameter.
    pub suppressed: bool,
}

/// The scaling table of `file` (named `origin` in messages) at `sizes` (σ, each > 0).
pub fn table(
    file: &ModelFile,
    origin: &str,
    sizes: &[f64],
    geometry: Option<Geometry>,
    overrides: &[(String, f64)],
    solver: &Solver,
) -> Result<Vec<Row>> {
    if let Some(d) = sizes.iter().find(|d| !(d.is_finite() && **d > 0.0)) {
        return Err(Error::input(
            "diameters",
            format!("diameter {d} must be > 0"),
            "give sizes in σ, e.g. 50:100000:30 with --log",
        ));
    }
    sizes
        .iter()
        .map(|&d| {
            let spec = ModelSpec {
                size: d,
                geometry,
                overrides: overrides.to_vec(),
            };
            let b = build(file.clone(), origin, &spec)?;
            let s = b.model.summary(solver)?;
            Ok(Row {
                diameter: d,
                max_ratio: s.max_ratio,
                excess: s.excess,
                excess_analytic: s.excess_analytic,
                h_star: s.h_star,
                h_d: s.h_d,
                suppressed: s.anomaly_suppressed,
            })
        })
        .collect()
}

/// Least-squares slope of ln y against ln x over points with x, y > 0; None with < 2 points.
pub fn loglog_slope(pts: &[(f64, f64)]) -> Option<f64> {
    let v: Vec<(f64, f64)> = pts
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if v.len() < 2 {
        return None;
    }
    let n = v.len() as f64;
    let mx = v.iter().map(|p| p.0).sum::<f64>() / n;
    let my = v.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = v.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = v.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// The slopes `janssen scaling` reports: over every row, and over the large-D half (the rows
/// from the middle on, whose smallest D is returned with it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Slopes {
    /// Over all rows.
    pub all: Option<f64>,
    /// Over the large-D half.
    pub large_half: Option<f64>,
    /// Smallest D of the large-D half (None without rows).
    pub large_half_from: Option<f64>,
}

/// Slopes of the excess against D (see [`Slopes`]).
pub fn slopes(rows: &[Row]) -> Slopes {
    let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.diameter, r.excess)).collect();
    let half = &pts[pts.len() / 2..];
    Slopes {
        all: loglog_slope(&pts),
        large_half: loglog_slope(half),
        large_half_from: half.first().map(|p| p.0),
    }
}

/// What `janssen scaling --json` prints: the table and its slopes (keys sorted, as every
/// JSON of the project).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScalingReport {
    /// Model name.
    pub model: String,
    /// The table.
    pub rows: Vec<Row>,
    /// Log–log slope of the excess over all rows.
    pub slope_all: Option<f64>,
    /// Over the large-D half.
    pub slope_large_half: Option<f64>,
    /// Smallest D of the large-D half.
    pub large_half_from: Option<f64>,
    /// The grain of lab sizes (None for sizes in σ).
    pub grain: Option<crate::units::Grain>,
}

impl ScalingReport {
    /// The report of `rows` of the model `model`.
    pub fn new(model: &str, rows: &[Row], grain: Option<crate::units::Grain>) -> ScalingReport {
        let s = slopes(rows);
        ScalingReport {
            model: model.into(),
            rows: rows.to_vec(),
            slope_all: s.all,
            slope_large_half: s.large_half,
            large_half_from: s.large_half_from,
            grain,
        }
    }

    /// The JSON text.
    pub fn text(&self) -> Result<String> {
        crate::io::typed::json_text(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn slope_of_a_power_law() {
        let pts: Vec<(f64, f64)> = (1..10).map(|i| (i as f64, 3.0 / i as f64)).collect();
        assert!((loglog_slope(&pts).unwrap() + 1.0).abs() < 1e-12);
        assert_eq!(loglog_slope(&pts[..1]), None);
    }
}

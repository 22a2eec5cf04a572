//! The paper's reverse-Janssen model as a fittable [`Law`]: the continuum model's m_a/m(h)
//! with parameters ξ, h_a, h*, F_c, k (free by default) and φ, a, b, anomaly_min_diameter
//! (fixed unless `--free`).

use super::law::Law;
use crate::continuum::{Column, Model, Params, Solver};
use crate::error::Result;

/// The reverse-Janssen law; `rtol` is the continuum solver's relative tolerance.
#[derive(Debug, Clone, Copy)]
pub struct Reverse {
    /// Relative tolerance of the exact continuum solver.
    pub rtol: f64,
}

impl Reverse {
    /// The law with solver tolerance `rtol`.
    pub fn new(rtol: f64) -> Self {
        Reverse { rtol }
    }

    /// Parameters from the law's value vector (in [`Params::NAMES`] order).
    pub fn params(values: &[f64]) -> Result<Params> {
        let mut p = Params::default();
        for (n, v) in Params::NAMES.iter().zip(values) {
            p.set(n, *v)?;
        }
        Ok(p)
    }
}

impl Law for Reverse {
    fn ratio(&self, values: &[f64], column: &Column, heights: &[f64]) -> Result<Vec<f64>> {
        let model = Model::new(Self::params(values)?, *column)?;
        model.ratio(heights, &Solver::Exact { rtol: self.rtol })
    }
    fn name(&self) -> &'static str {
        "reverse"
    }
    fn names(&self) -> &'static [&'static str] {
        &Params::NAMES
    }
    fn default_free(&self) -> &'static [&'static str] {
        &["xi", "h_a", "h_star", "f_c", "k"]
    }
}

/// Characteristic numbers of the reverse model for one column.
#[derive(Debug, Clone, Copy)]
pub struct Characteristics {
    /// max(m_a/m), at h = h*.
    pub max_ratio: f64,
    /// max(m_a/m) − 1.
    pub excess: f64,
    /// Height > h* where m_a/m = 1 again, if it exists.
    pub h_d: Option<f64>,
    /// Deep-column apparent mass m∞ = A Σ∞ (M), if k > 0.
    pub m_inf: Option<f64>,
}

/// Characteristics at law values `values` for `column` from the continuum model's summary
/// (None when the model cannot be evaluated there).
pub fn summary(values: &[f64], column: &Column, rtol: f64) -> Option<Characteristics> {
    let model = Model::new(Reverse::params(values).ok()?, *column).ok()?;
    let s = model.summary(&Solver::Exact { rtol }).ok()?;
    Some(Characteristics {
        max_ratio: s.max_ratio,
        excess: s.excess,
        h_d: s.h_d,
        m_inf: s.m_inf,
    })
}

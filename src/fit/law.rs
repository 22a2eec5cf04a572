//! The one trait every fittable law implements, [`Law`] (m_a/m at a set of filling heights for
//! one column), and the physical bounds of the parameters. The laws themselves are in
//! [`super::models`] and [`super::reverse`].

use crate::continuum::Column;
use crate::error::Result;

/// One fittable law: its parameters and m_a/m(h).
pub trait Law: Send + Sync {
    /// m_a/m at each height (σ) for `column`, with `values[i]` the value of `self.names()[i]`.
    fn ratio(&self, values: &[f64], column: &Column, heights: &[f64]) -> Result<Vec<f64>>;

    /// The law's name as written on the command line.
    fn name(&self) -> &'static str;

    /// All parameter names (free or fixed).
    fn names(&self) -> &'static [&'static str];

    /// The names free by default (the rest are fixed unless `--free`).
    fn default_free(&self) -> &'static [&'static str] {
        self.names()
    }
}

/// Physical bounds of a parameter, `lo ≤ value ≤ hi` (open bounds are shifted by a tiny
/// margin). The coupled bound h_a < h* is applied by the problem's projection.
pub fn bounds(name: &str) -> (f64, f64) {
    match name {
        "xi" | "a" => (1e-6, f64::INFINITY),
        "f_c" => (f64::NEG_INFINITY, 0.0),
        "phi" => (1e-3, 1.0 - 1e-3),
        "h_a" | "h_star" | "k" | "b" | "z0" | "anomaly_min_diameter" => (0.0, f64::INFINITY),
        _ => (f64::NEG_INFINITY, f64::INFINITY),
    }
}

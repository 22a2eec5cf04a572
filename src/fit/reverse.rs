//! The paper's reverse-Janssen model as a fittable [`Law`]: the continuum model's m_a/m(h)
//! with parameters ξ, h_a, h*, F_c, k (free by default) and φ, a, b, anomaly_min_diameter
//! (fixed unless `--free`).

use super::models::Law;
use crate::continuum::{Column, Params};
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
        let p = Self::params(values)?;
        p.validate()?;
        Ok(interim_ratio(&p, column, heights))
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

/// Stand-in until the continuum solver lands: closed form to h*, RK4 below.
fn interim_ratio(p: &Params, c: &Column, heights: &[f64]) -> Vec<f64> {
    let rho = c.bulk_density(p.phi);
    let fc = if c.size < p.anomaly_min_diameter { 0.0 } else { p.f_c };
    let cc = -c.contacts_per_height(p.a, p.b) * fc / c.area();
    let kappa = c.p_over_a() * p.k;
    let s_star = rho * p.h_star + cc * (p.h_star - p.h_a).max(0.0);
    heights
        .iter()
        .map(|&h| {
            if h <= p.h_star {
                (rho * h + cc * (h - p.h_a).max(0.0)) / (rho * h)
            } else {
                let f = |u: f64, s: f64| rho - kappa * (1.0 - (-u / p.xi).exp()) * s;
                let n = (((h - p.h_star) / 0.02).ceil() as usize).max(1);
                let dt = (h - p.h_star) / n as f64;
                let mut s = s_star;
                for i in 0..n {
                    let u = i as f64 * dt;
                    let k1 = f(u, s);
                    let k2 = f(u + dt / 2.0, s + dt / 2.0 * k1);
                    let k3 = f(u + dt / 2.0, s + dt / 2.0 * k2);
                    let k4 = f(u + dt, s + dt * k3);
                    s += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
                }
                s / (rho * h)
            }
        })
        .collect()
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

/// Characteristics at law values `values` for `column` (None when the model cannot be
/// evaluated there).
pub fn summary(values: &[f64], column: &Column, _rtol: f64) -> Option<Characteristics> {
    let p = Reverse::params(values).ok()?;
    p.validate().ok()?;
    let hs = p.h_star.max(1e-9);
    let max_ratio = interim_ratio(&p, column, &[hs])[0];
    let f = |h: f64| interim_ratio(&p, column, &[h])[0] - 1.0;
    let mut h_d = None;
    if max_ratio > 1.0 {
        let (mut a, mut b) = (hs, hs + 1.0);
        while f(b) > 0.0 && b < 1e4 {
            a = b;
            b *= 2.0;
        }
        if f(b) <= 0.0 {
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if f(m) > 0.0 {
                    a = m
                } else {
                    b = m
                }
            }
            h_d = Some(0.5 * (a + b));
        }
    }
    let m_inf = (p.k > 0.0).then(|| column.bulk_density(p.phi) * column.area() / (column.p_over_a() * p.k));
    Some(Characteristics {
        max_ratio,
        excess: max_ratio - 1.0,
        h_d,
        m_inf,
    })
}

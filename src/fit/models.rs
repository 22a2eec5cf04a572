//! The laws that can be fitted — hydrostatic, Janssen, Janssen with a hydrostatic offset, and
//! the paper's reverse-Janssen model — behind one small trait, [`Law`], that gives m_a/m at a
//! set of filling heights for one column.
//!
//! Predictions are ratios: the fit compares the reading m_a with m·R(h), where m is the added
//! mass read with it. The classic laws then do not depend on the bulk density at all, and a
//! packing fraction that is slightly off does not bias the hydrostatic part of any law.

pub use super::law::{bounds, Law};
use crate::continuum::Column;
use crate::error::{Error, Result};
use std::str::FromStr;

/// Which law to fit (`--law`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum LawKind {
    /// m_a = m.
    Hydrostatic,
    /// Janssen: m_a/m = (λ/h)(1 − e^{−h/λ}), λ = A/(P k).
    Janssen,
    /// Hydrostatic to depth z0, Janssen below.
    JanssenOffset,
    /// The paper's reverse-Janssen continuum model.
    Reverse,
}

impl LawKind {
    /// All laws in the order `--compare` fits them.
    pub const ALL: [LawKind; 4] = [
        LawKind::Hydrostatic,
        LawKind::Janssen,
        LawKind::JanssenOffset,
        LawKind::Reverse,
    ];

    /// Name as on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            LawKind::Hydrostatic => "hydrostatic",
            LawKind::Janssen => "janssen",
            LawKind::JanssenOffset => "janssen-offset",
            LawKind::Reverse => "reverse",
        }
    }

    /// The law object; `rtol` is the continuum solver tolerance for `reverse`.
    pub fn build(&self, rtol: f64) -> Box<dyn Law> {
        match self {
            LawKind::Hydrostatic => Box::new(Hydrostatic),
            LawKind::Janssen => Box::new(Janssen),
            LawKind::JanssenOffset => Box::new(JanssenOffset),
            LawKind::Reverse => Box::new(super::reverse::Reverse::new(rtol)),
        }
    }
}

impl std::fmt::Display for LawKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for LawKind {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        LawKind::ALL
            .iter()
            .copied()
            .find(|k| k.name() == s.trim())
            .ok_or_else(|| {
                Error::input(
                    "--law",
                    format!("unknown law '{s}'"),
                    "allowed: hydrostatic, janssen, janssen-offset, reverse",
                )
            })
    }
}

/// Hydrostatic column: no wall friction, m_a/m = 1.
#[derive(Debug, Clone, Copy)]
pub struct Hydrostatic;

impl Law for Hydrostatic {
    fn ratio(&self, _v: &[f64], _c: &Column, heights: &[f64]) -> Result<Vec<f64>> {
        Ok(vec![1.0; heights.len()])
    }
    fn name(&self) -> &'static str {
        "hydrostatic"
    }
    fn names(&self) -> &'static [&'static str] {
        &[]
    }
}

/// (1 − e^{−x})/x, stable at small x.
fn one_minus_exp_over(x: f64) -> f64 {
    if x.abs() < 1e-12 {
        1.0 - 0.5 * x
    } else {
        -(-x).exp_m1() / x
    }
}

/// Janssen (1895): dΣ/dz = ρg − (P/A) k Σ, so Σ = ρgλ(1 − e^{−z/λ}) with λ = A/(P k), and
/// m_a/m = (λ/h)(1 − e^{−h/λ}); equivalently m_a = m∞(1 − e^{−m/m∞}), m∞ = ρAλ
/// (docs/physics.md §3, "Classic models"). One parameter: k (= μK) ≥ 0.
#[derive(Debug, Clone, Copy)]
pub struct Janssen;

impl Law for Janssen {
    fn ratio(&self, v: &[f64], c: &Column, heights: &[f64]) -> Result<Vec<f64>> {
        let kappa = c.p_over_a() * v[0];
        Ok(heights
            .iter()
            .map(|&h| one_minus_exp_over(kappa * h))
            .collect())
    }
    fn name(&self) -> &'static str {
        "janssen"
    }
    fn names(&self) -> &'static [&'static str] {
        &["k"]
    }
}

/// Janssen below a hydrostatic top layer of depth z0: Σ = ρgz for z ≤ z0, then
/// dΣ/dz = ρg − (P/A) k Σ, so with κ = (P/A)k and u = z − z0,
/// Σ/(ρg) = z0 e^{−κu} + (1 − e^{−κu})/κ. Two parameters: k ≥ 0 and z0 ≥ 0 (σ).
#[derive(Debug, Clone, Copy)]
pub struct JanssenOffset;

impl Law for JanssenOffset {
    fn ratio(&self, v: &[f64], c: &Column, heights: &[f64]) -> Result<Vec<f64>> {
        let kappa = c.p_over_a() * v[0];
        let z0 = v[1];
        Ok(heights
            .iter()
            .map(|&h| {
                if h <= z0 {
                    1.0
                } else {
                    let u = h - z0;
                    (z0 * (-kappa * u).exp() + u * one_minus_exp_over(kappa * u)) / h
                }
            })
            .collect())
    }
    fn name(&self) -> &'static str {
        "janssen-offset"
    }
    fn names(&self) -> &'static [&'static str] {
        &["k", "z0"]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::continuum::Geometry;

    #[test]
    fn janssen_laws_match_closed_forms() {
        let c = Column::new(Geometry::Cylinder, 8.0).unwrap();
        let h = [0.5, 5.0, 50.0, 500.0];
        let r = Janssen.ratio(&[0.1], &c, &h).unwrap();
        let lam = 8.0 / (4.0 * 0.1);
        for (ri, hi) in r.iter().zip(h) {
            assert!((ri - lam / hi * (1.0 - (-hi / lam).exp())).abs() < 1e-14);
        }
        // Deep: m_a → ρAλ, so m_a/m → λ/h.
        assert!((r[3] - lam / 500.0).abs() < 1e-6);
        let o = JanssenOffset.ratio(&[0.1, 0.0], &c, &h).unwrap();
        for (a, b) in o.iter().zip(&r) {
            assert!((a - b).abs() < 1e-14);
        }
        let o = JanssenOffset
            .ratio(&[0.1, 10.0], &c, &[5.0, 10.0, 12.0])
            .unwrap();
        assert_eq!(&o[..2], &[1.0, 1.0]);
        // Finite difference of Σ/ρ just below z0 + du: slope 1 − κ z0.
        let du = 1e-6;
        let s = |h: f64| JanssenOffset.ratio(&[0.1, 10.0], &c, &[h]).unwrap()[0] * h;
        let slope = (s(10.0 + du) - s(10.0)) / du;
        assert!((slope - (1.0 - 0.05 * 10.0)).abs() < 1e-5, "{slope}");
        assert_eq!(Hydrostatic.ratio(&[], &c, &h).unwrap(), vec![1.0; 4]);
    }
}

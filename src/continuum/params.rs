//! Model parameters (plain data, reduced units) and model files (`models/*.toml`).

use super::geometry::Geometry;
use crate::error::{Error, Result};
use crate::units::Grain;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// Parameters of the wall-force profile ⟨F_w(z)⟩ and of the column's packing, in reduced units
/// (σ = M = g = 1). The paper's simulation set (Fig. 2a) is the default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// ξ (σ): decay length over which wall contacts below h* approach the Coulomb threshold. > 0.
    pub xi: f64,
    /// h_a (σ): depth where compressive wall friction starts. 0 ≤ h_a ≤ h*.
    pub h_a: f64,
    /// h* (σ): depth where wall friction turns supportive; the maximum of m_a/m is at h = h*.
    pub h_star: f64,
    /// F_c (Mg): mean wall friction per wall-touching grain in the band h_a ≤ z < h*; ≤ 0
    /// (compressive, pointing down on the grain).
    pub f_c: f64,
    /// k (dimensionless): Janssen coefficient (μK) reached deep in the column; τ → kΣ. ≥ 0.
    pub k: f64,
    /// φ: packing fraction, sets the bulk density ρ. 0 < φ < 1.
    pub phi: f64,
    /// a: contact-density amplitude of n_c (paper SM: ≈ 0.8). > 0.
    pub a: f64,
    /// b (σ): finite-size suppression of n_c (paper SM: ≈ 0.9). ≥ 0.
    pub b: f64,
    /// Below this column size (σ) no wedge can form (single file): F_c is taken as 0.
    /// Paper: no anomaly for D < 2σ. ≥ 0.
    pub anomaly_min_diameter: f64,
}

impl Default for Params {
    /// The paper's simulation set (Fig. 2a, μ = 0.2) with φ = 0.6 (an assumption: the paper
    /// does not give φ).
    fn default() -> Self {
        Params {
            xi: 5.6,
            h_a: 5.6,
            h_star: 10.5,
            f_c: -0.36,
            k: 0.14,
            phi: 0.6,
            a: 0.8,
            b: 0.9,
            anomaly_min_diameter: 2.0,
        }
    }
}

impl Params {
    /// Names accepted by [`Params::set`], `--set`, `--free` and `--fix`.
    pub const NAMES: [&'static str; 9] = [
        "xi",
        "h_a",
        "h_star",
        "f_c",
        "k",
        "phi",
        "a",
        "b",
        "anomaly_min_diameter",
    ];

    /// The value of parameter `name`, if it exists.
    pub fn get(&self, name: &str) -> Option<f64> {
        Some(match name {
            "xi" => self.xi,
            "h_a" => self.h_a,
            "h_star" => self.h_star,
            "f_c" => self.f_c,
            "k" => self.k,
            "phi" => self.phi,
            "a" => self.a,
            "b" => self.b,
            "anomaly_min_diameter" => self.anomaly_min_diameter,
            _ => return None,
        })
    }

    /// Sets parameter `name`; unknown names are an input error listing the allowed ones.
    /// Does not validate (call [`Params::validate`] once all overrides are applied).
    pub fn set(&mut self, name: &str, value: f64) -> Result<()> {
        let slot = match name {
            "xi" => &mut self.xi,
            "h_a" => &mut self.h_a,
            "h_star" => &mut self.h_star,
            "f_c" => &mut self.f_c,
            "k" => &mut self.k,
            "phi" => &mut self.phi,
            "a" => &mut self.a,
            "b" => &mut self.b,
            "anomaly_min_diameter" => &mut self.anomaly_min_diameter,
            _ => {
                return Err(Error::input(
                    format!("parameter '{name}'"),
                    "unknown model parameter",
                    format!("allowed names: {}", Self::NAMES.join(", ")),
                ))
            }
        };
        *slot = value;
        Ok(())
    }

    /// Checks every physical bound; the error names the field and its allowed range.
    pub fn validate(&self) -> Result<()> {
        let bad = |name: &str, v: f64, allowed: &str| {
            Err(Error::input(
                format!("parameter {name}"),
                format!("value {v} is out of range"),
                format!("allowed: {allowed}"),
            ))
        };
        for n in Self::NAMES {
            let v = self.get(n).unwrap_or(f64::NAN);
            if !v.is_finite() {
                return bad(n, v, "a finite number");
            }
        }
        if self.xi <= 0.0 {
            return bad("xi", self.xi, "xi > 0 (decay length in σ)");
        }
        if self.h_a < 0.0 {
            return bad("h_a", self.h_a, "0 <= h_a <= h_star");
        }
        if self.h_a > self.h_star {
            return Err(Error::input(
                "parameter h_a",
                format!("h_a = {} is above h_star = {}", self.h_a, self.h_star),
                "allowed: 0 <= h_a <= h_star (the compressive band is h_a <= z < h_star)",
            ));
        }
        if self.f_c > 0.0 {
            return bad(
                "f_c",
                self.f_c,
                "f_c <= 0 (compressive wall friction in Mg; 0 switches the band off)",
            );
        }
        if self.k < 0.0 {
            return bad("k", self.k, "k >= 0");
        }
        if !(self.phi > 0.0 && self.phi < 1.0) {
            return bad("phi", self.phi, "0 < phi < 1 (packing fraction)");
        }
        if self.a <= 0.0 {
            return bad("a", self.a, "a > 0");
        }
        if self.b < 0.0 {
            return bad("b", self.b, "b >= 0");
        }
        if self.anomaly_min_diameter < 0.0 {
            return bad(
                "anomaly_min_diameter",
                self.anomaly_min_diameter,
                "anomaly_min_diameter >= 0 (σ)",
            );
        }
        Ok(())
    }
}

/// A model file as written in `models/*.toml`. Every key is documented in docs/continuum.md
/// ("Model files"); unknown keys are errors. Exactly one of `k` and `[k_by_diameter]` must be given.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// Short name, printed in outputs.
    pub name: String,
    /// Where the numbers come from.
    #[serde(default)]
    pub description: String,
    /// Default geometry for this model (`cylinder`, `slot`, `square`).
    #[serde(default)]
    pub geometry: Geometry,
    /// ξ (σ).
    pub xi: f64,
    /// h_a (σ).
    pub h_a: f64,
    /// h* (σ).
    pub h_star: f64,
    /// F_c (Mg), ≤ 0.
    pub f_c: f64,
    /// k, one value for every diameter.
    #[serde(default)]
    pub k: Option<f64>,
    /// k per column size: keys are sizes in σ written as strings ("8.2"), values k.
    /// Between keys k is interpolated linearly in ln(size); outside it is held at the end value.
    #[serde(default)]
    pub k_by_diameter: Option<BTreeMap<String, f64>>,
    /// φ, packing fraction.
    pub phi: f64,
    /// a of n_c.
    #[serde(default = "default_a")]
    pub a: f64,
    /// b of n_c (σ).
    #[serde(default = "default_b")]
    pub b: f64,
    /// Size (σ) below which F_c is taken as 0.
    #[serde(default = "default_min_d")]
    pub anomaly_min_diameter: f64,
    /// The grain that sets the units, for lab data.
    #[serde(default)]
    pub grain: Option<Grain>,
    /// Free-form notes on assumptions.
    #[serde(default)]
    pub notes: Vec<String>,
}

fn default_a() -> f64 {
    0.8
}
fn default_b() -> f64 {
    0.9
}
fn default_min_d() -> f64 {
    2.0
}

/// How k was obtained for a given size.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum KSource {
    /// One k for all sizes.
    Single,
    /// Taken from the table at this size.
    Table,
    /// Interpolated between two table entries.
    Interpolated,
    /// Outside the table: held at the nearest end value.
    Clamped,
}

impl ModelFile {
    /// Loads and checks a model file (unknown keys, k given twice or not at all, bounds).
    pub fn load(path: impl AsRef<Path>) -> Result<ModelFile> {
        let path = path.as_ref();
        let m: ModelFile = crate::io::load_toml(path)?;
        m.check(&path.display().to_string())?;
        Ok(m)
    }

    /// Parses a model from TOML text (`origin` names it in messages).
    pub fn parse(text: &str, origin: &str) -> Result<ModelFile> {
        let m: ModelFile = crate::io::parse_toml(text, origin)?;
        m.check(origin)?;
        Ok(m)
    }

    fn check(&self, origin: &str) -> Result<()> {
        match (&self.k, &self.k_by_diameter) {
            (Some(_), Some(_)) => {
                return Err(Error::input(
                    format!("{origin}: k"),
                    "both `k` and `[k_by_diameter]` are given",
                    "keep one: `k = 0.14` for all diameters, or a `[k_by_diameter]` table",
                ))
            }
            (None, None) => {
                return Err(Error::input(
                    format!("{origin}: k"),
                    "missing `k`",
                    "add `k = 0.14` or a `[k_by_diameter]` table like `\"8.2\" = 0.12`",
                ))
            }
            (None, Some(t)) => {
                if t.is_empty() {
                    return Err(Error::input(
                        format!("{origin}: [k_by_diameter]"),
                        "the table is empty",
                        "add entries like `\"8.2\" = 0.12`",
                    ));
                }
                self.k_table(origin)?;
            }
            _ => {}
        }
        self.params_for(10.0)
            .and_then(|p| p.validate())
            .map_err(|e| match e {
                Error::Input {
                    location,
                    message,
                    hint,
                } => Error::input(format!("{origin}: {location}"), message, hint),
                other => other,
            })
    }

    fn k_table(&self, origin: &str) -> Result<Vec<(f64, f64)>> {
        let mut v = Vec::new();
        if let Some(t) = &self.k_by_diameter {
            for (key, &k) in t {
                let d: f64 = key.trim().parse().map_err(|_| {
                    Error::input(
                        format!("{origin}: [k_by_diameter] key \"{key}\""),
                        "key is not a number",
                        "keys are diameters in σ, e.g. \"8.2\" = 0.12",
                    )
                })?;
                if !(d.is_finite() && d > 0.0) {
                    return Err(Error::input(
                        format!("{origin}: [k_by_diameter] key \"{key}\""),
                        "diameter must be > 0",
                        "keys are diameters in σ, e.g. \"8.2\" = 0.12",
                    ));
                }
                if !(k.is_finite() && k >= 0.0) {
                    return Err(Error::input(
                        format!("{origin}: [k_by_diameter] \"{key}\""),
                        format!("k = {k} is out of range"),
                        "allowed: k >= 0",
                    ));
                }
                v.push((d, k));
            }
        }
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ok(v)
    }

    /// k at column size `size` and how it was obtained.
    pub fn k_for(&self, size: f64) -> Result<(f64, KSource)> {
        if let Some(k) = self.k {
            return Ok((k, KSource::Single));
        }
        let t = self.k_table(&self.name)?;
        if let Some(&(_, k)) = t
            .iter()
            .find(|(d, _)| (d - size).abs() <= 1e-9 * d.max(1.0))
        {
            return Ok((k, KSource::Table));
        }
        let first = t[0];
        let last = t[t.len() - 1];
        if size <= first.0 {
            return Ok((first.1, KSource::Clamped));
        }
        if size >= last.0 {
            return Ok((last.1, KSource::Clamped));
        }
        let i = t.iter().position(|(d, _)| *d > size).unwrap_or(t.len() - 1);
        let (d0, k0) = t[i - 1];
        let (d1, k1) = t[i];
        let w = (size.ln() - d0.ln()) / (d1.ln() - d0.ln());
        Ok((k0 + w * (k1 - k0), KSource::Interpolated))
    }

    /// The parameters at column size `size` (k resolved from the table if there is one).
    pub fn params_for(&self, size: f64) -> Result<Params> {
        let (k, _) = self.k_for(size)?;
        Ok(Params {
            xi: self.xi,
            h_a: self.h_a,
            h_star: self.h_star,
            f_c: self.f_c,
            k,
            phi: self.phi,
            a: self.a,
            b: self.b,
            anomaly_min_diameter: self.anomaly_min_diameter,
        })
    }

    /// The model's default geometry.
    pub fn geometry(&self) -> Geometry {
        self.geometry
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SIM: &str = "name='s'\nxi=5.6\nh_a=5.6\nh_star=10.5\nf_c=-0.36\nk=0.14\nphi=0.6\n";

    #[test]
    fn model_file_rules() {
        let m = ModelFile::parse(SIM, "m.toml").unwrap();
        assert_eq!(m.params_for(8.0).unwrap(), Params::default());
        let e = ModelFile::parse(&format!("{SIM}zeta=1\n"), "m.toml").unwrap_err();
        assert!(e.to_string().contains("zeta"), "{e}");
        let e = ModelFile::parse(&SIM.replace("h_a=5.6", "h_a=12"), "m.toml").unwrap_err();
        assert!(e.to_string().contains("h_a"), "{e}");
        let e = ModelFile::parse(&SIM.replace("xi=5.6", "xi=0"), "m.toml").unwrap_err();
        assert!(e.to_string().contains("xi"), "{e}");
        let table = SIM.replace("k=0.14\n", "") + "[k_by_diameter]\n\"8\"=0.12\n\"32\"=0.03\n";
        let m = ModelFile::parse(&table, "m.toml").unwrap();
        assert_eq!(m.k_for(8.0).unwrap(), (0.12, KSource::Table));
        let (k, s) = m.k_for(16.0).unwrap();
        assert!((k - 0.075).abs() < 1e-12 && s == KSource::Interpolated);
        assert_eq!(m.k_for(100.0).unwrap(), (0.03, KSource::Clamped));
        let mut p = Params::default();
        assert!(p.set("kappa", 1.0).is_err());
        p.set("k", 0.2).unwrap();
        assert_eq!(p.k, 0.2);
    }
}

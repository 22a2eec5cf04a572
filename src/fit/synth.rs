//! Synthetic readings from a law with known parameters, for examples and twin experiments.
//!
//! Noise model (a lab scale): the apparent mass gets relative Gaussian noise that grows with
//! the load plus an absolute resolution term, m_a = m R(h)(1 + ε₁ noise) + ε₂ noise_abs,
//! ε ~ N(0, 1), and the file records apparent_mass_std = √((noise · m R)² + noise_abs²) (the
//! known noise level) unless `std_column` is false (real scale readings have no std column);
//! heights may get absolute Gaussian jitter (the added mass stays the exact ρAh). Each diameter
//! is one series; `realizations` repeat the heights with fresh noise. Files are written in
//! reduced units ([`to_csv`]) or in lab units, mm and g ([`to_csv_lab`]).

use super::models::LawKind;
use super::readings::{fmt_size, Point, Series};
use crate::continuum::{Column, Geometry};
use crate::error::{Error, Result};
use crate::units::Grain;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::fmt::Write as _;

/// What to synthesize.
#[derive(Debug, Clone)]
pub struct SynthSpec {
    /// The law that makes the data.
    pub law: LawKind,
    /// Column geometry.
    pub geometry: Geometry,
    /// Column sizes (σ).
    pub diameters: Vec<f64>,
    /// True filling heights (σ), > 0.
    pub heights: Vec<f64>,
    /// Relative noise on the apparent mass (0.02 = 2%).
    pub noise: f64,
    /// Absolute noise on the apparent mass (M): the scale's resolution.
    pub noise_abs: f64,
    /// Record the known noise level as an apparent_mass_std column.
    pub std_column: bool,
    /// Absolute Gaussian jitter on the recorded height (σ).
    pub height_jitter: f64,
    /// Realizations per diameter.
    pub realizations: usize,
    /// Random seed.
    pub seed: u64,
    /// Packing fraction (added mass m = ρAh).
    pub phi: f64,
    /// Continuum solver tolerance (reverse law).
    pub rtol: f64,
}

impl SynthSpec {
    /// Checks the spec; errors name the flag.
    pub fn validate(&self) -> Result<()> {
        if self.diameters.is_empty() || self.diameters.iter().any(|d| !(d.is_finite() && *d > 0.0))
        {
            return Err(Error::input(
                "--diameters",
                "need sizes > 0",
                "e.g. --diameters 8,16,29",
            ));
        }
        if self.heights.is_empty() || self.heights.iter().any(|h| !(h.is_finite() && *h > 0.0)) {
            return Err(Error::input(
                "--heights",
                "heights must be > 0",
                "e.g. --heights 1:60:1",
            ));
        }
        if !(self.noise >= 0.0 && self.noise < 1.0) {
            return Err(Error::input(
                "--noise",
                format!("{} is not in [0, 1)", self.noise),
                "e.g. --noise 0.02 for 2%",
            ));
        }
        if !(self.noise_abs >= 0.0 && self.noise_abs.is_finite()) {
            return Err(Error::input(
                "--noise-abs",
                format!("{} is not >= 0", self.noise_abs),
                "e.g. --noise-abs 0.05 (grams with lab units)",
            ));
        }
        if !(self.height_jitter >= 0.0 && self.height_jitter.is_finite()) {
            return Err(Error::input(
                "--height-jitter",
                "must be >= 0",
                "e.g. --height-jitter 0.1",
            ));
        }
        if self.realizations == 0 {
            return Err(Error::input(
                "--realizations",
                "must be >= 1",
                "e.g. --realizations 3",
            ));
        }
        Ok(())
    }
}

/// Makes the series; `values(d)` gives the law's parameter values at size d.
pub fn generate(spec: &SynthSpec, values: &dyn Fn(f64) -> Result<Vec<f64>>) -> Result<Vec<Series>> {
    spec.validate()?;
    let law = spec.law.build(spec.rtol);
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let eps = Normal::new(0.0, 1.0).expect("unit normal");
    let mut out = Vec::new();
    let mut line = 0;
    for &d in &spec.diameters {
        let col = Column::new(spec.geometry, d)?;
        let v = values(d)?;
        let ratio = law.ratio(&v, &col, &spec.heights)?;
        let rho_a = col.bulk_density(spec.phi) * col.area();
        let mut pts = Vec::new();
        for _ in 0..spec.realizations {
            for (&h, &r) in spec.heights.iter().zip(&ratio) {
                let m = rho_a * h;
                let ma_true = m * r;
                let ma = ma_true * (1.0 + spec.noise * eps.sample(&mut rng));
                let ma = if spec.noise_abs > 0.0 {
                    ma + spec.noise_abs * eps.sample(&mut rng)
                } else {
                    ma
                };
                let mut hr = h + spec.height_jitter * eps.sample(&mut rng);
                if hr <= 0.0 {
                    hr = h;
                }
                line += 1;
                pts.push(Point {
                    height: hr,
                    added_mass: m,
                    apparent_mass: ma.max(0.0),
                    std: (spec.std_column && (spec.noise > 0.0 || spec.noise_abs > 0.0))
                        .then(|| (spec.noise * ma_true).hypot(spec.noise_abs)),
                    line,
                });
            }
        }
        out.push(Series {
            name: format!("D={}", fmt_size(d)),
            column: col,
            points: pts,
            source: "synth".into(),
            heights_derived: false,
            masses_derived: false,
            grain: None,
        });
    }
    Ok(out)
}

/// The readings file in lab units (mm, g) for `series` made in reduced units, converted with
/// `grain`; series named `D=<size>` are renamed `D=<size in mm>mm`.
pub fn to_csv_lab(series: &[Series], comments: &[String], grain: Grain) -> String {
    let mut s = String::new();
    for c in comments {
        let _ = writeln!(s, "# {c}");
    }
    let std = series
        .iter()
        .all(|x| x.points.iter().all(|p| p.std.is_some()));
    s.push_str("series,geometry,diameter_mm,height_mm,added_mass_g,apparent_mass_g");
    s.push_str(if std { ",apparent_mass_std_g\n" } else { "\n" });
    for ser in series {
        let d_mm = grain.sigma_to_mm(ser.column.size);
        let name = if ser.name.starts_with("D=") {
            format!("D={}mm", fmt_size(d_mm))
        } else {
            ser.name.clone()
        };
        for p in &ser.points {
            let _ = write!(
                s,
                "{name},{},{},{:.4},{:.6},{:.6}",
                ser.column.geometry,
                fmt_size(d_mm),
                grain.sigma_to_mm(p.height),
                grain.m_to_g(p.added_mass),
                grain.m_to_g(p.apparent_mass)
            );
            if std {
                let _ = write!(s, ",{:.6}", grain.m_to_g(p.std.unwrap_or(0.0)));
            }
            s.push('\n');
        }
    }
    s
}

/// The readings file (reduced units) for `series`; `first_comment` must say "synthetic".
pub fn to_csv(series: &[Series], comments: &[String]) -> String {
    let mut s = String::new();
    for c in comments {
        let _ = writeln!(s, "# {c}");
    }
    let std = series
        .iter()
        .all(|x| x.points.iter().all(|p| p.std.is_some()));
    s.push_str("series,geometry,diameter_sigma,height_sigma,added_mass_M,apparent_mass_M");
    s.push_str(if std { ",apparent_mass_std_M\n" } else { "\n" });
    for ser in series {
        for p in &ser.points {
            let _ = write!(
                s,
                "{},{},{},{:.6},{:.6},{:.6}",
                ser.name,
                ser.column.geometry,
                fmt_size(ser.column.size),
                p.height,
                p.added_mass,
                p.apparent_mass
            );
            if std {
                let _ = write!(s, ",{:.6}", p.std.unwrap_or(0.0));
            }
            s.push('\n');
        }
    }
    s
}

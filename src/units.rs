//! Reduced units (σ = M = g = 1) inside; lab units (mm, g) only at the boundary.

use serde::{Deserialize, Serialize};

/// The grain that sets the units: its diameter σ and mass M in lab units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grain {
    /// Grain diameter σ in millimetres.
    pub diameter_mm: f64,
    /// Grain mass M in milligrams.
    pub mass_mg: f64,
}

impl Grain {
    /// The paper's plastic beads: σ = 5.94 mm, M = 112.6 mg.
    pub const PAPER: Grain = Grain {
        diameter_mm: 5.94,
        mass_mg: 112.6,
    };

    /// Length in mm → σ.
    pub fn mm_to_sigma(&self, mm: f64) -> f64 {
        mm / self.diameter_mm
    }
    /// Length in σ → mm.
    pub fn sigma_to_mm(&self, s: f64) -> f64 {
        s * self.diameter_mm
    }
    /// Mass in g → M.
    pub fn g_to_m(&self, g: f64) -> f64 {
        g * 1000.0 / self.mass_mg
    }
    /// Mass in M → g.
    pub fn m_to_g(&self, m: f64) -> f64 {
        m * self.mass_mg / 1000.0
    }
}

/// The dimension of a named quantity of the model or the fit, for showing it in lab units.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// A length in σ, shown in mm.
    Length,
    /// A mass in M, shown in g. A force in Mg (F_c) is shown as the mass whose weight it is,
    /// also in g (gram-force).
    Mass,
    /// A pure number.
    None,
}

impl Dimension {
    /// The dimension of parameter or derived quantity `name` (`xi`, `h_star`, `f_c`, `m_inf`,
    /// `k`, ...); unknown names are treated as pure numbers.
    pub fn of(name: &str) -> Dimension {
        match name {
            "xi"
            | "h_a"
            | "h_star"
            | "h_d"
            | "z0"
            | "b"
            | "anomaly_min_diameter"
            | "height"
            | "diameter" => Dimension::Length,
            "f_c" | "m_inf" | "added_mass" | "apparent_mass" => Dimension::Mass,
            _ => Dimension::None,
        }
    }

    /// The lab unit: `"mm"`, `"g"` or `""`.
    pub fn lab_unit(&self) -> &'static str {
        match self {
            Dimension::Length => "mm",
            Dimension::Mass => "g",
            Dimension::None => "",
        }
    }

    /// The reduced unit: `"σ"`, `"M"` (`"Mg"` for F_c is written by the caller) or `""`.
    pub fn reduced_unit(&self) -> &'static str {
        match self {
            Dimension::Length => "σ",
            Dimension::Mass => "M",
            Dimension::None => "",
        }
    }
}

impl Grain {
    /// A value (or a standard error) of dimension `d` in reduced units → lab units.
    pub fn to_lab(&self, d: Dimension, v: f64) -> f64 {
        match d {
            Dimension::Length => self.sigma_to_mm(v),
            Dimension::Mass => self.m_to_g(v),
            Dimension::None => v,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn round_trips() {
        let g = Grain::PAPER;
        assert!((g.sigma_to_mm(g.mm_to_sigma(49.1)) - 49.1).abs() < 1e-12);
        assert!((g.m_to_g(g.g_to_m(3.0)) - 3.0).abs() < 1e-12);
        assert!((g.mm_to_sigma(172.0) - 28.956).abs() < 1e-3);
        assert!((g.to_lab(Dimension::of("h_star"), 10.0) - 59.4).abs() < 1e-12);
        assert!((g.to_lab(Dimension::of("m_inf"), 1000.0) - 112.6).abs() < 1e-12);
        assert_eq!(g.to_lab(Dimension::of("k"), 0.1), 0.1);
        assert_eq!(Dimension::of("f_c").lab_unit(), "g");
    }
}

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

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn round_trips() {
        let g = Grain::PAPER;
        assert!((g.sigma_to_mm(g.mm_to_sigma(49.1)) - 49.1).abs() < 1e-12);
        assert!((g.m_to_g(g.g_to_m(3.0)) - 3.0).abs() < 1e-12);
        assert!((g.mm_to_sigma(172.0) - 28.956).abs() < 1e-3);
    }
}

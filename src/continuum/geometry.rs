//! Column geometries: cylinder (diameter D), 2D slot (width W) and square box (side L), each
//! giving the cross-section A, the perimeter P, P/A, the bulk density from φ, and the wall-contact
//! density n_c(size) of paper SM Eq. (S-ncd).

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;

/// The shape of the column's cross-section.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Geometry {
    /// Circular cylinder of diameter D (3D; the paper).
    #[default]
    Cylinder,
    /// Two parallel walls a width W apart (2D; per unit depth; the 2D DEM).
    Slot,
    /// Square box of side L (3D).
    Square,
}

impl Geometry {
    /// All geometries, for messages.
    pub const ALL: [&'static str; 3] = ["cylinder", "slot", "square"];

    /// Name as written in files and flags.
    pub fn name(&self) -> &'static str {
        match self {
            Geometry::Cylinder => "cylinder",
            Geometry::Slot => "slot",
            Geometry::Square => "square",
        }
    }
}

impl fmt::Display for Geometry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Geometry {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "cylinder" => Ok(Geometry::Cylinder),
            "slot" => Ok(Geometry::Slot),
            "square" => Ok(Geometry::Square),
            other => Err(Error::input(
                "geometry",
                format!("unknown geometry '{other}'"),
                "allowed values: cylinder, slot, square",
            )),
        }
    }
}

/// A column: a geometry and its size (D, W or L) in grain diameters σ.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Column {
    /// Cross-section shape.
    pub geometry: Geometry,
    /// Diameter D (cylinder), width W (slot) or side L (square), in σ. Must be > 0.
    pub size: f64,
}

impl Column {
    /// A column of the given geometry and size; errors when size is not finite and > 0.
    pub fn new(geometry: Geometry, size: f64) -> Result<Self> {
        if !(size.is_finite() && size > 0.0) {
            return Err(Error::input(
                "diameter",
                format!("column size must be a finite number > 0 (got {size})"),
                "give the diameter/width in grain diameters σ, e.g. --diameter 8",
            ));
        }
        Ok(Column { geometry, size })
    }

    /// Cross-section A (σ²; for the slot, σ per unit depth: A = W).
    pub fn area(&self) -> f64 {
        let s = self.size;
        match self.geometry {
            Geometry::Cylinder => PI * s * s / 4.0,
            Geometry::Slot => s,
            Geometry::Square => s * s,
        }
    }

    /// Wall perimeter P (σ; for the slot, 2 walls per unit depth).
    pub fn perimeter(&self) -> f64 {
        let s = self.size;
        match self.geometry {
            Geometry::Cylinder => PI * s,
            Geometry::Slot => 2.0,
            Geometry::Square => 4.0 * s,
        }
    }

    /// P/A: 4/D (cylinder), 2/W (slot), 4/L (square).
    pub fn p_over_a(&self) -> f64 {
        let s = self.size;
        match self.geometry {
            Geometry::Cylinder | Geometry::Square => 4.0 / s,
            Geometry::Slot => 2.0 / s,
        }
    }

    /// Grain–wall contacts per unit height, n_c (1/σ). Paper SM Eq. (S-ncd) for the cylinder,
    /// σ n_c = a π (D/σ) / (1 + b σ/D); the slot and square use the same suppression factor with
    /// their own perimeter: 2a/(1 + b/W) and 4aL/(1 + b/L).
    pub fn contacts_per_height(&self, a: f64, b: f64) -> f64 {
        a * self.perimeter() / (1.0 + b / self.size)
    }

    /// Bulk density ρ (M/σ³ in 3D, M/σ² in the slot) for packing fraction φ:
    /// ρ = φ M/(πσ³/6) in 3D, ρ = φ M/(πσ²/4) in 2D.
    pub fn bulk_density(&self, phi: f64) -> f64 {
        match self.geometry {
            Geometry::Cylinder | Geometry::Square => phi / (PI / 6.0),
            Geometry::Slot => phi / (PI / 4.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn perimeter_over_area_matches_shapes() {
        for (g, s) in [
            (Geometry::Cylinder, 8.0),
            (Geometry::Slot, 5.0),
            (Geometry::Square, 3.0),
        ] {
            let c = Column::new(g, s).unwrap();
            assert!((c.p_over_a() - c.perimeter() / c.area()).abs() < 1e-15);
        }
        let c = Column::new(Geometry::Cylinder, 29.0).unwrap();
        // Paper: σ n_c = a π D / (1 + b/D)
        let nc = 0.8 * PI * 29.0 / (1.0 + 0.9 / 29.0);
        assert!((c.contacts_per_height(0.8, 0.9) - nc).abs() < 1e-12);
        assert!(Column::new(Geometry::Slot, 0.0).is_err());
        assert!("tube".parse::<Geometry>().is_err());
    }
}

//! `contacts.csv`, every contact of a run's final state (`janssen simulate`): one row per
//! contact with its normal and tangential force on i, the shear history and the overlap; j is
//! the other grain's index or the wall's name. One struct per dimension, written and read back
//! through the same type.

use crate::io::typed::fmt;
use serde::{Deserialize, Serialize};

/// One row of a 2D `contacts.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactRow2 {
    /// Grain i.
    pub i: usize,
    /// Grain j, or the wall's name (`left`, `right`, `bottom`).
    pub j: String,
    /// Normal force on i, x \[Mg\].
    #[serde(serialize_with = "fmt::e9")]
    pub fn_x: f64,
    /// Normal force on i, y \[Mg\].
    #[serde(serialize_with = "fmt::e9")]
    pub fn_y: f64,
    /// Tangential force on i, x \[Mg\].
    #[serde(serialize_with = "fmt::e9")]
    pub ft_x: f64,
    /// Tangential force on i, y \[Mg\].
    #[serde(serialize_with = "fmt::e9")]
    pub ft_y: f64,
    /// Shear history, x \[σ\].
    #[serde(serialize_with = "fmt::e9")]
    pub shear_x: f64,
    /// Shear history, y \[σ\].
    #[serde(serialize_with = "fmt::e9")]
    pub shear_y: f64,
    /// Overlap \[σ\].
    #[serde(serialize_with = "fmt::e9")]
    pub overlap: f64,
}

/// One row of a 3D `contacts.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactRow3 {
    /// Grain i.
    pub i: usize,
    /// Grain j, or the wall's name (`side`, `bottom`).
    pub j: String,
    /// Normal force on i, x \[Mg\].
    #[serde(serialize_with = "fmt::e9")]
    pub fn_x: f64,
    /// Normal force on i, y \[Mg\].
    #[serde(serialize_with = "fmt::e9")]
    pub fn_y: f64,
    /// Normal force on i, z \[Mg\].
    #[serde(serialize_with = "fmt::e9")]
    pub fn_z: f64,
    /// Tangential force on i, x \[Mg\].
    #[serde(serialize_with = "fmt::e9")]
    pub ft_x: f64,
    /// Tangential force on i, y \[Mg\].
    #[serde(serialize_with = "fmt::e9")]
    pub ft_y: f64,
    /// Tangential force on i, z \[Mg\].
    #[serde(serialize_with = "fmt::e9")]
    pub ft_z: f64,
    /// Shear history, x \[σ\].
    #[serde(serialize_with = "fmt::e9")]
    pub shear_x: f64,
    /// Shear history, y \[σ\].
    #[serde(serialize_with = "fmt::e9")]
    pub shear_y: f64,
    /// Shear history, z \[σ\].
    #[serde(serialize_with = "fmt::e9")]
    pub shear_z: f64,
    /// Overlap \[σ\].
    #[serde(serialize_with = "fmt::e9")]
    pub overlap: f64,
}

/// The header of a `contacts.csv` in `n` dimensions (2 or 3).
pub fn header(n: usize) -> &'static str {
    if n == 2 {
        "i,j,fn_x,fn_y,ft_x,ft_y,shear_x,shear_y,overlap"
    } else {
        "i,j,fn_x,fn_y,fn_z,ft_x,ft_y,ft_z,shear_x,shear_y,shear_z,overlap"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::typed;

    #[test]
    fn the_headers_are_the_structs_columns() {
        let r2 = ContactRow2 {
            i: 0,
            j: "bottom".into(),
            fn_x: 0.0,
            fn_y: 1.0,
            ft_x: 0.0,
            ft_y: 0.0,
            shear_x: 0.0,
            shear_y: 0.0,
            overlap: 1e-3,
        };
        assert_eq!(typed::csv_header(&r2).unwrap(), header(2));
        let line = typed::csv_line(&r2).unwrap();
        assert_eq!(
            line,
            "0,bottom,0.000000000e0,1.000000000e0,0.000000000e0,0.000000000e0,0.000000000e0,0.000000000e0,1.000000000e-3"
        );
        let back: Vec<ContactRow2> =
            typed::parse_csv(&format!("{}\n{line}\n", header(2)), "t", "").unwrap();
        assert_eq!(back, vec![r2]);
        let r3 = ContactRow3 {
            i: 1,
            j: "2".into(),
            fn_x: 0.0,
            fn_y: 0.0,
            fn_z: 0.0,
            ft_x: 0.0,
            ft_y: 0.0,
            ft_z: 0.0,
            shear_x: 0.0,
            shear_y: 0.0,
            shear_z: 0.0,
            overlap: 0.0,
        };
        assert_eq!(typed::csv_header(&r3).unwrap(), header(3));
    }
}

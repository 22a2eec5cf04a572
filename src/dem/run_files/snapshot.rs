//! The per-contact snapshots of a deposition (`dem::snapshots`): `wall_contacts_h{H}.csv`
//! (and `_next`), every grain–side-wall contact, and `contacts_h{H}.csv`, every grain–grain
//! contact; one row struct each, written and read back through it. 2D snapshots have no
//! `z` columns (the `Option` fields are `None` and not written).

use crate::error::Result;
use crate::io::typed::{self, fmt};
use serde::{Deserialize, Serialize};

/// One row of `wall_contacts_h{H}.csv`: a grain on a side wall, the wall's normal and
/// tangential force on it \[Mg\] and the contact point's slip over one step \[σ\], split into
/// its translational and rotational parts.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct WallSnapshotRow {
    /// Grain id.
    pub id: usize,
    /// Centre x \[σ\].
    #[serde(serialize_with = "fmt::f9")]
    pub x: f64,
    /// Centre y \[σ\].
    #[serde(serialize_with = "fmt::f9")]
    pub y: f64,
    /// Centre z \[σ\] (3D).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "fmt::opt_f9"
    )]
    pub z: Option<f64>,
    /// Radius \[σ\].
    #[serde(serialize_with = "fmt::shortest")]
    pub radius: f64,
    /// Normal force of the wall on the grain, x \[Mg\].
    #[serde(serialize_with = "fmt::e9")]
    pub fn_x: f64,
    /// y.
    #[serde(serialize_with = "fmt::e9")]
    pub fn_y: f64,
    /// z (3D).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "fmt::opt_e9"
    )]
    pub fn_z: Option<f64>,
    /// Tangential force of the wall on the grain, x \[Mg\].
    #[serde(serialize_with = "fmt::e9")]
    pub ft_x: f64,
    /// y.
    #[serde(serialize_with = "fmt::e9")]
    pub ft_y: f64,
    /// z (3D).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "fmt::opt_e9"
    )]
    pub ft_z: Option<f64>,
    /// Translational slip of the contact point over one step, x \[σ\].
    #[serde(serialize_with = "fmt::e6")]
    pub slip_t_x: f64,
    /// y.
    #[serde(serialize_with = "fmt::e6")]
    pub slip_t_y: f64,
    /// z (3D).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "fmt::opt_e6"
    )]
    pub slip_t_z: Option<f64>,
    /// Rotational slip of the contact point over one step, x \[σ\].
    #[serde(serialize_with = "fmt::e6")]
    pub slip_r_x: f64,
    /// y.
    #[serde(serialize_with = "fmt::e6")]
    pub slip_r_y: f64,
    /// z (3D).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "fmt::opt_e6"
    )]
    pub slip_r_z: Option<f64>,
}

impl WallSnapshotRow {
    /// The header of a `dimension`-D snapshot.
    pub fn header(dimension: usize) -> Result<String> {
        let z = (dimension == 3).then_some(0.0);
        typed::csv_header(&WallSnapshotRow {
            z,
            fn_z: z,
            ft_z: z,
            slip_t_z: z,
            slip_r_z: z,
            ..Default::default()
        })
    }
}

/// One row of `contacts_h{H}.csv`: a grain–grain contact, its normal and tangential force
/// magnitudes \[Mg\] and both centres \[σ\].
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PairContactRow {
    /// Grain i (id).
    pub i: usize,
    /// Grain j (id).
    pub j: usize,
    /// |F_n| \[Mg\].
    #[serde(rename = "fn", serialize_with = "fmt::e9")]
    pub f_n: f64,
    /// |F_t| \[Mg\].
    #[serde(rename = "ft", serialize_with = "fmt::e9")]
    pub f_t: f64,
    /// Centre of i, x \[σ\].
    #[serde(serialize_with = "fmt::f6")]
    pub i_x: f64,
    /// y.
    #[serde(serialize_with = "fmt::f6")]
    pub i_y: f64,
    /// z (3D).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "fmt::opt_f6"
    )]
    pub i_z: Option<f64>,
    /// Centre of j, x \[σ\].
    #[serde(serialize_with = "fmt::f6")]
    pub j_x: f64,
    /// y.
    #[serde(serialize_with = "fmt::f6")]
    pub j_y: f64,
    /// z (3D).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "fmt::opt_f6"
    )]
    pub j_z: Option<f64>,
}

impl PairContactRow {
    /// The header of a `dimension`-D snapshot.
    pub fn header(dimension: usize) -> Result<String> {
        let z = (dimension == 3).then_some(0.0);
        typed::csv_header(&PairContactRow {
            i_z: z,
            j_z: z,
            ..Default::default()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_headers_are_the_files_columns() {
        assert_eq!(
            WallSnapshotRow::header(3).unwrap(),
            "id,x,y,z,radius,fn_x,fn_y,fn_z,ft_x,ft_y,ft_z,slip_t_x,slip_t_y,slip_t_z,slip_r_x,slip_r_y,slip_r_z"
        );
        assert_eq!(
            WallSnapshotRow::header(2).unwrap(),
            "id,x,y,radius,fn_x,fn_y,ft_x,ft_y,slip_t_x,slip_t_y,slip_r_x,slip_r_y"
        );
        assert_eq!(
            PairContactRow::header(3).unwrap(),
            "i,j,fn,ft,i_x,i_y,i_z,j_x,j_y,j_z"
        );
        assert_eq!(
            PairContactRow::header(2).unwrap(),
            "i,j,fn,ft,i_x,i_y,j_x,j_y"
        );
    }

    #[test]
    fn shipped_snapshots_write_back_as_they_are() {
        let d8 =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/dem3d/sweep-diameter/D8");
        fn check<T: serde::de::DeserializeOwned + Serialize>(p: &std::path::Path, header: String) {
            let text = std::fs::read_to_string(p).unwrap();
            let lines: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
            assert_eq!(header, lines[0]);
            let rows: Vec<T> = typed::parse_csv(&text, "snapshot", "").unwrap();
            assert_eq!(rows.len() + 1, lines.len());
            for (r, l) in rows.iter().zip(&lines[1..]) {
                assert_eq!(typed::csv_line(r).unwrap(), *l);
            }
        }
        check::<WallSnapshotRow>(
            &d8.join("seed1/wall_contacts_h10.csv"),
            WallSnapshotRow::header(3).unwrap(),
        );
        check::<PairContactRow>(
            &d8.join("seed7/contacts_h10.csv"),
            PairContactRow::header(3).unwrap(),
        );
    }
}

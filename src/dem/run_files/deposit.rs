//! The per-insertion files of a deposition run: `deposit.csv` (one row per insertion),
//! `deposit_wall_contacts.csv` (2D: every side-wall contact of every insertion) and
//! `readings.csv` (the settled records in the format `janssen fit` reads).

use crate::error::{Error, Result};
use crate::io::typed::{self, fmt};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// What to do about a damaged per-insertion file.
const HINT: &str = "regenerate the file with janssen simulate";

/// One row of `deposit.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct DepositRow {
    /// Grains inserted so far.
    pub n: usize,
    /// Pile top \[σ\].
    #[serde(rename = "height_sigma", serialize_with = "fmt::f6")]
    pub height: f64,
    /// Added mass \[M\].
    #[serde(rename = "added_mass_M", serialize_with = "fmt::f6")]
    pub added_mass: f64,
    /// Apparent mass (floor force / g) \[M\].
    #[serde(rename = "apparent_mass_M", serialize_with = "fmt::f9")]
    pub apparent_mass: f64,
    /// Vertical wall friction total / g \[M\] (+ = supportive).
    #[serde(rename = "wall_friction_M", serialize_with = "fmt::f9")]
    pub wall_friction: f64,
    /// Kinetic energy at the end of the relaxation \[Mgσ\].
    #[serde(serialize_with = "fmt::e6")]
    pub kinetic_energy: f64,
    /// Steps of this insertion.
    pub steps: u64,
}

/// Reads `deposit.csv`; also returns the column size from its `# … diameter_sigma=W` line
/// (an input error when the line is missing).
pub fn read_deposit(path: &Path) -> Result<(f64, Vec<DepositRow>)> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let size = text
        .lines()
        .take_while(|l| l.starts_with('#'))
        .find_map(|l| l.split("diameter_sigma=").nth(1))
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .ok_or_else(|| {
            Error::input(
                path.display().to_string(),
                "no `# ... diameter_sigma=W` line: the column size is not stated",
                HINT,
            )
        })?;
    Ok((
        size,
        typed::parse_csv(&text, &path.display().to_string(), HINT)?,
    ))
}

/// One row of `deposit_wall_contacts.csv` (2D).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WallContactRow {
    /// Insertion number (1-based).
    pub n: usize,
    /// Grain id.
    pub disk: usize,
    /// `left` or `right`.
    pub wall: crate::dem::walls::Wall,
    /// Centre x \[σ\].
    #[serde(rename = "x_sigma", serialize_with = "fmt::f6")]
    pub x: f64,
    /// Centre height \[σ\].
    #[serde(rename = "y_sigma", serialize_with = "fmt::f6")]
    pub y: f64,
    /// Depth below the pile top \[σ\].
    #[serde(rename = "depth_sigma", serialize_with = "fmt::f6")]
    pub depth: f64,
    /// Normal force \[Mg\].
    #[serde(serialize_with = "fmt::e9")]
    pub f_n: f64,
    /// Vertical friction on the grain \[Mg\] (+ = up, supportive).
    #[serde(serialize_with = "fmt::e9")]
    pub f_t: f64,
    /// f_t/(μ_wall f_n) (0 without wall friction or normal force).
    #[serde(rename = "f_t_over_mu_f_n", serialize_with = "fmt::f6")]
    pub mobilisation: f64,
}

/// Reads `deposit_wall_contacts.csv`.
pub fn read_wall_contacts(path: &Path) -> Result<Vec<WallContactRow>> {
    typed::read_csv(path, HINT)
}

/// One row of a run's `readings.csv` (a settled record).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ReadingRow {
    /// Series name.
    pub series: String,
    /// `slot` (2D) or `cylinder` (3D).
    pub geometry: crate::continuum::Geometry,
    /// Column size \[σ\].
    #[serde(rename = "diameter_sigma", serialize_with = "fmt::shortest")]
    pub diameter: f64,
    /// Pile top \[σ\].
    #[serde(rename = "height_sigma", serialize_with = "fmt::f10")]
    pub height: f64,
    /// Added mass \[M\].
    #[serde(rename = "added_mass_M", serialize_with = "fmt::f10")]
    pub added_mass: f64,
    /// Apparent mass \[M\].
    #[serde(rename = "apparent_mass_M", serialize_with = "fmt::f12")]
    pub apparent_mass: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_structs_write_the_files_columns() {
        use crate::dem::protocols::deposit::{CSV_COLUMNS, WALL_CSV_COLUMNS};
        use crate::dem::snapshots::READINGS_COLUMNS;
        assert_eq!(
            typed::csv_header(&DepositRow::default()).unwrap(),
            CSV_COLUMNS
        );
        let w = WallContactRow {
            n: 1,
            disk: 0,
            wall: crate::dem::walls::Wall::Left,
            x: 0.5,
            y: 0.5,
            depth: 1.0,
            f_n: 1.0,
            f_t: 0.1,
            mobilisation: 0.5,
        };
        assert_eq!(typed::csv_header(&w).unwrap(), WALL_CSV_COLUMNS);
        assert_eq!(
            typed::csv_header(&ReadingRow::default()).unwrap(),
            READINGS_COLUMNS
        );
    }

    #[test]
    fn a_renamed_column_names_the_file_and_the_column() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("deposit.csv");
        std::fs::write(
            &p,
            "# geometry=slot diameter_sigma=8\nn,height,added_mass_M,apparent_mass_M,wall_friction_M,kinetic_energy,steps\n1,1.0,1.0,1.0,0.0,0.0,10\n",
        )
        .unwrap();
        let e = read_deposit(&p).unwrap_err();
        assert!(e.to_string().contains("deposit.csv"), "{e}");
        assert!(e.to_string().contains("no column 'height_sigma'"), "{e}");
        assert_eq!(e.exit_code(), 2);
    }

    #[test]
    fn every_shipped_deposit_file_reads() {
        let mut stack = vec![Path::new(env!("CARGO_MANIFEST_DIR")).join("data")];
        let (mut deposits, mut walls) = (0, 0);
        while let Some(d) = stack.pop() {
            for e in std::fs::read_dir(&d).unwrap() {
                let p = e.unwrap().path();
                match p.file_name().and_then(|n| n.to_str()) {
                    _ if p.is_dir() => stack.push(p),
                    Some("deposit.csv") => {
                        let (w, _) = read_deposit(&p).unwrap();
                        assert!(w > 0.0, "{}", p.display());
                        deposits += 1;
                    }
                    Some("deposit_wall_contacts.csv") => {
                        assert!(!read_wall_contacts(&p).unwrap().is_empty());
                        walls += 1;
                    }
                    _ => {}
                }
            }
        }
        assert!(deposits > 100 && walls > 0, "{deposits} {walls}");
    }
}

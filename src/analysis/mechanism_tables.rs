//! The tables of `janssen ensemble mechanism`, from the 3D runs' snapshots, written into one
//! folder: wall friction and mobilisation by depth (`fw_profile.csv`), rotation against
//! translation at the wall (`rotation.csv`, `rotation_by_diameter.csv`, `rotation_bins.csv`),
//! measured wall contacts per diameter (`nc.csv`), and optionally the fitted piecewise ⟨F_w⟩
//! zone by zone (`fw_band.csv`) and the friction sweep's profiles (`fw_profile_mu.csv`).

use super::{band, ensemble3d, mechanism};
use crate::error::{Error, Result};
use crate::io::write_atomic;
use std::path::PathBuf;

/// What to tabulate.
#[derive(Debug, Clone)]
pub struct MechanismSpec {
    /// Ensemble folder with D{D}/seed{S}/ runs.
    pub dir: PathBuf,
    /// Fill heights of the snapshots \[σ\].
    pub heights: Vec<f64>,
    /// Wall friction coefficient (mobilisation = |f_t|/(μ |f_n|)).
    pub mu: f64,
    /// Output folder (created).
    pub out: PathBuf,
    /// A replicate fit's JSON report: compare its piecewise ⟨F_w⟩ with the measured wall
    /// friction zone by zone.
    pub fits: Option<PathBuf>,
    /// A friction sweep folder with mu{μ}/seed{S}/ runs at one diameter.
    pub friction: Option<PathBuf>,
    /// Column diameter of the friction sweep \[σ\].
    pub friction_diameter: f64,
}

/// The tables written (as text), for the caller to report.
#[derive(Debug, Clone)]
pub struct MechanismTables {
    /// `fw_profile.csv`.
    pub fw_profile: String,
    /// `rotation.csv`.
    pub rotation: String,
    /// `fw_band.csv`, when fits were given.
    pub fw_band: Option<String>,
    /// `fw_profile_mu.csv` was written (a friction sweep was given).
    pub fw_profile_mu: bool,
}

impl MechanismTables {
    /// Data rows of `fw_profile.csv` (no comments, no header).
    pub fn fw_profile_rows(&self) -> usize {
        self.fw_profile
            .lines()
            .filter(|l| !l.starts_with('#'))
            .count()
            .saturating_sub(1)
    }
}

/// Computes and writes every table of `spec` into `spec.out`.
pub fn write_mechanism_tables(spec: &MechanismSpec) -> Result<MechanismTables> {
    let (dir, heights, out) = (&spec.dir, &spec.heights[..], &spec.out);
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let fw = mechanism::fw_profile(dir, heights, spec.mu)?;
    write_atomic(out.join("fw_profile.csv"), fw.as_bytes())?;
    let rot = mechanism::rotation_table(dir, heights)?;
    write_atomic(out.join("rotation.csv"), rot.as_bytes())?;
    let adds = mechanism::seed_additions(dir, heights)?;
    write_atomic(
        out.join("rotation_by_diameter.csv"),
        mechanism::rotation_by_diameter_rows(&adds)?.as_bytes(),
    )?;
    write_atomic(
        out.join("rotation_bins.csv"),
        mechanism::rotation_bins_rows(&adds)?.as_bytes(),
    )?;
    let hmax = heights.iter().cloned().fold(0.0, f64::max);
    let nc = mechanism::nc_points(dir, hmax)?;
    write_atomic(out.join("nc.csv"), nc.as_bytes())?;
    let mut fw_band = None;
    if let Some(f) = &spec.fits {
        let params = ensemble3d::fitted_params(f)?;
        let t = band::fw_zones(dir, heights, &params, spec.mu)?;
        write_atomic(out.join("fw_band.csv"), t.as_bytes())?;
        fw_band = Some(t);
    }
    if let Some(f) = &spec.friction {
        let t = mechanism::fw_profile_mu(f, spec.friction_diameter, heights)?;
        write_atomic(out.join("fw_profile_mu.csv"), t.as_bytes())?;
    }
    Ok(MechanismTables {
        fw_profile: fw,
        rotation: rot,
        fw_band,
        fw_profile_mu: spec.friction.is_some(),
    })
}

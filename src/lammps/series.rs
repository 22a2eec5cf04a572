//! The series the LAMMPS figures draw, read from run logs and their wall-force dumps:
//! m_a/m against fill height per run ([`RatioSeries`]) and ⟨F_w⟩ against depth per dump
//! ([`ProfileSeries`]); `janssen::plot::lammps` draws them.

use super::ingest;
use crate::error::Result;
use std::path::{Path, PathBuf};

/// One run's apparent-mass curve: (label, points (h σ, m_a/m, settled)).
#[derive(Debug, Clone)]
pub struct RatioSeries {
    /// Legend label, e.g. `D = 4σ, seed 1`.
    pub label: String,
    /// (height σ, m_a/m, whether the record met the equilibrium threshold).
    pub points: Vec<(f64, f64, bool)>,
}

/// One wall-force profile: (label, points (depth σ, ⟨F_w⟩ Mg, standard error Mg)).
#[derive(Debug, Clone)]
pub struct ProfileSeries {
    /// Legend label, e.g. `D = 6σ, h = 20σ`.
    pub label: String,
    /// (depth mid-bin σ, mean vertical wall friction per wall grain Mg (+ = up), s.e.m. Mg).
    pub points: Vec<(f64, f64, f64)>,
}

/// Reads every log (and, with `with_profiles`, the wall-force dumps it names, next to it) into
/// the figures' series.
pub fn read_series(
    logs: &[PathBuf],
    with_profiles: bool,
) -> Result<(Vec<RatioSeries>, Vec<ProfileSeries>)> {
    let mut ratios = Vec::new();
    let mut profiles = Vec::new();
    for path in logs {
        let log = ingest::parse_log_file(path)?;
        let d = &log.deck;
        ratios.push(RatioSeries {
            label: format!("D = {}σ, μ = {}, seed {}", d.diameter, d.mu, d.seed),
            points: log
                .records
                .iter()
                .map(|r| (r.top, r.base_fz / r.added_mass(), r.settled))
                .collect(),
        });
        if with_profiles && !log.dumps.is_empty() {
            let dir = path.parent().unwrap_or(Path::new("."));
            let dir = if dir.as_os_str().is_empty() {
                Path::new(".")
            } else {
                dir
            };
            for dump in ingest::read_dumps(&log, dir)? {
                profiles.push(ProfileSeries {
                    label: format!("D = {}σ, h = {:.1}σ", d.diameter, dump.top),
                    points: ingest::profile(&dump, d.mu)
                        .iter()
                        .map(|b| (0.5 * (b.depth_lo + b.depth_hi), b.mean_fw, b.sem_fw))
                        .collect(),
                });
            }
        }
    }
    Ok((ratios, profiles))
}

//! Per-run numbers of a deposition (what a sweep summarises) and averages across seeds.

use super::profiles::{self, Insertion};
use crate::error::Result;
use crate::io::typed;
use std::path::Path;

/// The file name of a run's metrics.
pub const FILE: &str = "metrics.json";

/// Heights below this are left out of the maximum of m_a/m \[σ\]: in the first layers the base
/// force of a few disks is dominated by single-disk transients (insertions capped at
/// max_steps), not by the pile's wall friction.
pub const MIN_HEIGHT_FOR_MAX: f64 = 5.0;

/// Numbers of one deposition run: `metrics.json`, written and read through this struct (a NaN
/// is written as `null` and read back as NaN).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunMetrics {
    /// Slot width \[σ\].
    #[serde(deserialize_with = "typed::null_as_nan")]
    pub width: f64,
    /// Insertions.
    pub n_insert: usize,
    /// Final pile height \[σ\].
    #[serde(deserialize_with = "typed::null_as_nan")]
    pub final_height: f64,
    /// m_a/m at the end.
    #[serde(deserialize_with = "typed::null_as_nan")]
    pub final_ratio: f64,
    /// Max of the 1σ-binned m_a/m over heights ≥ [`MIN_HEIGHT_FOR_MAX`].
    #[serde(deserialize_with = "typed::null_as_nan")]
    pub max_ratio: f64,
    /// Height of that maximum \[σ\].
    #[serde(deserialize_with = "typed::null_as_nan")]
    pub h_at_max: f64,
    /// Wall contacts per unit height at the end [1/σ].
    #[serde(deserialize_with = "typed::null_as_nan")]
    pub n_c: f64,
    /// Mean steps per insertion.
    #[serde(deserialize_with = "typed::null_as_nan")]
    pub steps_per_insertion: f64,
    /// Fraction of insertions stopped at max_steps.
    #[serde(deserialize_with = "typed::null_as_nan")]
    pub capped_fraction: f64,
    /// Wall time of the run \[s\] (from summary.json).
    #[serde(deserialize_with = "typed::null_as_nan")]
    pub wall_seconds: f64,
    /// 1σ-binned m_a/m curve (bin centre, ratio).
    pub curve: Vec<(f64, f64)>,
}

impl RunMetrics {
    /// Names of the scalar metrics, in [`RunMetrics::scalars`] order.
    pub fn scalar_names() -> Vec<&'static str> {
        vec![
            "final_height",
            "final_ratio",
            "max_ratio",
            "h_at_max",
            "n_c",
            "steps_per_insertion",
            "capped_fraction",
            "wall_seconds",
        ]
    }

    /// The scalar metrics.
    pub fn scalars(&self) -> Vec<f64> {
        vec![
            self.final_height,
            self.final_ratio,
            self.max_ratio,
            self.h_at_max,
            self.n_c,
            self.steps_per_insertion,
            self.capped_fraction,
            self.wall_seconds,
        ]
    }

    /// JSON text (`metrics.json`; keys in field order, as it has always been written).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Reads the `metrics.json` of run folder `dir`; a missing key is an input error naming the
    /// file and the key.
    pub fn read(dir: &Path) -> Result<RunMetrics> {
        typed::read_json(
            &dir.join(FILE),
            "metrics.json is written when a run finishes (RunMetrics); a file without one of \
             its keys was not written by janssen",
        )
    }
}

/// Computes the metrics of a finished deposition run folder.
pub fn run_metrics(dir: &Path) -> Result<RunMetrics> {
    let (width, ins) = profiles::read_deposit(&dir.join("deposit.csv"))?;
    // Shipped sweep runs may keep only deposit.csv + metrics.json (the wall-contact file is
    // large): n_c then comes from the metrics written when the run finished.
    let wall_path = dir.join("deposit_wall_contacts.csv");
    // no metrics.json yet: n_c unknown (NaN); one without the key is an error
    let stored_nc = || -> Result<f64> {
        if dir.join(FILE).exists() {
            Ok(RunMetrics::read(dir)?.n_c)
        } else {
            Ok(f64::NAN)
        }
    };
    let max_steps = ins.iter().map(|r| r.steps).max().unwrap_or(0);
    let last: Option<&Insertion> = ins.last();
    let final_height = last.map(|r| r.height).unwrap_or(f64::NAN);
    let curve = profiles::ratio_curve(&ins);
    let (h_at_max, max_ratio) = curve.iter().filter(|c| c.0 >= MIN_HEIGHT_FOR_MAX).fold(
        (f64::NAN, f64::NEG_INFINITY),
        |b, c| {
            if c.1 > b.1 {
                *c
            } else {
                b
            }
        },
    );
    // an unfinished run has no summary.json, and no wall time (NaN); a summary without the
    // key is an error
    let wall_seconds = if dir.join("summary.json").exists() {
        crate::dem::run_files::RunSummary::read(dir)?
            .timings_seconds
            .total
    } else {
        f64::NAN
    };
    let n = ins.len().max(1) as f64;
    Ok(RunMetrics {
        width,
        n_insert: ins.len(),
        final_height,
        final_ratio: last
            .map(|r| r.apparent_mass / r.added_mass)
            .unwrap_or(f64::NAN),
        max_ratio,
        h_at_max,
        n_c: if wall_path.exists() {
            profiles::n_c(
                &profiles::last_state(&profiles::read_wall_contacts(&wall_path)?),
                final_height,
            )
        } else {
            match cylinder_nc(dir, final_height)? {
                Some(n) => n,
                None => stored_nc()?,
            }
        },
        steps_per_insertion: ins.iter().map(|r| r.steps as f64).sum::<f64>() / n,
        // A run whose every insertion converged early has max < cap; count those at the cap.
        capped_fraction: ins
            .iter()
            .filter(|r| r.steps >= max_steps && max_steps >= 100_000)
            .count() as f64
            / n,
        wall_seconds,
        curve,
    })
}

/// The columns of a run's `final.csv` that [`cylinder_nc`] reads (the file has more; they are
/// read by name).
#[derive(Debug, serde::Deserialize)]
struct GrainXyd {
    x: f64,
    y: f64,
    diameter: f64,
}

/// n_c of a cylinder run (3D): grains overlapping the side wall in `final.csv`
/// (distance from the axis + radius > D/2) per unit of the final height; None when the run is
/// not a cylinder, or has no `scene.toml` or `final.csv` (shipped runs may keep neither). A
/// scene that does not parse, or a `final.csv` without the x, y or diameter column, is an
/// input error naming the file.
pub fn cylinder_nc(dir: &Path, height: f64) -> Result<Option<f64>> {
    let scene_path = dir.join("scene.toml");
    let final_path = dir.join("final.csv");
    if !scene_path.exists() || height.is_nan() || height <= 0.0 {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&scene_path)
        .map_err(|e| crate::error::Error::io(&scene_path, e))?;
    let scene = crate::dem::scene::Scene::parse_resolved(&text, &scene_path.display().to_string())?;
    if scene.container.kind != crate::dem::scene::ContainerKind::Cylinder || !final_path.exists() {
        return Ok(None);
    }
    let radius = 0.5 * scene.container.diameter;
    let grains: Vec<GrainXyd> = typed::read_csv(
        &final_path,
        "final.csv is the run's last state (id,x,y,z,...,diameter,mass)",
    )?;
    let touching = grains
        .iter()
        .filter(|g| g.x.hypot(g.y) + 0.5 * g.diameter > radius)
        .count();
    Ok(Some(touching as f64 / height))
}

/// Mean and the s.d. column of the seed tables ([`crate::stats::sd_or_zero_for_one`]: 0 for one
/// value).
pub fn mean_std(x: &[f64]) -> (f64, f64) {
    (crate::stats::mean(x), crate::stats::sd_or_zero_for_one(x))
}

/// Seed average of the runs' binned curves: (height, mean, std, runs with that bin).
pub fn average_curves(ms: &[RunMetrics]) -> Vec<(f64, f64, f64, usize)> {
    let mut hs: Vec<f64> = ms
        .iter()
        .flat_map(|m| m.curve.iter().map(|c| c.0))
        .collect();
    hs.sort_by(|a, b| a.total_cmp(b));
    hs.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    hs.iter()
        .map(|&h| {
            let v: Vec<f64> = ms
                .iter()
                .filter_map(|m| m.curve.iter().find(|c| (c.0 - h).abs() < 1e-9).map(|c| c.1))
                .collect();
            let (a, s) = mean_std(&v);
            (h, a, s, v.len())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cylinder_nc_reads_the_scene_and_names_a_missing_column() {
        let dir = tempfile::tempdir().unwrap();
        let shipped =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("data/dem3d/protocol-D8/chunk12/seed1");
        std::fs::copy(shipped.join("scene.toml"), dir.path().join("scene.toml")).unwrap();
        // D = 8: the first grain touches the wall (3.6 + 0.5 > 4), the second does not
        let header = "id,x,y,z,vx,vy,vz,omega_x,omega_y,omega_z,diameter,mass";
        let rows = "0,3.6,0,0.5,0,0,0,0,0,0,1,0.5\n1,0,0,0.5,0,0,0,0,0,0,1,0.5\n";
        std::fs::write(dir.path().join("final.csv"), format!("{header}\n{rows}")).unwrap();
        assert_eq!(cylinder_nc(dir.path(), 2.0).unwrap(), Some(0.5));
        let no_d = header.replace(",diameter", ",d");
        std::fs::write(dir.path().join("final.csv"), format!("{no_d}\n{rows}")).unwrap();
        let e = cylinder_nc(dir.path(), 2.0).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("final.csv") && msg.contains("no column 'diameter'"),
            "{msg}"
        );
        assert_eq!(e.exit_code(), 2);
        // no scene.toml: not known to be a cylinder
        std::fs::remove_file(dir.path().join("scene.toml")).unwrap();
        assert_eq!(cylinder_nc(dir.path(), 2.0).unwrap(), None);
    }

    #[test]
    fn metrics_json_reads_back_through_its_struct_and_a_missing_key_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let m = RunMetrics {
            width: 8.0,
            n_insert: 3,
            final_height: 2.5,
            final_ratio: 0.9,
            max_ratio: 1.0,
            h_at_max: 2.0,
            n_c: f64::NAN,
            steps_per_insertion: 10.0,
            capped_fraction: 0.0,
            wall_seconds: 1.5,
            curve: vec![(0.5, 1.0)],
        };
        std::fs::write(dir.path().join(FILE), m.to_json()).unwrap();
        let back = RunMetrics::read(dir.path()).unwrap();
        assert!(
            back.n_c.is_nan(),
            "a NaN is written as null and read back as NaN"
        );
        assert_eq!(back.to_json(), m.to_json());
        let without = m.to_json().replace("  \"n_c\": null,\n", "");
        std::fs::write(dir.path().join(FILE), without).unwrap();
        let e = RunMetrics::read(dir.path()).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("metrics.json") && msg.contains("missing field `n_c`"),
            "{msg}"
        );
        assert_eq!(e.exit_code(), 2);
    }
}

//! `summary.json` of a run folder: what the run did, its wall forces and its cost.
//!
//! Keys added as the engine grew are `Option`s, absent in the runs made before them (the
//! shipped data hold four generations); every key a reader relies on is required.

use crate::dem::engine::Term;
use crate::dem::protocols::RelaxReport;
use crate::dem::scene::{Equilibrium, ProtocolKind};
use crate::error::Result;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Wall time by stage \[s\] (timings: they change from run to run).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StageSeconds {
    /// Neighbour-list builds.
    pub neighbours: f64,
    /// Contact and wall forces.
    pub forces: f64,
    /// Time integration.
    pub integrate: f64,
    /// Synchronisation of the threads (absent in the oldest runs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sync: Option<f64>,
    /// Observers (energies, equilibrium checks, records).
    pub observe: f64,
    /// The whole run.
    pub total: f64,
}

/// `summary.json`. Forces are in Mg (per unit depth in 2D), vectors (x, y\[, z\]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Scene name.
    pub name: String,
    /// 2 or 3.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dimension: Option<usize>,
    /// The protocol's kind.
    pub protocol: ProtocolKind,
    /// Whether the run finished (absent in the oldest runs: not known to be complete).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub complete: Option<bool>,
    /// `janssen VERSION` that made the run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine: Option<String>,
    /// Threads the engine used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threads: Option<usize>,
    /// Threads asked for (`--threads`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threads_requested: Option<usize>,
    /// Whether the run was resumed from a checkpoint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resumed: Option<bool>,
    /// Grains at the end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grains: Option<usize>,
    /// Grains at the end (2D runs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub disks: Option<usize>,
    /// Grains at the end (3D runs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spheres: Option<usize>,
    /// Steps over the whole run.
    pub steps: u64,
    /// Kinetic energy at the end \[Mgσ\].
    pub kinetic_energy: f64,
    /// Force of the grains on the floor.
    pub base_force: Vec<f64>,
    /// Force on the left wall (2D).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub left_wall_force: Option<Vec<f64>>,
    /// Force on the right wall (2D).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub right_wall_force: Option<Vec<f64>>,
    /// Force on the cylinder wall (3D).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cylinder_wall_force: Option<Vec<f64>>,
    /// Vertical friction of the side walls on the grains \[Mg\] (+ = up).
    pub wall_friction_vertical: f64,
    /// Weight of the grains \[Mg\].
    pub weight: f64,
    /// Largest |net force| on a grain at the end \[Mg\].
    pub max_net_force: f64,
    /// Grains inserted (deposition).
    pub insertions: usize,
    /// Steps per inserted grain (0 without insertions).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps_per_grain: Option<f64>,
    /// Share of the relaxations that met the thresholds (1 without relaxations).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settled_fraction: Option<f64>,
    /// Relaxations run.
    pub relaxations: usize,
    /// Whether every relaxation met the thresholds.
    pub relax_converged: bool,
    /// Relaxations stopped at `protocol.max_steps`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub capped: Option<usize>,
    /// Snapshot files a resumed run had written before its checkpoint but did not find on
    /// disk (lost when the unfinished folder was copied or committed without them); absent
    /// when none is missing.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub missing_snapshots: Vec<String>,
    /// The equilibrium rule.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub equilibrium: Option<Equilibrium>,
    /// Grains inserted together before each relaxation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chunk: Option<usize>,
    /// The last relaxation (None without one).
    pub last_relax: Option<RelaxReport>,
    /// The terms the engine assembled.
    pub terms: Vec<Term>,
    /// Neighbour-list builds.
    pub neighbour_builds: u64,
    /// CPU time \[s\] (a timing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cpu_seconds: Option<f64>,
    /// Wall time \[s\], resumed parts included (a timing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_seconds: Option<f64>,
    /// Wall time of the process that finished the run \[s\] (a timing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_seconds_this_process: Option<f64>,
    /// Wall time by stage (timings).
    pub timings_seconds: StageSeconds,
    /// Throughput (a timing).
    pub particle_steps_per_second: f64,
}

/// What to do about a damaged `summary.json`.
pub const HINT: &str =
    "the run's summary.json is missing a key or damaged: rerun the run (or restore the file from git)";

impl RunSummary {
    /// Reads `dir/summary.json`.
    pub fn read(dir: &Path) -> Result<RunSummary> {
        crate::io::typed::read_json(&dir.join("summary.json"), HINT)
    }

    /// The file's text (keys sorted, as always).
    pub fn text(&self) -> Result<String> {
        Ok(crate::io::typed::json_text(self)? + "\n")
    }

    /// Whether the run finished.
    pub fn is_complete(&self) -> bool {
        self.complete == Some(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Same keys, same values, numbers to 1e-15 relative.
    fn close(a: &serde_json::Value, b: &serde_json::Value) -> bool {
        use serde_json::Value as V;
        match (a, b) {
            (V::Number(x), V::Number(y)) => {
                let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
                (x - y).abs() <= 1e-15 * x.abs().max(y.abs())
            }
            (V::Array(x), V::Array(y)) => {
                x.len() == y.len() && x.iter().zip(y).all(|(x, y)| close(x, y))
            }
            (V::Object(x), V::Object(y)) => {
                x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| close(v, w)))
            }
            _ => a == b,
        }
    }

    #[test]
    fn every_shipped_run_summary_reads_and_writes_back() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
        let mut checked = 0;
        let mut stack = vec![root];
        while let Some(d) = stack.pop() {
            for e in std::fs::read_dir(&d).unwrap() {
                let p = e.unwrap().path();
                if p.is_dir() {
                    stack.push(p);
                } else if p.file_name().is_some_and(|n| n == "summary.json") {
                    let text = std::fs::read_to_string(&p).unwrap();
                    if !text.contains("\"timings_seconds\"") {
                        continue; // a study's summary, not a run's
                    }
                    let s = RunSummary::read(p.parent().unwrap()).unwrap();
                    // every key and value survives (compared as parsed JSON: serde_json's default
                    // float parser may read the last digit one ulp off, the same on both sides)
                    let back: serde_json::Value = serde_json::from_str(&s.text().unwrap()).unwrap();
                    let file: serde_json::Value = serde_json::from_str(&text).unwrap();
                    assert!(close(&back, &file), "{}", p.display());
                    checked += 1;
                }
            }
        }
        assert!(checked > 0);
    }

    #[test]
    fn a_missing_key_names_the_file_and_the_key() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("summary.json"), "{\"name\": \"x\"}").unwrap();
        let e = RunSummary::read(dir.path()).unwrap_err();
        assert!(e.to_string().contains("summary.json"), "{e}");
        assert!(e.to_string().contains("missing field `protocol`"), "{e}");
        assert_eq!(e.exit_code(), 2);
    }
}

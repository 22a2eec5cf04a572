//! `run.json` of a sweep's run folder: what made the run (command, engine, seed, the swept
//! values) and its cost. (The LAMMPS ensembles' `run.json`, written by their shell scripts,
//! is another file: nothing here reads it.)

use crate::error::Result;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// `run.json` of a sweep run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// The sweep command, with the run's folder.
    pub command: String,
    /// `janssen VERSION`.
    pub engine: String,
    /// 2 or 3.
    pub dimension: usize,
    /// Threads the engine used.
    pub threads: usize,
    /// Threads asked for (absent in runs made before it was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threads_requested: Option<usize>,
    /// CPU time \[s\] (a timing).
    pub cpu_seconds: f64,
    /// Wall time \[s\] (a timing).
    pub wall_seconds: f64,
    /// Steps per inserted grain.
    pub steps_per_grain: f64,
    /// Share of the relaxations that met the thresholds.
    pub settled_fraction: f64,
    /// Grains at the end.
    pub grains: usize,
    /// Steps over the run.
    pub steps: u64,
    /// The swept parameters' values (`section.key` → value).
    pub values: BTreeMap<String, f64>,
    /// The scene seed.
    pub seed: u64,
    /// Always true: a simulated run.
    pub simulated: bool,
}

/// What to do about a damaged `run.json`.
pub const HINT: &str =
    "a sweep run's run.json is missing a key or damaged: rerun the sweep for that run (or restore the file from git)";

impl RunRecord {
    /// Reads `dir/run.json`.
    pub fn read(dir: &Path) -> Result<RunRecord> {
        crate::io::typed::read_json(&dir.join("run.json"), HINT)
    }

    /// The file's text (keys sorted, as always).
    pub fn text(&self) -> Result<String> {
        Ok(crate::io::typed::json_text(self)? + "\n")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_sweep_runs_read() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/dem3d/threshold/ke1e-8/seed1");
        let r = RunRecord::read(&dir).unwrap();
        assert_eq!(r.dimension, 3);
        assert!(r.simulated && r.steps_per_grain > 0.0);
    }
}

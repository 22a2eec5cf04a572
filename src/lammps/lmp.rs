//! Running `lmp` and reading its custom dumps back: the last frame's named columns by atom
//! id (2D run decks dump `id x y vx vy omegaz`, 3D ones `id x y z vx vy vz omegax omegay
//! omegaz`, all `%.17g`).

use crate::error::{Error, Result};
use std::path::Path;

/// One frame of a LAMMPS custom dump: the requested columns of every atom, by id − 1.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Frame {
    /// Timestep.
    pub step: u64,
    /// Rows by id − 1, columns in the requested order (NaN where the dump lacks one).
    pub rows: Vec<Vec<f64>>,
}

/// Reads the last frame of a custom dump, taking the named columns (any order in the file).
pub fn read_last_frame_columns(path: &Path, columns: &[&str]) -> Result<Frame> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut frame = Frame::default();
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        if line.starts_with("ITEM: TIMESTEP") {
            frame = Frame::default();
            frame.step = lines.next().unwrap_or("0").trim().parse().unwrap_or(0);
        } else if line.starts_with("ITEM: NUMBER OF ATOMS") {
            let n: usize = lines.next().unwrap_or("0").trim().parse().unwrap_or(0);
            frame.rows = vec![vec![f64::NAN; columns.len()]; n];
        } else if let Some(cols) = line.strip_prefix("ITEM: ATOMS") {
            let names: Vec<&str> = cols.split_whitespace().collect();
            let idx = |k: &str| names.iter().position(|c| *c == k);
            let id = idx("id").ok_or_else(|| {
                Error::runtime(format!("{}: dump has no id column", path.display()))
            })?;
            let want: Vec<Option<usize>> = columns.iter().map(|c| idx(c)).collect();
            for _ in 0..frame.rows.len() {
                let l = lines.next().unwrap_or("");
                let v: Vec<&str> = l.split_whitespace().collect();
                let k: usize = v.get(id).and_then(|s| s.parse().ok()).unwrap_or(0);
                if k == 0 || k > frame.rows.len() {
                    return Err(Error::runtime(format!(
                        "{}: bad atom line '{l}'",
                        path.display()
                    )));
                }
                for (c, w) in want.iter().enumerate() {
                    if let Some(w) = w {
                        frame.rows[k - 1][c] =
                            v.get(*w).and_then(|s| s.parse().ok()).unwrap_or(f64::NAN);
                    }
                }
            }
        }
    }
    Ok(frame)
}

/// Columns of a 3D run deck's dump, in [`read_last_frame_3d`] order.
pub const COLUMNS_3D: [&str; 9] = [
    "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz",
];

/// Reads the last frame of a 3D run deck's dump: rows [x, y, z, vx, vy, vz, ωx, ωy, ωz].
pub fn read_last_frame_3d(path: &Path) -> Result<Frame> {
    read_last_frame_columns(path, &COLUMNS_3D)
}

/// Whether `lmp` is on PATH.
pub fn lmp_available() -> bool {
    std::process::Command::new("lmp")
        .arg("-h")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .map(|s| s.success())
        .unwrap_or(false)
}

/// Runs `lmp -in DECK` in `dir` (single core, no screen output, log `log.lammps`); errors carry
/// the log tail.
pub fn run_lmp_deck(dir: &Path, deck: &str) -> Result<()> {
    let out = std::process::Command::new("lmp")
        .args(["-in", deck, "-log", "log.lammps", "-screen", "none"])
        .current_dir(dir)
        .env("OMP_NUM_THREADS", "1")
        .output()
        .map_err(|e| Error::runtime(format!("cannot run lmp: {e}")))?;
    if !out.status.success() {
        let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default();
        let tail: Vec<&str> = log.lines().rev().take(15).collect();
        return Err(Error::runtime(format!(
            "lmp failed ({}):\n{}",
            out.status,
            tail.into_iter().rev().collect::<Vec<_>>().join("\n")
        )));
    }
    Ok(())
}

/// Runs `lmp -in in.deck` in `dir` (see [`run_lmp_deck`]).
pub fn run_lmp(dir: &Path) -> Result<()> {
    run_lmp_deck(dir, "in.deck")
}

//! 2D LAMMPS decks written from a DEM scene's current state, with the same law, walls, gravity,
//! time step and fix order as [`crate::dem::Engine`]:
//! `pair_style gran/hooke/history` (dampflag 1), `fix nve/sphere disc`, `fix gravity`,
//! `fix wall/gran hooke/history ... xplane 0 W`, `... yplane 0 NULL`, `fix enforce2d`.
//! Masses are set per atom (`set atom ID mass`) with round-trip decimal output, so both codes
//! start from bit-identical states. The deck is [`super::rundeck`]'s, shared with 3D.

use super::lmp::read_last_frame_columns;
pub use super::lmp::{lmp_available, run_lmp};
use super::rundeck::write_engine_deck;
pub use super::rundeck::DeckOptions;
use crate::dem::dim::Two;
use crate::dem::Engine;
use crate::error::Result;
use std::path::Path;

/// Writes the deck of a scene's initial state (explicit, CSV and generated disks), running
/// `protocol.steps` steps with the scene's skin; returns the deck path.
pub fn write_scene_deck(scene: &crate::dem::Scene, dir: &Path) -> Result<std::path::PathBuf> {
    super::rundeck::write_scene_deck::<Two>(scene, dir, false)
}

/// Writes `in.deck` and the data file into `dir`; returns the deck path.
pub fn write_deck(engine: &Engine, dir: &Path, opts: &DeckOptions) -> Result<std::path::PathBuf> {
    write_engine_deck(engine, dir, opts)
}

/// One frame of a custom dump with columns id x y vx vy omegaz.
#[derive(Debug, Clone, Default)]
pub struct DumpFrame {
    /// Timestep.
    pub step: u64,
    /// Rows (x, y, vx, vy, omegaz), by id − 1.
    pub atoms: Vec<[f64; 5]>,
}

/// Reads the last frame of a LAMMPS custom dump (`id x y vx vy omegaz`, any column order).
pub fn read_last_frame(path: &Path) -> Result<DumpFrame> {
    let f = read_last_frame_columns(path, &["x", "y", "vx", "vy", "omegaz"])?;
    Ok(DumpFrame {
        step: f.step,
        atoms: f
            .rows
            .into_iter()
            .map(|r| [r[0], r[1], r[2], r[3], r[4]])
            .collect(),
    })
}

//! 2D LAMMPS decks written from a DEM scene's current state, with the same law, walls, gravity,
//! time step and fix order as [`crate::dem::Engine`]:
//! `pair_style gran/hooke/history` (dampflag 1), `fix nve/sphere disc`, `fix gravity`,
//! `fix wall/gran hooke/history ... xplane 0 W`, `... yplane 0 NULL`, `fix enforce2d`.
//! Masses are set per atom (`set atom ID mass`) with round-trip decimal output, so both codes
//! start from bit-identical states. The deck text is [`super::rundeck`]'s, shared with 3D.

pub use super::rundeck::{lmp_available, run_lmp, DeckOptions};
use super::rundeck::{read_last_frame_columns, write_run_deck, Geometry, Grains, Law, RunState};
use crate::dem::Engine;
use crate::error::Result;
use std::path::Path;

/// Writes the deck of a scene's initial state (explicit, CSV and generated disks), running
/// `protocol.steps` steps with the scene's skin; returns the deck path.
pub fn write_scene_deck(scene: &crate::dem::Scene, dir: &Path) -> Result<std::path::PathBuf> {
    let eng = Engine::from_scene(scene)?;
    let opts = DeckOptions {
        steps: scene.protocol.steps,
        dump_every: scene.protocol.steps.max(1),
        skin: scene.integrator.skin,
        ..Default::default()
    };
    write_deck(&eng, dir, &opts)
}

/// The plain run state of a 2D engine (disks in a slot), as the shared deck writer takes it.
pub fn run_state(engine: &Engine) -> RunState {
    let n = engine.n();
    let mut grains = Grains::default();
    for i in 0..n {
        let om = if engine.flags.rotation {
            engine.omega[i]
        } else {
            0.0
        };
        grains.push(
            [engine.x[i], engine.y[i], 0.0],
            [engine.vx[i], engine.vy[i], 0.0],
            [0.0, 0.0, om],
            engine.radius[i],
            engine.mass[i],
        );
    }
    let fl = engine.flags;
    let (np, tp, tw) = (engine.normal, engine.tangential, engine.tangential_wall);
    RunState {
        grains,
        law: Law {
            kn: np.kn,
            kt: tp.kt,
            gamma_n: np.gamma_n,
            gamma_t: tp.gamma_t,
            mu: if fl.friction { tp.mu } else { 0.0 },
            kt_wall: tw.kt,
            gamma_t_wall: tw.gamma_t,
            mu_wall: if fl.wall_friction { tw.mu } else { 0.0 },
        },
        geometry: Geometry::Slot {
            width: engine.walls.width,
            side_walls: engine.walls.side,
            bottom: engine.walls.bottom,
        },
        gravity: fl.gravity.then_some(engine.g),
        rotation: fl.rotation,
        dt: engine.dt,
    }
}

/// Writes `in.deck` and the data file into `dir`; returns the deck path.
pub fn write_deck(engine: &Engine, dir: &Path, opts: &DeckOptions) -> Result<std::path::PathBuf> {
    write_run_deck(
        &run_state(engine),
        dir,
        opts,
        "2D DEM scene written by janssen: same law, fixes and order as the Rust engine",
    )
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

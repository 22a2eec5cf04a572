//! LAMMPS bridge: input decks out, logs and dumps in.
//!
//! - [`batch`]: an ensemble of depositions as a Slurm job array and a sequential script, and
//!   its finished tasks read back into the ensembles' layout;
//! - [`rundeck`]: a scene's state run for N steps (2D slot or 3D cylinder), the dump reader
//!   and the `lmp` runner;
//! - [`deposit_deck`]: sequential deposition of a DEM `deposit` scene (2D or 3D) with the
//!   engine's own insertions;
//! - [`deck3d`]: the stand-alone 3D cylinder deposition deck (`--diameter`, LAMMPS's RNG);
//! - [`lmp`]: running `lmp`, reading dumps; [`deck2d`]: the 2D names of the run deck;
//!   [`ingest`]: logs and dumps back into readings; [`series`]: the series the LAMMPS figures
//!   draw, read from logs and dumps.

pub mod batch;
pub mod deck2d;
pub mod deck3d;
pub mod deposit_deck;
pub mod ingest;
pub mod lmp;
pub mod rundeck;
pub mod series;

/// Writes a LAMMPS deck that runs a scene's `protocol.steps` steps from its initial state, in
/// the scene's dimension (2D slot or 3D cylinder); returns the deck path.
pub fn scene_deck(
    scene: &crate::dem::Scene,
    dir: &std::path::Path,
) -> crate::error::Result<std::path::PathBuf> {
    scene_deck_with(scene, dir, false)
}

/// [`scene_deck`], with LAMMPS's best domain decomposition of a narrow column for `mpirun`
/// when `column_decomposition` (3D: `processors 1 1 *`, `balance 1.0 shift z 20 1.0`).
pub fn scene_deck_with(
    scene: &crate::dem::Scene,
    dir: &std::path::Path,
    column_decomposition: bool,
) -> crate::error::Result<std::path::PathBuf> {
    use crate::dem::dim::{Three, Two};
    match scene.dimension {
        crate::dem::Dimension::Two => rundeck::write_scene_deck::<Two>(scene, dir, false),
        crate::dem::Dimension::Three => {
            rundeck::write_scene_deck::<Three>(scene, dir, column_decomposition)
        }
    }
}

/// What [`deck_for_scene`] wrote.
#[derive(Debug, Clone)]
pub struct SceneDeck {
    /// The deck (`in.deck` or `in.deposit`).
    pub path: std::path::PathBuf,
    /// One line for the user: what the deck does and how to run it.
    pub summary: String,
}

/// The LAMMPS deck of a DEM scene, into folder `dir`: a `deposit` scene gets the sequential
/// deposition deck ([`deposit_deck`]), any other scene the run deck of its initial state
/// ([`scene_deck`]); `command` is recorded in deposition decks' headers.
pub fn deck_for_scene(
    scene: &crate::dem::Scene,
    dir: &std::path::Path,
    command: &str,
    column_decomposition: bool,
) -> crate::error::Result<SceneDeck> {
    let three = scene.dimension == crate::dem::Dimension::Three;
    let grains = if three { "spheres" } else { "disks" };
    let mpi = if three && column_decomposition {
        " (or mpirun -np N lmp -in ...)"
    } else {
        ""
    };
    if scene.protocol.kind() == crate::dem::scene::ProtocolKind::Deposit {
        let (path, n) = deposit_deck::write(scene, dir, command, column_decomposition)?;
        let target = crate::dem::protocols::deposit::DepositParams::from_scene(scene).target_height;
        let stop = if target > 0.0 {
            format!(", until the first record with pile top >= {target}")
        } else {
            String::new()
        };
        Ok(SceneDeck {
            path,
            summary: format!(
                "{}D deposition of up to {n} {grains}{stop}, scene '{}'; run: cd {} && lmp -in in.deposit{mpi}; read back with janssen lammps ingest log.lammps",
                scene.dimension.n(),
                scene.name,
                dir.display()
            ),
        })
    } else {
        let path = scene_deck_with(scene, dir, column_decomposition)?;
        Ok(SceneDeck {
            path,
            summary: format!(
                "{} steps of {}D scene '{}' from its initial state; run: cd {} && lmp -in in.deck{mpi}",
                scene.protocol.run_steps(),
                scene.dimension.n(),
                scene.name,
                dir.display()
            ),
        })
    }
}

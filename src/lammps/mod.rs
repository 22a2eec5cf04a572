//! LAMMPS bridge: input decks out (3D cylinder deposition, 2D scenes), logs and dumps in.

pub mod deck2d;
pub mod deck3d;
pub mod deposit2d;
pub mod ingest;

/// Writes a LAMMPS deck that runs a scene's `protocol.steps` steps from its initial state (2D
/// scenes; 3D scene decks come with the 3D validation work).
pub fn scene_deck(
    scene: &crate::dem::Scene,
    dir: &std::path::Path,
) -> crate::error::Result<std::path::PathBuf> {
    match scene.dimension {
        crate::dem::Dimension::Two => deck2d::write_scene_deck(scene, dir),
        crate::dem::Dimension::Three => Err(crate::error::Error::input(
            "--lammps-deck",
            "this build writes LAMMPS decks for 2D scenes only",
            "use `janssen lammps deck` for 3D depositions",
        )),
    }
}

//! LAMMPS bridge: input decks out (3D cylinder deposition, 2D scenes), logs and dumps in.

pub mod deck2d;
pub mod deck3d;
pub mod deposit2d;
pub mod deposit_deck;
pub mod ingest;
pub mod rundeck;

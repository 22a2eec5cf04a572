//! 2D LAMMPS decks written from a DEM scene.

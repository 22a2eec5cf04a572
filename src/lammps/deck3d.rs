//! 3D LAMMPS decks for sequential deposition in a cylinder.

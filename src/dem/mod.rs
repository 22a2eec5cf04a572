//! The 2D disk DEM engine: scenes, LAMMPS `gran/hooke/history` contact law, walls, neighbours,
//! the `nve/sphere disc` integrator, protocols and observers.

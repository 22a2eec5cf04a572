//! SVG figures with plotters. `style` holds the shared look; one file per family of figures.

pub mod continuum;
pub mod dem;
pub mod dem3d;
pub mod fit;
pub mod lammps;
pub mod mechanism3d;
pub mod studies;
pub mod style;
pub mod wedge3d;
pub mod xy;

//! SVG figures with plotters, from typed data: `style` holds the shared look; one file per
//! family of figures. The figure jobs that read run folders and tables are in `figures`.

pub mod continuum;
pub mod dem;
pub mod dem3d;
pub mod fit;
pub mod lammps;
pub mod style;
pub mod xy;

//! The figure jobs: read the tables the studies write, take the numbers from `analysis` and
//! draw them with `plot` (the layer above both; `janssen figures` and `janssen ensemble` call
//! these).
//!
//! - [`ensemble3d`]: the 3D ensemble figures (Figs. 2a, 3a, 4 and the SM panels);
//! - [`network3d`]: the 3D force-network tables and figure.

pub mod ensemble3d;
pub mod network3d;

//! The figure jobs: read the tables the studies write, take the numbers from `analysis` and
//! draw them with `plot` (the layer above both; `janssen figures` and `janssen ensemble` call
//! these).
//!
//! - [`curves`]: m_a/m(h) and the characteristic heights for several D from a model file;
//! - [`jobs`]: the job table and runner of `janssen figures` (and the index it writes);
//! - [`ensemble3d`]: the 3D ensemble figures (Figs. 2a, 3a, 4 and the SM panels);
//! - [`network3d`]: the 3D force-network tables and figure;
//! - [`open_question`]: F_c(D), the deposition arms of the open question, the tall column;
//! - [`mechanism3d`]: the 3D mechanism panels (force network, mobilisation, rotation);
//! - [`studies`]: the 2D study figures from `data/dem2d`;
//! - [`wedge3d`]: the 3D wedge-test figures.

pub mod curves;
pub mod ensemble3d;
pub mod jobs;
pub mod mechanism3d;
pub mod network3d;
pub mod open_question;
pub mod studies;
pub mod wedge3d;

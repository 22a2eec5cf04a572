//! The continuum model: dΣ/dz = ρg − (P/A) τ(z) with the paper's piecewise wall-force profile
//! (docs/physics.md §3), its three solver paths, and derived quantities.

pub mod accuracy;
pub mod build;
pub mod geometry;
pub mod model;
pub mod params;
pub mod profile;
pub mod scaling;
pub mod solve;

pub use build::{build, load_and_build, Built, ModelSpec};
pub use geometry::{Column, Geometry};
pub use model::{Model, Summary};
pub use params::{KSource, ModelFile, Params};
pub use profile::Profile;
pub use solve::{solve, solve_with_estimate, Solution, Solver, SolverKind, Work};

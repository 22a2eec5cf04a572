//! The 2D disk DEM engine: scenes, LAMMPS `gran/hooke/history` contact law, walls, neighbours,
//! the `nve/sphere disc` integrator, protocols and observers.
//!
//! - [`scene`]: the TOML scene (plain data, `validate()`);
//! - [`normal`], [`tangential`], [`contact`]: the contact law, split by role;
//! - [`walls`], [`neighbours`], [`integrator`]: geometry, Verlet/brute lists, time stepping;
//! - [`engine`]: the engine assembled from a scene (only the terms asked for);
//! - [`observe`]: contacts, energies, forces, safety checks;
//! - [`protocols`]: run, relax, FIRE, deposit, add-one;
//! - [`output`]: final.csv, summary.json, contacts, LAMMPS dumps, checkpoints;
//! - [`profiles`], [`metrics`]: a deposition run folder read back (deposit.csv, wall contacts)
//!   and the per-run numbers a sweep writes (metrics.json) with their seed averages;
//! - [`accuracy`]: what accuracy costs in time.

pub mod accuracy;
pub mod contact;
pub mod dim;
pub mod engine;
pub mod integrator;
pub mod metrics;
pub mod neighbours;
pub mod normal;
pub mod observe;
pub mod output;
pub mod profiles;
pub mod protocols;
pub mod scene;
pub mod simulate;
pub mod snapshots;
pub mod sweep;
pub mod tangential;
pub mod walls;

pub use engine::{Engine, Engine3, EngineN, Term};
pub use scene::Dimension;
pub use scene::Scene;

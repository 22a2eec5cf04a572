//! The DEM engine, for disks in a slot (2D) and spheres in a cylinder (3D): scenes, the LAMMPS
//! `gran/hooke/history` contact law, walls, neighbours, the `nve/sphere` integrator (`disc` in
//! 2D), protocols, observers, run folders and sweeps (no analysis, no plotting: those are
//! `analysis` and `plot`). The law and its parameters:
//! docs/physics.md §4 (disks) and §4b (spheres); scenes and outputs: docs/dem.md.
//!
//! - [`scene`]: the TOML scene (plain data, `validate()`);
//! - [`dim`]: the dimension as a type ([`dim::Two`], [`dim::Three`]);
//! - [`normal`], [`tangential`], [`contact`]: the contact law, split by role;
//! - [`walls`], [`neighbours`], [`integrator`]: geometry, Verlet/brute lists, time stepping;
//! - [`engine`]: the engine assembled from a scene (only the terms asked for);
//! - [`observe`]: contacts, energies, forces, safety checks;
//! - [`protocols`]: run, relax, FIRE, deposit, add-one;
//! - [`simulate`], [`sweep`]: a scene run to completion with its outputs; parameter sweeps;
//! - [`run_files`]: the run-folder files read back, one serde struct each;
//! - [`output`], [`snapshots`]: final.csv, summary.json, contacts, LAMMPS dumps, checkpoints,
//!   readings and per-contact snapshots of a deposition;
//! - [`profiles`], [`metrics`]: a deposition run folder read back (deposit.csv, wall contacts)
//!   and the per-run numbers a sweep writes (metrics.json) with their seed averages;
//! - [`accuracy`]: what accuracy costs in time.
//!
//! A scene is data; the engine assembles only the terms it asks for. The shipped head-on
//! collision (`models/scenes/collision.toml`, the restitution protocol of docs/physics.md §4)
//! gives LAMMPS's coefficient of restitution to all printed digits:
//!
//! ```
//! use janssen::dem::{Engine, Scene};
//!
//! let scene = Scene::load("models/scenes/collision.toml", &[])?;
//! let mut eng = Engine::from_scene(&scene)?;
//! assert!(!eng.has_shear_history()); // friction is off in this scene: no history is kept
//! eng.run(200); // 0.02 time units: the disks have separated
//! let e_n = -(eng.vx[0] - eng.vx[1]); // relative speed after / before (1)
//! assert!((e_n - 0.90008751).abs() < 5e-9, "e_n = {e_n}"); // LAMMPS 20220106, dt = 1e-4
//! # Ok::<(), janssen::Error>(())
//! ```

pub mod accuracy;
pub mod contact;
pub mod dim;
pub mod engine;
pub mod granular;
pub mod integrator;
pub mod metrics;
pub mod neighbours;
pub mod normal;
pub mod observe;
pub mod output;
pub mod profiles;
pub mod protocols;
pub mod run_files;
pub mod scene;
pub mod simulate;
pub mod snapshot_view;
pub mod snapshots;
pub mod sweep;
pub mod tangential;
pub mod wall_stream;
pub mod walls;

pub use engine::{ContactKernel, Engine, Engine3, EngineN, Term};
pub use scene::Dimension;
pub use scene::Scene;

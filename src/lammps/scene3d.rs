//! 3D LAMMPS run decks from a sphere engine's current state (PHYSICS.md §4b): the same law,
//! cylinder, floor, gravity, time step and fix order as [`crate::dem::Engine3`]
//! (`pair_style gran/hooke/history` dampflag 1, `fix nve/sphere`, `fix gravity … vector 0 0 -1`,
//! `fix wall/gran hooke/history … zcylinder D/2`, `… zplane 0.0 NULL`), written by the shared
//! [`super::rundeck`] writer with round-trip decimals, so both codes start from bit-identical
//! states and a run scene's deck ends where `janssen simulate` ends (to round-off).

use super::rundeck::{write_run_deck, DeckOptions, Geometry, Grains, Law, RunState};
use crate::dem::{Engine3, Scene};
use crate::error::Result;
use std::path::{Path, PathBuf};

/// The plain run state of a 3D engine.
pub fn run_state(engine: &Engine3) -> RunState {
    let fl = engine.flags;
    let mut grains = Grains::default();
    for i in 0..engine.n() {
        let om = if fl.rotation {
            engine.omega[i]
        } else {
            [0.0; 3]
        };
        grains.push(
            [engine.x[i], engine.y[i], engine.z[i]],
            [engine.vx[i], engine.vy[i], engine.vz[i]],
            om,
            engine.radius[i],
            engine.mass[i],
        );
    }
    let (np, tp, tw) = (engine.normal, engine.tangential, engine.tangential_wall);
    RunState {
        grains,
        law: Law {
            kn: np.kn,
            kt: tp.kt,
            gamma_n: np.gamma_n,
            gamma_t: tp.gamma_t,
            mu: if fl.friction { tp.mu } else { 0.0 },
            kt_wall: tw.kt,
            gamma_t_wall: tw.gamma_t,
            mu_wall: if fl.wall_friction { tw.mu } else { 0.0 },
        },
        geometry: Geometry::Cylinder {
            diameter: engine.walls.width,
            side_walls: engine.walls.side,
            bottom: engine.walls.bottom,
        },
        gravity: fl.gravity.then_some(engine.g),
        rotation: fl.rotation,
        dt: engine.dt,
    }
}

/// Writes `dir/in.deck` and its data file for the engine's current state; returns the deck path.
pub fn write_deck(engine: &Engine3, dir: &Path, opts: &DeckOptions) -> Result<PathBuf> {
    write_run_deck(
        &run_state(engine),
        dir,
        opts,
        "3D DEM scene (spheres in a cylinder) written by janssen: same law, fixes and order as the Rust engine",
    )
}

/// Writes the deck of a 3D scene's initial state, running `protocol.steps` steps with the
/// scene's skin; returns the deck path.
pub fn write_scene_deck(scene: &Scene, dir: &Path) -> Result<PathBuf> {
    let eng = Engine3::from_scene(scene)?;
    let opts = DeckOptions {
        steps: scene.protocol.steps,
        dump_every: scene.protocol.steps.max(1),
        skin: scene.integrator.skin,
        ..Default::default()
    };
    write_deck(&eng, dir, &opts)
}

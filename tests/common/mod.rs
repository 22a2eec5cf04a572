//! Helpers shared by the DEM tests: small scenes written inline.
#![allow(dead_code)]

use janssen::dem::{Engine, Scene};

/// Parses an inline scene (panics on error: test scenes are fixed).
pub fn scene(text: &str) -> Scene {
    Scene::parse(text, "test.toml", &[]).unwrap()
}

/// Head-on collision of two diameter-1 disks of areal density 1 (PHYSICS.md §4 protocol:
/// start in touching contact, relative speed 1, γ_t = 0); returns e_n = −Δv_after/Δv_before.
pub fn disk_disk_restitution(dt: f64) -> f64 {
    let t = format!(
        "[container]\nside_walls=false\nbottom=false\n[material]\ndensity=1.0\ngamma_t=0.0\nmu=0.0\n\
         [effects]\ngravity=false\nfriction=false\nwall_friction=false\n[integrator]\ndt={dt}\nmax_dt_fraction=0.5\n\
         [[particles]]\nx=0.0\ny=5.0\nvx=0.5\n[[particles]]\nx=1.0\ny=5.0\nvx=-0.5\n"
    );
    let mut e = Engine::from_scene(&scene(&t)).unwrap();
    e.run((0.02 / dt) as u64);
    assert!(e.x[1] - e.x[0] > 1.0, "disks must have separated");
    -(e.vx[0] - e.vx[1])
}

/// A disk of diameter 1 and areal density 1 hitting the floor at speed 1 from a gap of 0.1.
pub fn disk_wall_restitution(dt: f64) -> f64 {
    let t = format!(
        "[container]\nside_walls=false\nbottom=true\n[material]\ndensity=1.0\ngamma_t=0.0\nmu=0.0\n\
         [effects]\ngravity=false\nfriction=false\nwall_friction=false\n[integrator]\ndt={dt}\nmax_dt_fraction=0.5\n\
         [[particles]]\nx=0.0\ny=0.6\nvy=-1.0\n"
    );
    let mut e = Engine::from_scene(&scene(&t)).unwrap();
    e.run((0.12 / dt) as u64);
    assert!(e.y[0] > 0.5, "disk must have left the floor");
    e.vy[0]
}

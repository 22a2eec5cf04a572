//! Helpers of the 3D tests (spheres in a cylinder): scene text from a list of spheres, a
//! loose random pile, and the engine-against-`lmp` comparison (gate: `common::lmp_or_skip`).
#![allow(dead_code)]

use rand::{Rng, SeedableRng};
use std::fmt::Write as _;

/// One sphere of a scene (`[[particles]]`).
#[derive(Debug, Clone, Copy)]
pub struct Sphere {
    /// Centre [σ].
    pub pos: [f64; 3],
    /// Velocity [√(gσ)].
    pub vel: [f64; 3],
    /// Angular velocity [√(g/σ)].
    pub omega: [f64; 3],
    /// Diameter [σ].
    pub d: f64,
}

/// A 3D scene: `header` (TOML: dimension, container, material, effects, integrator, protocol)
/// followed by one `[[particles]]` table per sphere, every float in round-trip form.
pub fn scene_text(header: &str, spheres: &[Sphere]) -> String {
    let mut t = String::from(header);
    if !t.ends_with('\n') {
        t.push('\n');
    }
    for s in spheres {
        let f = |x: f64| format!("{x:?}");
        let _ = writeln!(
            t,
            "[[particles]]\nx = {}\ny = {}\nz = {}\ndiameter = {}\nvx = {}\nvy = {}\nvz = {}\nomega_x = {}\nomega_y = {}\nomega_z = {}",
            f(s.pos[0]), f(s.pos[1]), f(s.pos[2]), f(s.d),
            f(s.vel[0]), f(s.vel[1]), f(s.vel[2]),
            f(s.omega[0]), f(s.omega[1]), f(s.omega[2])
        );
    }
    t
}

/// A loose pile for a cylinder of diameter `cyl`: `layers` layers of a square lattice of pitch
/// `pitch` (the sites whose sphere fits inside the wall with 0.02σ to spare), starting just
/// above the floor, diameters uniform in [1 − p, 1 + p], velocities uniform in ±`speed` and
/// spins uniform in ±`spin` per component (seeded ChaCha8, so the pile is fixed).
pub fn loose_pile(
    cyl: f64,
    layers: usize,
    pitch: f64,
    p: f64,
    speed: f64,
    spin: f64,
    seed: u64,
) -> Vec<Sphere> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let rmax = 0.5 * (1.0 + p);
    let reach = 0.5 * cyl - rmax - 0.02;
    let k = (reach / pitch).floor() as i64;
    let mut sites = Vec::new();
    for i in -k..=k {
        for j in -k..=k {
            let (x, y) = (i as f64 * pitch, j as f64 * pitch);
            if (x * x + y * y).sqrt() <= reach {
                sites.push((x, y));
            }
        }
    }
    let mut out = Vec::new();
    for l in 0..layers {
        let z = rmax + 0.02 + l as f64 * pitch;
        for &(x, y) in &sites {
            let mut u = || 2.0 * rng.gen::<f64>() - 1.0;
            let d = 1.0 + p * u();
            let vel = [speed * u(), speed * u(), speed * u()];
            let omega = [spin * u(), spin * u(), spin * u()];
            out.push(Sphere {
                pos: [x, y, z],
                vel,
                omega,
                d,
            });
        }
    }
    out
}

use janssen::dem::{Engine3, Scene};
use janssen::lammps::lmp::{read_last_frame_3d, run_lmp};
use janssen::lammps::rundeck::DeckOptions;

/// Parses an inline 3D scene (panics on error: test scenes are fixed).
pub fn scene(text: &str) -> Scene {
    Scene::parse(text, "test3d.toml", &[]).unwrap()
}

/// The engine's state as dump rows [x, y, z, vx, vy, vz, ωx, ωy, ωz].
pub fn rows(e: &Engine3) -> Vec<Vec<f64>> {
    (0..e.n())
        .map(|i| {
            let w = if e.flags.rotation {
                e.omega[i]
            } else {
                [0.0; 3]
            };
            vec![
                e.x[i], e.y[i], e.z[i], e.vx[i], e.vy[i], e.vz[i], w[0], w[1], w[2],
            ]
        })
        .collect()
}

/// Engine and lmp after the same steps from the same state.
pub struct Comparison {
    /// Largest |Δ| of a position component [σ].
    pub dx: f64,
    /// Largest |Δ| of a velocity component.
    pub dv: f64,
    /// Largest |Δ| of an angular-velocity component.
    pub dw: f64,
    /// lmp's final rows.
    pub lmp: Vec<Vec<f64>>,
    /// The engine after the run.
    pub engine: Engine3,
}

/// Largest component differences (positions, velocities, spins) between two row sets.
pub fn max_diff(a: &[Vec<f64>], b: &[Vec<f64>]) -> (f64, f64, f64) {
    assert_eq!(a.len(), b.len(), "different grain counts");
    let (mut dx, mut dv, mut dw) = (0.0f64, 0.0f64, 0.0f64);
    for (r, s) in a.iter().zip(b) {
        for k in 0..9 {
            let d = (r[k] - s[k]).abs();
            assert!(!d.is_nan(), "NaN in a compared state: {r:?} vs {s:?}");
            match k {
                0..=2 => dx = dx.max(d),
                3..=5 => dv = dv.max(d),
                _ => dw = dw.max(d),
            }
        }
    }
    (dx, dv, dw)
}

/// Runs `steps` steps of the engine's current state in lmp (the shared 3D run deck, the
/// scene's skin); returns lmp's final rows.
pub fn lmp_rows(e: &Engine3, skin: f64, steps: u64) -> Vec<Vec<f64>> {
    let dir = tempfile::tempdir().unwrap();
    let opts = DeckOptions {
        steps,
        dump_every: steps,
        skin,
        ..Default::default()
    };
    janssen::lammps::rundeck::write_engine_deck(e, dir.path(), &opts).unwrap();
    run_lmp(dir.path()).unwrap();
    let f = read_last_frame_3d(&dir.path().join(&opts.dump_file)).unwrap();
    assert_eq!(f.step, steps);
    f.rows
}

/// Runs `steps` steps of the scene in the engine and, from the engine's initial state, in
/// lmp; returns both ends and their largest differences.
pub fn compare_with_lmp(s: &Scene, steps: u64) -> Comparison {
    let mut e = Engine3::from_scene(s).unwrap();
    let lmp = lmp_rows(&e, s.integrator.skin, steps);
    e.run(steps);
    let (dx, dv, dw) = max_diff(&lmp, &rows(&e));
    Comparison {
        dx,
        dv,
        dw,
        lmp,
        engine: e,
    }
}

/// Runs the scene's initial state for `steps` steps in lmp only; returns the final rows.
pub fn lmp_only(s: &Scene, steps: u64) -> Vec<Vec<f64>> {
    lmp_rows(&Engine3::from_scene(s).unwrap(), s.integrator.skin, steps)
}

/// Spheres from dump rows and the diameters they had.
pub fn spheres_from_rows(rows: &[Vec<f64>], diameters: &[f64]) -> Vec<Sphere> {
    rows.iter()
        .zip(diameters)
        .map(|(r, &d)| Sphere {
            pos: [r[0], r[1], r[2]],
            vel: [r[3], r[4], r[5]],
            omega: [r[6], r[7], r[8]],
            d,
        })
        .collect()
}

/// Pair, side-wall and floor contacts of the engine's current state.
pub fn contact_counts(e: &Engine3) -> (usize, usize, usize) {
    let c = e.contacts();
    let pairs = c.iter().filter(|c| c.j.is_some()).count();
    let side = c
        .iter()
        .filter(|c| c.j.is_none() && c.wall == janssen::dem::walls::SIDE)
        .count();
    let floor = c
        .iter()
        .filter(|c| c.j.is_none() && c.wall == janssen::dem::walls::BOTTOM)
        .count();
    (pairs, side, floor)
}

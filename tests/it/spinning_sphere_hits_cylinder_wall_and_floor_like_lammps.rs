//! A spinning sphere thrown at the wall of a narrow cylinder (D = 3σ) under gravity: it hits
//! the floor and the curved side wall several times, sliding and rolling on both, with wall
//! friction μ_w = 0.3. This checks `fix wall/gran … zcylinder R` (the contact normal is
//! radial, the wall has infinite mass and radius, one shear history per grain and wall) and
//! `… zplane 0 NULL`, and the order in which gravity, side wall and floor add to the force,
//! against lmp from the same state; one body, so agreement is to the last bits (< 1e-12).

use crate::common::lmp_or_skip;
use crate::common3d::*;

#[test]
fn spinning_sphere_in_cylinder_agrees_with_lmp() {
    if !lmp_or_skip("spinning_sphere_hits_cylinder_wall_and_floor_like_lammps") {
        return;
    }
    let text = scene_text(
        "dimension = 3\n[container]\nkind = \"cylinder\"\ndiameter = 3.0\n\
         [material]\nmu = 0.3\n[protocol]\nkind = \"run\"\nsteps = 30000\n",
        &[Sphere {
            pos: [0.3, -0.2, 0.9],
            vel: [1.5, 0.8, -1.0],
            omega: [4.0, -6.0, 10.0],
            d: 1.0,
        }],
    );
    let s = scene(&text);
    // Count the wall hits along the way in the engine alone.
    let mut e = janssen::dem::Engine3::from_scene(&s).unwrap();
    let (mut side, mut floor, mut was) = (0, 0, (0, 0, 0));
    for _ in 0..30000 {
        e.step();
        let now = contact_counts(&e);
        side += usize::from(now.1 > was.1);
        floor += usize::from(now.2 > was.2);
        was = now;
    }
    let c = compare_with_lmp(&s, 30000);
    eprintln!(
        "{side} side-wall and {floor} floor contacts began; max |Δx| = {:e}, |Δv| = {:e}, |Δω| = {:e}",
        c.dx, c.dv, c.dw
    );
    assert!(
        side >= 2 && floor >= 2,
        "the sphere must hit both walls more than once"
    );
    assert!(c.dx < 1e-12, "positions differ by {:e}", c.dx);
    assert!(c.dv < 1e-10 && c.dw < 1e-10, "Δv {:e}, Δω {:e}", c.dv, c.dw);
}

//! A short settling pile of 40 polydisperse spheres in a narrow cylinder (D = 3.5σ; friction
//! μ = 0.2 on grains and wall, rotation, damping, gravity) agrees with lmp to round-off over
//! 3000 steps (|Δx| ≤ 1e-10). The pile is first poured in lmp alone (5·10⁴ steps from a loose
//! lattice with random velocities and spins), so the compared stretch starts dense, with many
//! lasting pair, wall and floor contacts (shear histories start at zero in both codes). Forces
//! are summed in different orders in the two codes, and collisions amplify round-off
//! exponentially (a Coulomb-branch flip turns it into an O(dt) difference), so the stretch is
//! kept short, as in 2D (tests/dem_matches_lammps_binary.rs). Measured max |Δx| after 1000,
//! 2000, 3000, 5000, 10 000 steps: 6e-15, 4e-13, 2.5e-12, 7e-11, 1e-9.

use crate::common::lmp_or_skip;
use crate::common3d::*;

const HEADER: &str = "dimension = 3\n[container]\nkind = \"cylinder\"\ndiameter = 3.5\n\
    [material]\nmu = 0.2\n[protocol]\nkind = \"run\"\nsteps = 3000\n";

#[test]
fn settling_pile_agrees_with_lmp() {
    if !lmp_or_skip("settling_pile_3d_matches_lammps") {
        return;
    }
    let loose = loose_pile(3.5, 8, 1.12, 0.1, 0.5, 2.0, 7);
    assert_eq!(loose.len(), 40);
    let poured = lmp_only(&scene(&scene_text(HEADER, &loose)), 50_000);
    let d: Vec<f64> = loose.iter().map(|s| s.d).collect();
    let s = scene(&scene_text(HEADER, &spheres_from_rows(&poured, &d)));
    let c = compare_with_lmp(&s, 3000);
    let (p, w, f) = contact_counts(&c.engine);
    eprintln!(
        "40 spheres, 3000 steps: max |Δx| = {:e}, |Δv| = {:e}, |Δω| = {:e}; contacts at the end: {p} pair, {w} side wall, {f} floor",
        c.dx, c.dv, c.dw
    );
    assert!(
        p >= 40 && w >= 10 && f >= 3,
        "the pile must be dense: {p} {w} {f}"
    );
    assert!(c.dx <= 1e-10, "positions differ by {:e}", c.dx);
}

//! A relaxed frictional pile of spheres in a narrow cylinder is in mechanical equilibrium: the
//! floor's vertical force plus the side wall's vertical (frictional: the cylinder's normal is
//! horizontal) force carries the whole weight, F_base + F_wall = Σ m g, to 1e-6 of the weight.
//! Pair forces cancel in pairs, so the residual is Σ m a_z, bounded by the relaxation's net-force
//! threshold (40 · 1e-8 ≪ 1e-6 W). The wall carries a visible share here (Janssen), so a wrong
//! sign, a missing wall term or a total that disagrees with the forces applied fails the test.

use crate::common3d::*;
use janssen::dem::protocols::{relax::relax, Guard, RelaxParams};
use janssen::dem::scene::Equilibrium;
use janssen::dem::Engine3;

#[test]
fn base_plus_side_wall_equals_weight() {
    let header = "dimension = 3\n[container]\nkind = \"cylinder\"\ndiameter = 3.5\n\
        [material]\nmu = 0.2\n[protocol]\nkind = \"relax\"\n";
    let s = scene(&scene_text(
        header,
        &loose_pile(3.5, 8, 1.12, 0.1, 0.1, 0.0, 5),
    ));
    let mut e = Engine3::from_scene(&s).unwrap();
    let mut g = Guard::from_scene(&s);
    // Equilibrium is judged by the net forces: grains resting on the floor may keep twisting
    // about the vertical (the law has no twisting or rolling resistance), which holds kinetic
    // energy but no force.
    let p = RelaxParams {
        ke_per_disk: 1e-4,
        max_force: 1e-8,
        check_every: 1000,
        max_steps: 1_000_000,
        rule: Equilibrium::MeanKe,
        force_tol: 0.0,
    };
    let r = relax(&mut e, &mut g, &p).unwrap();
    assert!(r.converged, "{r:?}");
    let (base, wall, w) = (e.base_force(), e.wall_vertical_force(), e.weight());
    let fz: f64 = e.fz.iter().sum();
    eprintln!(
        "{} spheres relaxed in {} steps: base {base:.9} + side wall {wall:.9} = {:.9}, weight {w:.9}; residual {:e} W (Σ f_z = {fz:e})",
        e.n(),
        r.steps,
        base + wall,
        (base + wall - w) / w
    );
    assert!(
        wall > 1e-2 * w,
        "the wall should carry part of the weight: {wall}"
    );
    assert!((base + wall - w).abs() < 1e-6 * w, "{base} + {wall} != {w}");
    // The totals are the forces the walls really apply: their sum with gravity is Σ f_z.
    assert!(
        (base + wall - w - fz).abs() < 1e-9 * w,
        "totals disagree with the forces"
    );
}

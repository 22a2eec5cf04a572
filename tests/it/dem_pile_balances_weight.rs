//! A relaxed frictional pile is in mechanical equilibrium: the floor's normal force plus the
//! vertical friction of the side walls carries the whole weight, F_base + F_wall = Σ m g, to
//! 1e-6 of the weight. Wall friction is not negligible here (Janssen), so a wrong sign or a
//! missing wall term fails the test.

use janssen::dem::protocols::{relax::relax, Guard, RelaxParams};
use janssen::dem::scene::Equilibrium;
use janssen::dem::walls::{BOTTOM, LEFT, RIGHT};
use janssen::dem::{Engine, Scene};

#[test]
fn base_plus_wall_friction_equals_weight() {
    let s = Scene::load("models/scenes/pile.toml", &[]).unwrap();
    let mut e = Engine::from_scene(&s).unwrap();
    let mut g = Guard::from_scene(&s);
    let p = RelaxParams {
        ke_per_disk: 1e-14,
        max_force: 1e-8,
        check_every: 1000,
        max_steps: 2_000_000,
        rule: Equilibrium::MeanKe,
        force_tol: 0.0,
    };
    let r = relax(&mut e, &mut g, &p).unwrap();
    assert!(r.converged, "{r:?}");
    let wt = e.wall_totals;
    let base = wt[BOTTOM].force[1];
    let fric = wt[LEFT].tangential[1] + wt[RIGHT].tangential[1];
    let w = e.weight();
    eprintln!(
        "base {base:.9} + wall friction {fric:.9} = {:.9}, weight {w:.9}",
        base + fric
    );
    assert!(
        fric.abs() > 1e-2 * w,
        "wall friction should carry part of the weight: {fric}"
    );
    assert!((base + fric - w).abs() < 1e-6 * w, "{base} + {fric} != {w}");
    // horizontal balance: the walls' normal forces and the floor's friction cancel
    let fx = wt[BOTTOM].force[0] + wt[LEFT].force[0] + wt[RIGHT].force[0];
    assert!(fx.abs() < 1e-6 * w, "{fx}");
}

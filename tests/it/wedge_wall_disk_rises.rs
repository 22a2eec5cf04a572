//! The wedge mechanism (paper Fig. 4b): in the shipped frictionless packing, adding one disk on
//! top must lift at least one wall-touching disk, and the finding must name a wedge — a
//! neighbour below it that moved outward towards the wall and pushes it up. Downward-only
//! (hydrostatic, incompressible-like) responses would fail this test.

use janssen::analysis::wedge;
use janssen::dem::protocols::add_one::AddOne;
use janssen::dem::protocols::{Guard, RelaxParams};
use janssen::dem::walls::BOTTOM;
use janssen::dem::{Engine, Scene};

#[test]
fn a_wall_disk_rises_and_a_wedge_pushes_it() {
    let s = Scene::load("models/scenes/wedge.toml", &[]).unwrap();
    let mut e = Engine::from_scene(&s).unwrap();
    let mut g = Guard::from_scene(&s);
    let p = RelaxParams::from_scene(&s);
    let a = AddOne::from_scene(&s);
    let w0 = e.weight();
    let (res, f) = wedge::wedge_test(&mut e, &mut g, &p, &a, 1e-8).unwrap();
    assert!(res.before.converged && res.after.converged);
    // Resolution: residual / k_n far below the rises we count.
    let err = res.after.max_force.max(res.before.max_force) / s.material.kn;
    assert!(err < 1e-10, "displacement error {err}");
    assert!(!f.risen.is_empty(), "no wall disk rose: {:?}", f.disks);
    let top = &f.risen[0];
    assert!(top.dy > 1e3 * err, "rise {} vs error {err}", top.dy);
    let c = top.wedge.expect("the largest rise has a wedge");
    let cd = &f.disks[c];
    let outward = if top.wall == janssen::dem::walls::Wall::Left {
        -cd.dx
    } else {
        cd.dx
    };
    assert!(outward > 0.0 && top.wedge_push_up > 0.0);
    assert!(cd.y < f.disks[top.disk].y);
    // Frictionless: the floor carries the whole weight, including the added disk's.
    let base = e.wall_totals[BOTTOM].force[1];
    assert!(
        (base - w0 - e.mass[e.n() - 1]).abs() < 1e-6,
        "{base} vs {w0}"
    );
}

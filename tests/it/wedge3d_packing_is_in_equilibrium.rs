//! The 3D wedge test on a small frictionless packing (60 spheres, D = 3.5σ): both FIRE
//! relaxations reach mechanical equilibrium — the largest net force is below the scene's
//! 10⁻⁷ Mg, and with frictionless walls the floor carries exactly the weight, the added
//! sphere's included (the cylinder can only push radially); the measured displacement error
//! (`noise`) stays far below the rise threshold; and the finding is a function of the seed:
//! the same seed gives the same bytes, another seed another packing.

use janssen::analysis::wedge3d::{csv, run_packing, RISE_THRESHOLD};
use janssen::dem::walls::BOTTOM;
use janssen::dem::{Engine3, Scene};

fn scene() -> Scene {
    Scene::load(
        "models/scenes/wedge3d.toml",
        &[
            "generator.n=60".into(),
            "container.diameter=3.5".into(),
            "protocol.add_x=0.4".into(),
            "protocol.add_y=0.2".into(),
        ],
    )
    .unwrap()
}

#[test]
fn relaxed_packing_carries_its_weight_on_the_floor() {
    let s = scene();
    let r = run_packing(&s, 3, RISE_THRESHOLD).unwrap();
    let f = &r.finding;
    for rep in &f.reports {
        assert!(rep.converged, "{rep:?}");
    }
    assert!(
        f.residual() < s.protocol.relaxation().unwrap().max_force,
        "{}",
        f.residual()
    );
    assert!(
        f.noise < 0.1 * RISE_THRESHOLD,
        "displacement error {} vs threshold {RISE_THRESHOLD}",
        f.noise
    );
    assert_eq!(f.grains.len(), 60);
    assert!(f.wall_grains > 10 && f.wall_grains < 60);
    // The relaxed state, rebuilt from the scene and relaxed again the same way: floor = weight.
    let mut s1 = s.clone();
    s1.seed = 3;
    let mut eng = Engine3::from_scene(&s1).unwrap();
    let mut guard = janssen::dem::protocols::Guard::from_scene(&s1);
    let p = janssen::dem::protocols::RelaxParams::from_scene(&s1);
    let a = janssen::dem::protocols::add_one::AddOne::from_scene(&s1);
    janssen::dem::protocols::add_one::add_one(&mut eng, &mut guard, &p, &a).unwrap();
    eng.setup();
    assert!(eng.max_net_force() < s.protocol.relaxation().unwrap().max_force);
    let base = eng.wall_totals[BOTTOM].force[2];
    assert!(
        (base - eng.weight()).abs() < 1e-6,
        "floor {base} vs weight {}",
        eng.weight()
    );
    assert_eq!(eng.n(), 61);
}

#[test]
fn the_finding_is_a_function_of_the_seed() {
    let s = scene();
    let a = run_packing(&s, 5, RISE_THRESHOLD).unwrap();
    let b = run_packing(&s, 5, RISE_THRESHOLD).unwrap();
    let c = run_packing(&s, 6, RISE_THRESHOLD).unwrap();
    let (ta, tb, tc) = (
        csv(&a.finding, 5, 3.5).unwrap(),
        csv(&b.finding, 5, 3.5).unwrap(),
        csv(&c.finding, 6, 3.5).unwrap(),
    );
    assert_eq!(ta, tb);
    assert_eq!(a.finding.risen, b.finding.risen);
    assert_ne!(
        ta.lines().nth(8),
        tc.lines().nth(8),
        "seed 6 is another packing"
    );
}

//! The engine is assembled from the scene: friction off → no shear-history store; rotation off
//! → no angular state; gravity off → no gravity term; and the frictionless engine does no
//! tangential work (a frictional and a frictionless run differ, the frictionless one keeps
//! ω = 0 and zero tangential contact forces).

use janssen::dem::{Engine, Scene, Term};

fn engine(sets: &[&str]) -> Engine {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let s = Scene::parse(
        "[container]\nwidth = 5.0\n[generator]\nkind = \"lattice\"\nn = 20\npolydispersity = 0.1\n",
        "t.toml",
        &sets,
    )
    .unwrap();
    Engine::from_scene(&s).unwrap()
}

#[test]
fn full_scene_has_all_terms() {
    let e = engine(&[]);
    assert!(e.has_shear_history());
    assert!(e.has_angular_state());
    for t in [
        Term::Friction,
        Term::WallFriction,
        Term::Rotation,
        Term::Gravity,
        Term::NormalDamping,
    ] {
        assert!(e.terms().contains(&t), "{t:?}");
    }
}

#[test]
fn off_means_absent() {
    let e = engine(&[
        "effects.friction=false",
        "effects.wall_friction=false",
        "effects.rotation=false",
        "effects.gravity=false",
    ]);
    assert!(!e.has_shear_history());
    assert!(e.list.shear.is_empty() && e.list.touch.is_empty());
    assert!(!e.has_angular_state());
    assert!(e.omega.is_empty() && e.torque.is_empty());
    assert_eq!(
        e.terms(),
        vec![
            Term::NormalSpring,
            Term::NormalDamping,
            Term::SideWalls,
            Term::Floor
        ]
    );
    let mut e = e;
    e.run(2000);
    // no gravity: the lattice (with gaps) does not move
    assert!(e.vy.iter().all(|v| *v == 0.0));
}

#[test]
fn frictionless_run_has_no_tangential_forces() {
    let mut e = engine(&["effects.friction=false", "effects.wall_friction=false"]);
    let mut f = engine(&[]);
    e.run(40000);
    f.run(40000);
    assert!(e.contacts().iter().all(|c| c.ft_v == [0.0, 0.0]));
    assert!(e.omega.iter().all(|w| *w == 0.0));
    assert!(f.contacts().iter().any(|c| c.ft_v != [0.0, 0.0]));
    assert!(f.omega.iter().any(|w| *w != 0.0));
}

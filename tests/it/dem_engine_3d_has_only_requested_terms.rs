//! In 3D too the scene decides what is computed: without friction there is no shear-history
//! store (pairs or walls), without rotation no angular state, without gravity no gravity term,
//! and switching a term off changes the dynamics only through that term.

use janssen::dem::{Engine3, Scene, Term};

fn engine(sets: &[&str]) -> Engine3 {
    let text = "dimension = 3\n[container]\nkind = \"cylinder\"\ndiameter = 3.0\n\
        [[particles]]\nx = 0.0\ny = 0.0\nz = 0.5\n\
        [[particles]]\nx = 0.3\ny = 0.1\nz = 1.45\nvx = 0.5\nomega_y = 2.0\n\
        [[particles]]\nx = 1.0\ny = 0.0\nz = 0.6\nvy = 0.4\n";
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Engine3::from_scene(&Scene::parse(text, "t.toml", &sets).unwrap()).unwrap()
}

#[test]
fn absent_terms_hold_no_state_in_3d() {
    let mut e = engine(&[
        "effects.friction=false",
        "effects.wall_friction=false",
        "effects.rotation=false",
        "effects.gravity=false",
    ]);
    e.run(2000);
    assert!(!e.has_shear_history() && e.list.shear.is_empty() && e.list.touch.is_empty());
    assert!(!e.has_angular_state() && e.omega.is_empty() && e.torque.is_empty());
    let t = e.terms();
    for absent in [
        Term::Friction,
        Term::WallFriction,
        Term::Rotation,
        Term::Gravity,
    ] {
        assert!(!t.contains(&absent), "{absent:?} in {t:?}");
    }
    assert!(e.contacts().iter().all(|c| c.ft_v == [0.0; 3]));

    let mut f = engine(&[]);
    f.run(2000);
    assert!(f.has_shear_history() && f.has_angular_state());
    assert_eq!(f.omega.len(), 3);
    assert!(f.terms().contains(&Term::Gravity) && f.terms().contains(&Term::SideWalls));
    // with friction and rotation, the tangential forces spin the spheres
    assert!(f.omega.iter().any(|w| w.iter().any(|c| *c != 0.0)));
}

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

#[test]
fn rolling_and_twisting_resistance_hold_state_only_when_asked() {
    // off by default: no term, no history anywhere
    let mut off = engine(&[]);
    off.run(2000);
    let t = off.terms();
    assert!(!t.contains(&Term::RollingResistance) && !t.contains(&Term::TwistingResistance));
    assert_eq!(off.has_resistance_history(), (false, false));
    assert!(off.list.roll.is_empty() && off.list.twist.is_empty());
    assert!(off.wall_roll.iter().all(Vec::is_empty));
    assert!(off.wall_twist.iter().all(Vec::is_empty));
    assert!(off.granular.is_none());
    let s = off.snapshot();
    assert!(s.pair_roll.is_empty() && s.pair_twist.is_empty());

    // rolling only: rolling history for every list entry and grain, none for twisting
    let mut roll = engine(&["effects.rolling=true", "material.mu_r=0.1"]);
    roll.run(2000);
    assert!(roll.terms().contains(&Term::RollingResistance));
    assert!(!roll.terms().contains(&Term::TwistingResistance));
    assert_eq!(roll.has_resistance_history(), (true, false));
    assert_eq!(roll.list.roll.len(), roll.list.len());
    assert!(roll.list.twist.is_empty() && roll.wall_twist.iter().all(Vec::is_empty));
    assert!(roll.wall_roll.iter().all(|h| h.len() == 3));
    // the floor contacts roll the spheres, so some rolling history is non-zero
    roll.run(8000);
    assert!(
        roll.wall_roll[1]
            .iter()
            .any(|h| h.iter().any(|c| *c != 0.0)),
        "{:?} ω {:?} z {:?}",
        roll.wall_roll,
        roll.omega,
        roll.z
    );

    // twisting only
    let mut tw = engine(&["effects.twisting=true"]);
    tw.run(2000);
    assert_eq!(tw.has_resistance_history(), (false, true));
    assert!(tw.list.roll.is_empty() && tw.wall_roll.iter().all(Vec::is_empty));
    assert_eq!(tw.list.twist.len(), tw.list.len());
    let s = tw.snapshot();
    assert!(s.pair_roll.is_empty() && s.pair_twist.len() == s.pair_history.len());
}

#[test]
fn rolling_and_twisting_resistance_are_validated() {
    let text = "dimension = 3\n[container]\nkind = \"cylinder\"\ndiameter = 3.0\n";
    for (sets, says) in [
        (vec!["effects.rolling=true"], "material.mu_r is required"),
        (vec!["material.mu_r=0.1"], "effects.rolling is off"),
        (
            vec!["effects.rolling=true", "material.mu_r=-1.0"],
            "must be a finite number >= 0",
        ),
        (
            vec!["effects.twisting=true", "material.twist_model=\"sds\""],
            "material.k_tw is required",
        ),
        (
            vec!["effects.twisting=true", "material.k_tw=3.0"],
            "used only by twist_model",
        ),
        (
            vec!["effects.twisting=true", "effects.wall_friction=false"],
            "need effects.rotation",
        ),
    ] {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let e = Scene::parse(text, "t.toml", &sets).unwrap_err();
        assert_eq!(e.exit_code(), 2, "{e}");
        assert!(e.to_string().contains(says), "{sets:?}: {e}");
    }
    // 2D scenes have neither
    let e = Scene::parse(
        "",
        "t.toml",
        &["effects.rolling=true".into(), "material.mu_r=0.1".into()],
    )
    .unwrap_err();
    assert!(e.to_string().contains("only in 3D"), "{e}");
}

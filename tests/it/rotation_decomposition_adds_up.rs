//! The rotation study splits each wall contact's tangential-displacement growth into the
//! centre's vertical motion Δy and the rotational part ∓R Δθ (v_s,y = v_y ∓ R ω on the left /
//! right wall). While a contact sticks, the engine's stored shear history grows by exactly that
//! sum; a wrong sign of the rotational term, or the wrong (full-step instead of half-step) ω,
//! breaks the equality. With μ_wall = 50 no wall contact slides; contacts that opened during
//! the relaxation (history reset) are flagged `continuous = false` and left out.

use janssen::analysis::rotation;
use janssen::dem::protocols::{relax::relax, Guard, RelaxParams};
use janssen::dem::{Engine, Scene};

#[test]
fn translational_plus_rotational_equals_history_growth() {
    let s = Scene::load(
        "models/scenes/rotation.toml",
        &[
            "generator.n=30".into(),
            "container.width=4.0".into(),
            "material.mu_wall=50.0".into(),
            "protocol.ke_per_disk=1e-9".into(),
        ],
    )
    .unwrap();
    let mut e = Engine::from_scene(&s).unwrap();
    let mut g = Guard::from_scene(&s);
    let p = RelaxParams::from_scene(&s);
    relax(&mut e, &mut g, &p).unwrap();
    let mut rows = vec![];
    for (k, x) in [1.0, 2.9].iter().enumerate() {
        let (_, r) = rotation::add_and_decompose(&mut e, &mut g, &p, *x, 1.0, 0.05, k + 1).unwrap();
        rows.extend(r);
    }
    let cont: Vec<_> = rows.iter().filter(|r| r.continuous).collect();
    assert!(
        cont.len() >= 4,
        "too few continuous wall contacts: {}",
        cont.len()
    );
    let mut rot_seen = false;
    for r in cont {
        let scale = r.translational.abs() + r.rotational.abs();
        assert!(
            (r.history_growth - r.total()).abs() <= 1e-9 * scale + 1e-13,
            "{r:?}"
        );
        assert_eq!(r.total(), r.translational + r.rotational);
        rot_seen |= r.rotational.abs() > 1e-9;
    }
    assert!(
        rot_seen,
        "no rotation at all: the test would not see a sign error"
    );
    let f = rotation::summarise(&rows);
    assert_eq!(f.contacts, rows.len());
    assert!(f.rotation_fraction >= 0.0 && f.rotation_fraction <= 1.0);
}

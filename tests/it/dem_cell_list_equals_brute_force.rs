//! The Verlet list (cell grid + skin, rebuilt on displacement > skin/2, history carried over
//! rebuilds) and the brute-force all-pairs loop call the same kernel in the same order, so the
//! forces, torques and trajectories must be bit-identical through a dense, colliding,
//! polydisperse pile with friction — including across many list rebuilds.

use janssen::dem::neighbours::Mode;
use janssen::dem::{Engine, Scene};

#[test]
fn verlet_list_equals_brute_force() {
    let s = Scene::parse(
        "seed = 4\n[container]\nwidth = 7.0\n[generator]\nkind = \"lattice\"\nn = 80\npolydispersity = 0.2\ngap = 0.02\n",
        "t.toml",
        &[],
    )
    .unwrap();
    let mut a = Engine::from_scene(&s).unwrap();
    let mut b = Engine::from_scene_with_mode(&s, Mode::Brute).unwrap();
    let mut max_contacts = 0;
    for _ in 0..40 {
        a.run(2500);
        b.run(2500);
        assert_eq!(a.fx, b.fx);
        assert_eq!(a.fy, b.fy);
        assert_eq!(a.torque, b.torque);
        assert_eq!(a.x, b.x);
        max_contacts = max_contacts.max(a.contacts().iter().filter(|c| c.j.is_some()).count());
    }
    assert!(
        a.list.builds > 10,
        "the Verlet list should have been rebuilt: {}",
        a.list.builds
    );
    assert!(a.list.len() < b.list.len() / 5);
    assert!(
        max_contacts > 40,
        "the test must exercise contacts: {max_contacts}"
    );
}

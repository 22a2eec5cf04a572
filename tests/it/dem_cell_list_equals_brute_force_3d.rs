//! In 3D too, the Verlet list (cell grid + skin, rebuilt on displacement > skin/2, shear
//! histories carried over rebuilds) and the brute-force all-pairs loop call the same kernel in
//! the same order, so forces, torques and trajectories of spheres must be bit-identical through
//! a polydisperse pile of spheres with friction and rotation poured into a cylinder (falling,
//! colliding, then dense: about 90 pair contacts) — across many list rebuilds.

use crate::common3d::*;
use janssen::dem::neighbours::Mode;
use janssen::dem::Engine3;

#[test]
fn verlet_list_equals_brute_force_in_3d() {
    let header = "dimension = 3\n[container]\nkind = \"cylinder\"\ndiameter = 5.0\n\
        [material]\nmu = 0.3\n[protocol]\nkind = \"run\"\n";
    let s = scene(&scene_text(
        header,
        &loose_pile(5.0, 6, 1.21, 0.2, 0.5, 2.0, 11),
    ));
    let mut a = Engine3::from_scene(&s).unwrap();
    let mut b = Engine3::from_scene_with_mode(&s, Mode::Brute).unwrap();
    assert!(a.n() >= 50, "{} spheres", a.n());
    let mut max_contacts = 0;
    for _ in 0..24 {
        a.run(5000);
        b.run(5000);
        assert_eq!(a.fx, b.fx);
        assert_eq!(a.fy, b.fy);
        assert_eq!(a.fz, b.fz);
        assert_eq!(a.torque, b.torque);
        assert_eq!(a.x, b.x);
        assert_eq!(a.z, b.z);
        assert_eq!(a.omega, b.omega);
        max_contacts = max_contacts.max(contact_counts(&a).0);
    }
    eprintln!(
        "{} spheres, 120000 steps: {} list builds, up to {max_contacts} pair contacts, bit-identical",
        a.n(),
        a.list.builds
    );
    assert!(
        a.list.builds > 10,
        "the list should have been rebuilt: {}",
        a.list.builds
    );
    assert!(
        max_contacts > 40,
        "the test must exercise contacts: {max_contacts}"
    );
}

//! The 3D wedge analysis on a configuration whose answer is known by construction: in a
//! cylinder of radius 2σ a wall sphere b rises by 2·10⁻⁵ σ; below it, in contact, sphere c moves
//! 3·10⁻⁵ σ radially outward (towards b's wall contact) and pushes b up; a second neighbour
//! below b moves inward, a neighbour above moves outward but pushes b down, and a wall sphere
//! on the other side sinks. The whole field is then turned by a rigid rotation about the axis
//! (the zero mode of a frictionless cylinder). The finding must undo the rotation, name b as
//! the only rise with c as its wedge (outward motion and push as constructed), and list the
//! sinking wall sphere in the control. Any sign slip (outward/inward, up/down, force on i vs
//! on j) or a rotation left in the field changes the answer.

use janssen::analysis::wedge::find_rises;
use janssen::analysis::wedge3d::{moved_grains, rotation_angle, without_rotation};
use janssen::dem::{Engine3, Scene};

const HEADER: &str = "dimension = 3\n[container]\nkind = \"cylinder\"\ndiameter = 4.0\n[effects]\ngravity = false\nfriction = false\nwall_friction = false\n";

#[test]
fn the_wedge_under_a_risen_wall_sphere_is_found_through_a_rigid_rotation() {
    // b, c (below b, inside), d (below b, on the wall), e (other side, wall), f (above b).
    let pos = [
        [1.5, 0.0, 2.0],
        [0.9, 0.0, 1.22],
        [1.5, 0.0, 1.02],
        [-1.5, 0.0, 2.0],
        [1.0, 0.0, 2.85],
    ];
    let u = [
        [0.0, 0.0, 2e-5],
        [3e-5, 0.0, -1e-5],
        [-1e-5, 0.0, 0.0],
        [0.0, 0.0, -1e-5],
        [4e-5, 0.0, 0.0],
    ];
    let mut text = HEADER.to_string();
    for p in &pos {
        text.push_str(&format!(
            "[[particles]]\nx = {}\ny = {}\nz = {}\ndiameter = 1.0\n",
            p[0], p[1], p[2]
        ));
    }
    let scene = Scene::parse(&text, "constructed.toml", &[]).unwrap();
    let eng = Engine3::from_scene(&scene).unwrap();
    let theta = 1e-3;
    let turned: Vec<[f64; 3]> = pos
        .iter()
        .zip(&u)
        .map(|(p, u)| [u[0] - theta * p[1], u[1] + theta * p[0], u[2]])
        .collect();
    let mass = vec![1.0; pos.len()];
    let th = rotation_angle(&pos, &turned, &mass);
    assert!((th - theta).abs() < 1e-15, "rotation {th} vs {theta}");
    let disp: Vec<[f64; 3]> = pos
        .iter()
        .zip(&turned)
        .map(|(p, t)| without_rotation(p, t, th))
        .collect();
    for (a, b) in disp.iter().zip(&u) {
        for k in 0..3 {
            assert!((a[k] - b[k]).abs() < 1e-15, "{a:?} vs {b:?}");
        }
    }
    let radius = vec![0.5; pos.len()];
    let grains = moved_grains(&pos, &disp, &radius, 2.0);
    let walls: Vec<usize> = grains
        .iter()
        .filter(|g| g.outward.is_some())
        .map(|g| g.id)
        .collect();
    assert_eq!(walls, vec![0, 2, 3], "b, d and e touch the wall");
    let contacts = eng.contacts();
    let risen = find_rises(&contacts, &grains, 3.35, 1e-7);
    assert_eq!(risen.len(), 1, "{risen:?}");
    let b = &risen[0];
    assert_eq!(
        (b.disk, b.wall, b.wedge),
        (0, janssen::dem::walls::Wall::Side, Some(1))
    );
    assert!((b.dy - 2e-5).abs() < 1e-15);
    assert!((b.depth - 1.35).abs() < 1e-12);
    assert!((b.wedge_outward - 3e-5).abs() < 1e-15);
    // c pushes b along the line of centres with k_n × overlap: vertical part 0.78/r of it.
    let r = (0.6f64 * 0.6 + 0.78 * 0.78).sqrt();
    let push = scene.material.kn * (1.0 - r) * 0.78 / r;
    assert!(
        (b.wedge_push_up - push).abs() < 1e-9 * push,
        "{} vs {push}",
        b.wedge_push_up
    );
    // The control (vertical displacements flipped): e sank; b's "rise" is gone.
    let flipped: Vec<_> = grains
        .iter()
        .map(|g| janssen::analysis::wedge::Moved {
            disp: [g.disp[0], g.disp[1], -g.disp[2]],
            ..*g
        })
        .collect();
    let sunk = find_rises(&contacts, &flipped, 3.35, 1e-7);
    assert_eq!(sunk.iter().map(|s| s.disk).collect::<Vec<_>>(), vec![3]);
    assert_eq!(sunk[0].wedge, None, "e has no neighbour");
}

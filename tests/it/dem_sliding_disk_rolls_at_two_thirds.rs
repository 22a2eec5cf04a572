//! A disk launched sliding (v0 = 1, ω = 0) on a frictional floor: Coulomb friction decelerates
//! the centre and spins the disk up until the contact point stops slipping, v = R ω. With disk
//! inertia ½MR², momentum about the contact point gives v_final = v0 / (1 + I/(MR²)) = 2/3 v0
//! (a sphere's 2/5 would give 5/7). LAMMPS `nve/sphere disc` gives 0.6667 (docs/physics.md §4).

use janssen::dem::Engine;

#[test]
fn sliding_disk_ends_rolling_at_two_thirds() {
    let s = janssen::dem::Scene::load("models/scenes/sliding.toml", &[]).unwrap();
    let mut e = Engine::from_scene(&s).unwrap();
    e.run(s.protocol.run_steps());
    let v = e.vx[0];
    let w = e.omega[0];
    assert!((v - 2.0 / 3.0).abs() < 1e-4, "final speed {v}");
    assert!(
        (v + 0.5 * w).abs() < 1e-6,
        "not rolling: v = {v}, R ω = {}",
        0.5 * w
    );
    assert!((v - 5.0 / 7.0).abs() > 0.04, "sphere inertia used");
}

#[test]
fn without_rotation_the_disk_slides_to_rest() {
    // rotation off: no angular state, so friction can only stop the disk.
    let s = janssen::dem::Scene::load(
        "models/scenes/sliding.toml",
        &["effects.rotation=false".into()],
    )
    .unwrap();
    let mut e = Engine::from_scene(&s).unwrap();
    assert!(e.omega.is_empty());
    e.run(s.protocol.run_steps());
    assert!(e.vx[0].abs() < 1e-3, "{}", e.vx[0]);
}
